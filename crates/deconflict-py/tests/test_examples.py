"""The Python examples run and say what they should."""

import subprocess
import sys

import pytest


def run(root, name, out):
    return subprocess.run(
        [sys.executable, str(root / "examples" / "python" / name), str(out)],
        capture_output=True,
        text=True,
        check=True,
    ).stdout


def test_quickstart(root, tmp_path):
    text = run(root, "quickstart.py", tmp_path)
    closest = float(text.split("closest approach ")[1].split()[0])
    assert 2.0 <= closest < 3.0, text  # they pass outside d_sep = 2, without a wide detour
    assert "paper_symmetric" in text and "collisions 0" in text


def test_campaign(root, tmp_path):
    pytest.importorskip("pandas")
    text = run(root, "campaign.py", tmp_path)
    assert "deconflict-live" in text and "orca" in text
    assert (tmp_path / "results.csv").exists()
