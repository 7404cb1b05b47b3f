"""Results of Exudyn's run-up and coast-down of the 14-DOF model (members with free tilts on
their bearings): frozen containers, no physics (:mod:`hypoid_mbs.solvers.multibody.
six_dof_runup`).

The fields of the 10-DOF :class:`~hypoid_mbs.results.multibody.MultibodySweep` keep their
meaning, except that ``dofs`` and ``velocities`` are X, X' of the 14-DOF model (order
:data:`hypoid_mbs.model.six_dof_model.DOF_NAMES`) and ``bearing_forces`` is per *bearing*
(its name from the layout): its load on the housing in its own frame, (F_t, F_r, F_a, M_t,
M_r, M_a) = K_b d + C_b d' (N, N m), static part included.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypoid_mbs.results.multibody import MultibodySweep


@dataclass(frozen=True)
class SixDofSweep(MultibodySweep):
    """Speed ramp of the 14-DOF model: Kv envelope per mesh cycle (as the 10-DOF sweep), each
    bearing's force and the misalignment at the mesh over time.

    ``misalignment`` (n, 4): Delta E, Delta P, Delta G (m) and Delta Sigma (rad) of the
    pinion relative to the gear at the mean point, static part included.
    """

    misalignment: np.ndarray | None = None
    # the analytic model's static values, for the like-for-like plots
    static_bearing_forces: dict[str, np.ndarray] | None = None
    static_misalignment: np.ndarray | None = None

    @property
    def dof_names(self) -> tuple[str, ...]:
        from hypoid_mbs.model.six_dof_model import DOF_NAMES
        return DOF_NAMES

    @property
    def bearing_names(self) -> tuple[str, ...]:
        return tuple(self.bearing_forces)
