"""The GIL is released while sam integrates: another Python thread makes progress during a
long run. (Held, the other thread could not run at all until the run returned.)"""

import threading
import time

import sam
from conftest import PAPER_EXAMPLE


def test_gil_released_during_run():
    system = sam.System.from_file(PAPER_EXAMPLE)
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.005)

    other = threading.Thread(target=ticker)
    other.start()
    try:
        time.sleep(0.05)
        started = time.perf_counter()
        # About 30 times the paper's run (a second or more here), on a coarse output grid.
        system.run(t_end=60000.0, dt=10.0)
        finished = time.perf_counter()
    finally:
        stop.set()
        other.join()
    during = [t for t in ticks if started <= t <= finished]
    duration = finished - started
    assert duration > 0.3, "the run is too short to tell"
    # The other thread kept ticking through the run: no gap near the run's length (with a
    # wide margin for a loaded machine).
    edges = [started, *during, finished]
    largest_gap = max(b - a for a, b in zip(edges, edges[1:]))
    assert len(during) >= 10, (len(during), duration)
    assert largest_gap < duration / 3, (largest_gap, duration)
