"""Controller, Decision, Params and Live: values against the command and against
Definition 2 evaluated directly; every error path."""

import math

import numpy as np
import pytest

import deconflict as dc
from conftest import read_bands_csv, write_snapshot


def random_states(rng, n, extent=12.0):
    return np.column_stack(
        [
            rng.uniform(-extent, extent, n),
            rng.uniform(-extent, extent, n),
            rng.uniform(-math.pi, math.pi, n),
            rng.uniform(0.5, 1.5, n),
        ]
    )


def test_head_on_pair_turns_left_at_full_rate():
    d = dc.Controller().decide((0.0, 0.0, 0.0, 1.0), 0.0, [(10.0, 0.0, math.pi, 1.0)])
    assert d.in_conflict and d.u == 1.0 and d.piece == "full_left"
    assert d.gamma_plus < 0 < d.gamma_minus
    assert len(d.bands) == 1 and d.band_sources == [(0, 0)]
    lo, hi = d.bands[0]
    # The own heading 0 is inside the band (hi passes 2 pi).
    assert 0 <= lo < 2 * math.pi < hi


def test_no_neighbours_flies_the_saturated_desired_rate():
    c = dc.Controller(dc.Params(u_max=0.5))
    d = c.decide((1.0, 2.0, 0.3, 1.0), 2.0)
    assert d.u == 0.5 and d.u_desired == 0.5 and d.desired_limited and d.follows_desired
    assert d.bands == [] and not d.in_conflict and d.piece == "desired"
    asym = dc.Controller(dc.Params(saturation="asymmetric")).decide((0, 0, 0, 1), -1.0)
    assert asym.u == -0.5  # eq. (42): right turns limited to u_max / 2


def test_array_and_list_inputs_agree():
    rng = np.random.default_rng(1)
    others = random_states(rng, 7)
    c = dc.Controller()
    a = c.decide(np.array([0.0, 0.0, 0.2, 1.0]), 0.1, others)
    b = c.decide([0.0, 0.0, 0.2, 1.0], 0.1, [tuple(r) for r in others])
    assert (a.u, a.gamma_plus, a.gamma_minus, a.bands) == (b.u, b.gamma_plus, b.gamma_minus, b.bands)
    ints = c.decide((0, 0, 0, 1), 0, np.array([[10, 0, 3, 1]]))  # integer arrays convert
    assert ints.in_conflict


def test_a_fifth_column_is_the_pair_separation():
    c = dc.Controller()
    other = (10.0, 1.5, math.pi, 1.0)  # passes 1.5 away: a conflict only with d_sep > 1.5
    assert c.decide((0, 0, 0, 1), 0.0, [other]).in_conflict
    assert not c.decide((0, 0, 0, 1), 0.0, [other + (1.0,)]).in_conflict


def definition_2(own, other, d_sep):
    """Definition 2 directly: both fly straight at constant speed; the pair is in conflict if
    their distance ever drops below d_sep (closest approach of the relative motion)."""
    r = np.array([other[0] - own[0], other[1] - own[1]])
    v = np.array(
        [
            other[3] * math.cos(other[2]) - own[3] * math.cos(own[2]),
            other[3] * math.sin(other[2]) - own[3] * math.sin(own[2]),
        ]
    )
    vv = v @ v
    t = 0.0 if vv == 0 else max(0.0, -(r @ v) / vv)
    return np.linalg.norm(r + t * v), t


def test_in_conflict_is_definition_2_on_random_pairs():
    """Tolerance: pairs whose closest approach is within 1e-9 of d_sep are skipped (the
    boundary is where the printed cone edge and the sampled definition may round apart)."""
    rng = np.random.default_rng(2)
    c = dc.Controller()
    checked = 0
    for _ in range(2000):
        own = (0.0, 0.0, rng.uniform(-math.pi, math.pi), rng.uniform(0.2, 2.0))
        other = tuple(random_states(rng, 1, extent=8.0)[0])
        miss, _ = definition_2(own, other, 2.0)
        if abs(miss - 2.0) < 1e-9 or math.hypot(other[0], other[1]) <= 2.0:
            continue
        assert c.decide(own, 0.0, [other]).in_conflict == (miss < 2.0), (own, other, miss)
        checked += 1
    assert checked > 1500


def test_decisions_equal_the_bands_command_bit_for_bit(tmp_path, cli):
    rng = np.random.default_rng(3)
    states = random_states(rng, 25)
    write_snapshot(tmp_path / "s.csv", states)
    rows = read_bands_csv(cli("bands", tmp_path / "s.csv").stdout)
    c = dc.Controller()
    for i, row in enumerate(rows):
        others = np.delete(states, i, axis=0)
        d = c.decide(states[i], 0.0, others)
        assert (d.u, d.gamma_plus, d.gamma_minus, d.in_conflict) == (
            row["u"],
            row["gamma_plus"],
            row["gamma_minus"],
            row["in_conflict"],
        )
        assert d.bands == row["bands"]
        assert len(d.band_sources) == len(d.bands)


@pytest.mark.parametrize(
    "own, others, message",
    [
        ((0, 0, math.nan, 1), [], "heading = NaN is not finite"),
        ((0, 0, 0, -1), [], "speed = -1 is out of range"),
        ((0, 0, 0), [], "own: expected (x, y, heading, speed)"),
        ("abcd", [], "own: expected (x, y, heading, speed)"),
        ((0, 0, 0, 1), [(1, 2, math.inf, 1)], "others[0]: heading = inf is not finite"),
        ((0, 0, 0, 1), [(5, 0, 0, 1), (1, 2, 0, -2)], "others[1]: speed = -2 is out of range"),
        ((0, 0, 0, 1), [(5, 0, 0, 1, -1.0)], "others[0]: d_sep = -1 is out of range"),
        ((0, 0, 0, 1), [(5, 0, 0)], "others[0]: expected (x, y, heading, speed[, d_sep])"),
        ((0, 0, 0, 1), np.zeros((3, 2)), "expected a (k, 4) or (k, 5) array, got shape (3, 2)"),
        ((0, 0, 0, 1), "nope", "others: expected a (k, 4) array"),
    ],
)
def test_bad_decide_input_is_named(own, others, message):
    with pytest.raises(dc.DeconflictError) as e:
        dc.Controller().decide(own, 0.0, others)
    assert message in str(e.value)
    assert isinstance(e.value, ValueError)


def test_bad_u_desired_is_named():
    with pytest.raises(dc.DeconflictError, match="u_desired = NaN is not finite"):
        dc.Controller().decide((0, 0, 0, 1), math.nan)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"d_sep": 0.0}, "d_sep = 0 is out of range"),
        ({"d_sep": math.nan}, "d_sep = NaN is not finite"),
        ({"u_max": -1.0}, "u_max = -1 is out of range"),
        ({"epsilon": 0.0}, "epsilon = 0 is out of range"),
        ({"saturation": "left"}, 'saturation = "left"'),
        ({"right_fraction": 0.3}, "applies to saturation = \"asymmetric\" only"),
        ({"saturation": "asymmetric", "right_fraction": 2.0}, "right_fraction = 2 is out of range"),
    ],
)
def test_bad_params_are_named(kwargs, message):
    with pytest.raises(dc.DeconflictError) as e:
        dc.Params(**kwargs)
    assert message in str(e.value)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"horizon": -1.0}, "horizon = -1 is out of range"),
        ({"exit": "sideways"}, 'exit = "sideways"'),
        ({"bias": 0.2}, "applies to exit"),
        ({"widening": 4.0}, "widening = 4 is out of range"),
    ],
)
def test_bad_live_options_are_named(kwargs, message):
    with pytest.raises(dc.DeconflictError) as e:
        dc.Live(**kwargs)
    assert message in str(e.value)


def test_params_round_trip_and_extension():
    p = dc.Params(d_sep=3.0, saturation="asymmetric")
    assert (p.d_sep, p.u_max, p.epsilon, p.saturation, p.right_fraction) == (
        3.0,
        1.0,
        0.1,
        "asymmetric",
        0.5,
    )
    assert p.live is None and p == dc.Params(d_sep=3.0, saturation="asymmetric")
    live = p.deconflict_live().live
    assert live == dc.Live.recommended(1.0, 0.1)
    assert (live.horizon, live.exit, live.bias, live.widening) == (2 * math.pi, "shared-sense", 0.5, 0.1)
    assert "Live(" in repr(p.deconflict_live())
    c = dc.Controller(p.deconflict_live())
    assert c.params.live == live
    c.decide((0, 0, 0, 1), 0.0, [(10, 0, math.pi, 1)])  # the extension's path runs
