"""The example script of examples/python runs and reports what the paper shows."""

import subprocess
import sys

from conftest import ROOT

SCRIPT = ROOT / "examples" / "python" / "paper_example.py"


def test_example_script_runs(tmp_path):
    done = subprocess.run(
        [sys.executable, str(SCRIPT), "--plot", str(tmp_path / "alpha.png")],
        capture_output=True,
        text=True,
        cwd=tmp_path,  # the script finds the example from its own location
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    assert "verdict: the linearized model is trustworthy" in done.stdout
    assert "alpha(2000 s): linear 83.28" in done.stdout
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        assert "Matplotlib is not installed" in done.stdout
    else:
        assert (tmp_path / "alpha.png").read_bytes()[:4] == b"\x89PNG"
