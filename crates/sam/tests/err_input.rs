//! Every check the model makes before integrating, each with a bad file: the error is an
//! input error of the file, at the field (1-based, naming the item), of the expected kind.

mod common;
use common::with_line;
use sam::error::{LayoutProblem, Reason, SamError};
use sam::expr::ExprErrorKind;
use sam::input::Form;
use sam::model::System;
use sam::problems::{NUTATION_DAMPER as F, NUTATION_DAMPER_CONSTANTS as C};

/// The field and reason of the input error `text` must raise.
fn input_error(text: &str) -> (String, Reason) {
    match System::from_toml_str(text, "bad.toml") {
        Ok(_) => panic!("the bad file was accepted"),
        Err(SamError::Input {
            file,
            field,
            reason,
        }) => {
            assert_eq!(file, "bad.toml");
            (field, reason)
        }
        Err(other) => panic!("not an input error: {other}"),
    }
}

/// The parser's message for a file that is not valid TOML.
fn syntax_error(text: &str) -> String {
    match System::from_toml_str(text, "bad.toml") {
        Err(SamError::Syntax { file, message }) => {
            assert_eq!(file, "bad.toml");
            message
        }
        Ok(_) => panic!("the bad file was accepted"),
        Err(other) => panic!("not a syntax error: {other}"),
    }
}

/// The full message, as the user reads it.
fn message(text: &str) -> String {
    match System::from_toml_str(text, "bad.toml") {
        Ok(_) => panic!("the bad file was accepted"),
        Err(e) => e.to_string(),
    }
}

/// Asserts the expression error at `field` for an undefined `name`.
fn assert_undefined(text: &str, field: &str, name: &str) {
    let (f, reason) = input_error(text);
    assert_eq!(f, field);
    match reason {
        Reason::Expression { error, .. } => {
            assert_eq!(
                error.kind,
                ExprErrorKind::UndefinedName { name: name.into() }
            )
        }
        other => panic!("not an expression error: {other:?}"),
    }
}

#[test]
fn err_not_toml_is_a_syntax_error_with_its_line() {
    let msg = syntax_error(&F.replace("dt = 1.0", "dt = = 1.0"));
    assert!(msg.contains("line 56"), "{msg}");
    assert!(msg.contains("dt = = 1.0"), "{msg}");
}

#[test]
fn err_unknown_field() {
    let text = F.replace("name = \"P\"", "name = \"P\"\ncolour = \"red\"");
    let (field, reason) = input_error(&text);
    assert_eq!(field, "bodies[2] (P).colour");
    match reason {
        Reason::Layout(layout) => {
            assert!(
                matches!(&layout.problem, LayoutProblem::UnknownField { allowed, sweep_file: false }
                    if allowed.iter().any(|f| f == "position")),
                "{layout:?}"
            );
            assert!(layout.line.is_some());
        }
        other => panic!("not a layout error: {other:?}"),
    }
}

/// The layout problem of a file whose TOML does not have the documented layout.
fn layout_error(text: &str) -> (String, LayoutProblem) {
    match input_error(text) {
        (field, Reason::Layout(layout)) => (field, layout.problem),
        (_, other) => panic!("not a layout error: {other:?}"),
    }
}

#[test]
fn err_missing_field() {
    let missing = |name: &str| LayoutProblem::Missing {
        name: name.to_string(),
    };
    let text = F.replace("mass = \"m_P\"\n", "");
    assert_eq!(
        layout_error(&text),
        ("bodies[2] (P).mass".to_string(), missing("mass"))
    );
    let text = F.replace("t_end = 2000.0", "");
    assert_eq!(
        layout_error(&text),
        ("integration.t_end".to_string(), missing("t_end"))
    );
    let text = F.replace("position = [\"x\", \"a\", 0]", "");
    let (field, reason) = input_error(&text);
    assert_eq!(field, "bodies[2] (P).position");
    assert!(matches!(reason, Reason::Missing { .. }), "{reason:?}");
}

#[test]
fn err_undefined_name() {
    let text = F.replace(
        "position = [\"x\", \"a\", 0]",
        "position = [\"x\", \"b\", 0]",
    );
    assert_undefined(&text, "bodies[2] (P).position[2]", "b");
    let text = F.replace("\"-mu*x_dot\"", "\"-nu*x_dot\"");
    assert_undefined(&text, "coordinates[1] (x).dissipation", "nu");
    let text = F.replace("\"sigma*x^2/2\"", "\"sigma*x^2/2 + y\"");
    assert_undefined(&text, "forces.potential", "y");
    // The message names file, field and expression.
    let msg = message(&text);
    assert!(
        msg.starts_with(
            "bad.toml: field `forces.potential`: `sigma*x^2/2 + y`: undefined name `y`"
        ),
        "{msg}"
    );
}

#[test]
fn err_wrong_dimensions() {
    let text = F.replace("position = [\"x\", \"a\", 0]", "position = [\"x\", \"a\"]");
    assert_eq!(
        input_error(&text),
        (
            "bodies[2] (P).position".to_string(),
            Reason::WrongLength {
                expected: 3,
                found: 2
            }
        )
    );
    let text = C.replace("g_r = [[1, 0, 0]]", "g_r = [[1, 0, 0], [0, 0, 0]]");
    assert_eq!(
        input_error(&text),
        (
            "bodies[2] (P).g_r".to_string(),
            Reason::NotOnePerCoordinate {
                what: "row [g1, g2, g3]",
                n: 1,
                found: 2
            }
        )
    );
    let text = with_line(F, "omega", "[1.0, 0.1]");
    assert_eq!(
        input_error(&text),
        (
            "initial.omega".to_string(),
            Reason::WrongLength {
                expected: 3,
                found: 2
            }
        )
    );
    // The n×n blocks of the constants form: each level's length, and paths to the item.
    let p_block = "g_rs = [[[0, 0, 0]]]                           # lines 11-13\n#";
    assert!(C.contains(p_block));
    for (block, field, expected) in [
        (
            "g_rs = [[[0, 0, 0], [0, 0, 0]]]",
            "bodies[2] (P).g_rs[1]",
            "row [g1, g2, g3]",
        ),
        (
            "g_rs = [[[0, 0, 0]], [[0, 0, 0]]]",
            "bodies[2] (P).g_rs",
            "n×3 block",
        ),
    ] {
        let (f, reason) = input_error(&C.replace(p_block, &format!("{block}\n#")));
        assert_eq!(f, field);
        assert!(
            matches!(reason, Reason::NotOnePerCoordinate { what, n: 1, found: 2 } if what == expected),
            "{reason:?}"
        );
    }
    let (f, reason) = input_error(&C.replace(p_block, "g_rs = [[[0, 0]]]\n#"));
    assert_eq!(f, "bodies[2] (P).g_rs[1][1]");
    assert!(
        matches!(
            reason,
            Reason::WrongLength {
                expected: 3,
                found: 2
            }
        ),
        "{reason:?}"
    );
    let beta_rs = "omega_r = [[0, 0, 0]]                          # omega~_i,1 = 0";
    let (f, reason) = input_error(&C.replace(
        beta_rs,
        &format!("{beta_rs}\nbeta_rs = [[[[0, 0, 0], [0, 0, 0]]]]"),
    ));
    assert_eq!(f, "bodies[1] (W).beta_rs[1][1]");
    assert!(
        matches!(reason, Reason::NotThreeRows { found: 2 }),
        "{reason:?}"
    );
    let text = C.replace("v_rs = [[\"sigma\"]]", "v_rs = [[\"sigma\", 0]]");
    let (field, reason) = input_error(&text);
    assert_eq!(field, "forces.v_rs[1]");
    assert!(
        matches!(reason, Reason::NotOnePerCoordinate { found: 2, .. }),
        "{reason:?}"
    );
}

#[test]
fn err_non_positive_mass() {
    let text = F.replace("mass = \"m_P\"", "mass = \"-m_P\"");
    assert_eq!(
        input_error(&text),
        (
            "bodies[2] (P).mass".to_string(),
            Reason::NotPositive { value: -52.748 }
        )
    );
    let text = F.replace("mass = \"m_P\"", "mass = 0");
    assert_eq!(
        input_error(&text),
        (
            "bodies[2] (P).mass".to_string(),
            Reason::NotPositive { value: 0.0 }
        )
    );
    assert!(message(&text).ends_with("field `bodies[2] (P).mass`: must be positive, found 0"));
}

#[test]
fn err_beta_not_orthonormal() {
    let text = C.replace(
        "beta = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]",
        "beta = [[1, 0, 0], [0, 1.1, 0], [0, 0, 1]]",
    );
    let (field, reason) = input_error(&text);
    assert_eq!(field, "bodies[1] (W).beta");
    assert!(
        matches!(reason, Reason::NotRotation { deviation, at: None, .. } if (deviation - 0.21).abs() < 1e-9),
        "{reason:?}"
    );
    // A reflection is orthonormal but not a rotation.
    let text = C.replace(
        "beta = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]",
        "beta = [[1, 0, 0], [0, 1, 0], [0, 0, -1]]",
    );
    let (field, reason) = input_error(&text);
    assert_eq!(field, "bodies[1] (W).beta");
    assert!(
        matches!(reason, Reason::NotRotation { determinant, .. } if determinant == -1.0),
        "{reason:?}"
    );
    // Functions form: a matrix of expressions that stops being a rotation away from q = 0.
    let text = F.replace(
        "# no rotations: W is fixed in B (beta = identity)",
        "orientation_matrix = [[1, 0, 0], [0, \"cos(x)\", \"-sin(x)\"], [0, \"sin(x)\", \"2*cos(x)-1\"]]",
    );
    let (field, reason) = input_error(&text);
    assert_eq!(field, "bodies[1] (W).orientation_matrix");
    assert!(
        matches!(reason, Reason::NotRotation { at: Some(_), .. }),
        "{reason:?}"
    );
}

#[test]
fn err_omega_inconsistent_with_beta() {
    let text = C.replace("omega_r = [[0, 0, 0]]", "omega_r = [[0, 0, 1]]");
    assert_eq!(
        input_error(&text),
        (
            "bodies[1] (W).omega_r[1]".to_string(),
            Reason::OmegaRInconsistent {
                derived: [0.0, 0.0, 0.0]
            }
        )
    );
    let text = C.replace("omega_rs = [[[0, 0, 0]]]", "omega_rs = [[[0, 0.5, 0]]]");
    let (field, reason) = input_error(&text);
    assert_eq!(field, "bodies[1] (W).omega_rs[1][1]");
    assert!(
        matches!(reason, Reason::OmegaRsInconsistent { .. }),
        "{reason:?}"
    );
}

#[test]
fn err_dissipation_not_zero_at_rest() {
    let text = F.replace("\"-mu*x_dot\"", "\"-mu*x_dot - 0.1*x\"");
    let (field, reason) = input_error(&text);
    assert_eq!(field, "coordinates[1] (x).dissipation");
    match reason {
        Reason::DissipationAtRest { value, at: Some(q) } => {
            assert!((value + 0.1 * q[0]).abs() < 1e-15, "{value} at {q:?}")
        }
        other => panic!("{other:?}"),
    }
    let text = F.replace("\"-mu*x_dot\"", "\"-mu*(x_dot + 0.01)\"");
    let (field, reason) = input_error(&text);
    assert_eq!(field, "coordinates[1] (x).dissipation");
    assert!(
        matches!(reason, Reason::DissipationAtRest { at: None, .. }),
        "{reason:?}"
    );
    assert!(message(&text).contains("D_r(q, 0) must vanish (the paper's (3))"));
    assert!(message(&text).ends_with(" at q = 0"));
}

#[test]
fn err_u_not_positive_definite() {
    // A coordinate on which nothing depends moves no mass: U is singular.
    let text = F.replace(
        "[[bodies]]\nname = \"W\"",
        "[[coordinates]]\nname = \"y\"\n\n[[bodies]]\nname = \"W\"",
    );
    // No geometry mentions it: refused by name lookup, before the mass properties.
    let (field, reason) = input_error(&text);
    assert_eq!(field, "coordinates[2] (y)");
    assert!(
        matches!(&reason, Reason::MentionedNowhere { name } if name == "y"),
        "{reason:?}"
    );
    assert!(message(&text).contains("(49)"));
    // Mentioned, but nothing moves with it: M̃_rr = 0, found in the mass properties.
    let text = text.replace(
        "position = [\"x\", \"a\", 0]",
        "position = [\"x + 0*y\", \"a\", 0]",
    );
    let (field, reason) = input_error(&text);
    assert_eq!(field, "coordinates[2] (y)");
    assert!(
        matches!(&reason, Reason::MovesNoMass { name, m_rr } if name == "y" && *m_rr == 0.0),
        "{reason:?}"
    );
    // Two coordinates that move the same mass the same way: U is singular, and the
    // message names both.
    let text = F
        .replace(
            "[[bodies]]\nname = \"W\"",
            "[[coordinates]]\nname = \"y\"\n\n[[bodies]]\nname = \"W\"",
        )
        .replace(
            "position = [\"x\", \"a\", 0]",
            "position = [\"x + y\", \"a\", 0]",
        );
    let (field, reason) = input_error(&text);
    assert_eq!(field, "coordinates");
    match reason {
        Reason::NoIndependentMass(c) => {
            assert_eq!(c.names, ["x", "y"]);
            assert!(c.relative_eigenvalue.abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn err_b_axes_not_principal_and_the_option_that_aligns_them() {
    let text = F.replace(
        "position = [\"x\", \"a\", 0]",
        "position = [\"x\", \"a\", 0.5]",
    );
    let (field, reason) = input_error(&text);
    assert_eq!(field, "bodies");
    match &reason {
        Reason::NotPrincipal { products, .. } => {
            assert!(
                products.iter().any(|&(i, j, _)| (i, j) == (2, 3)),
                "{products:?}"
            )
        }
        other => panic!("{other:?}"),
    }
    let msg = message(&text);
    for part in [
        "not principal axes",
        "I23",
        "b1' = [",
        "align_b_to_principal_axes",
    ] {
        assert!(msg.contains(part), "`{part}` missing from {msg}");
    }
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
    use sam::integrate::{Setting, SettingsError};
    assert_eq!(
        input_error(&with_line(F, "dt", "-1")),
        (
            "integration.dt".to_string(),
            Reason::Settings(SettingsError::NotPositive {
                setting: Setting::Dt,
                value: -1.0
            })
        )
    );
    assert_eq!(
        input_error(&with_line(F, "dt", "5000")),
        (
            "integration.dt".to_string(),
            Reason::Settings(SettingsError::DtLongerThanEnd {
                dt_s: 5000.0,
                t_end_s: 2000.0
            })
        )
    );
    assert_eq!(
        layout_error(&F.replace("form = \"functions\"", "form = \"tabular\"")),
        (
            "form".to_string(),
            LayoutProblem::WrongType {
                expected: "\"functions\" or \"constants\"".to_string(),
                found: "\"tabular\"".to_string()
            }
        )
    );
    let text = F.replace(
        "position = [\"x\", \"a\", 0]",
        "position = [\"x\", \"a\", 0]\ng_r = [[1, 0, 0]]",
    );
    let (field, reason) = input_error(&text);
    assert_eq!(field, "bodies[2] (P).g_r");
    assert!(
        matches!(
            reason,
            Reason::OtherForm {
                belongs_to: Form::Constants,
                ..
            }
        ),
        "{reason:?}"
    );
    let text = F.replace("\"m_W*(L1^2 + L2^2)/12\"]", "\"m_W*(L1^2 + L2^2)/12*5\"]");
    let (field, reason) = input_error(&text);
    assert_eq!(field, "bodies[1] (W).inertia");
    assert!(
        matches!(reason, Reason::NotPhysicalInertia { .. }),
        "{reason:?}"
    );
    // Parameters that refer to each other in a circle: the cycle is named.
    let text = F.replace("a = 1.0 ", "a = \"2*b\"\nb = \"a\" ");
    let (field, reason) = input_error(&text);
    assert_eq!(field, "parameters.a");
    assert!(
        matches!(&reason, Reason::DefinedThroughItself { cycle } if cycle == "a -> b -> a"),
        "{reason:?}"
    );
    let text = F.replace("\"sigma*x^2/2\"", "\"sigma*x^2/2 + x_dot\"");
    assert_eq!(
        input_error(&text),
        (
            "forces.potential".to_string(),
            Reason::PotentialDependsOnRates
        )
    );
}

#[test]
fn err_names() {
    let text = F.replace("name = \"x\"", "name = \"sin\"");
    let (field, reason) = input_error(&text);
    assert_eq!(field, "coordinates[1] (sin).name");
    assert_eq!(
        reason,
        Reason::UnusableName {
            name: "sin".to_string()
        }
    );
    let text = F.replace("a = 1.0 ", "a = 1.0\nx = 2.0 ");
    assert_eq!(
        input_error(&text),
        (
            "coordinates[1] (x).name".to_string(),
            Reason::AlsoParameter {
                name: "x".to_string()
            }
        )
    );
    let text = F.replace("a = 1.0 ", "a = 1.0\npi = 3.0 ");
    assert_eq!(
        input_error(&text),
        (
            "parameters.pi".to_string(),
            Reason::UnusableParameterName {
                name: "pi".to_string()
            }
        )
    );
}

#[test]
fn err_kink_at_q0_is_refused_where_sam_needs_derivatives() {
    // (field, original line, replacement, message parts)
    let cases: [(&str, &str, &str, &[&str]); 5] = [
        (
            "bodies[2] (P).position[1]",
            "position = [\"x\", \"a\", 0]",
            "position = [\"abs(x)\", \"a\", 0]",
            &[
                "`abs(x)` has a kink at q = 0 (its argument `x` is 0 there)",
                "along -x its first derivative is 1",
                "not the -1 sam would use",
            ],
        ),
        (
            "bodies[2] (P).position[1]",
            "position = [\"x\", \"a\", 0]",
            "position = [\"(x+abs(x))/2\", \"a\", 0]",
            &["`abs(x)` has a kink", "along -x its first derivative is 0"],
        ),
        (
            // C¹ but not C²: the linear model needs g̃_{,rs}.
            "bodies[2] (P).position[1]",
            "position = [\"x\", \"a\", 0]",
            "position = [\"x + x*abs(x)\", \"a\", 0]",
            &[
                "along -x its second derivative is -2",
                "not the 2 sam would use",
            ],
        ),
        (
            "forces.potential",
            "potential = \"sigma*x^2/2\"",
            "potential = \"sigma*x^2/2 + sigma*x*abs(x)\"",
            &["`abs(x)` has a kink at q = 0", "second derivative"],
        ),
        (
            // A force that does not vanish to first order on one side.
            "coordinates[1] (x).dissipation",
            "dissipation = \"-mu*x_dot\"",
            "dissipation = \"-mu*abs(x_dot)\"",
            &[
                "`abs(x_dot)` has a kink at q = q̇ = 0",
                "sam needs its first derivatives there",
            ],
        ),
    ];
    for (field, from, to, parts) in cases {
        let text = F.replace(from, to);
        assert_ne!(text, F, "{to}");
        let (f, reason) = input_error(&text);
        assert_eq!(f, field, "{to}");
        assert!(
            matches!(reason, Reason::KinkAtZero { .. }),
            "{to}: {reason:?}"
        );
        let msg = message(&text);
        for p in parts {
            assert!(msg.contains(p), "{to}: `{p}` missing from {msg}");
        }
    }
    // A rotation angle with a kink, and a kink in a second coordinate's direction only.
    let two = F.replace(
        "[[bodies]]\nname = \"W\"",
        "[[coordinates]]\nname = \"y\"\ninitial = 0.0\n\n[[bodies]]\nname = \"W\"",
    );
    let text = two.replace(
        "position = [\"x\", \"a\", 0]",
        "position = [\"x\", \"a\", 0]\nrotations = [{ axis = 3, angle = \"0.1*(y + abs(x - y))\" }]",
    );
    let (f, reason) = input_error(&text);
    assert_eq!(f, "bodies[2] (P).rotations[1].angle");
    match reason {
        Reason::KinkAtZero { kink, .. } => {
            assert_eq!(
                (kink.call.as_str(), kink.argument.as_str()),
                ("abs(x - y)", "x - y")
            )
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn err_kinks_that_keep_the_derivatives_sam_needs_are_accepted() {
    // Each is as smooth at q = 0 as its field needs: the value and derivatives sam uses
    // are those of every side.
    let two = F.replace(
        "[[bodies]]\nname = \"W\"",
        "[[coordinates]]\nname = \"y\"\ninitial = 0.0\n\n[[bodies]]\nname = \"W\"",
    );
    for (from, to) in [
        // C²: |x|³ has first and second derivatives 0 from both sides.
        ("\"x\", \"a\", 0]", "\"x + abs(x)^3\", \"a\", 0]"),
        // Smooth: |x²| = x², |x|² = x².
        ("\"x\", \"a\", 0]", "\"x + abs(x^2) - abs(x)^2\", \"a\", 0]"),
        // Identically zero.
        ("\"x\", \"a\", 0]", "\"x + abs(x) - abs(x)\", \"a\", 0]"),
        // The kink lies at x = 1, away from q = 0.
        ("\"x\", \"a\", 0]", "\"x\", \"a\", \"abs(x - 1) - 1\"]"),
        // Quadratic drag: C¹ in q̇, and a dissipation needs only its first derivatives.
        ("\"-mu*x_dot\"", "\"-mu*x_dot - mu*x_dot*abs(x_dot)\""),
        // A C² potential.
        ("\"sigma*x^2/2\"", "\"sigma*x^2/2 + sigma*abs(x)^3\""),
    ] {
        let text = F.replace(from, to);
        assert_ne!(text, F, "{to}");
        if let Err(e) = System::from_toml_str(&text, "ok.toml") {
            panic!("{to}: refused: {e}");
        }
    }
    // A product of kinks in different coordinates that vanishes to second order.
    let text = two.replace(
        "position = [\"x\", \"a\", 0]",
        "position = [\"x + abs(x)*abs(y)*x\", \"a\", \"y\"]",
    );
    if let Err(e) = System::from_toml_str(&text, "ok.toml") {
        panic!("refused: {e}");
    }
}

#[test]
fn err_coordinate_that_moves_mass_only_at_second_order_is_named_as_such() {
    let two = F.replace(
        "[[bodies]]\nname = \"W\"",
        "[[coordinates]]\nname = \"y\"\n\n[[bodies]]\nname = \"W\"",
    );
    // P depends on y, at second order only: M̃_yy = 0 (it was told "no body's position or
    // orientation depends on it").
    let text = two.replace(
        "position = [\"x\", \"a\", 0]",
        "position = [\"x + y^2\", \"a\", 0]",
    );
    let (field, reason) = input_error(&text);
    assert_eq!(field, "coordinates[2] (y)");
    assert!(
        matches!(&reason, Reason::NoFirstOrderMass { name, body, second_order: true, .. }
            if name == "y" && body == "bodies[2] (P)"),
        "{reason:?}"
    );
    let msg = message(&text);
    assert!(
        msg.contains("bodies[2] (P) depends on it only at second order (its first derivatives at q = 0 vanish), so the linear model gives it no mass"),
        "{msg}"
    );
    assert!(!msg.contains("no body's position"), "{msg}");
    // P (a particle) turned by y: it depends on y at first order, but carries no inertia.
    let text = two.replace(
        "position = [\"x\", \"a\", 0]",
        "position = [\"x\", \"a\", 0]\nrotations = [{ axis = 3, angle = \"y\" }]",
    );
    let (field, reason) = input_error(&text);
    assert_eq!(field, "coordinates[2] (y)");
    assert!(
        matches!(
            &reason,
            Reason::NoFirstOrderMass {
                second_order: false,
                ..
            }
        ),
        "{reason:?}"
    );
    assert!(message(&text).contains("bodies[2] (P) depends on it, but carries no mass or inertia"));
}
