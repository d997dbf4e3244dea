"""system.stability(): the verdicts and eigenvalues of `sam stability`, from Python."""

import pytest

import sam
from conftest import PAPER_EXAMPLE, PAPER_EXAMPLE_CONSTANTS, ROOT, run_cli


def test_regress_stability_equals_cli(sam_bin):
    done = run_cli(sam_bin, "stability", str(PAPER_EXAMPLE))
    st = sam.System.from_file(PAPER_EXAMPLE).stability()
    assert done.stdout.endswith(st.summary())
    one = sam.System.from_file(PAPER_EXAMPLE).stability(axis=1, spin=0.5)
    done = run_cli(sam_bin, "stability", str(PAPER_EXAMPLE), "--axis", "1", "--spin", "0.5")
    assert done.stdout.endswith(one.summary())


def test_val_energy_sink_rule_on_the_paper_example():
    """The damper makes the minor-axis (b1) spin unstable (the paper's Fig. 2 shows alpha
    growing); linear and exact models linearize the same motion."""
    st = sam.System.from_file(PAPER_EXAMPLE).stability()
    assert st.dissipation and st.exact_available
    assert st.verdicts["b1"] == "unstable"
    b1 = st.axes[0]
    assert b1["axis"] == 1 and b1["kind"] == "minor"
    assert b1["max_re_per_s"] > 0 and b1["e_fold_s"] == pytest.approx(1 / b1["max_re_per_s"])
    assert b1["linear_exact_difference"] < 1e-8
    assert all(isinstance(m["eigenvalue"], complex) for m in b1["modes"])
    assert max(m["eigenvalue"].real for m in b1["modes"]) == b1["max_re_per_s"]
    assert len(b1["exact_eigenvalues"]) == len(b1["modes"])
    assert "unstable" in repr(st)
    # The constants form has the linear model only.
    st_c = sam.System.from_file(PAPER_EXAMPLE_CONSTANTS).stability(axis=1)
    assert not st_c.exact_available and st_c.axes[0]["exact_eigenvalues"] is None
    assert st_c.verdicts == {"b1": "unstable"}
    assert st.exact_absent is None
    assert st_c.exact_absent == "the exact model needs the functions form"


def test_exact_absent_says_why_a_fine_boom_has_the_linear_model_only(sam_bin, tmp_path):
    """Above MAX_N_EXACT = 400 coordinates only the linear model is linearized; Python
    gives the reason the CLI prints."""
    large_boom = ROOT / "examples" / "large_boom.toml"
    text = large_boom.read_text().replace("elements = 500", "elements = 201")  # n = 402
    assert "elements = 201" in text
    path = tmp_path / "boom402.toml"
    path.write_text(text)
    st = sam.System.from_file(path).stability(axis=1)
    assert not st.exact_available
    assert st.exact_absent == "the exact model is linearized only for n ≤ 400 (n = 402)"
    cli = run_cli(sam_bin, "stability", str(path), "--axis", "1").stdout
    assert st.exact_absent in " ".join(cli.split())


def test_err_stability_arguments(sam_bin):
    system = sam.System.from_file(PAPER_EXAMPLE)
    with pytest.raises(sam.InputError) as info:
        system.stability(axis=4)
    assert info.value.field == "axis"
    with pytest.raises(sam.InputError) as info:
        system.stability(spin=-1.0)
    assert info.value.field == "spin"
    done = run_cli(sam_bin, "stability", str(PAPER_EXAMPLE), "--spin=-1", check=False)
    assert done.returncode == 1
    assert done.stderr.strip() == f"error: {info.value}"
