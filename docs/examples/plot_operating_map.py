"""
The mesh at every load: an operating map, drive and coast
=========================================================

Kv, the DTE of each mesh order and the bearing factors of the seed over pinion speed x load
torque, the tooth-pair mesh re-shared at each torque (``hypoid-mbs map``). At light load the
ease-off keeps the pairs near entry and exit unloaded: fewer pairs share the load, k̄ drops
and the LTE is the ease-off's. From a few hundred N m on every engaged pair carries load; the
LTE is then mostly F̄n/k(φ), the stiffness variation of about 2.56 pairs in contact, so it
grows in proportion to the load and Kv − 1 tends to a constant instead of falling as 1/T (as
it would for an LTE that does not depend on the load).

Negative torques load the coast flank (the load drives the gear backwards, as on overrun):
the model is rebuilt on the coast flank's own line of action (its larger pressure angle,
F̄n = T_L over the coast lever arm λ_c,g) and the tooth pairs mesh on the teeth's other
side. The two flanks are contoured apart; the float band around T_L = 0 (no flank loaded) is
not computed.
"""

# %%
import numpy as np

import hypoid_mbs as hm
from hypoid_mbs.outputs.figures.operating_map import operating_map_figure
from hypoid_mbs.outputs.reports.operating_map import operating_map_lines

seed = hm.load_scenario("seed")
# few torques and speeds: this page is computed when the docs are built
m = hm.operating_map(seed, [-2000.0, -1000.0, -250.0, 250.0, 1000.0, 2000.0, 4000.0],
                     np.linspace(500.0, 12000.0, 80))
print("\n".join(operating_map_lines(m)))

# %%
fig = operating_map_figure(m, title="seed: operating map, tooth-pair mesh at each load "
                                    "(T_L < 0: coast flank)")
