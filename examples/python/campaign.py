"""A comparison campaign analysed with pandas.

    python examples/python/campaign.py [OUT_DIR]

Runs (or resumes) the smoke preset — every method on small instances of every family — into
OUT_DIR (default out/python-campaign), then tabulates per method: runs, runs with a
collision, the worst minimum separation and the fraction of goals reached.
"""

import pathlib
import sys

import deconflict as dc

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main(out):
    results = dc.compare(preset="smoke", out=out)  # a pandas DataFrame, one row per run
    results["collided"] = results["collision_pairs"] > 0
    table = results.groupby("method").agg(
        runs=("run", "count"),
        collided=("collided", "sum"),
        worst_min_separation=("min_separation", "min"),
        goal_vehicles=("goal_vehicles", "sum"),
        goals_reached=("goals_reached", "sum"),
    )
    table["goals_reached_pct"] = 100 * table["goals_reached"] / table["goal_vehicles"]
    print(table.drop(columns=["goal_vehicles", "goals_reached"]).round(3).to_string())
    print(f"\n{len(results)} runs in {out}/results.csv; the command's summary: {out}/summary.md")


if __name__ == "__main__":
    main(pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "out" / "python-campaign")
