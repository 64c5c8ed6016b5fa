"""Quick start: the law in a vehicle loop, then a scenario of the paper.

    python examples/python/quickstart.py [OUT_DIR]

1. Two vehicles head-on, each running its own Controller on what it senses of the other
   (sense, decide, integrate the unicycle of eq. (1)): they turn away and pass at d_sep.
2. The paper's symmetric six-vehicle scenario (Fig. 5) through `simulate`, plotted with
   matplotlib when it is installed (OUT_DIR/fig5.png; default out/python).
"""

import math
import pathlib
import sys

import numpy as np

import deconflict as dc

ROOT = pathlib.Path(__file__).resolve().parents[2]


def head_on_pair(dt=0.01, duration=20.0):
    params = dc.Params()  # the paper's: d_sep = 2, u_max = 1 rad/s, epsilon = 0.1 rad
    controllers = [dc.Controller(params), dc.Controller(params)]
    states = np.array([[0.0, 0.0, 0.0, 1.0], [10.0, 0.0, math.pi, 1.0]])  # x, y, heading, speed
    closest = math.inf
    for _ in range(int(round(duration / dt))):
        # Sense (each sees the other exactly) and decide, both on the same instant...
        u = [controllers[i].decide(states[i], 0.0, states[[1 - i]]).u for i in range(2)]
        # ...then integrate x' = v cos(psi), y' = v sin(psi), psi' = u (forward Euler).
        for i in range(2):
            x, y, heading, speed = states[i]
            states[i] = [
                x + dt * speed * math.cos(heading),
                y + dt * speed * math.sin(heading),
                heading + dt * u[i],
                speed,
            ]
        closest = min(closest, float(np.hypot(*(states[0, :2] - states[1, :2]))))
    return closest


def main(out):
    closest = head_on_pair()
    print(f"head-on pair: closest approach {closest:.4f} (d_sep = 2)")

    sim = dc.simulate(ROOT / "scenarios" / "paper_symmetric.toml")
    m = sim.metrics
    print(
        f"{sim.name}: {len(sim.ids)} vehicles, {len(sim.t)} instants, "
        f"min separation {m['min_separation']:.4f}, collisions {m['collisions']}"
    )
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no figure (pip install matplotlib)")
        return
    out.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(6, 6))
    for j, vid in enumerate(sim.ids):
        ax.plot(sim.x[:, j], sim.y[:, j], label=f"vehicle {vid}")
        ax.add_patch(plt.Circle((sim.x[-1, j], sim.y[-1, j]), 1.0, fill=False))
    ax.set_aspect("equal")
    ax.set_title("Fig. 5: six vehicles aimed at the centre")
    ax.legend(fontsize=7)
    fig.savefig(out / "fig5.png", dpi=100)
    print(f"wrote {out / 'fig5.png'}")


if __name__ == "__main__":
    main(pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "out" / "python")
