"""compare and load_results: the campaign files equal `deconflict compare`'s."""

import pytest

import deconflict as dc


def test_smoke_campaign_equals_the_compare_command(tmp_path, cli):
    pd = pytest.importorskip("pandas")
    cli("compare", "--preset", "smoke", "--out", tmp_path / "cli", "--no-plots")
    df = dc.compare(preset="smoke", out=tmp_path / "py", threads=2)
    for name in ("results.csv", "summary.md"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert isinstance(df, pd.DataFrame) and len(df) > 0
    again = dc.load_results(tmp_path / "cli")
    pd.testing.assert_frame_equal(df, again)
    # Every float reads back to the bits of the file's shortest round-trip decimals.
    with open(tmp_path / "cli" / "results.csv") as f:
        header = f.readline().strip().split(",")
        column = header.index("min_separation")
        exact = [float(line.split(",")[column]) for line in f]
    assert list(again["min_separation"]) == exact
    # Resuming a finished campaign runs nothing and changes nothing.
    before = (tmp_path / "py" / "results.csv").read_bytes()
    dc.compare(preset="smoke", out=tmp_path / "py")
    assert (tmp_path / "py" / "results.csv").read_bytes() == before


def test_campaign_errors_are_named(tmp_path):
    with pytest.raises(dc.DeconflictError, match="preset"):
        dc.compare(out=tmp_path)
    with pytest.raises(dc.DeconflictError, match="huge"):
        dc.compare(preset="huge", out=tmp_path)
    with pytest.raises(dc.DeconflictError, match="shard"):
        dc.compare(preset="smoke", out=tmp_path, shard="3/2")
    with pytest.raises(dc.DeconflictError, match="missing.toml"):
        dc.compare(tmp_path / "missing.toml", out=tmp_path)
    with pytest.raises(FileNotFoundError, match="results.csv"):
        dc.load_results(tmp_path / "nothing")
