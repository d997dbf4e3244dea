//! The `sam` program as a user meets it: commands, files written, exit codes.

mod common;
use common::{example, fits_80_columns, no_unreadable_numbers, read_table, sam, sam_ok, text};
use std::path::Path;

#[test]
fn val_run_writes_the_paper_table() {
    let dir = tempfile::tempdir().unwrap();
    let file = example("nutation_damper.toml");
    let out = sam(
        &["run", file.to_str().unwrap(), "--t-end", "100"],
        dir.path(),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("Spacecraft with passive nutation damper"),
        "no echo: {stdout}"
    );
    assert!(stdout.contains("drift |H_lin|") && stdout.contains("max |x|"));
    let csv = std::fs::read_to_string(dir.path().join("nutation_damper.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,alpha_deg,H_mag,omega1,omega2,omega3,eps1,eps2,eps3,eps4,eps_sq,x,x_dot"
    );
    assert_eq!(csv.lines().count(), 1 + 101);
    let first: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(first.len(), 13);
    assert!((first[1] - 13.856).abs() < 1e-3);
}

#[test]
fn val_run_both_forms_and_options() {
    let dir = tempfile::tempdir().unwrap();
    for (f, o) in [
        ("nutation_damper.toml", "a.csv"),
        ("nutation_damper_constants.toml", "b.csv"),
    ] {
        let file = example(f);
        let out = sam(
            &[
                "run",
                file.to_str().unwrap(),
                "-o",
                o,
                "--t-end",
                "50",
                "--dt",
                "0.5",
                "--quiet",
            ],
            dir.path(),
        );
        assert!(out.status.success(), "{}", text(&out.stderr));
        assert!(
            !text(&out.stdout).contains("integration      t_end"),
            "--quiet still echoes"
        );
    }
    let a = std::fs::read_to_string(dir.path().join("a.csv")).unwrap();
    let b = std::fs::read_to_string(dir.path().join("b.csv")).unwrap();
    assert_eq!(a.lines().count(), 102);
    let last = |s: &str| -> f64 {
        s.lines()
            .last()
            .unwrap()
            .split(',')
            .nth(1)
            .unwrap()
            .parse()
            .unwrap()
    };
    assert!((last(&a) - last(&b)).abs() < 1e-6);
}

#[test]
fn val_check_prints_derived_quantities() {
    let dir = tempfile::tempdir().unwrap();
    let file = example("nutation_damper.toml");
    let out = sam(&["check", file.to_str().unwrap()], dir.path());
    assert!(out.status.success());
    let s = text(&out.stdout);
    // Every figure with its unit (x is a length: it moves P and turns nothing).
    for part in [
        "  2 P            particle   m = 52.748 kg      moves with: x\n",
        "  1 x            q(0) = 0 m            q_dot(0) = 0 m/s\n",
        "omega(0)         [1, 0.1, 0] rad/s\n",
        "total mass       5327.572 kg\n",
        "S* from O        [0, 0.009900945, 0] m\n",
        "I~ (I1, I2, I3)  [893.8978, 2204.905, 2205.543] kg m^2\n",
        "h~_x             [0, 0, -52.22574] kg m\n",
        "M~ (kg)\n",
        "U (49) = M~ - h~.I~^-1 h~ (kg)\n",
        "simple spin (23) exists at any rate",
        "check            OK: ready to integrate",
    ] {
        assert!(s.contains(part), "`{part}` missing: {s}");
    }
    no_unreadable_numbers(&s);
    // An angle (theta turns the panel) beside two lengths; the panel's file is short-named.
    std::fs::copy(
        example("two_dampers_and_panel.toml"),
        dir.path().join("p.toml"),
    )
    .unwrap();
    let out = sam(&["check", "p.toml"], dir.path());
    assert!(out.status.success());
    let s = text(&out.stdout);
    for part in [
        "  3 theta        q(0) = 0.01 rad       q_dot(0) = 0 rad/s\n",
        "h~_x1            [0, -0.3667768, -52.748] kg m\n",
        "h~_theta         [0, 33.68455, 0] kg m^2\n",
        "M~ (kg, kg m or kg m^2 as q_r and q_s are m or rad)\n",
    ] {
        assert!(s.contains(part), "`{part}` missing: {s}");
    }
    fits_80_columns(&s);
    no_unreadable_numbers(&s);
    std::fs::remove_file(dir.path().join("p.toml")).unwrap();
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "check wrote a file"
    );
}

#[test]
fn err_bad_file_fails_cleanly_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let good = std::fs::read_to_string(example("nutation_damper.toml")).unwrap();
    let bad = good.replace("mass = \"m_P\"", "mass = -5");
    std::fs::write(dir.path().join("bad.toml"), bad).unwrap();
    let out = sam(&["run", "bad.toml", "-o", "bad.csv"], dir.path());
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(
        err.contains("bad.toml")
            && err.contains("bodies[2] (P).mass")
            && err.contains("must be positive"),
        "{err}"
    );
    assert!(!err.contains("panicked"));
    assert!(!dir.path().join("bad.csv").exists());
    let out = sam(&["run", "missing.toml"], dir.path());
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("missing.toml: cannot read"));
    let out = sam(&["run", "bad.toml", "--dt=-1"], dir.path());
    assert_eq!(out.status.code(), Some(1));
}

#[test]
fn err_overrides_are_checked() {
    let dir = tempfile::tempdir().unwrap();
    let file = example("nutation_damper.toml");
    let out = sam(&["run", file.to_str().unwrap(), "--dt", "0"], dir.path());
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("--dt must be a positive number"));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    // A run too long for the file's dt is blamed on --t-end, the option given, not on dt.
    let out = sam(
        &["run", file.to_str().unwrap(), "--t-end", "1e13"],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(
        err.contains(
            "--t-end = 1e13 s with integration.dt (from the file) = 1 s gives 1.0e13 output rows \
             (t_end / dt), more than 10¹², beyond what double precision resolves on the grid t = \
             k·dt; shorten --t-end (or lengthen integration.dt)"
        ),
        "{err}"
    );
    let out = sam(
        &["run", file.to_str().unwrap(), "--t-end", "0.5"],
        dir.path(),
    );
    let err = text(&out.stderr);
    assert!(
        err.contains("--t-end 0.5 s is shorter than integration.dt (from the file), 1 s"),
        "{err}"
    );
    // A tiny value is echoed as a power of ten, not as 300 zeros (reviewer's R6).
    let out = sam(
        &["run", file.to_str().unwrap(), "--t-end", "1e-300"],
        dir.path(),
    );
    let err = text(&out.stderr);
    assert!(
        err.contains("--t-end 1e-300 s is shorter than integration.dt (from the file), 1 s"),
        "{err}"
    );
    let out = sam(&["run", file.to_str().unwrap(), "--dt", "1e-6"], dir.path());
    let err = text(&out.stderr);
    assert!(
        err.contains("the run would write 2000000001 rows") && err.contains("--force"),
        "{err}"
    );
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

const FUNCTION_EXAMPLES: [&str; 4] = [
    "nutation_damper.toml",
    "hinged_panel.toml",
    "two_dampers_and_panel.toml",
    "spinning_booms_modal.toml",
];

#[test]
fn val_exact_run_and_compare_on_every_shipped_example() {
    let dir = tempfile::tempdir().unwrap();
    for name in FUNCTION_EXAMPLES {
        let file = example(name);
        let f = file.to_str().unwrap();
        let out = sam(
            &[
                "run",
                f,
                "--model",
                "exact",
                "-o",
                "exact.csv",
                "--t-end",
                "20",
                "-q",
            ],
            dir.path(),
        );
        assert!(out.status.success(), "{name}: {}", text(&out.stderr));
        let s = text(&out.stdout);
        assert!(
            s.contains("model            exact")
                && s.contains("energy balance")
                && s.contains("drift H in N"),
            "{s}"
        );
        let compare = [
            "compare", f, "-o", "cmp", "--t-end", "20", "--dt", "0.5", "-q",
        ];
        let s = sam_ok(&compare, dir.path());
        // The verdict comes last, folded at 80 columns with a hanging indent.
        let (_, verdict) = s.rsplit_once("\nverdict: ").expect("a verdict");
        assert!(
            verdict.lines().skip(1).all(|l| l.starts_with("         ")),
            "{s}"
        );
        assert!(s.contains("max |delta alpha|"));
        for t in ["linear.csv", "exact.csv"] {
            let csv = std::fs::read_to_string(dir.path().join("cmp").join(t)).unwrap();
            assert_eq!(csv.lines().count(), 42, "{name} {t}");
        }
    }
}

#[test]
fn err_exact_model_of_a_constants_file_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let file = example("nutation_damper_constants.toml");
    let out = sam(
        &[
            "run",
            file.to_str().unwrap(),
            "--model",
            "exact",
            "-o",
            "x.csv",
        ],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("the exact model needs the functions form"));
    assert!(!dir.path().join("x.csv").exists());
    let out = sam(
        &["compare", file.to_str().unwrap(), "-o", "cmp"],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(1));
    assert!(!dir.path().join("cmp").exists());
}

#[test]
fn val_exact_table_appends_energy_work_and_h_in_n_which_balance() {
    let dir = tempfile::tempdir().unwrap();
    let file = example("hinged_panel.toml");
    let out = sam(
        &[
            "run",
            file.to_str().unwrap(),
            "--model",
            "exact",
            "-o",
            "exact.csv",
            "-q",
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let (header, rows) = read_table(&dir.path().join("exact.csv"));
    assert_eq!(
        header.join(","),
        "t,alpha_deg,H_mag,omega1,omega2,omega3,eps1,eps2,eps3,eps4,eps_sq,theta,theta_dot,\
         T_plus_V,W_dissipated,H_N1,H_N2,H_N3"
    );
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (e, w) = (col("T_plus_V"), col("W_dissipated"));
    let first = &rows[0];
    let last = rows.last().unwrap();
    assert_eq!(first[w], 0.0, "no work is dissipated at t = 0");
    // The damper takes energy out (most of T + V is the spin's): W grows, never falls.
    assert!(last[w] > 1e-3 * first[e], "{} -> {}", first[e], last[e]);
    assert!(rows
        .windows(2)
        .all(|p| p[1][w] >= p[0][w] - 1e-12 * first[e]));
    // T + V + W_dissipated is constant (the energy balance), as is H in N, and |H| = H_mag.
    let h0 = [first[col("H_N1")], first[col("H_N2")], first[col("H_N3")]];
    let h0_mag = h0.iter().map(|x| x * x).sum::<f64>().sqrt();
    for r in &rows {
        let balance = r[e] + r[w];
        assert!(
            (balance - (first[e] + first[w])).abs() < 1e-6 * first[e],
            "energy balance broken at t = {}: {balance}",
            r[0]
        );
        let h = [r[col("H_N1")], r[col("H_N2")], r[col("H_N3")]];
        let dh = (0..3).map(|i| (h[i] - h0[i]).powi(2)).sum::<f64>().sqrt();
        assert!(dh < 1e-6 * h0_mag, "H in N moved by {dh} at t = {}", r[0]);
        let h_mag = h.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!((h_mag - r[col("H_mag")]).abs() < 1e-9 * h0_mag);
    }
    // The linear model's table keeps the paper's columns only.
    let out = sam(
        &["run", file.to_str().unwrap(), "-o", "linear.csv", "-q"],
        dir.path(),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let (header, _) = read_table(&dir.path().join("linear.csv"));
    assert_eq!(header.last().unwrap(), "theta_dot");
}

#[test]
fn regress_readme_installs_sam_before_the_tour_calls_it() {
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md"))
            .unwrap();
    let lines: Vec<&str> = readme.lines().collect();
    // Lines inside ``` code blocks: the commands a reader copies.
    let mut in_code = false;
    let code: Vec<bool> = lines
        .iter()
        .map(|l| {
            if l.starts_with("```") {
                in_code = !in_code;
                false
            } else {
                in_code
            }
        })
        .collect();
    let first_call = (0..lines.len())
        .find(|&k| code[k] && lines[k].starts_with("sam "))
        .expect("the README shows sam commands");
    let install = lines
        .iter()
        .position(|l| l.starts_with("cargo install --path crates/sam-cli"))
        .expect("the README says how to install sam");
    assert!(
        install < first_call,
        "line {}: `{}` before sam is installed (line {})",
        first_call + 1,
        lines[first_call],
        install + 1
    );
    // The set-up itself runs sam through cargo, so it works before any install.
    let setup = lines
        .iter()
        .position(|l| l.starts_with("## Set-up"))
        .unwrap();
    assert!(setup < install);
    assert!((setup..install)
        .filter(|&k| code[k] && lines[k].contains("examples/nutation_damper.toml"))
        .all(|k| lines[k].starts_with("cargo run --release -- ")));
}

/// The nodal boom example runs in both models and in `sam compare` (briefly: its exact
/// model is costly), and `sam check` reports the booms' cantilever frequencies.
#[test]
fn val_nodal_boom_example_checks_runs_and_compares() {
    let dir = tempfile::tempdir().unwrap();
    let file = example("spinning_booms.toml");
    let f = file.to_str().unwrap();
    let out = sam(&["check", f], dir.path());
    assert!(out.status.success(), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    assert!(
        s.contains("appendage        boom_a: beam")
            && s.contains("first five cantilever frequencies")
            && s.contains("rad/s"),
        "{s}"
    );
    let s = sam_ok(
        &[
            "compare", f, "-o", "cmp", "--t-end", "1", "--dt", "0.1", "-q",
        ],
        dir.path(),
    );
    assert!(s.contains("\nverdict: "), "{s}");
    let modal = example("spinning_booms_modal.toml");
    let out = sam(&["check", modal.to_str().unwrap()], dir.path());
    let s = text(&out.stdout);
    assert!(
        s.contains("4 lowest cantilever modes of 80") && s.contains("first dropped mode"),
        "{s}"
    );
    // The hub is the one body; the booms' mass points are counted apart.
    assert!(
        s.contains("\nbodies           1 (and 162 mass points of 2 appendages, below)\n"),
        "{s}"
    );
    // The appendage sections (other sections have their own width tests).
    let wide = |l: &&str| {
        !l.starts_with("file ") && !l.starts_with("stability ") && l.chars().count() > 80
    };
    assert!(!s.lines().any(|l| wide(&l)), "{s}");
}

#[test]
fn regress_check_of_the_large_boom_is_quick_and_tells_what_each_model_can_do() {
    let dir = tempfile::tempdir().unwrap();
    let f = example("large_boom.toml");
    let out = sam_ok(&["check", f.to_str().unwrap()], dir.path());
    // The exact model refuses this mesh (`sam compare` says why): check must not say
    // "available"; the stability verdict of n = 1000 is left to `sam stability`.
    assert!(
        out.contains("exact model      not available: appendage `boom` (500 elements)"),
        "{out}"
    );
    assert!(
        out.contains("stability        not analysed here (n = 1000 > 200): `sam stability`"),
        "{out}"
    );
    assert!(
        out.contains("check            OK: ready to integrate"),
        "{out}"
    );
}

#[test]
fn val_a_system_at_rest_says_alpha_is_undefined_and_a_tiny_spin_keeps_its_angle() {
    // Reviewer's S9: with ω(0) = 0 (H = 0: α, the angle between b1 and H, has no direction)
    // the summary said "alpha 0 deg ... max alpha 0 deg" and "stability forces 0 times as
    // many"; with ω(0) = [1e-200, 1e-200, 0] rad/s the sum of squares underflowed, so |H| was
    // written as 0 and α as 0 instead of the angle of H.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let paper = std::fs::read_to_string(example("nutation_damper.toml")).unwrap();
    let at = |omega: &str| paper.replace("omega = [1.0, 0.1, 0.0]", omega);
    std::fs::write(d.join("rest.toml"), at("omega = [0.0, 0.0, 0.0]")).unwrap();
    std::fs::write(d.join("tiny.toml"), at("omega = [1e-200, 1e-200, 0.0]")).unwrap();
    std::fs::write(d.join("one.toml"), at("omega = [1.0, 1.0, 0.0]")).unwrap();

    let rest = sam_ok(&["run", "rest.toml", "--t-end", "5", "-o", "r.csv"], d);
    assert!(
        rest.contains("alpha            undefined: H_lin(0) = 0 (nothing turns;"),
        "{rest}"
    );
    assert!(!rest.contains("max alpha"), "{rest}");
    assert!(!rest.contains("0 times as many"), "{rest}");
    let words = rest.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(words.contains("the motion stays at rest"), "{rest}");
    fits_80_columns(&rest);

    // The tiny spin's α and |H| are the scaled ones of ω(0) = [1, 1, 0] rad/s.
    sam_ok(
        &["run", "tiny.toml", "--t-end", "1", "-o", "t.csv", "-q"],
        d,
    );
    sam_ok(&["run", "one.toml", "--t-end", "1", "-o", "o.csv", "-q"], d);
    let (_, tiny) = read_table(&d.join("t.csv"));
    let (_, one) = read_table(&d.join("o.csv"));
    assert!(tiny[0][1] > 1.0, "alpha at t = 0: {}", tiny[0][1]);
    assert!(
        (tiny[0][1] - one[0][1]).abs() < 1e-9,
        "{} {}",
        tiny[0][1],
        one[0][1]
    );
    assert!((tiny[0][2] / 1e-200 - one[0][2]).abs() < 1e-9 * one[0][2]);
}
