"""Shared fixtures: the repository's root, the CLI binary and the CLI's own tables.

The tests compare the Python package with the `sam` program itself, not with earlier
output of Python: `sam_bin` is the CLI built from the same source (scripts/test.sh builds
it with the Rust suite; set SAM_BIN to use another build).
"""

import csv
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PAPER_EXAMPLE = ROOT / "examples" / "nutation_damper.toml"
PAPER_EXAMPLE_CONSTANTS = ROOT / "examples" / "nutation_damper_constants.toml"


@pytest.fixture(scope="session")
def sam_bin() -> Path:
    """The `sam` CLI binary, built from this checkout if SAM_BIN does not name one."""
    given = os.environ.get("SAM_BIN")
    if given:
        path = Path(given)
    else:
        subprocess.run(
            ["cargo", "build", "--release", "--quiet", "-p", "sam-cli"],
            cwd=ROOT,
            check=True,
        )
        path = ROOT / "target" / "release" / "sam"
    assert path.is_file(), f"no sam binary at {path}"
    return path


def run_cli(sam_bin: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    """Runs `sam ARGS` (piped, so quiet) and returns the finished process."""
    done = subprocess.run(
        [str(sam_bin), *args], capture_output=True, text=True, cwd=ROOT
    )
    if check:
        assert done.returncode == 0, done.stderr
    return done


def cli_error(sam_bin: Path, *args: str) -> str:
    """The CLI's error message (its stderr line without `error: `); asserts exit code 1."""
    done = run_cli(sam_bin, *args, check=False)
    assert done.returncode == 1, done.stdout
    assert done.stderr.startswith("error: ")
    return done.stderr[len("error: ") :].rstrip("\n")


def read_csv(path: Path) -> tuple[list[str], dict[str, list[float]]]:
    """A CSV table as (header, {column: values}), each cell read by Python's float()."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    columns = {name: [float(r[k]) for r in rows[1:]] for k, name in enumerate(header)}
    return header, columns
