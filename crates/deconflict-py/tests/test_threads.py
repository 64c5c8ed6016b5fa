"""The GIL is released while Rust computes: other Python threads keep running."""

import math
import threading
import time

import deconflict as dc


def test_simulation_releases_the_gil():
    """One simulation call (80 vehicles on a circle, one thread, about half a second) runs in
    a worker while this thread ticks. Holding the GIL would stall the ticks for the whole
    call; released, the longest pause is a scheduler slice. Bound: half the call's own
    duration (generous on a loaded machine; a stall would be all of it)."""
    n, radius = 80, 60.0
    scenario = {
        "duration": 10.0,
        "vehicles": [
            {
                "x": radius * math.cos(2 * math.pi * i / n),
                "y": radius * math.sin(2 * math.pi * i / n),
                "heading": 2 * math.pi * i / n + math.pi,
            }
            for i in range(n)
        ],
    }
    done = {}

    def work():
        start = time.perf_counter()
        dc.simulate(scenario, threads=1, record_every=100)
        done["seconds"] = time.perf_counter() - start

    worker = threading.Thread(target=work)
    ticks, longest = 0, 0.0
    last = time.perf_counter()
    worker.start()
    while worker.is_alive():
        now = time.perf_counter()
        longest = max(longest, now - last)
        last = now
        ticks += 1
        time.sleep(0.001)
    worker.join()
    assert done["seconds"] > 0.05, done
    assert longest < 0.5 * done["seconds"], (longest, done, ticks)
