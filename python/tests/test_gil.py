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
    setup = f"s = sam.System.from_file({str(PAPER_EXAMPLE)!r})\n"
    out = _interrupted("s.run(t_end=1e7, dt=10.0, force=True)", setup)
    assert "interrupted: stopped on request at t = " in out, out


def _interrupted(call: str, setup: str = ""):
    """Runs `call` in a child Python, sends it SIGINT once it started, and returns its
    output and how long it took to end after the signal."""
    import os
    import signal
    import subprocess
    import sys

    script = (
        "import sys, sam\n"
        f"{setup}"
        "print('started', flush=True)\n"
        "try:\n"
        f"    {call}\n"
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
    # Not a timing test: the work would take minutes; a loaded machine has seconds to spare.
    assert waited < 30, waited
    return out


def test_err_ctrl_c_stops_a_long_sweep_soon():
    """SIGINT during sam.sweep() (rayon's threads, the GIL released) was ignored until every
    case had run: the cases poll a stop flag that the calling thread sets from Python's
    signals, and KeyboardInterrupt is raised."""
    text = PAPER_EXAMPLE.read_text()
    setup = (
        f"system_text = {text!r}\n"
        "plan = sam.Sweep.from_toml('system = \"p.toml\"\\nt_end = 1e7\\ndt = 10.0\\n"
        "[vary]\\nmu = [50.0, 60.0, 70.0, 80.0]\\n', system_text)\n"
    )
    out = _interrupted("sam.sweep_table(plan, threads=2, force=True)", setup)
    assert "interrupted: the sweep was stopped on request: 0 of 4 cases had finished" in out, out


def test_err_ctrl_c_stops_a_long_stability_chart_soon():
    """SIGINT during system.stability_chart() was ignored until every point was analysed:
    the chart's sink ends it once the calling thread saw the signal."""
    setup = f"s = sam.System.from_file({str(PAPER_EXAMPLE)!r})\n"
    out = _interrupted(
        "s.stability_chart(['sigma=16.68..166.8:1000:log', 'mu=33.36..333.6:1000:log'], axis=3)",
        setup,
    )
    assert "interrupted: the chart was stopped on request: " in out, out
    assert " of 1000000 points had been analysed; no chart is returned" in out, out
