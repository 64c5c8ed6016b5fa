"""deconflict: decentralized reactive collision avoidance for unicycle-type vehicles.

The collision-cone law of E. Lalish, K. A. Morgansen and T. Tsukamaki, *Decentralized
Reactive Collision Avoidance for Multiple Unicycle-Type Vehicles* (ACC 2008), its simulator
and its comparison campaigns, from NumPy (and pandas, when installed). The computations run
in Rust and release the GIL; results are bit-identical to the ``deconflict`` command's.

Units throughout: lengths in the scenario's units, time in seconds, angles in radians
(headings counter-clockwise from +x), turn rates in rad/s.

Quick start::

    import deconflict as dc
    d = dc.Controller().decide(own=(0, 0, 0, 1), u_desired=0.0, others=[(10, 0, 3.14159, 1)])
    d.u, d.gamma_plus, d.gamma_minus, d.in_conflict, d.bands
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, Optional, Union

import numpy as np

from . import _native
from ._native import Controller, Decision, DeconflictError, Live, Params, __version__

__all__ = [
    "Controller",
    "Decision",
    "DeconflictError",
    "Live",
    "Params",
    "Simulation",
    "bands",
    "compare",
    "decide_all",
    "load_results",
    "methods",
    "read_scenario",
    "simulate",
    "__version__",
]

PathLike = Union[str, "os.PathLike[str]"]


def _real_array(value: Any, name: str, ndim: int) -> np.ndarray:
    """``value`` as a C-contiguous float64 array of ``ndim`` dimensions, or a clear error."""
    array = np.asarray(value)
    if array.dtype.kind not in "biuf":
        raise TypeError(f"{name}: expected real numbers, got an array of dtype {array.dtype}")
    array = np.asarray(array, dtype=np.float64, order="C")
    if array.ndim != ndim:
        raise ValueError(f"{name}: expected {ndim} dimensions, got shape {array.shape}")
    return array


def _states(states: Any) -> np.ndarray:
    array = _real_array(states, "states", 2) if np.size(states) else np.zeros((0, 4))
    if array.shape[1] != 4:
        raise ValueError(
            f"states: expected an (n, 4) array of x, y, heading, speed; got shape {array.shape}"
        )
    bad = np.argwhere(~np.isfinite(array))
    if bad.size:
        i, j = bad[0]
        column = ("x", "y", "heading", "speed")[j]
        raise ValueError(f"states[{i}, {j}] ({column}) = {array[i, j]} is not finite")
    return array


def decide_all(
    states: Any,
    u_desired: Any = None,
    params: Optional[Params] = None,
    sensing_range: Optional[float] = None,
) -> Dict[str, np.ndarray]:
    """Every vehicle's decision for one traffic picture, in one call.

    Each vehicle senses every other (or, with ``sensing_range`` R, those closer than R), all
    pairs ``params.d_sep`` apart, as ``deconflict bands`` evaluates a snapshot; the results
    equal one ``Controller.decide`` call per vehicle, bit for bit. Vehicles are decided in
    parallel in Rust, with the GIL released.

    Args:
        states: (n, 4) array of x, y, heading (rad), speed (units/s).
        u_desired: (n,) array of desired turn rates, rad/s (default: all 0).
        params: ``Params`` (default: the paper's).
        sensing_range: R, units (> 0 and >= d_sep), or None for all-to-all sensing.

    Returns:
        dict of (n,) arrays: ``u``, ``u_desired`` (saturated), ``gamma_plus``,
        ``gamma_minus`` (rad), ``in_conflict`` and ``follows_desired`` (bool).

    Raises:
        TypeError, ValueError: an array of the wrong dtype, shape or a non-finite value.
        DeconflictError: a value the law rejects (e.g. a negative speed), naming the vehicle.
    """
    array = _states(states)
    n = array.shape[0]
    if u_desired is None:
        ud = np.zeros(n)
    else:
        ud = _real_array(u_desired, "u_desired", np.ndim(u_desired))
        if ud.ndim == 0:
            ud = np.full(n, float(ud))
        elif ud.shape != (n,):
            raise ValueError(f"u_desired: expected shape ({n},) for {n} vehicles, got {ud.shape}")
    return _native.decide_all(array, ud, params, sensing_range)


def bands(
    states: Any, params: Optional[Params] = None, sensing_range: Optional[float] = None
) -> List[np.ndarray]:
    """Each vehicle's conflicting headings after union (the cones of Sec. IV), as
    ``deconflict bands`` prints them.

    Args:
        states: (n, 4) array of x, y, heading (rad), speed (units/s).
        params: ``Params`` (default: the paper's).
        sensing_range: R, units, or None for all-to-all sensing.

    Returns:
        list of n arrays of shape (m_i, 2): absolute (lo, hi) headings, rad, lo in
        [0, 2 pi), hi = lo + width, sorted by lo; (0, 2) when no heading conflicts.
    """
    return _native.bands(_states(states), params, sensing_range)


@dataclass
class Simulation:
    """A simulated run: per-vehicle time series and the run's metrics.

    Arrays of shape (m, n) have one row per recorded instant (``t``) and one column per
    vehicle, in increasing id (``ids``).
    """

    name: str
    t: np.ndarray
    ids: np.ndarray
    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    u: np.ndarray
    u_desired: np.ndarray
    gamma_plus: np.ndarray
    gamma_minus: np.ndarray
    in_conflict: np.ndarray
    follows_desired: np.ndarray
    metrics: Dict[str, Any] = field(repr=False)

    def to_pandas(self):
        """The series as a long pandas DataFrame with the columns of ``trajectory.csv``
        (``t, id, x, y, heading, u, u_desired, gamma_plus, gamma_minus, in_conflict``) plus
        ``follows_desired``, sorted by t then id. Needs pandas."""
        pd = _pandas("Simulation.to_pandas")
        m, n = self.x.shape
        columns = {
            "t": np.repeat(self.t, n),
            "id": np.tile(self.ids, m),
        }
        for key in (
            "x",
            "y",
            "heading",
            "u",
            "u_desired",
            "gamma_plus",
            "gamma_minus",
            "in_conflict",
            "follows_desired",
        ):
            columns[key] = getattr(self, key).reshape(-1)
        return pd.DataFrame(columns)


def simulate(
    scenario: Union[PathLike, Mapping[str, Any]],
    *,
    record_every: int = 1,
    threads: Optional[int] = None,
) -> Simulation:
    """Flies a scenario, as ``deconflict run`` does, and returns its time series.

    Args:
        scenario: a scenario file's path, or its content as a dict (the same keys and
            tables as the TOML file: ``deconflict help scenario``; e.g.
            ``{"duration": 5, "vehicles": [{"x": 0, "y": 0, "heading": 0}, ...]}``).
        record_every: keep every k-th instant (t = 0, k dt, ...), like ``--record-every``.
        threads: worker threads (default: all cores); the results do not depend on it.

    Returns:
        Simulation, whose arrays equal ``trajectory.csv`` and whose ``metrics`` equal
        ``metrics.json`` of ``deconflict run`` on the same scenario, bit for bit.

    Raises:
        DeconflictError: a bad scenario (the message ``deconflict run`` prints), e.g.
            an unknown key, a NaN, an unknown policy.
    """
    if isinstance(scenario, Mapping) and not isinstance(scenario, dict):
        scenario = dict(scenario)
    raw = _native.simulate(scenario, record_every, threads)
    return Simulation(
        name=raw["name"],
        t=raw["t"],
        ids=raw["id"],
        x=raw["x"],
        y=raw["y"],
        heading=raw["heading"],
        u=raw["u"],
        u_desired=raw["u_desired"],
        gamma_plus=raw["gamma_plus"],
        gamma_minus=raw["gamma_minus"],
        in_conflict=raw["in_conflict"],
        follows_desired=raw["follows_desired"],
        metrics=json.loads(raw["metrics_json"]),
    )


def compare(
    campaign: Optional[PathLike] = None,
    *,
    out: PathLike,
    preset: Optional[str] = None,
    shard: Optional[str] = None,
    threads: Optional[int] = None,
):
    """Runs (or resumes) a comparison campaign, as ``deconflict compare`` does.

    Writes ``out/results.csv`` (one row per run, in run order), ``out/summary.md`` and the
    timing files, byte-identical to the command's (which also draws the figures: run
    ``deconflict compare --merge OUT --out OUT2`` for them). Interrupted runs resume where
    they stopped; ``shard="i/n"`` runs every n-th run, for merging later.

    Args:
        campaign: a campaign file's path (``deconflict help campaign``), or None with
            ``preset``.
        out: the output directory.
        preset: "smoke" (seconds) or "full" (minutes on two cores).
        shard: "i/n" (1 <= i <= n), or None for every run.
        threads: worker threads (default: all cores); the results do not depend on it.

    Returns:
        The results as a pandas DataFrame (``load_results(out)``) when pandas is
        installed, else a dict with the counts ``planned``, ``skipped``, ``ran`` and the
        paths ``results`` and ``summary``.
    """
    outcome = _native.compare(
        None if campaign is None else os.fspath(campaign),
        out=os.fspath(out),
        preset=preset,
        shard=shard,
        threads=threads,
    )
    try:
        import pandas  # noqa: F401
    except ImportError:
        return outcome
    return load_results(out)


def load_results(directory: PathLike):
    """A campaign directory's ``results.csv`` as a pandas DataFrame, with every float read
    back exactly (the file holds shortest round-trip decimals). Needs pandas."""
    pd = _pandas("load_results")
    path = os.path.join(os.fspath(directory), "results.csv")
    if not os.path.exists(path):
        raise FileNotFoundError(f"{path}: no results.csv (run compare first)")
    # pandas < 3 parses floats approximately unless asked; pandas >= 3 is exact by default
    # (and deprecates the argument).
    exact = {"float_precision": "round_trip"} if int(pd.__version__.split(".")[0]) < 3 else {}
    return pd.read_csv(path, **exact)


def read_scenario(path: PathLike) -> Dict[str, Any]:
    """A scenario file's content as a dict (any Python >= 3.9; no TOML package needed), to
    change and pass to ``simulate``::

        s = dc.read_scenario("scenarios/random_disc.toml")
        s["duration"] = 5.0
        s["sensing_range"] = 8.0
        sim = dc.simulate(s)
    """
    return _native.read_scenario(os.fspath(path))


def methods() -> List[str]:
    """The avoidance methods a scenario's ``policy`` key or a campaign can name."""
    return list(_native.methods())


def _pandas(what: str):
    try:
        import pandas as pd
    except ImportError as e:  # pragma: no cover - exercised without pandas only
        raise ImportError(f"{what} needs pandas: pip install pandas") from e
    return pd
