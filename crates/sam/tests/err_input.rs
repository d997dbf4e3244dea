//! Every check the model makes before integrating, each with a bad file: the error names
//! the file, the field and the problem.

mod common;
use common::with_line;
use sam::model::System;
use sam::problems::{NUTATION_DAMPER as F, NUTATION_DAMPER_CONSTANTS as C};

fn error_of(text: &str) -> String {
    match System::from_toml_str(text, "bad.toml") {
        Ok(_) => panic!("the bad file was accepted"),
        Err(e) => e.to_string(),
    }
}

fn assert_mentions(msg: &str, parts: &[&str]) {
    assert!(msg.starts_with("bad.toml: "), "no file name in: {msg}");
    for p in parts {
        assert!(msg.contains(p), "`{p}` missing from: {msg}");
    }
}

#[test]
fn err_unknown_field() {
    let text = F.replace("name = \"P\"", "name = \"P\"\ncolour = \"red\"");
    assert_mentions(&error_of(&text), &["unknown field `colour`", "line"]);
}

#[test]
fn err_missing_field() {
    let text = F.replace("mass = \"m_P\"\n", "");
    assert_mentions(&error_of(&text), &["missing field `mass`"]);
    let text = F.replace("t_end = 2000.0", "");
    assert_mentions(&error_of(&text), &["missing field `t_end`"]);
    let text = F.replace("position = [\"x\", \"a\", 0]", "");
    assert_mentions(&error_of(&text), &["bodies[1] (P).position", "missing"]);
}

#[test]
fn err_undefined_name() {
    let text = F.replace(
        "position = [\"x\", \"a\", 0]",
        "position = [\"x\", \"b\", 0]",
    );
    assert_mentions(
        &error_of(&text),
        &["bodies[1] (P).position[1]", "undefined name `b`"],
    );
    let text = F.replace("\"-mu*x_dot\"", "\"-nu*x_dot\"");
    assert_mentions(
        &error_of(&text),
        &["coordinates[0].dissipation", "undefined name `nu`"],
    );
    let text = F.replace("\"sigma*x^2/2\"", "\"sigma*x^2/2 + y\"");
    assert_mentions(
        &error_of(&text),
        &["forces.potential", "undefined name `y`"],
    );
}

#[test]
fn err_wrong_dimensions() {
    let text = F.replace("position = [\"x\", \"a\", 0]", "position = [\"x\", \"a\"]");
    assert_mentions(
        &error_of(&text),
        &["bodies[1] (P).position", "needs 3 components, found 2"],
    );
    let text = C.replace("g_r = [[1, 0, 0]]", "g_r = [[1, 0, 0], [0, 0, 0]]");
    assert_mentions(
        &error_of(&text),
        &[
            "bodies[1] (P).g_r",
            "one row [g1, g2, g3] per internal coordinate (1), found 2",
        ],
    );
    let text = with_line(F, "omega", "[1.0, 0.1]");
    assert_mentions(&error_of(&text), &["initial.omega", "needs 3 components"]);
    let text = C.replace("v_rs = [[\"sigma\"]]", "v_rs = [[\"sigma\", 0]]");
    assert_mentions(&error_of(&text), &["forces.v_rs[0]", "found 2"]);
}

#[test]
fn err_non_positive_mass() {
    let text = F.replace("mass = \"m_P\"", "mass = \"-m_P\"");
    assert_mentions(
        &error_of(&text),
        &["bodies[1] (P).mass", "must be positive"],
    );
    let text = F.replace("mass = \"m_P\"", "mass = 0");
    assert_mentions(
        &error_of(&text),
        &["bodies[1] (P).mass", "must be positive, found 0"],
    );
}

#[test]
fn err_beta_not_orthonormal() {
    let text = C.replace(
        "beta = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]",
        "beta = [[1, 0, 0], [0, 1.1, 0], [0, 0, 1]]",
    );
    assert_mentions(&error_of(&text), &["bodies[0] (W).beta", "proper rotation"]);
    // A reflection is orthonormal but not a rotation.
    let text = C.replace(
        "beta = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]",
        "beta = [[1, 0, 0], [0, 1, 0], [0, 0, -1]]",
    );
    assert_mentions(&error_of(&text), &["bodies[0] (W).beta", "determinant"]);
    // Functions form: a matrix of expressions that stops being a rotation away from q = 0.
    let text = F.replace(
        "# no rotations: W is fixed in B (beta = identity)",
        "orientation_matrix = [[1, 0, 0], [0, \"cos(x)\", \"-sin(x)\"], [0, \"sin(x)\", \"2*cos(x)-1\"]]",
    );
    assert_mentions(
        &error_of(&text),
        &["bodies[0] (W).orientation_matrix", "at q = "],
    );
}

#[test]
fn err_omega_inconsistent_with_beta() {
    let text = C.replace("omega_r = [[0, 0, 0]]", "omega_r = [[0, 0, 1]]");
    assert_mentions(
        &error_of(&text),
        &["bodies[0] (W).omega_r[0]", "inconsistent with β̃"],
    );
    let text = C.replace("omega_rs = [[[0, 0, 0]]]", "omega_rs = [[[0, 0.5, 0]]]");
    assert_mentions(
        &error_of(&text),
        &["bodies[0] (W).omega_rs[0][0]", "inconsistent"],
    );
}

#[test]
fn err_dissipation_not_zero_at_rest() {
    let text = F.replace("\"-mu*x_dot\"", "\"-mu*x_dot - 0.1*x\"");
    assert_mentions(
        &error_of(&text),
        &[
            "coordinates[0].dissipation",
            "D_r(q, 0) must vanish",
            "at q = ",
        ],
    );
    let text = F.replace("\"-mu*x_dot\"", "\"-mu*(x_dot + 0.01)\"");
    assert_mentions(
        &error_of(&text),
        &["coordinates[0].dissipation", "at q = 0"],
    );
}

#[test]
fn err_u_not_positive_definite() {
    // A coordinate on which nothing depends moves no mass: U is singular.
    let text = F.replace(
        "[[bodies]]\nname = \"W\"",
        "[[coordinates]]\nname = \"y\"\n\n[[bodies]]\nname = \"W\"",
    );
    assert_mentions(
        &error_of(&text),
        &["coordinates", "(49)", "not positive definite"],
    );
}

#[test]
fn err_b_axes_not_principal_and_the_option_that_aligns_them() {
    let text = F.replace(
        "position = [\"x\", \"a\", 0]",
        "position = [\"x\", \"a\", 0.5]",
    );
    let msg = error_of(&text);
    assert_mentions(
        &msg,
        &[
            "bodies",
            "not principal axes",
            "I23",
            "b1' = [",
            "align_b_to_principal_axes",
        ],
    );
    let aligned = text.replace(
        "form = \"functions\"",
        "form = \"functions\"\nalign_b_to_principal_axes = true",
    );
    let s = System::from_toml_str(&aligned, "ok.toml").expect("aligned system loads");
    let r = s.b_rotation().expect("B was rotated");
    assert!((r.transpose() * r - nalgebra::Matrix3::identity()).amax() < 1e-12);
    let i = s.tilde().mass.inertia;
    assert!(i[(1, 2)].abs() < 1e-9 * i.amax() && i[(0, 1)].abs() < 1e-9 * i.amax());
    // ω(0) is re-expressed in the new axes: same vector, same magnitude.
    assert!((s.omega0_rad_s().norm() - (1.0f64 + 0.01).sqrt()).abs() < 1e-12);
}

#[test]
fn err_bad_values_elsewhere() {
    assert_mentions(
        &error_of(&with_line(F, "dt", "-1")),
        &["integration.dt", "positive"],
    );
    assert_mentions(
        &error_of(&with_line(F, "dt", "5000")),
        &["integration.dt", "longer than t_end"],
    );
    assert_mentions(
        &error_of(&F.replace("form = \"functions\"", "form = \"tabular\"")),
        &["unknown variant `tabular`"],
    );
    let text = F.replace(
        "position = [\"x\", \"a\", 0]",
        "position = [\"x\", \"a\", 0]\ng_r = [[1, 0, 0]]",
    );
    assert_mentions(
        &error_of(&text),
        &["bodies[1] (P).g_r", "belongs to the constants form"],
    );
    let text = F.replace("\"m_W*(L1^2 + L2^2)/12\"]", "\"m_W*(L1^2 + L2^2)/12*5\"]");
    assert_mentions(
        &error_of(&text),
        &["bodies[0] (W).inertia", "not those of a physical body"],
    );
    let text = F.replace("a = 1.0 ", "a = \"2*b\"\nb = \"a\" ");
    assert_mentions(&error_of(&text), &["parameters."]);
    let text = F.replace("\"sigma*x^2/2\"", "\"sigma*x^2/2 + x_dot\"");
    assert_mentions(&error_of(&text), &["forces.potential", "q only"]);
}
