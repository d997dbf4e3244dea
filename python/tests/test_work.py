"""The work estimate before any work, as the CLI's: an absurd run, compare or report raises
sam.WorkError (an InputError) with the CLI's message (naming force=True where the CLI names
--force) and the estimate's numbers; report() takes the CLI's integration options."""

import pytest

import sam
from conftest import PAPER_EXAMPLE, cli_error, run_cli

PAPER_TEXT = PAPER_EXAMPLE.read_text()


def test_err_too_many_rows_as_cli(sam_bin, tmp_path):
    system = sam.System.from_file(PAPER_EXAMPLE)
    with pytest.raises(sam.WorkError) as info:
        system.run(dt=1e-5)
    e = info.value
    assert isinstance(e, sam.InputError) and isinstance(e, ValueError)
    cli = cli_error(sam_bin, "run", str(PAPER_EXAMPLE), "--dt", "1e-5", "-o", str(tmp_path / "t.csv"))
    assert "--force" in cli
    assert str(e) == cli.replace("--force", "force=True")
    assert e.file == str(PAPER_EXAMPLE) and e.field is None
    assert e.rows == 200_000_000  # as the message says
    assert 1e9 < e.table_bytes < 1e11
    assert e.min_steps > 0
    assert not list(tmp_path.iterdir())


def test_err_compare_and_report_refused_as_cli(sam_bin, tmp_path):
    system = sam.System.from_file(PAPER_EXAMPLE)
    with pytest.raises(sam.WorkError) as info:
        system.compare(dt=1e-5)
    cli = cli_error(sam_bin, "compare", str(PAPER_EXAMPLE), "--dt", "1e-5", "-o", str(tmp_path / "c"))
    assert str(info.value) == cli.replace("--force", "force=True")
    with pytest.raises(sam.WorkError) as info:
        system.report(tmp_path / "r", dt=1e-5, method="bdf")
    cli = cli_error(
        sam_bin, "report", str(PAPER_EXAMPLE), "--dt", "1e-5", "--method", "bdf", "-o", str(tmp_path / "r")
    )
    assert str(info.value) == cli.replace("--force", "force=True")
    assert not (tmp_path / "r").exists()


def test_err_too_many_steps_as_cli(sam_bin, tmp_path):
    path = tmp_path / "stiff.toml"
    path.write_text(PAPER_TEXT.replace("sigma = 52.748 ", "sigma = 5e16 ", 1))
    system = sam.System.from_file(path)
    # DOP853's steps are bounded by the 3.1e7 rad/s mode; "auto" would take Kvaerno5,
    # which no mode limits, and run it.
    with pytest.raises(sam.WorkError) as info:
        system.run(method="dop853")
    cli = cli_error(sam_bin, "run", str(path), "-o", str(tmp_path / "s.csv"), "--method", "dop853")
    assert str(info.value) == cli.replace("--force", "force=True")
    assert info.value.min_steps > 1e8
    assert "insist with force=True" in str(info.value)


def test_err_check_work_is_sam_check_verdict(sam_bin, tmp_path):
    # `sam check` exits 1 on a file run would refuse (a negative spring diverging over
    # 28,009 e-foldings, or 10^8 rows) and 0 otherwise; System.check_work() raises the
    # error run() would raise in exactly those cases, with run's message.
    assert run_cli(sam_bin, "check", "-q", str(PAPER_EXAMPLE)).returncode == 0
    sam.System.from_file(PAPER_EXAMPLE).check_work()
    path = tmp_path / "neg.toml"
    path.write_text(PAPER_TEXT.replace("sigma = 52.748 ", "sigma = -10000 ", 1))
    system = sam.System.from_file(path)
    done = run_cli(sam_bin, "check", "-q", str(path), check=False)
    assert done.returncode == 1 and "NOT READY" in done.stdout
    with pytest.raises(sam.WorkError) as info:
        system.check_work()
    cli = cli_error(sam_bin, "run", str(path), "-o", str(tmp_path / "n.csv"))
    assert str(info.value) == cli.replace("--force", "force=True")
    with pytest.raises(sam.WorkError) as info:
        system.run()
    assert str(info.value) == cli.replace("--force", "force=True")
    system.check_work(t_end=1.0)  # 14 e-foldings: run goes ahead, with a warning
    system.check_work(force=True)
    with pytest.raises(sam.WorkError) as info:
        sam.System.from_file(PAPER_EXAMPLE).check_work(dt=1e-5)
    assert info.value.rows == 200_000_000  # as test_err_too_many_rows_as_cli
    assert not list(p for p in tmp_path.iterdir() if p.suffix == ".csv")


def test_err_check_work_refuses_a_runaway_as_cli(sam_bin, tmp_path):
    # The reviewer's D3: a slope of V at q = 0 that no spring resists, and a "damper" that
    # adds energy, were "OK: ready"; check_work() raises run()'s refusal, as `sam check`
    # is NOT READY and `sam run` refuses, naming the field and the value.
    cases = [
        ('potential = "sigma*x^2/2"', 'potential = "sigma*x"', "Ṽ_,x(0) = 52.75 N, but nothing holds x"),
        ('dissipation = "-mu*x_dot"', 'dissipation = "+mu*x_dot"', "eigenvalue σ = -2.069 1/s < 0"),
    ]
    for k, (old, new, part) in enumerate(cases):
        assert old in PAPER_TEXT
        path = tmp_path / f"runaway{k}.toml"
        path.write_text(PAPER_TEXT.replace(old, new, 1))
        done = run_cli(sam_bin, "check", "-q", str(path), check=False)
        assert done.returncode == 1 and "NOT READY" in done.stdout
        system = sam.System.from_file(path)
        with pytest.raises(sam.WorkError) as info:
            system.check_work()
        cli = cli_error(sam_bin, "run", str(path), "-o", str(tmp_path / "r.csv"))
        assert part in cli
        assert str(info.value) == cli.replace("--force", "force=True")
    assert not list(p for p in tmp_path.iterdir() if p.suffix == ".csv")


def test_val_report_takes_method_as_cli(sam_bin, tmp_path):
    system = sam.System.from_file(PAPER_EXAMPLE)
    page = system.report(tmp_path / "py", t_end=20.0, method="dop853", force=True)
    run_cli(
        sam_bin, "report", str(PAPER_EXAMPLE), "--t-end", "20", "--method", "dop853", "-o", str(tmp_path / "cli")
    )
    for table in ["linear.csv", "exact.csv"]:
        assert (tmp_path / "py" / table).read_bytes() == (tmp_path / "cli" / table).read_bytes()
    assert 'method="dop853"' in open(page).read()
    with pytest.raises(sam.InputError) as info:
        system.report(tmp_path / "bad", method="rk4")
    assert info.value.field == "method"
    assert not (tmp_path / "bad").exists()


def write_sweep(tmp_path, body: str):
    (tmp_path / "system.toml").write_text(PAPER_TEXT)
    path = tmp_path / "sweep.toml"
    path.write_text('system = "system.toml"\n' + body)
    return path


def test_err_sweep_refused_as_cli_unless_forced(sam_bin, tmp_path):
    # Too many rows in each case, and too many cases: sam.sweep raises the CLI's message
    # before any case runs; force=True passes the sweep's own estimate.
    for body in [
        "t_end = 1.0\ndt = 1e-8\n[vary]\nmu = [50.0]\n",
        "t_end = 10.0\n[vary]\nmu = { from = 1.0, to = 2.0, n = 1001 }\nsigma = { from = 1.0, to = 2.0, n = 1000 }\n",
    ]:
        path = write_sweep(tmp_path, body)
        with pytest.raises(sam.WorkError) as info:
            sam.sweep(path)
        cli = cli_error(sam_bin, "sweep", str(path), "-o", str(tmp_path / "out.csv"))
        assert "--force" in cli
        assert str(info.value) == cli.replace("--force", "force=True")
        assert info.value.file == str(path) and info.value.field is None
        plan = sam.Sweep.from_file(path)
        with pytest.raises(sam.WorkError):
            plan.check_work()
        plan.check_work(force=True)
        assert not (tmp_path / "out.csv").exists()
    assert info.value.rows == 11  # rows of one case (t_end 10 s, dt 1 s)


def test_val_sweep_force_runs_a_case_its_own_estimate_refuses(sam_bin, tmp_path):
    # A negative spring over 1.5 s (21 e-foldings, more than 20): the case is a failed row
    # refused before it ran, as in `sam sweep`; force=True runs it, as `--force` does.
    path = write_sweep(tmp_path, "t_end = 1.5\n[vary]\nsigma = [-10000.0]\n")
    df = sam.sweep(path)
    assert list(df["status"]) == ["failed"]
    assert "refused before it ran" in df["error"][0] and "no minimum at q = 0" in df["error"][0]
    run_cli(sam_bin, "sweep", str(path), "-o", str(tmp_path / "cli.csv"), "--quiet")
    assert sam.sweep_table(path) == (tmp_path / "cli.csv").read_text()
    forced = sam.sweep(path, force=True)
    assert list(forced["status"]) == ["ok"], forced["error"][0]
    run_cli(sam_bin, "sweep", str(path), "-o", str(tmp_path / "forced.csv"), "--quiet", "--force")
    assert sam.sweep_table(path, force=True) == (tmp_path / "forced.csv").read_text()


def test_err_tables_too_big_for_memory_refused_before_work(sam_bin, tmp_path):
    # 1.5e7 rows pass the CLI's estimate (sam run streams them to disk), but Python keeps
    # them: about 5 GB. run(t_end=2e7) was accepted and would have needed about 24 GB
    # (reviewer's R23).
    system = sam.System.from_file(PAPER_EXAMPLE)
    with pytest.raises(sam.WorkError, match=r"15000001 rows would take about 5 GB of memory") as info:
        system.run(t_end=1.5e6, dt=0.1)
    assert info.value.rows == 15_000_001
    assert "force=True" in str(info.value) and "sam run" in str(info.value)
    with pytest.raises(sam.WorkError, match="of memory"):
        system.compare(t_end=7e5, dt=0.1)  # two tables, the exact one wider


def test_val_run_memory_is_about_the_table_itself(tmp_path):
    # 10^6 rows of the paper's example: 336 bytes a row (the row and its 13 float64 cells).
    # The table used to be formatted to CSV text and read back through one String per
    # cell: 1.22 GB peak. Measured in a fresh interpreter, so other tests do not count.
    import subprocess
    import sys

    code = (
        "import resource, sam\n"
        f"run = sam.System.from_file({str(PAPER_EXAMPLE)!r}).run(t_end=1e5, dt=0.1)\n"
        "assert len(run.table['t']) == 1_000_001\n"
        "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    peak_mb = int(out.stdout.split()[-1]) / 1024
    assert peak_mb < 600, f"peak {peak_mb:.0f} MB for 10^6 rows"
