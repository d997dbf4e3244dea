"""The package's surface: results as NumPy/pandas, CSV and plots as the CLI writes them,
readable reprs, and type stubs that match the module."""

import ast
from pathlib import Path

import numpy as np
import pytest

import sam
from conftest import PAPER_EXAMPLE, read_csv, run_cli

STUBS = Path(sam.__file__).with_name("_sam.pyi")


@pytest.fixture(scope="module")
def short_run():
    return sam.System.from_file(PAPER_EXAMPLE).run(t_end=50.0)


def test_system_attributes_and_repr():
    system = sam.System.from_file(PAPER_EXAMPLE)
    assert system.coordinates == ["x"]
    assert system.bodies == ["W", "P"]
    assert system.has_functions
    assert system.integration["t_end"] == 2000.0 and system.integration["dt"] == 1.0
    assert system.title in repr(system) and "n = 1 (x)" in repr(system)
    assert "S*" in system.describe() or "I" in system.describe()


def test_method_keyword_reaches_the_integrator():
    system = sam.System.from_file(PAPER_EXAMPLE)
    assert system.integration["method"] == "auto"
    dop = system.run(t_end=50.0, method="dop853")
    bdf = system.run(t_end=50.0, method="bdf")
    # Different integrators (their step counts differ), the same motion.
    assert dop.accepted_steps != bdf.accepted_steps
    assert abs(dop.alpha_final_deg - bdf.alpha_final_deg) < 1e-5


def test_describe_is_sam_check(sam_bin):
    # The whole of check's stdout: describe() used to stop before the engine, stability,
    # method and verdict lines (reviewer's R25).
    done = run_cli(sam_bin, "check", str(PAPER_EXAMPLE))
    described = sam.System.from_file(PAPER_EXAMPLE).describe()
    assert done.stdout == described
    assert "linear engine" in described and "method" in described
    assert described.splitlines()[-1].startswith("check            OK: ready to integrate")


def test_table_and_pandas(short_run):
    table = short_run.table
    assert list(table)[:11] == [
        "t", "alpha_deg", "H_mag", "omega1", "omega2", "omega3",
        "eps1", "eps2", "eps3", "eps4", "eps_sq",
    ]
    assert list(table)[11:] == ["x", "x_dot"]
    assert all(v.shape == (51,) for v in table.values())
    table["t"][0] = 99.0  # a fresh, writable copy each time
    assert short_run.table["t"][0] == 0.0
    pd = pytest.importorskip("pandas")
    df = short_run.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == short_run.columns
    assert np.array_equal(df["alpha_deg"].to_numpy(), short_run.table["alpha_deg"])


def test_to_csv_is_the_cli_file(short_run, tmp_path):
    path = tmp_path / "out.csv"
    short_run.to_csv(path)
    assert path.read_text() == short_run.to_csv()
    header, columns = read_csv(path)
    assert header == short_run.columns
    assert columns["alpha_deg"][-1] == short_run.alpha_final_deg


def test_plot_writes_png_and_svg(short_run, tmp_path):
    short_run.plot(tmp_path / "fig.png")
    assert (tmp_path / "fig.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    short_run.plot(str(tmp_path / "fig.svg"))
    assert "<svg" in (tmp_path / "fig.svg").read_text()[:500]
    with pytest.raises(ValueError, match="png"):
        short_run.plot(tmp_path / "fig.gif")


def test_run_repr_and_summary(short_run):
    text = repr(short_run)
    assert text.startswith("<sam.Run linear model") and "51 rows" in text
    assert "max |x|" in short_run.summary()
    assert short_run.accepted_steps > 0 and short_run.evaluations > short_run.accepted_steps
    assert short_run.warnings == []


def test_comparison_repr():
    c = sam.System.from_file(PAPER_EXAMPLE).compare(t_end=100.0, threshold=0.01)
    assert "sam.Comparison" in repr(c)
    assert c.threshold_deg == 0.01
    assert c.exact.model == "exact" and c.linear.model == "linear"
    assert set(c.max_dq) == {"x"}


def stub_classes():
    tree = ast.parse(STUBS.read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            out[node.name] = {
                n.name for n in node.body if isinstance(n, ast.FunctionDef)
            } | {
                n.target.id for n in node.body
                if isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name)
            }
    return out


def test_stubs_match_the_module():
    for name, members in stub_classes().items():
        cls = getattr(sam, name)
        public = {m for m in members if not m.startswith("_")}
        if issubclass(cls, BaseException):
            continue  # attributes of instances, checked in test_err_input
        have = {m for m in dir(cls) if not m.startswith("_")}
        assert public == have, name
    assert (Path(sam.__file__).parent / "py.typed").is_file()


def test_report_as_cli(sam_bin, tmp_path):
    run_cli(sam_bin, "report", str(PAPER_EXAMPLE), "-o", str(tmp_path / "cli"), "--quiet")
    page = sam.System.from_file(PAPER_EXAMPLE).report(tmp_path / "py")
    assert page == tmp_path / "py" / "report.html"
    html = page.read_text()
    assert "Spacecraft with passive nutation damper" in html and "<svg" in html
    for table in ("linear.csv", "exact.csv"):
        assert (tmp_path / "py" / table).read_bytes() == (tmp_path / "cli" / table).read_bytes()
