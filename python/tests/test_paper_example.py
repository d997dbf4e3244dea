"""The paper's example (Roth & Kane 1976, Table 1 and Fig. 2) from Python equals the CLI's
tables to the last digit, and shows the paper's figures."""

import math

import numpy as np
import pytest

import sam
from conftest import PAPER_EXAMPLE, read_csv, run_cli


def assert_same_table(run: "sam.Run", csv_path) -> None:
    """Same columns in the same order, and every value bit for bit."""
    header, cli = read_csv(csv_path)
    assert run.columns == header
    table = run.table
    assert list(table) == header
    for name in header:
        ours = table[name]
        theirs = np.array(cli[name], dtype=np.float64)
        assert ours.dtype == np.float64
        assert ours.shape == theirs.shape, name
        # Bit for bit (also -0.0 against 0.0), not approximately.
        assert ours.tobytes() == theirs.tobytes(), name


@pytest.mark.parametrize("model", ["linear", "exact"])
def test_regress_paper_example_equals_cli_csv(sam_bin, tmp_path, model):
    out = tmp_path / f"{model}.csv"
    done = run_cli(sam_bin, "run", str(PAPER_EXAMPLE), "-o", str(out), "--model", model)
    run = sam.System.from_file(PAPER_EXAMPLE).run(model=model)
    assert_same_table(run, out)
    # The summary is the CLI's, word for word.
    assert run.summary() in done.stdout
    assert run.model == model


def test_regress_overrides_equal_cli_flags(sam_bin, tmp_path):
    out = tmp_path / "short.csv"
    run_cli(sam_bin, "run", str(PAPER_EXAMPLE), "-o", str(out), "--t-end", "120", "--dt", "0.25")
    run = sam.System.from_file(PAPER_EXAMPLE).run(t_end=120, dt=0.25)
    assert_same_table(run, out)
    assert len(run) == 481


def test_regress_compare_equals_cli(sam_bin, tmp_path):
    done = run_cli(sam_bin, "compare", str(PAPER_EXAMPLE), "-o", str(tmp_path))
    c = sam.System.from_file(PAPER_EXAMPLE).compare()
    assert_same_table(c.linear, tmp_path / "linear.csv")
    assert_same_table(c.exact, tmp_path / "exact.csv")
    # The same words as the CLI (which folds the verdict at 80 columns).
    assert " ".join(c.verdict.split()) in " ".join(done.stdout.split())
    cli_lines = done.stdout.splitlines()
    assert all(line in cli_lines for line in c.summary().splitlines())


def test_val_paper_example_figures():
    """The paper's Fig. 2: α grows from 13.86° to about 83° over 0..2000 s (the minor-axis
    spin is unstable with the damper) while |x| stays below 0.31 m; linear and exact α
    agree within 0.2° (the paper's claim)."""
    system = sam.System.from_file(PAPER_EXAMPLE)
    c = system.compare()
    run = c.linear
    assert run.alpha_initial_deg == pytest.approx(13.86, abs=0.005)
    assert 80.0 < run.alpha_final_deg < 86.0
    assert run.q_max_abs["x"] < 0.31
    assert c.max_dalpha_deg < 0.2 and c.trustworthy and c.first_exceed_s is None
    # The table agrees with the summary figures.
    alpha = run.table["alpha_deg"]
    assert alpha[-1] == run.alpha_final_deg
    assert float(np.max(np.abs(run.table["x"]))) == run.q_max_abs["x"]
    # Exact motion conserves H in N and balances energy (drifts reported by the summary).
    assert c.exact.h_vector_drift < 1e-6
    assert c.exact.energy_balance_drift is not None and c.exact.energy_balance_drift < 1e-6
    assert c.linear.energy_balance_drift is None
    eps_sq = c.exact.table["eps_sq"]
    assert float(np.max(np.abs(eps_sq - 1.0))) == pytest.approx(c.exact.eps_norm_drift)
    assert math.isclose(c.linear.table["t"][-1], 2000.0)


def test_regress_summaries_are_the_clis_text(sam_bin, tmp_path):
    """summary() is the text `sam run -q` and `sam compare -q` print, without the lines
    naming the files written (Python writes none): compare's lacked each model's summary
    and the method line, run's counted '1 Jacobians' (reviewer's S16)."""
    def without_files(stdout):
        return "".join(
            line for line in stdout.splitlines(keepends=True)
            if not line.startswith(("table ", "tables "))
        )

    system = sam.System.from_file(PAPER_EXAMPLE)
    for method in ["auto", "bdf"]:
        done = run_cli(sam_bin, "run", str(PAPER_EXAMPLE), "-q", "--t-end", "50",
                       "--method", method, "-o", str(tmp_path / f"{method}.csv"))
        assert system.run(t_end=50, method=method).summary() == without_files(done.stdout)
    done = run_cli(sam_bin, "compare", str(PAPER_EXAMPLE), "-q", "-o", str(tmp_path / "c"))
    assert system.compare().summary() == without_files(done.stdout)
