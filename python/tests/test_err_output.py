"""Python's writers check their target before writing, as the CLI checks `-o` and `--plot`
(issue #8, item 4): the folder must exist, and the file must be absent or a regular file
that is not the system's own file, never a device, a pipe or a folder. Before, `to_csv`
replaced a device node (as root) or the input file without a word."""

import os
import shutil
import stat

import pytest

import sam
from conftest import PAPER_EXAMPLE

VARY = ["sigma=16.68..166.8:3:log"]


@pytest.fixture()
def system_file(tmp_path):
    path = tmp_path / "system.toml"
    shutil.copy(PAPER_EXAMPLE, path)
    return path


@pytest.fixture()
def run(system_file):
    return sam.System.from_file(system_file).run(t_end=2.0)


def fifo(tmp_path, name):
    """A named pipe: not a regular file, harmless to create (unlike a device node)."""
    path = tmp_path / name
    os.mkfifo(path)
    return path


def assert_untouched_fifo(path):
    assert stat.S_ISFIFO(os.lstat(path).st_mode), f"{path} was replaced"


def test_err_run_to_csv_refuses_a_pipe(run, tmp_path):
    target = fifo(tmp_path, "t.csv")
    with pytest.raises(sam.InputError, match="not a regular file") as info:
        run.to_csv(target)
    assert info.value.field == "path"
    assert_untouched_fifo(target)


def test_err_run_to_csv_refuses_the_input(run, system_file):
    before = system_file.read_bytes()
    with pytest.raises(sam.InputError, match="is the input file"):
        run.to_csv(system_file)
    assert system_file.read_bytes() == before


def test_err_run_to_csv_refuses_a_folder_or_a_missing_folder(run, tmp_path):
    with pytest.raises(sam.InputError, match="is a directory"):
        run.to_csv(tmp_path)
    with pytest.raises(sam.InputError, match="does not exist"):
        run.to_csv(tmp_path / "missing" / "t.csv")
    assert not (tmp_path / "missing").exists()


def test_err_plots_refuse_a_pipe(run, system_file, tmp_path):
    png = fifo(tmp_path, "run.png")
    with pytest.raises(sam.InputError, match="not a regular file"):
        run.plot(png)
    assert_untouched_fifo(png)
    svg = fifo(tmp_path, "compare.svg")
    comparison = sam.System.from_file(system_file).compare(t_end=2.0)
    with pytest.raises(sam.InputError, match="not a regular file"):
        comparison.plot(svg)
    assert_untouched_fifo(svg)


def test_err_chart_writers_refuse_a_pipe(tmp_path):
    chart = sam.System.from_file(PAPER_EXAMPLE).stability_chart(VARY, axis=3)
    csv = fifo(tmp_path, "chart.csv")
    png = fifo(tmp_path, "chart.png")
    with pytest.raises(sam.InputError, match="not a regular file"):
        chart.to_csv(csv)
    with pytest.raises(sam.InputError, match="not a regular file"):
        chart.plot(png)
    assert_untouched_fifo(csv)
    assert_untouched_fifo(png)


def test_err_chart_writers_refuse_the_input(system_file, tmp_path, monkeypatch):
    # Chart.to_csv(the system file) replaced the user's input with the chart (reviewer's R13);
    # `sam stability --vary -o INPUT` refuses it. Also under another spelling of the path.
    before = system_file.read_bytes()
    chart = sam.System.from_file(system_file).stability_chart(VARY, axis=3)
    with pytest.raises(sam.InputError, match="is the input file") as info:
        chart.to_csv(system_file)
    assert info.value.field == "path"
    monkeypatch.chdir(tmp_path)
    with pytest.raises(sam.InputError, match="is the input file"):
        chart.to_csv("./system.toml")
    assert system_file.read_bytes() == before


def test_err_report_checks_its_folder_before_work(system_file, tmp_path):
    folder = tmp_path / "report"
    folder.mkdir()
    page = fifo(folder, "report.html")
    with pytest.raises(sam.InputError, match="not a regular file"):
        sam.System.from_file(system_file).report(folder, t_end=2.0)
    assert_untouched_fifo(page)
    assert not (folder / "linear.csv").exists()  # refused before any work
    with pytest.raises(sam.InputError, match="is not a folder"):
        sam.System.from_file(system_file).report(system_file, t_end=2.0)
