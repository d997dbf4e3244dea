"""system.stability_chart() and sam.plot_tables(): `sam stability --vary` and `sam plot`
from Python, compared with the CLI's own files."""

import pytest

import sam
from conftest import PAPER_EXAMPLE, ROOT, run_cli

VARY = ["sigma=16.68..166.8:4:log", "mu=33.36..333.6:3:log"]


def test_regress_chart_equals_cli(sam_bin, tmp_path):
    cli_csv = tmp_path / "cli.csv"
    run_cli(sam_bin, "stability", str(PAPER_EXAMPLE), "--axis", "3",
            "--vary", VARY[0], "--vary", VARY[1], "-o", str(cli_csv))
    chart = sam.System.from_file(PAPER_EXAMPLE).stability_chart(VARY, axis=3)
    assert chart.to_csv() == cli_csv.read_text()
    py_csv = tmp_path / "py.csv"
    chart.to_csv(py_csv)
    assert py_csv.read_bytes() == cli_csv.read_bytes()
    assert len(chart) == 12 and chart.axis == 3 and chart.varied == ["sigma", "mu"]
    t = chart.table
    assert list(t) == ["sigma", "mu", "max_re", "efold_s", "verdict"]
    assert t["sigma"][0] == pytest.approx(16.68) and t["mu"][-1] == pytest.approx(333.6)
    df = chart.to_pandas()
    assert list(df.columns) == list(t) and len(df) == 12


def test_val_chart_agrees_with_stability():
    """Each point of a one-parameter chart is the verdict of stability() at that value."""
    system = sam.System.from_file(PAPER_EXAMPLE)
    chart = system.stability_chart("spin=0.5..2:4", axis=1)
    for spin, max_re in zip(chart.table["spin"], chart.table["max_re"]):
        one = system.stability(axis=1, spin=float(spin)).axes[0]
        assert one["max_re_per_s"] == pytest.approx(max_re, rel=1e-9)


def test_val_chart_plot_files(tmp_path):
    chart = sam.System.from_file(PAPER_EXAMPLE).stability_chart(VARY, axis=3)
    chart.plot(tmp_path / "chart.png")
    assert (tmp_path / "chart.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    chart.plot(tmp_path / "chart.svg")
    assert (tmp_path / "chart.svg").read_text().lstrip().startswith("<svg")


def test_err_chart_arguments():
    system = sam.System.from_file(PAPER_EXAMPLE)
    with pytest.raises(sam.InputError) as info:
        system.stability_chart("sigma=1..2")
    assert info.value.field == "vary" and "expected NAME=LO..HI:N" in str(info.value)
    with pytest.raises(sam.InputError) as info:
        system.stability_chart("nosuch=1..2:3")
    assert info.value.field == "vary" and "nosuch" in str(info.value)
    with pytest.raises(sam.InputError) as info:
        system.stability_chart("sigma=1..2:3", axis=4)
    assert info.value.field == "axis"


def test_regress_plot_tables_equals_cli(sam_bin, tmp_path):
    system = sam.System.from_file(PAPER_EXAMPLE)
    lin, ex = tmp_path / "linear.csv", tmp_path / "exact.csv"
    system.run(t_end=50.0).to_csv(lin)
    system.run(model="exact", t_end=50.0).to_csv(ex)
    cli_svg, py_svg = tmp_path / "cli.svg", tmp_path / "py.svg"
    run_cli(sam_bin, "plot", str(lin), str(ex), "-o", str(cli_svg))
    assert sam.plot_tables([lin, ex], py_svg) is None
    assert py_svg.read_text() == cli_svg.read_text()
    # With the system file, coordinates carry their units, as `sam plot --system`.
    run_cli(sam_bin, "plot", str(lin), "-o", str(cli_svg), "--system", str(PAPER_EXAMPLE))
    sam.plot_tables([lin], py_svg, system=PAPER_EXAMPLE)
    assert py_svg.read_text() == cli_svg.read_text()


def test_val_plot_tables_warns_on_unrelated(tmp_path):
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    sam.System.from_file(PAPER_EXAMPLE).run(t_end=10.0).to_csv(a)
    sam.System.from_file(ROOT / "examples" / "hinged_panel.toml").run(t_end=10.0).to_csv(b)
    warning = sam.plot_tables([a, b], tmp_path / "ab.png")
    assert warning is not None and "different systems" in warning and "theta vs x" in warning
    with pytest.raises(ValueError, match="must end in .png or .svg"):
        sam.plot_tables([a], tmp_path / "ab.bmp")
    assert not (tmp_path / "ab.bmp").exists()


def test_err_plot_tables_never_overwrites_an_input(tmp_path):
    a = tmp_path / "table.svg"  # a table under a plot's name
    sam.System.from_file(PAPER_EXAMPLE).run(t_end=10.0).to_csv(a)
    before = a.read_bytes()
    with pytest.raises(sam.InputError) as info:
        sam.plot_tables([a], a)
    assert info.value.field == "output" and "input" in str(info.value)
    assert a.read_bytes() == before


def test_err_chart_threads_beyond_the_cap_are_a_value_error_not_the_vary_argument():
    """RAYON_NUM_THREADS beyond the sweep's cap is refused before any thread starts, as a
    ValueError (it was reported as a fault of the `vary` argument)."""
    import os
    import subprocess
    import sys

    code = (
        "import sam\n"
        f"s = sam.System.from_file({str(PAPER_EXAMPLE)!r})\n"
        "try:\n"
        "    s.stability_chart('sigma=1..10:3')\n"
        "except sam.InputError as e:\n"
        "    print('InputError', e)\n"
        "except ValueError as e:\n"
        "    print('ValueError', e)\n"
    )
    env = dict(os.environ, RAYON_NUM_THREADS="100000")
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("ValueError"), done.stdout
    assert "100000" in done.stdout, done.stdout
