"""Sweeps from Python: the local run (rayon) gives the CLI's table byte for byte, and a
dask.distributed.LocalCluster with 2 worker processes gives the same table."""

import pickle

import pytest

import sam
from conftest import ROOT, run_cli

pd = pytest.importorskip("pandas")

# The shipped grid over the paper's damper, shortened (the same file, fewer seconds and a
# smaller grid) so that the suite stays quick: 12 cases.
GRID = (ROOT / "examples" / "sweep_damper_grid.toml").read_text()
SMALL_GRID = (
    GRID.replace("t_end = 2000.0", "t_end = 300.0")
    .replace("n = 7, log = true }   # N/m", "n = 3, log = true }   # N/m")
    .replace("n = 7, log = true }      # N s/m", "n = 4, log = true }      # N s/m")
)
MONTE_CARLO = (ROOT / "examples" / "sweep_monte_carlo.toml").read_text()
SMALL_MC = MONTE_CARLO.replace("cases = 1000", "cases = 10").replace("t_end = 2000.0", "t_end = 200.0")


def write_sweep(tmp_path, text, name):
    assert text != GRID and text != MONTE_CARLO, "the shortening no longer applies"
    system = tmp_path / "nutation_damper.toml"
    system.write_text((ROOT / "examples" / "nutation_damper.toml").read_text())
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def grid_file(tmp_path_factory):
    return write_sweep(tmp_path_factory.mktemp("grid"), SMALL_GRID, "grid.toml")


@pytest.fixture(scope="module")
def mc_file(tmp_path_factory):
    return write_sweep(tmp_path_factory.mktemp("mc"), SMALL_MC, "mc.toml")


def cli_table(sam_bin, sweep_file, out):
    run_cli(sam_bin, "sweep", str(sweep_file), "-o", str(out), "--quiet")
    return out.read_text()


@pytest.mark.parametrize("which", ["grid_file", "mc_file"])
def test_regress_local_sweep_equals_cli(sam_bin, tmp_path, request, which):
    sweep_file = request.getfixturevalue(which)
    cli = cli_table(sam_bin, sweep_file, tmp_path / "cli.csv")
    plan = sam.Sweep.from_file(sweep_file)
    assert sam.sweep_table(plan) == cli
    assert sam.sweep_table(sweep_file, threads=1) == cli
    df = sam.sweep(sweep_file)
    expected = sam.read_table((tmp_path / "cli.csv").read_text())
    pd.testing.assert_frame_equal(df, expected, check_exact=True)
    assert list(df.columns) == plan.columns
    assert list(df["case"]) == list(range(len(plan)))


def test_val_sweep_rows_are_the_runs(grid_file):
    """A row's figures are those of `System.run` with the case's values."""
    df = sam.sweep(grid_file)
    assert set(df["status"]) == {"ok"}
    text = (grid_file.parent / "nutation_damper.toml").read_text()
    row = df.iloc[5]
    case = (
        text.replace("sigma = 52.748", f"sigma = {float(row['sigma'])!r}", 1)
        .replace("mu = 105.496", f"mu = {float(row['mu'])!r}", 1)
    )
    run = sam.System.from_toml(case).run(t_end=300.0, dt=1.0)
    assert run.alpha_final_deg == row["alpha_final_deg"]
    assert run.q_max_abs["x"] == row["max_abs_x"]


def test_sweep_pickles_and_chunks(grid_file):
    plan = sam.Sweep.from_file(grid_file)
    copy = pickle.loads(pickle.dumps(plan))
    assert copy.hash == plan.hash and len(copy) == len(plan) == 12
    whole = plan.run_table()
    assert plan.header_line + plan.run_lines(0, 5) + copy.run_lines(5, 12) == whole
    with pytest.raises(ValueError):
        plan.run_lines(3, 13)
    assert "12 cases" in repr(plan)


def test_err_sweep_input(tmp_path):
    bad = write_sweep(tmp_path, SMALL_GRID.replace("[vary]", "[vary]\nnot_a_parameter = [1.0, 2.0]"), "bad.toml")
    with pytest.raises(sam.InputError) as info:
        sam.sweep(bad)
    assert info.value.file == str(bad)
    assert info.value.field is not None and "not_a_parameter" in info.value.field
    with pytest.raises(TypeError):
        sam.sweep(42)


def test_regress_dask_local_cluster_equals_local(grid_file, mc_file):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        for sweep_file in (grid_file, mc_file):
            local = sam.sweep(sweep_file)
            # Chunks of 5 cases: several per worker, the last one short.
            on_dask = sam.sweep(sweep_file, client, chunk_size=5)
            pd.testing.assert_frame_equal(on_dask, local, check_exact=True)
            assert sam.sweep_table(sweep_file, client) == sam.sweep_table(sweep_file)


def test_err_absurd_thread_count_is_refused(mc_file):
    # threads=100000 once started 100,000 threads before the first case (as --threads did).
    with pytest.raises(ValueError, match=r"threads= 100000: a sweep starts at most \d+ threads"):
        sam.sweep_table(mc_file, threads=100000)


def test_err_thread_counts_and_case_ranges_get_the_clis_words(mc_file):
    # threads=0 ran (the CLI refuses it); threads=-1 and run_lines(-1, 1) raised pyo3's
    # OverflowError "can't convert negative int to unsigned" (reviewer's R14).
    for bad in (0, -1):
        with pytest.raises(ValueError, match=f"threads must be at least 1, found {bad}"):
            sam.sweep_table(mc_file, threads=bad)
    plan = sam.Sweep.from_file(mc_file)
    with pytest.raises(ValueError, match=r"cases -1\.\.1 are not within 0\.\."):
        plan.run_lines(-1, 1)


def test_regress_tolerances_and_method_as_the_cli(sam_bin, mc_file, tmp_path):
    # sam.sweep had no rtol/atol/method although `sam sweep` takes them (reviewer's R19).
    out = tmp_path / "cli.csv"
    run_cli(sam_bin, "sweep", str(mc_file), "-o", str(out), "--quiet",
            "--rtol", "1e-5", "--method", "bdf")
    cli = out.read_text()
    assert sam.sweep_table(mc_file, rtol=1e-5, method="bdf") == cli
    plan = sam.Sweep.from_file(mc_file, rtol=1e-5, method="bdf")
    assert plan.hash != sam.Sweep.from_file(mc_file).hash
    assert sam.Sweep.from_file(mc_file).with_tolerances(rtol=1e-5, method="bdf").hash == plan.hash
    # The tolerances travel with a pickled sweep (as to a Dask worker).
    assert pickle.loads(pickle.dumps(plan)).hash == plan.hash
    assert cli != sam.sweep_table(mc_file)
    with pytest.raises(sam.InputError, match="method") as info:
        sam.Sweep.from_file(mc_file, method="rk4")
    assert info.value.field == "method"


def test_err_sweep_tolerances_are_named_as_arguments(mc_file):
    # Sweep.from_file(rtol=-1) said "--rtol must be a positive number": the CLI's option,
    # where System.run(rtol=-1) says "argument `rtol`".
    for call in (
        lambda: sam.Sweep.from_file(mc_file, rtol=-1),
        lambda: sam.Sweep.from_file(mc_file).with_tolerances(rtol=-1),
        lambda: sam.Sweep.from_toml(mc_file.read_text(), (mc_file.parent / "nutation_damper.toml").read_text(),
                                    name=str(mc_file), rtol=-1),
    ):
        with pytest.raises(sam.InputError) as info:
            call()
        assert str(info.value) == f"{mc_file}: argument `rtol` must be a positive number, found -1"
        assert info.value.field == "rtol"
        assert "--" not in str(info.value)
    with pytest.raises(sam.InputError, match=r"argument `atol` must be at most 1e-2, found 1 ") as info:
        sam.Sweep.from_file(mc_file, atol=1)
    assert info.value.field == "atol"
