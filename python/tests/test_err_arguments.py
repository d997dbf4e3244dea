"""Bad arguments to the Python API get the CLI's checks and `InputError` naming the
argument, never a pyo3 conversion message (reviewer's R14, issue #8 item 5)."""

import pytest

import sam
from conftest import PAPER_EXAMPLE, run_cli


@pytest.fixture(scope="module")
def system():
    return sam.System.from_file(PAPER_EXAMPLE)


def test_err_unknown_model_names_the_argument(system):
    with pytest.raises(sam.InputError, match='must be "linear" or "exact", found "Exact"') as info:
        system.run(model="Exact", t_end=1.0)
    assert info.value.field == "model"


def test_err_plot_file_names_get_input_error_on_path(system, tmp_path):
    run = system.run(t_end=1.0)
    with pytest.raises(sam.InputError, match=r"a\.jpg: a plot file must end in \.png or \.svg") as info:
        run.plot(tmp_path / "a.jpg")
    assert info.value.field == "path"
    assert not (tmp_path / "a.jpg").exists()


def test_plot_tables_takes_one_path_as_sam_plot_takes_one_table(sam_bin, system, tmp_path):
    # A single path raised TypeError "Can't extract `str` to `Vec`".
    table = tmp_path / "t.csv"
    system.run(t_end=5.0).to_csv(table)
    assert sam.plot_tables(str(table), str(tmp_path / "one.png")) is None
    assert (tmp_path / "one.png").stat().st_size > 0
    run_cli(sam_bin, "plot", str(table), "-o", str(tmp_path / "cli.png"))


def test_err_plot_tables_refuses_an_empty_list(tmp_path):
    # An empty list drew a figure of nothing; `sam plot` needs at least one table.
    with pytest.raises(sam.InputError, match="names no table") as info:
        sam.plot_tables([], tmp_path / "empty.png")
    assert info.value.field == "tables"
    assert not (tmp_path / "empty.png").exists()
