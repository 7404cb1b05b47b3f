"""Operating-point map: Kv, DTE per mesh order and bearing factors over speed x torque."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class OperatingMap:
    """Analytic results over T load torques x S pinion speeds, the linear model rebuilt at
    each torque (k_bar, F_n_bar and the LTE at that load; torques < 0 on the coast flank).

    The (T, S) arrays are values on the user's speed grid; ``max_kv`` and
    ``speed_of_max_kv`` per torque are the resonance-refined maxima of each torque's Kv
    curve (as ``kv`` reports them), so a coarse grid cannot step over a peak.
    """

    mesh_source: str  # "tooth_pairs", "scenario" or "tables"
    torques_nm: np.ndarray  # (T,)
    speeds_rpm: np.ndarray  # (S,)
    kv: np.ndarray  # (T, S) max Fn / F_n_bar
    fn_min: np.ndarray  # (T, S) N
    static_mesh_force: np.ndarray  # (T,) F_n_bar = |T_L| / |lambda_g| of the flank (N)
    mean_mesh_stiffness: np.ndarray  # (T,) k_bar at that load (N/m)
    loaded_pairs: np.ndarray  # (T,) mean number of loaded tooth pairs (nan: not tooth pairs)
    lte_peak_to_peak: np.ndarray  # (T,) peak-to-peak LTE at that load (m)
    orders: np.ndarray  # (H,) whole mesh orders reported for the DTE
    dte_amplitudes: np.ndarray  # (T, S, H) |D_h| (m)
    bearing_kv: dict[str, np.ndarray]  # member -> (T, S) max |F_b| / |F_b_bar|
    natural_frequencies_hz: np.ndarray  # (T, m) elastic undamped modes at each load
    max_kv: np.ndarray  # (T,) resonance-refined maximum of each torque's Kv curve
    speed_of_max_kv: np.ndarray  # (T,) rpm

    @property
    def flanks(self) -> tuple[str, ...]:
        """The flank each torque loads: "drive" (T_L > 0) or "coast" (T_L < 0, its own line of
        action; F_n_bar = |T_L| / |lambda_c,g|)."""
        return tuple("coast" if t < 0.0 else "drive" for t in self.torques_nm)

    @property
    def contact_loss(self) -> np.ndarray:
        """(T, S) bool: min Fn < 0 (teeth separate: the linear result is invalid there)."""
        return self.fn_min < 0.0
