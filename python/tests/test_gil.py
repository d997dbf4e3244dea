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


def test_ctrl_c_stops_a_long_run_soon():
    """SIGINT during a long run raises KeyboardInterrupt within moments, not when the run
    would have returned (minutes here): the run's stop flag asks Python for signals."""
    import os
    import signal
    import subprocess
    import sys

    script = (
        "import sys, sam\n"
        f"s = sam.System.from_file({str(PAPER_EXAMPLE)!r})\n"
        "print('started', flush=True)\n"
        "try:\n"
        "    s.run(t_end=1e7, dt=10.0, force=True)\n"
        "except KeyboardInterrupt as e:\n"
        "    print('interrupted:', e, flush=True)\n"
        "    sys.exit(3)\n"
        "print('finished', flush=True)\n"
    )
    child = subprocess.Popen(
        [sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        assert child.stdout.readline().strip() == "started"
        time.sleep(0.5)
        sent = time.perf_counter()
        os.kill(child.pid, signal.SIGINT)
        out, err = child.communicate(timeout=60)
        waited = time.perf_counter() - sent
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    assert child.returncode == 3, (out, err)
    assert "interrupted: stopped on request at t = " in out, out
    # Not a timing test: the run would take minutes; a loaded machine has seconds to spare.
    assert waited < 30, waited
