"""Type stubs of the native module (Rust, pyo3). Units: lengths in the scenario's units,
seconds, radians (headings counter-clockwise from +x), rad/s."""

from os import PathLike
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

class DeconflictError(ValueError):
    """A rejected input or a failed run; the message is the one ``deconflict`` prints."""

class Live:
    """Options of the dense-traffic extension ``deconflict-live``; ``Live()`` is the paper's law."""

    def __init__(
        self,
        horizon: Optional[float] = None,
        near_field: bool = False,
        exit: str = "nearest",
        bias: Optional[float] = None,
        widening: float = 0.0,
    ) -> None: ...
    @staticmethod
    def recommended(u_max: float, epsilon: float) -> Live: ...
    @property
    def horizon(self) -> Optional[float]:
        """Look-ahead tau of Definition 2, s; None: infinite (the paper's)."""
    @property
    def near_field(self) -> bool: ...
    @property
    def exit(self) -> str:
        """"nearest", "shared-sense" or "pair-sense"."""
    @property
    def bias(self) -> Optional[float]:
        """Tie bias of the shared or pair sense, rad."""
    @property
    def widening(self) -> float:
        """Margin delta, rad."""

class Params:
    """Parameters of the law (defaults: the paper's Sec. V values)."""

    def __init__(
        self,
        d_sep: float = 2.0,
        u_max: float = 1.0,
        epsilon: float = 0.1,
        saturation: str = "symmetric",
        right_fraction: Optional[float] = None,
        live: Optional[Live] = None,
    ) -> None: ...
    def deconflict_live(self) -> Params: ...
    @property
    def d_sep(self) -> float:
        """Minimum allowed distance between centres (Definition 1), units."""
    @property
    def u_max(self) -> float:
        """Turn-rate limit, eq. (2), rad/s."""
    @property
    def epsilon(self) -> float:
        """Width of F's transition band, eq. (27), rad."""
    @property
    def saturation(self) -> str:
        """"symmetric" (eq. (28)) or "asymmetric" (eq. (42))."""
    @property
    def right_fraction(self) -> Optional[float]: ...
    @property
    def live(self) -> Optional[Live]: ...

class Decision:
    """One control decision."""

    @property
    def u(self) -> float:
        """Turn rate to fly, rad/s."""
    @property
    def u_desired(self) -> float:
        """Desired turn rate after saturation, rad/s."""
    @property
    def desired_limited(self) -> bool: ...
    @property
    def gamma_plus(self) -> float:
        """gamma+, eq. (25), rad (<= 0 in conflict)."""
    @property
    def gamma_minus(self) -> float:
        """gamma-, eq. (26), rad."""
    @property
    def in_conflict(self) -> bool:
        """The heading is inside a united cone (Definition 2)."""
    @property
    def follows_desired(self) -> bool: ...
    @property
    def piece(self) -> str:
        """Piece of F, eq. (27): "desired", "right_band", "full_left", "left_band",
        "full_right" or "corner"."""
    @property
    def separation_violations(self) -> int: ...
    @property
    def bands(self) -> List[Tuple[float, float]]:
        """Conflicting headings after union, absolute (lo, hi), rad, sorted by lo."""
    @property
    def band_sources(self) -> List[Tuple[int, int]]:
        """Per band, the ``others`` indices whose cones give its lo and hi edges."""

_Rows = Union[npt.ArrayLike, Sequence[Sequence[float]]]

class Controller:
    """One vehicle's controller; reuses its buffers from call to call."""

    def __init__(self, params: Optional[Params] = None) -> None: ...
    @property
    def params(self) -> Params: ...
    def decide(
        self,
        own: Sequence[float],
        u_desired: float,
        others: Optional[_Rows] = None,
    ) -> Decision: ...

def decide_all(
    states: npt.NDArray[np.float64],
    u_desired: npt.NDArray[np.float64],
    params: Optional[Params] = None,
    sensing_range: Optional[float] = None,
) -> Dict[str, np.ndarray]: ...
def bands(
    states: npt.NDArray[np.float64],
    params: Optional[Params] = None,
    sensing_range: Optional[float] = None,
) -> List[npt.NDArray[np.float64]]: ...
def bench_decide_all(
    states: npt.NDArray[np.float64],
    u_desired: npt.NDArray[np.float64],
    repeats: int,
    params: Optional[Params] = None,
    sensing_range: Optional[float] = None,
) -> float: ...
def bench_decide(
    own: Sequence[float],
    u_desired: float,
    others: _Rows,
    repeats: int,
    params: Optional[Params] = None,
) -> float: ...
def simulate(
    scenario: Union[str, PathLike[str], Mapping[str, Any]],
    record_every: int = 1,
    threads: Optional[int] = None,
) -> Dict[str, Any]: ...
def read_scenario(path: str) -> Dict[str, Any]: ...
def scenario_from_dict(scenario: Mapping[str, Any]) -> str: ...
def compare(
    campaign: Optional[str] = None,
    *,
    out: str,
    preset: Optional[str] = None,
    shard: Optional[str] = None,
    threads: Optional[int] = None,
) -> Dict[str, Any]: ...
def methods() -> List[str]: ...
