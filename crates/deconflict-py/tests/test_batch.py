"""decide_all and bands: one call per traffic picture, against the command and against
per-vehicle Controller.decide calls, bit for bit."""

import math

import numpy as np
import pytest

import deconflict as dc
from conftest import read_bands_csv, write_snapshot
from test_controller import random_states


@pytest.mark.parametrize("n, sensing_range", [(30, None), (300, None), (300, 5.0)])
def test_decide_all_and_bands_equal_the_bands_command(tmp_path, cli, n, sensing_range):
    rng = np.random.default_rng(n)
    states = random_states(rng, n, extent=3.0 * math.sqrt(n))
    write_snapshot(tmp_path / "s.csv", states)
    args = ["bands", tmp_path / "s.csv"]
    if sensing_range is not None:
        args += ["--sensing-range", sensing_range]
    rows = read_bands_csv(cli(*args).stdout)
    got = dc.decide_all(states, params=dc.Params(), sensing_range=sensing_range)
    got_bands = dc.bands(states, sensing_range=sensing_range)
    assert len(rows) == n == len(got["u"]) == len(got_bands)
    for i, row in enumerate(rows):
        assert got["u"][i] == row["u"]
        assert got["gamma_plus"][i] == row["gamma_plus"]
        assert got["gamma_minus"][i] == row["gamma_minus"]
        assert got["in_conflict"][i] == row["in_conflict"]
        assert [tuple(b) for b in got_bands[i]] == row["bands"]
    assert got["u"].dtype == np.float64 and got["in_conflict"].dtype == np.bool_


def test_decide_all_equals_one_decide_per_vehicle():
    rng = np.random.default_rng(5)
    states = random_states(rng, 40)
    u_d = rng.uniform(-2, 2, 40)
    got = dc.decide_all(states, u_d)
    c = dc.Controller()
    for i in range(40):
        d = c.decide(states[i], u_d[i], np.delete(states, i, axis=0))
        assert (got["u"][i], got["u_desired"][i], got["follows_desired"][i]) == (
            d.u,
            d.u_desired,
            d.follows_desired,
        )


def test_inputs_of_any_layout_and_real_dtype_are_accepted():
    rng = np.random.default_rng(6)
    states = random_states(rng, 20)
    base = dc.decide_all(states)
    fortran = dc.decide_all(np.asfortranarray(states))
    strided = dc.decide_all(np.hstack([states, states])[:, :4])
    for key in base:
        assert np.array_equal(base[key], fortran[key]) and np.array_equal(base[key], strided[key])
    assert dc.decide_all(np.array([[0, 0, 0, 1], [10, 0, 3, 1]]))["in_conflict"].all()
    assert dc.decide_all(np.zeros((0, 4)))["u"].shape == (0,)
    assert dc.decide_all(states, 0.5)["u_desired"].shape == (20,)


@pytest.mark.parametrize(
    "states, kwargs, error, message",
    [
        (np.zeros((3, 3)), {}, ValueError, "expected an (n, 4) array"),
        (np.zeros(4), {}, ValueError, "expected 2 dimensions"),
        (np.zeros((2, 4), dtype=complex), {}, TypeError, "dtype complex128"),
        (np.array([["a", "b", "c", "d"]]), {}, TypeError, "expected real numbers"),
        (np.array([[0, 0, 0, 1], [1, math.nan, 0, 1]]), {}, ValueError, "states[1, 1] (y) = nan"),
        (np.array([[0, 0, 0, 1], [5, 0, 0, -1]]), {}, dc.DeconflictError, "vehicle 1"),
        (np.zeros((2, 4)), {"u_desired": np.zeros(3)}, ValueError, "expected shape (2,)"),
        (np.zeros((2, 4)), {"u_desired": [0, math.nan]}, dc.DeconflictError, "u_desired = NaN"),
        (np.zeros((2, 4)), {"sensing_range": 1.0}, dc.DeconflictError, "below the pair separation"),
        (np.zeros((2, 4)), {"sensing_range": -3.0}, dc.DeconflictError, "sensing_range"),
    ],
)
def test_bad_arrays_are_named(states, kwargs, error, message):
    with pytest.raises(error) as e:
        dc.decide_all(states, **kwargs)
    assert message in str(e.value)


def test_bands_names_bad_input():
    with pytest.raises(ValueError, match="states"):
        dc.bands(np.zeros((2, 5)))
