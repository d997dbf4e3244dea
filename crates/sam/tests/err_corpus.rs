//! The corpus of malformed inputs, `tests/malformed/*.toml`: each file states, in its
//! leading `# expect: …` lines, what its error message must contain. Every file must be
//! refused (not accepted, not a panic) with a message that names the file, contains each
//! expected part, stays short, and uses no Rust or serde vocabulary.
//!
//! A file whose first expectation is `# expect: refused before work` is a valid input
//! that the work estimate refuses (`sam check` NOT READY, `sam run` refusing before any
//! work: a runaway from q = 0, [`sam::work`]): it must load, and its refusal by
//! `Estimate::check`, named with the file as `sam run` names it, must contain the rest.
//!
//! Inputs too large to commit are generated here: a 20,000-parameter chain (resolution is
//! linear), a 5 MB line of TOML and a 200 kB expression (refused by the documented caps,
//! before parsing), and a 99 kB expression (under the cap: its echo is capped to a line).

use sam::model::System;
use std::path::Path;

/// Words of the implementation that no message may show a user: the library's own list
/// and a few more of serde's and toml's.
fn forbidden() -> impl Iterator<Item = &'static str> {
    sam::error::RUST_WORDS.iter().copied().chain([
        "struct",
        "Raw",
        "wanted",
        "expected a map",
        "invalid length",
        "a borrowed",
        "Map {",
        "Seq {",
    ])
}

/// Reads `text` as the file `name`, which must be refused with a message passing
/// [`check_message`].
fn check_refusal<S: AsRef<str>>(text: &str, name: &str, expects: &[S]) {
    match System::from_toml_str(text, name) {
        Ok(_) => panic!("{name}: accepted, expected a refusal"),
        Err(e) => check_message(name, &e.to_string(), expects),
    }
}

fn check_message<S: AsRef<str>>(name: &str, msg: &str, expects: &[S]) {
    assert!(
        msg.starts_with(name),
        "{name}: message does not name the file: {msg}"
    );
    for e in expects {
        let e = e.as_ref();
        assert!(msg.contains(e), "{name}: `{e}` missing from: {msg}");
    }
    for w in forbidden() {
        assert!(!msg.contains(w), "{name}: `{w}` in: {msg}");
    }
    assert!(
        !msg.chars().any(|c| c.is_control() && c != '\n'),
        "{name}: raw control character in: {msg}"
    );
    assert!(msg.len() < 1200, "{name}: {} bytes of message", msg.len());
    assert!(
        msg.lines().all(|l| l.chars().count() <= 400),
        "{name}: long line in {msg}"
    );
}

#[test]
fn err_malformed_corpus() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/malformed");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("corpus folder")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 20, "corpus missing: {}", files.len());
    for path in files {
        // Read as bytes: a file of the corpus may be binary after its `# expect:` lines.
        let text = String::from_utf8_lossy(&std::fs::read(&path).expect("readable")).to_string();
        let expects: Vec<String> = text
            .lines()
            .map_while(|l| l.strip_prefix("# expect: "))
            .map(str::to_string)
            .collect();
        let name = path.display().to_string();
        assert!(!expects.is_empty(), "{name}: no `# expect:` line");
        if expects[0] == BEFORE_WORK {
            let system = System::from_file(&path)
                .unwrap_or_else(|e| panic!("{name}: refused at load, not before work: {e}"));
            let settings = system.integration();
            match sam::work::Estimate::of(&system, settings).check(settings, false) {
                Ok(()) => panic!("{name}: the work estimate accepted it"),
                Err(e) => check_message(&name, &format!("{name}: {e}"), &expects[1..]),
            }
            continue;
        }
        match System::from_file(&path) {
            Ok(_) => panic!("{name} was accepted"),
            Err(e) => check_message(&name, &e.to_string(), &expects),
        }
    }
}

/// The first expectation of a file the work estimate refuses (see the module's doc).
const BEFORE_WORK: &str = "refused before work";

const BASE: &str = sam::problems::NUTATION_DAMPER;

#[test]
fn err_long_parameter_chain_resolves_in_linear_time() {
    // p0 = 1, p1 = p0 + 1, …, defined in reverse order of need (BTreeMap order is p0, p1,
    // p10, …; the chain runs against it often).
    let n = 20_000;
    let mut params = String::from("[parameters]\np0 = 1.0\n");
    for k in 1..n {
        params.push_str(&format!("p{k} = \"p{} + 1\"\n", k - 1));
    }
    let text = BASE.replace("[parameters]\n", &params).replace(
        "a = 1.0            # m, offset of P's line from W*",
        &format!("a = \"p{} / {n}\"", n - 1),
    );
    let started = std::time::Instant::now();
    let system = System::from_toml_str(&text, "chain.toml").expect("chain accepted");
    // A correctness check, not a timing test: a = p_{n-1}/n = 1, the shipped value.
    let g_p = system.jets(&[0.0])[1].2.g;
    assert!((g_p[1] - 1.0).abs() < 1e-12);
    // Quadratic resolution took over a minute; linear takes well under a second. Allow
    // a slow, shared machine a wide margin.
    assert!(started.elapsed().as_secs() < 20);
    // A cycle at the end of a long chain is named as the cycle.
    let text = text.replace("p0 = 1.0", &format!("p0 = \"p{}\"", n - 1));
    check_refusal(
        &text,
        "chain.toml",
        &[
            "is defined through itself: p",
            "p19999 -> p19998",
            "p1 -> p0 -> p19999",
        ],
    );
}

#[test]
fn err_huge_values_refused_by_the_caps() {
    use sam::expr::MAX_EXPRESSION_CHARS;
    use sam::input::read::MAX_LINE_CHARS;
    // A 5 MB expression: its line is over the line cap, refused before TOML parsing and
    // named by its field.
    let huge = "x+".repeat(2_500_000) + "?";
    let text = BASE.replace("\"sigma*x^2/2\"", &format!("\"{huge}\""));
    check_refusal(
        &text,
        "huge.toml",
        &[
            "field `forces.potential`: line 45 is 5000028 characters long".to_string(),
            format!("lines of at most {MAX_LINE_CHARS} characters"),
        ],
    );
    // A 5 MB title, likewise.
    let text = BASE.replace("title = \"", &format!("title = {huge}\""));
    check_refusal(&text, "huge.toml", &["field `title`: line 12 is"]);
    // An expression over the expression cap but under the line cap (one line, and in a
    // multi-line string): refused before it is tokenized.
    let long = "x+".repeat(MAX_EXPRESSION_CHARS) + "x";
    for quoted in [format!("\"{long}\""), format!("\"\"\"\n{long}\n\"\"\"")] {
        let text = BASE.replace("\"sigma*x^2/2\"", &quoted);
        check_refusal(
            &text,
            "long.toml",
            &[
                "field `forces.potential`".to_string(),
                format!("characters long; sam reads expressions of at most {MAX_EXPRESSION_CHARS}"),
            ],
        );
    }
}

#[test]
fn err_long_expression_under_the_cap_echoes_one_short_line() {
    let long = "x+".repeat(sam::expr::MAX_EXPRESSION_CHARS / 2 - 10) + "?";
    let text = BASE.replace("\"sigma*x^2/2\"", &format!("\"{long}\""));
    check_refusal(
        &text,
        "long.toml",
        &["forces.potential", "unexpected character `?`"],
    );
}

/// The total n is capped (docs/input.md, "Limits"), counted before anything n²-sized is
/// formed: 6000 `[[coordinates]]` took 17 s and 5.1 GB before the cap just to say that
/// the first moves no mass; now the list's length alone refuses them. At the cap, a file
/// whose extra coordinates no geometry mentions is refused by name lookup, naming the
/// first of them.
#[test]
fn err_too_many_coordinates_refused_by_counting() {
    use sam::model::MAX_COORDINATES;
    let many = |count: usize| -> String {
        let mut extra = String::new();
        for k in 0..count {
            extra.push_str(&format!("[[coordinates]]\nname = \"q{k}\"\n\n"));
        }
        BASE.replacen("[[bodies]]\n", &format!("{extra}[[bodies]]\n"), 1)
    };
    check_refusal(
        &many(6000),
        "many.toml",
        &[
            "field `coordinates`: 6001 [[coordinates]] entries: n = 6001 coordinates in all"
                .to_string(),
            format!("at most n = {MAX_COORDINATES}"),
        ],
    );
    // At the cap exactly: counted in, then refused by name, before the mass properties.
    check_refusal(
        &many(MAX_COORDINATES - 1),
        "many.toml",
        &[
            "field `coordinates[2] (q0)`",
            "`q0` moves no mass: no body's position, rotations or orientation_matrix mentions it",
        ],
    );
}

/// Names of parameters, coordinates and appendages are capped at
/// [`sam::error::MAX_NAME_CHARS`] characters, like body names: a 90,000-character
/// coordinate name was accepted (`sam run` would write it as a column header), and the
/// same name given twice echoed all 90,000 characters in the "used twice" message.
#[test]
fn err_long_names_refused_with_a_short_echo() {
    use sam::error::MAX_NAME_CHARS;
    let long = "x".repeat(90_000);
    let at_cap = "x".repeat(MAX_NAME_CHARS);
    let over = format!("{} characters long", MAX_NAME_CHARS + 1);
    // A coordinate: once (refused), and twice (refused by its length, not echoed).
    let once = BASE.replace("name = \"x\"", &format!("name = \"{long}\""));
    check_refusal(
        &once,
        "long.toml",
        &["coordinates[1] (xxx", "90000 characters long"],
    );
    let dup = BASE.replacen(
        "[[coordinates]]\n",
        &format!("[[coordinates]]\nname = \"{long}\"\n\n[[coordinates]]\nname = \"{long}\"\n\n[[coordinates]]\n"),
        1,
    );
    check_refusal(&dup, "dup.toml", &["90000 characters long"]);
    // A parameter: its field label is cut too.
    let param = BASE.replace(
        "m_W = ",
        &format!("{}x = 1\nm_W = ", "x".repeat(MAX_NAME_CHARS)),
    );
    check_refusal(&param, "param.toml", &["parameters.xxx", over.as_str()]);
    // An appendage.
    let booms = include_str!("../../../examples/spinning_booms.toml");
    let boom = booms.replace("\"boom_a\"", &format!("\"{long}\""));
    check_refusal(
        &boom,
        "boom.toml",
        &["appendages[1] (xxx", "90000 characters long"],
    );
    // At the cap, a name is fine.
    let text = BASE.replace("m_W = ", &format!("{at_cap} = 1\nm_W = "));
    assert!(System::from_toml_str(&text, "cap.toml").is_ok());
}
