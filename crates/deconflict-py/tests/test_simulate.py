"""simulate: trajectories and metrics equal `deconflict run`'s files bit for bit."""

import csv
import json
import math
import sys

import numpy as np
import pytest

import deconflict as dc

SCENARIOS = ["paper_symmetric.toml", "live_random_disc.toml", "static_obstacle.toml"]


def read_trajectory(path):
    """trajectory.csv as {(t, id): row}, floats exact (shortest round-trip decimals)."""
    with open(path) as f:
        return {(float(r["t"]), int(r["id"])): r for r in csv.DictReader(f)}


@pytest.mark.parametrize("name", SCENARIOS)
def test_simulate_equals_the_run_command(tmp_path, cli, root, name):
    path = root / "scenarios" / name
    cli("run", path, "--out", tmp_path, "--no-plots")
    sim = dc.simulate(path)
    rows = read_trajectory(tmp_path / "trajectory.csv")
    m, n = sim.x.shape
    assert len(rows) == m * n and list(sim.ids) == sorted(sim.ids)
    for i, t in enumerate(sim.t):
        for j, vid in enumerate(sim.ids):
            r = rows[(t, int(vid))]
            for key in ("x", "y", "heading", "u", "u_desired", "gamma_plus", "gamma_minus"):
                assert getattr(sim, key)[i, j] == float(r[key]), (name, t, vid, key)
            assert sim.in_conflict[i, j] == (r["in_conflict"] == "true")
    with open(tmp_path / "metrics.json") as f:
        assert sim.metrics == json.load(f)


def test_a_dict_is_the_same_scenario_as_its_file(root):
    if sys.version_info < (3, 11):
        pytest.skip("tomllib needs Python 3.11")
    import tomllib

    path = root / "scenarios" / "paper_random.toml"
    with open(path, "rb") as f:
        content = tomllib.load(f)
    a, b = dc.simulate(path, record_every=50), dc.simulate(content, record_every=50)
    assert np.array_equal(a.x, b.x) and np.array_equal(a.gamma_plus, b.gamma_plus)
    assert a.metrics == b.metrics


def test_a_sensing_table_equals_the_run_commands_sensing_flags(tmp_path, cli, root):
    """Imperfect sensing (issue 12) set in a dict's [sensing] table flies exactly the run
    command's --position-noise/--latency-steps/--dropout, and differs from perfect sensing."""
    path = root / "scenarios" / "random_disc.toml"
    cli(
        "run", path, "--out", tmp_path, "--no-plots", "--no-replay", "--duration", "3",
        "--position-noise", "0.1", "--latency-steps", "3", "--dropout", "0.1",
    )
    content = dc.read_scenario(path)
    content["duration"] = 3.0
    content["sensing"] = {"position_noise": 0.1, "latency_steps": 3, "dropout": 0.1}
    noisy = dc.simulate(content)
    with open(tmp_path / "metrics.json") as f:
        assert noisy.metrics == json.load(f)
    rows = read_trajectory(tmp_path / "trajectory.csv")
    for i, t in enumerate(noisy.t):
        for j, vid in enumerate(noisy.ids):
            assert noisy.x[i, j] == float(rows[(t, int(vid))]["x"])
    del content["sensing"]
    exact = dc.simulate(content)
    assert "sensing" in noisy.metrics and "sensing" not in exact.metrics
    assert not np.array_equal(noisy.x, exact.x)


def test_read_scenario_gives_the_same_scenario_and_can_be_edited(root):
    path = root / "scenarios" / "random_disc.toml"
    content = dc.read_scenario(path)
    a, b = dc.simulate(path, record_every=100), dc.simulate(content, record_every=100)
    assert np.array_equal(a.x, b.x) and a.metrics == b.metrics
    content["duration"] = 2.0
    short = dc.simulate(content, record_every=100)
    assert short.t[-1] == 2.0 and np.array_equal(short.x, a.x[: len(short.t)])
    with pytest.raises(dc.DeconflictError, match="missing.toml"):
        dc.read_scenario(root / "missing.toml")


def test_threads_and_record_every_do_not_change_the_values(root):
    path = root / "scenarios" / "random_disc.toml"
    one = dc.simulate(path, threads=1)
    two = dc.simulate(path, threads=2, record_every=7)
    assert np.array_equal(one.t[::7], two.t)
    assert np.array_equal(one.x[::7], two.x) and np.array_equal(one.u[::7], two.u)
    assert one.metrics == two.metrics


def test_to_pandas_has_the_trajectory_columns(root):
    pd = pytest.importorskip("pandas")
    sim = dc.simulate(root / "scenarios" / "head_on.toml", record_every=100)
    df = sim.to_pandas()
    assert list(df.columns[:10]) == [
        "t", "id", "x", "y", "heading", "u", "u_desired", "gamma_plus", "gamma_minus", "in_conflict",
    ]
    assert len(df) == sim.x.size
    first = df[(df.t == sim.t[1]) & (df.id == sim.ids[1])].iloc[0]
    assert first.x == sim.x[1, 1] and isinstance(df, pd.DataFrame)


def two_vehicles(**top):
    return {
        "duration": 1.0,
        "vehicles": [
            {"x": 0.0, "y": 0.0, "heading": 0.0},
            {"x": 10.0, "y": 0.0, "heading": math.pi},
        ],
        **top,
    }


def test_scenario_errors_carry_the_commands_message(tmp_path, cli):
    bad = tmp_path / "bad.toml"
    bad.write_text("duration = 5.0\ndt = -0.01\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n")
    printed = cli("run", bad, "--out", tmp_path / "o", check=False)
    assert printed.returncode != 0 and printed.stderr.startswith("error: ")
    with pytest.raises(dc.DeconflictError) as e:
        dc.simulate(bad)
    assert str(e.value) == printed.stderr.strip()[len("error: "):]


@pytest.mark.parametrize(
    "scenario, message",
    [
        (two_vehicles(colour="red"), "colour"),
        (two_vehicles(dt=math.nan), "dt"),
        (two_vehicles(policy="teleport"), "teleport"),
        (two_vehicles(duration=None), "scenario.duration"),
        (two_vehicles(duration=object()), "scenario.duration"),
    ],
)
def test_bad_dicts_are_named(scenario, message):
    with pytest.raises(dc.DeconflictError) as e:
        dc.simulate(scenario)
    assert message in str(e.value)


def test_other_bad_calls(tmp_path):
    with pytest.raises(dc.DeconflictError, match="record_every"):
        dc.simulate(two_vehicles(), record_every=0)
    with pytest.raises(dc.DeconflictError, match="threads"):
        dc.simulate(two_vehicles(), threads=0)
    with pytest.raises(dc.DeconflictError, match="missing.toml"):
        dc.simulate(tmp_path / "missing.toml")
    with pytest.raises(TypeError, match="expected a path"):
        dc.simulate(42)


def test_methods_lists_the_registry():
    names = dc.methods()
    assert {"deconflict", "deconflict-live", "orca", "cbf", "none"} <= set(names)
    sim = dc.simulate(two_vehicles(policy="orca"))
    assert sim.metrics["policy"] == "orca"
