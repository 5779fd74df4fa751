"""Type stubs of the native module (see rotorfault/__init__.py for the package API)."""

from os import PathLike
from typing import Any, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

Overrides = Union[Mapping[str, Any], Sequence[str], str, None]
FloatArray = npt.NDArray[np.float64]

class CaseError(ValueError):
    """Bad input; the message names file, line, column and key as the CLI's."""

class NumericalError(RuntimeError):
    """Singular matrix, NaN, divergence, unlocatable event."""

class Case:
    """A checked case and its finite-element model."""

    @staticmethod
    def from_toml(text: str, name: str = "<string>", set: Overrides = None) -> "Case": ...
    def with_overrides(self, set: Overrides) -> "Case": ...
    @property
    def name(self) -> str: ...
    @property
    def n_nodes(self) -> int: ...
    @property
    def node_x(self) -> FloatArray:
        """Axial node positions (m), shape (n_nodes,)."""
    @property
    def speed_rpm(self) -> Optional[float]: ...
    def to_toml(self) -> str: ...
    def critical_speeds(
        self, range: Tuple[float, float] = (100.0, 30000.0), regime: str = "contact"
    ) -> dict[str, Any]:
        """`critical --json`: {"critical_speeds_rpm": array (r/min), "damping": str, "damping_ratios": array}."""
    def modal(self, speed_rpm: float, modes: int = 10, regime: str = "contact") -> dict[str, Any]:
        """`modal --json`: speed_rpm, modes [{frequency_hz, natural_frequency_hz,
        damping_ratio, log_decrement, whirl}], overdamped, heavily_damped."""
    def campbell(
        self, speeds_rpm: Union[Sequence[float], FloatArray], modes: int = 8, regime: str = "contact"
    ) -> dict[str, Any]:
        """`campbell --json`: speeds_rpm (n,), frequencies_hz (n, modes) Hz, whirl, critical_speeds_rpm."""
    def unbalance(
        self,
        speeds_rpm: Union[Sequence[float], FloatArray],
        node: int,
        direction: str = "y",
        operating: Optional[Tuple[float, float]] = None,
        regime: str = "contact",
    ) -> dict[str, Any]:
        """`unbalance --json`: node, dir, speeds_rpm, amplitude_m (0-peak, m), phase_deg, peaks."""
    def simulate(self, speed_rpm: Optional[float] = None, **flags: Any) -> dict[str, Any]:
        """One nonlinear run. Keywords are `simulate`'s flags: revs=1200, transient=500,
        samples_per_rev=256, node=26, method="exact", newmark_steps=4096,
        initial="equilibrium", lyapunov=True, floquet=True.

        Returns `simulate --json`'s fields (verdict, period, reason, lyapunov {per_s, per_rev,
        uncertainty_per_rev}, zero_one_k, distinct_poincare_points, poincare (revs, 2) m,
        peak_to_peak, spectrum_peaks_y, switches, wall_s) plus time_s (n,) s,
        displacement_m (n, 2) m and velocity_m_s (n, 2) m/s as columns (y, z),
        pedestal_displacement_m (n,) or None, spectrum {order, amplitude_y_m, amplitude_z_m,
        phase_y_rad, phase_z_rad} and evidence; n = revs * samples_per_rev."""

def load_case(path: Union[str, PathLike[str]], set: Overrides = None) -> Case: ...
def sweep(
    case: Case,
    params: Union[str, Sequence[str]],
    *,
    set: Overrides = None,
    threads: Optional[int] = None,
    out: Optional[str] = None,
    resume: bool = False,
    **flags: Any,
) -> list[dict[str, Any]]: ...
def ross_to_case_toml(text: str, name: str = "<ross>") -> str: ...
def case_to_ross_toml(case: Case) -> Tuple[str, list[str]]: ...
