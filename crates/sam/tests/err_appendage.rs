//! Every check made on an `[[appendages]]` entry, each with a bad file: the error names the
//! file, the field and the problem.

use sam::model::System;

const GOOD: &str = include_str!("../../../examples/spinning_booms_modal.toml");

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

/// The good file with the first occurrence of `from` replaced by `to`.
fn edit(from: &str, to: &str) -> String {
    assert!(GOOD.contains(from), "{from}");
    GOOD.replacen(from, to, 1)
}

#[test]
fn err_appendage_fields() {
    let a = "appendages[1] (boom_a)";
    for (from, to, parts) in [
        (
            "kind = \"beam\"",
            "kind = \"plate\"",
            vec![".kind", "\"beam\""],
        ),
        (
            "EI = [\"EI\", \"EI\"]",
            "EI = [2000.0]",
            vec![".EI", "two values"],
        ),
        ("length = \"L\"", "length = -1", vec![".length", "positive"]),
        (
            "mass_per_length = \"rhoA\"",
            "mass_per_length = 0",
            vec![".mass_per_length", "positive"],
        ),
        (
            "elements = 20",
            "elements = 2.5",
            vec![".elements", "whole number"],
        ),
        (
            "elements = 20",
            "elements = 1000",
            vec![".elements", "at most 500"],
        ),
        (
            "tip_mass = 0.5",
            "tip_mass = -0.5",
            vec![".tip_mass", "negative"],
        ),
        (
            "damping_ratio = 0.01",
            "damping_ratio = 0.01\nrayleigh = [0, 0.001]",
            vec![".rayleigh", "not both"],
        ),
        (
            "damping_ratio = 0.01",
            "damping_ratio = 1.5",
            vec![".damping_ratio", "[0, 1)"],
        ),
        (
            "damping_ratio = 0.01",
            "rayleigh = [0.1]",
            vec![".rayleigh", "[a, b]"],
        ),
        ("modes = 4", "modes = 0", vec![".modes", "whole number"]),
        (
            "modes = 4",
            "modes = 81",
            vec![".modes", "between 1 and 80"],
        ),
        (
            "direction = [0, 1, 0]",
            "direction = [0, 0, 0]",
            vec![".direction", "nonzero"],
        ),
        (
            "root = [0, \"R0\", 0]",
            "root = [0, \"R0\"]",
            vec![".root", "3 components"],
        ),
        (
            "bending = [[1, 0, 0], [0, 0, 1]]",
            "bending = [[1, 1, 0], [0, 0, 1]]",
            vec![".bending", "orthogonal"],
        ),
        (
            "body = \"hub\"",
            "body = \"panel\"",
            vec![".body", "names no body"],
        ),
        (
            "kind = \"beam\"",
            "kind = \"beam\"\nmass = \"heavy\"",
            vec![".mass", "\"lumped\""],
        ),
        (
            "length = \"L\"",
            "length = \"L*q\"",
            vec![".length", "undefined name `q`"],
        ),
    ] {
        let msg = error_of(&edit(from, to));
        let mut all = vec![a];
        all.extend(parts);
        assert_mentions(&msg, &all);
    }
}

#[test]
fn err_appendage_name_clash_and_form() {
    let msg = error_of(&GOOD.replacen("name = \"boom_b\"", "name = \"boom_a\"", 1));
    assert_mentions(
        &msg,
        &["appendages[2] (boom_a).name", "boom_a_m1", "already"],
    );
    let msg = error_of(&GOOD.replacen("form = \"functions\"", "form = \"constants\"", 1));
    assert_mentions(&msg, &["appendages", "functions form"]);
}

#[test]
fn err_appendage_on_a_moving_body() {
    let text = GOOD.replacen(
        "[[appendages]]",
        "[[coordinates]]\nname = \"theta\"\n\n[[bodies]]\nname = \"panel\"\nmass = 5\ninertia = [1, 1, 1]\nposition = [0, 0, 0]\nrotations = [{ axis = 3, angle = \"theta\" }]\n\n[[appendages]]",
        1,
    )
    .replacen("body = \"hub\"", "body = \"panel\"", 1);
    let msg = error_of(&text);
    assert_mentions(
        &msg,
        &["appendages[1] (boom_a).body", "moves with the coordinates"],
    );
}

/// The exact model refuses a boom too fine for its dense foreshortening jets (the shipped
/// 500-element `large_boom.toml`) before allocating, naming the appendage and the limit;
/// the linear model takes it.
#[test]
fn err_exact_model_refuses_a_500_element_boom() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/large_boom.toml"
    );
    let system = System::from_file(path).expect("large_boom.toml loads");
    let msg = match sam::exact::ExactModel::new(&system) {
        Ok(_) => panic!("the exact model took a 500-element boom"),
        Err(e) => e.to_string(),
    };
    for part in [
        "large_boom.toml",
        "`boom`",
        "500 elements",
        "at most 20000000",
    ] {
        assert!(msg.contains(part), "`{part}` not in: {msg}");
    }
}
