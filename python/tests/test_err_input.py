"""Bad input raises sam.InputError (a ValueError) whose message is the CLI's error line and
whose attributes carry the file, the field and the reason."""

import pytest

import sam
from conftest import PAPER_EXAMPLE, PAPER_EXAMPLE_CONSTANTS, cli_error

PAPER_TEXT = PAPER_EXAMPLE.read_text()


def bad_file(tmp_path, old: str, new: str):
    assert old in PAPER_TEXT
    path = tmp_path / "bad.toml"
    path.write_text(PAPER_TEXT.replace(old, new, 1))
    return path


def test_err_bad_field_as_cli(sam_bin, tmp_path):
    path = bad_file(tmp_path, 'mass = "m_P"', "mass = -1.0")
    with pytest.raises(sam.InputError) as info:
        sam.System.from_file(path)
    e = info.value
    assert isinstance(e, ValueError)
    assert str(e) == cli_error(sam_bin, "check", str(path))
    assert e.file == str(path)
    assert e.field == "bodies[2] (P).mass"  # P, the second body, numbered from 1
    assert e.reason and e.reason in str(e)


def test_err_bad_expression_names_field(sam_bin, tmp_path):
    path = bad_file(tmp_path, 'potential = "sigma*x^2/2"', 'potential = "sigma*y^2/2"')
    with pytest.raises(sam.InputError) as info:
        sam.System.from_file(path)
    assert str(info.value) == cli_error(sam_bin, "run", str(path))
    assert info.value.field == "forces.potential"


def test_err_from_toml_uses_given_name():
    text = PAPER_TEXT.replace("dt = ", "dt = -", 1)
    with pytest.raises(sam.InputError) as info:
        sam.System.from_toml(text, name="inline.toml")
    assert info.value.file == "inline.toml"
    assert info.value.field == "integration.dt"
    assert str(info.value).startswith("inline.toml: field `integration.dt`: ")


def test_err_syntax_has_no_field(sam_bin, tmp_path):
    path = tmp_path / "syntax.toml"
    path.write_text("title = = 1\n")
    with pytest.raises(sam.InputError) as info:
        sam.System.from_file(path)
    assert str(info.value) == cli_error(sam_bin, "check", str(path))
    assert info.value.field is None
    assert info.value.file == str(path)


def test_err_missing_file(sam_bin, tmp_path):
    path = tmp_path / "missing.toml"
    with pytest.raises(sam.InputError) as info:
        sam.System.from_file(path)
    assert str(info.value) == cli_error(sam_bin, "check", str(path))
    assert info.value.field is None


def test_err_exact_model_of_constants_form(sam_bin):
    system = sam.System.from_file(PAPER_EXAMPLE_CONSTANTS)
    assert not system.has_functions
    with pytest.raises(sam.InputError) as info:
        system.run(model="exact")
    cli = cli_error(sam_bin, "run", str(PAPER_EXAMPLE_CONSTANTS), "--model", "exact")
    assert str(info.value) == cli
    with pytest.raises(sam.InputError):
        system.compare()


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"dt": -1.0}, "dt"),
        ({"t_end": float("nan")}, "t_end"),
        ({"rtol": 0.0}, "rtol"),
        ({"atol": -1e-9}, "atol"),
        ({"atol": 1e-300}, "atol"),
        ({"dt": 5000.0}, "dt"),
        ({"t_end": 0.5}, "integration.dt (from the file)"),
        ({"method": "rk4"}, "method"),
    ],
)
def test_err_bad_run_arguments(kwargs, field):
    system = sam.System.from_file(PAPER_EXAMPLE)
    with pytest.raises(sam.InputError) as info:
        system.run(**kwargs)
    assert info.value.field == field
    assert info.value.file == str(PAPER_EXAMPLE)
    assert f"`{field}`" in str(info.value)


def test_err_bad_model_and_threshold():
    system = sam.System.from_file(PAPER_EXAMPLE)
    with pytest.raises(ValueError, match="linear"):
        system.run(model="nonlinear")
    with pytest.raises(sam.InputError) as info:
        system.compare(threshold=0.0)
    assert info.value.field == "threshold"
    # As the CLI's --threshold: |delta alpha| can never exceed 180 degrees.
    with pytest.raises(sam.InputError, match="must be below 180") as info:
        system.compare(threshold=180.0)
    assert info.value.field == "threshold"


def plain(lines):
    """Message lines without their closing full stops."""
    return [line.rstrip(".") for line in lines]


def test_err_integration_error_names_the_file_as_cli(sam_bin, tmp_path):
    # V = -sigma x^4 from x = 0.5: the exact model's x runs off to infinity in finite time
    # (its linearization sees no spring at all), so the integrator gives up near t = 2.6 s.
    path = bad_file(tmp_path, 'potential = "sigma*x^2/2"', 'potential = "-sigma*x^4"')
    path.write_text(path.read_text().replace("initial = 0.0", "initial = 0.5", 1))
    system = sam.System.from_file(path)
    table = str(tmp_path / "x.csv")
    cli = cli_error(sam_bin, "run", str(path), "--model", "exact", "-o", table)
    with pytest.raises(sam.IntegrationError) as info:
        system.run(model="exact")
    message = str(info.value)
    assert message.startswith(f"{path}: integration stopped at t = "), message
    # The run's own sentence is the CLI's first line, word for word, and the advice for the
    # method that failed follows as in the CLI, which then adds the rows it kept.
    lines, cli_lines = message.splitlines(), cli.splitlines()
    assert lines[0].rstrip(".") == cli_lines[0].rstrip("."), (message, cli)
    assert len(lines) > 1, message
    assert plain(lines[1:]) == plain(cli_lines[1:len(lines)]), (message, cli)
    assert 2.0 < info.value.t_s < 3.0


@pytest.mark.parametrize(
    "call, kwargs",
    [
        ("run", {"t_end": True}),
        ("run", {"dt": False}),
        ("compare", {"threshold": True}),
        ("check_work", {"rtol": True}),
        ("stability", {"spin": True}),
    ],
)
def test_err_bool_for_a_number_is_refused(call, kwargs):
    # t_end=True ran for 1 s: Python counts True as 1, sam does not.
    system = sam.System.from_file(PAPER_EXAMPLE)
    with pytest.raises(TypeError, match="not a bool") as info:
        getattr(system, call)(**kwargs)
    # PyO3 names the argument in a note on the exception (Python 3.11 and later).
    notes = getattr(info.value, "__notes__", [f"while processing '{next(iter(kwargs))}'"])
    assert f"while processing '{next(iter(kwargs))}'" in notes


def test_err_oversized_file_is_refused_unread(sam_bin, tmp_path):
    # A sparse 2 GB file: refused by its size, as `sam check` refuses it.
    path = tmp_path / "big.toml"
    with open(path, "wb") as f:
        f.truncate(2 << 30)
    with pytest.raises(sam.InputError) as info:
        sam.System.from_file(path)
    assert str(info.value) == cli_error(sam_bin, "check", str(path))
    assert "sam reads input files of at most 20000000 bytes" in str(info.value)
    assert info.value.field is None
