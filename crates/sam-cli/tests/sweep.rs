//! `sam sweep` as a user meets it: the same table whatever the threads or shards, resume
//! after a real kill, clear errors for bad sweep files before any case runs, and plots.

mod common;
use common::{copy_example, read_table, sam, sam_ok, text};
use std::path::Path;
use std::process::{Command, Stdio};

/// A folder holding the paper's example as `system.toml` and `sweep` as `sweep.toml`.
fn setup(sweep: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    copy_example("nutation_damper.toml", dir.path(), "system.toml");
    std::fs::write(dir.path().join("sweep.toml"), sweep).unwrap();
    dir
}

const MONTE_CARLO: &str = r#"
system = "system.toml"
t_end = 100.0
dt = 1.0
alpha_threshold_deg = 20.0
cases = 13
seed = 7
[vary]
omega2 = { normal = [0.1, 0.02] }
mu = { uniform = [50.0, 200.0] }
"#;

const GRID: &str = r#"
system = "system.toml"
t_end = 100.0
[vary]
sigma = { from = 20.0, to = 80.0, n = 3 }
mu = [50.0, 100.0]
"#;

fn read(dir: &Path, name: &str) -> Vec<u8> {
    std::fs::read(dir.join(name)).unwrap()
}

#[test]
fn regress_thread_count_does_not_change_the_table() {
    let dir = setup(MONTE_CARLO);
    let d = dir.path();
    let one = sam_ok(
        &["sweep", "sweep.toml", "-o", "one.csv", "--threads", "1"],
        d,
    );
    assert!(one.contains("on 1 thread ("), "{one}");
    sam_ok(
        &["sweep", "sweep.toml", "-o", "two.csv", "--threads", "2"],
        d,
    );
    assert_eq!(read(d, "one.csv"), read(d, "two.csv"));
    // RAYON_NUM_THREADS is honoured when --threads is not given.
    let out = Command::new(env!("CARGO_BIN_EXE_sam"))
        .args(["sweep", "sweep.toml", "-o", "env.csv"])
        .env("RAYON_NUM_THREADS", "3")
        .current_dir(d)
        .output()
        .unwrap();
    assert!(
        text(&out.stdout).contains("on 3 threads"),
        "{}",
        text(&out.stdout)
    );
    assert_eq!(read(d, "one.csv"), read(d, "env.csv"));
    let csv = text(&read(d, "one.csv"));
    assert_eq!(csv.lines().count(), 1 + 13);
    assert!(csv.starts_with(
        "case,omega2,mu,status,alpha_final_deg,alpha_max_deg,t_cross_s,max_abs_x,h_drift,\
         eps_drift,error\n0,"
    ));
}

/// A sweep file's unknown field lists the sweep fields; it was told "this looks like a
/// sweep file: run it with `sam sweep FILE`", which is what the user did. A system file
/// given to `sam sweep` is named as one (reviewer's R8).
#[test]
fn err_sweep_files_unknown_fields_and_system_files_are_told_apart() {
    let dir = setup(&format!("colour = 1\n{MONTE_CARLO}"));
    let d = dir.path();
    let out = sam(&["sweep", "sweep.toml", "-o", "t.csv"], d);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(
        err.contains("field `colour`: is not a field sam knows here (the fields here are: system")
            && !err.contains("run it with `sam sweep FILE`"),
        "{err}"
    );
    let out = sam(&["sweep", "system.toml", "-o", "t.csv"], d);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(
        err.contains(
            "system.toml: field `bodies`: is a system file's field: system.toml is a \
                      system file, not a sweep file"
        ),
        "{err}"
    );
}

/// `--threads 100000` once started 100,000 threads (a load of 2,900 on 2 cores) before
/// the first case; RAYON_NUM_THREADS had the same effect. Both are refused up front now.
#[test]
fn err_absurd_thread_counts_are_refused_before_any_thread_starts() {
    let dir = setup(MONTE_CARLO);
    let d = dir.path();
    let out = sam(
        &["sweep", "sweep.toml", "-o", "t.csv", "--threads", "100000"],
        d,
    );
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(
        err.contains("--threads 100000: a sweep starts at most ")
            && err.contains("for each of this machine's"),
        "{err}"
    );
    let out = Command::new(env!("CARGO_BIN_EXE_sam"))
        .args(["sweep", "sweep.toml", "-o", "t.csv"])
        .env("RAYON_NUM_THREADS", "100000")
        .current_dir(d)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).contains("RAYON_NUM_THREADS 100000: a sweep starts at most"),
        "{}",
        text(&out.stderr)
    );
    assert!(!d.join("t.csv").exists() && !d.join("t.csv.partial").exists());
}

#[test]
fn regress_shards_merged_equal_one_run_byte_for_byte() {
    let dir = setup(MONTE_CARLO);
    let d = dir.path();
    sam_ok(&["sweep", "sweep.toml", "-o", "all.csv"], d);
    for k in 1..=3 {
        let shard = format!("{k}/3");
        let out = format!("part{k}.csv");
        sam_ok(&["sweep", "sweep.toml", "--shard", &shard, "-o", &out], d);
    }
    // Parts in any order.
    let merged = sam_ok(
        &[
            "sweep",
            "--merge",
            "-o",
            "merged.csv",
            "part3.csv",
            "part1.csv",
            "part2.csv",
        ],
        d,
    );
    assert!(
        merged.contains("merged           13 cases from 3 parts"),
        "{merged}"
    );
    assert_eq!(read(d, "all.csv"), read(d, "merged.csv"));
    assert_eq!(read(d, "all.csv.sweep"), read(d, "merged.csv.sweep"));
    // A missing shard is refused.
    let out = sam(
        &[
            "sweep",
            "--merge",
            "-o",
            "bad.csv",
            "part1.csv",
            "part3.csv",
        ],
        d,
    );
    assert!(!out.status.success());
    assert!(
        text(&out.stderr).contains("shard 2/3 is missing"),
        "{}",
        text(&out.stderr)
    );
    assert!(!d.join("bad.csv").exists());
    // A part with garbage after its rows (a torn tail; 2 GB of NULs was read whole and
    // merged without a word): refused, by its length when it is too long to be one.
    let part2 = read(d, "part2.csv");
    let merge_damaged = |tail: &[u8]| {
        let mut damaged = part2.clone();
        damaged.extend_from_slice(tail);
        std::fs::write(d.join("part2.csv"), damaged).unwrap();
        let out = sam(
            &[
                "sweep",
                "--merge",
                "-o",
                "bad.csv",
                "part1.csv",
                "part2.csv",
                "part3.csv",
            ],
            d,
        );
        assert!(!out.status.success());
        assert!(!d.join("bad.csv").exists());
        text(&out.stderr)
    };
    let err = merge_damaged(b"4,ok,1.2");
    assert!(
        err.contains("part2.csv: has 8 bytes after its last whole row: it is damaged"),
        "{err}"
    );
    let err = merge_damaged(&vec![0u8; 2_000_000]);
    assert!(err.contains("cases can be ("), "{err}");
}

#[test]
fn regress_resume_after_sigkill_equals_an_uninterrupted_run() {
    // Long enough cases that the kill lands midway.
    let sweep = r#"
system = "system.toml"
t_end = 2000.0
[vary]
mu = { from = 20.0, to = 400.0, n = 40, log = true }
"#;
    let dir = setup(sweep);
    let d = dir.path();
    sam_ok(&["sweep", "sweep.toml", "-o", "whole.csv"], d);
    let mut child = Command::new(env!("CARGO_BIN_EXE_sam"))
        .args(["sweep", "sweep.toml", "-o", "out.csv", "--threads", "1"])
        .current_dir(d)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let partial = d.join("out.csv.partial");
    let started = std::time::Instant::now();
    loop {
        let rows = std::fs::read(&partial).map_or(0, |b| b.iter().filter(|&&c| c == b'\n').count());
        if rows > 5 {
            break;
        }
        assert!(started.elapsed().as_secs() < 300, "no rows appeared");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    assert!(
        !d.join("out.csv").exists(),
        "the sweep finished before the kill"
    );
    let bytes = std::fs::read(&partial).unwrap();
    assert_eq!(bytes.last(), Some(&b'\n'), "a half row was left");
    let done = bytes.iter().filter(|&&c| c == b'\n').count() - 1;
    assert!(done < 40, "{done}");
    let again = sam_ok(&["sweep", "sweep.toml", "-o", "out.csv"], d);
    assert!(
        again.contains(&format!("resumed          {done} cases")),
        "{again}"
    );
    assert!(
        again.contains(&format!("ran              {} cases", 40 - done)),
        "{again}"
    );
    assert_eq!(read(d, "whole.csv"), read(d, "out.csv"));
    assert!(!partial.exists());
    // Once complete, a rerun runs nothing and leaves the table as it is.
    let third = sam_ok(&["sweep", "sweep.toml", "-o", "out.csv"], d);
    assert!(third.contains("ran              0 cases"), "{third}");
    assert_eq!(read(d, "whole.csv"), read(d, "out.csv"));
    // A changed sweep file is refused instead of mixing cases.
    std::fs::write(d.join("sweep.toml"), sweep.replace("n = 40", "n = 41")).unwrap();
    let out = sam(&["sweep", "sweep.toml", "-o", "out.csv"], d);
    assert!(!out.status.success());
    let err = text(&out.stderr);
    assert!(
        err.contains("out.csv: was started by a different sweep"),
        "{err}"
    );
    assert_eq!(read(d, "whole.csv"), read(d, "out.csv"));
}

#[test]
fn err_bad_sweep_files_are_refused_before_any_case_runs() {
    let base = "system = \"system.toml\"\nt_end = 10.0\n";
    let cases: &[(&str, &str)] = &[
        (
            "[vary]\nnu = [1.0, 2.0]",
            "sweep.toml: field `vary.nu`: system.toml: `nu` is neither a parameter nor an \
             initial condition of this system; parameters: L1, L2, L3, a, m_P, m_W, mu, sigma; \
             initial conditions: omega1, omega2, omega3, x, x_dot",
        ),
        (
            "[vary]\nmu = { from = 5.0, to = 5.0, n = 3 }",
            "sweep.toml: field `vary.mu`: empty range: from (5) must be less than to (5)",
        ),
        ("[vary]\nmu = []", "sweep.toml: field `vary.mu`: empty list: give at least one value"),
        (
            "[vary]\nmu = { from = 1.0, to = 5.0, n = 0 }",
            "sweep.toml: field `vary.mu`: n = 0: a range needs n >= 2 points",
        ),
        (
            "cases = 10\nseed = 1\n[vary]\nmu = { normal = [100.0, -1.0] }",
            "sweep.toml: field `vary.mu`: normal = [100, -1]: the standard deviation SD must \
             not be negative",
        ),
        (
            "cases = 10\n[vary]\nmu = { normal = [100.0, 1.0] }",
            "sweep.toml: field `seed`: draws need a `seed`",
        ),
        (
            "seed = 1\n[vary]\nmu = { normal = [100.0, 1.0] }",
            "sweep.toml: field `cases`: draws need `cases = N`",
        ),
        (
            "cases = 10\nseed = 1\n[vary]\nmu = { from = 1.0, to = 5.0, n = 3, normal = [1.0, 0.1] }",
            "sweep.toml: field `vary.mu`: gives both a grid (from, to, n) and a draw (normal); \
             choose one",
        ),
        (
            "cases = 10\nseed = 1\n[vary]\nmu = { normal = [1.0, 0.1], uniform = [1.0, 2.0] }",
            "sweep.toml: field `vary.mu`: gives both normal and uniform; choose one",
        ),
        (
            "[vary]\nmu = [1.0]\nmu = [2.0]",
            "duplicate key",
        ),
        (
            "model = \"exact\"\n[vary]\nmu = [1.0]",
            "",
        ),
    ];
    for (body, expected) in cases {
        let dir = setup(&format!("{base}{body}\n"));
        let d = dir.path();
        let out = sam(&["sweep", "sweep.toml", "-o", "out.csv"], d);
        if expected.is_empty() {
            // The control: a good file runs (so the others fail for their stated reason).
            assert!(out.status.success(), "{}", text(&out.stderr));
            continue;
        }
        assert!(!out.status.success(), "accepted: {body}");
        let err = text(&out.stderr);
        assert!(err.contains(expected), "{body}\n---\n{err}");
        // Said once (an error chain once printed the reason a second time).
        assert_eq!(err.matches(expected).count(), 1, "{body}\n---\n{err}");
        assert!(!err.contains("panicked"), "{err}");
        for f in ["out.csv", "out.csv.partial", "out.csv.sweep"] {
            assert!(!d.join(f).exists(), "{f} written for: {body}");
        }
    }
}

#[test]
fn val_a_failing_case_gets_its_error_and_the_others_run() {
    let dir =
        setup("system = \"system.toml\"\nt_end = 10.0\n[vary]\nm_P = [52.748, -1.0, 100.0]\n");
    let d = dir.path();
    let out = sam(&["sweep", "sweep.toml", "-o", "out.csv"], d);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("warning: 1 case failed"));
    let csv = text(&read(d, "out.csv"));
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 4);
    assert!(lines[1].starts_with("0,52.748,ok,"), "{}", lines[1]);
    assert!(lines[2].starts_with("1,-1.0,failed,,,,,,"), "{}", lines[2]);
    assert!(
        lines[2].contains("system.toml: field `bodies[2] (P)"),
        "{}",
        lines[2]
    );
    assert!(
        lines[2].contains("must be positive, found -1"),
        "{}",
        lines[2]
    );
    assert!(lines[3].starts_with("2,100.0,ok,"), "{}", lines[3]);
}

#[test]
fn val_a_case_equals_sam_run_of_the_edited_file() {
    // The independent reference: `sam run` on the system file with the values typed in.
    let dir = setup(GRID);
    let d = dir.path();
    sam_ok(
        &["sweep", "sweep.toml", "-o", "grid.csv", "--tables", "cases"],
        d,
    );
    let csv = text(&read(d, "grid.csv"));
    // Case 3: sigma = 50 (second of 20, 50, 80), mu = 100 (second of 50, 100).
    let row: Vec<&str> = csv.lines().nth(4).unwrap().split(',').collect();
    assert_eq!(&row[..4], &["3", "50.0", "100.0", "ok"]);
    let system = std::fs::read_to_string(d.join("system.toml")).unwrap();
    let edited = system
        .replace("sigma = 52.748", "sigma = 50.0")
        .replace("mu = 105.496", "mu = 100.0");
    std::fs::write(d.join("edited.toml"), edited).unwrap();
    sam_ok(
        &[
            "run",
            "edited.toml",
            "--t-end",
            "100",
            "-o",
            "edited.csv",
            "-q",
        ],
        d,
    );
    let run_csv = text(&read(d, "edited.csv"));
    let last: Vec<&str> = run_csv.lines().last().unwrap().split(',').collect();
    let alpha_run: f64 = last[1].parse().unwrap();
    let alpha_sweep: f64 = row[4].parse().unwrap();
    assert_eq!(alpha_run, alpha_sweep);
    // --tables kept the same motion.
    assert_eq!(read(d, "cases/case_3.csv"), read(d, "edited.csv"));
}

#[test]
fn val_draws_follow_their_distributions() {
    let sweep = r#"
system = "system.toml"
t_end = 1.0
cases = 400
seed = 11
[vary]
omega2 = { normal = [0.1, 0.01] }
omega3 = { uniform = [-0.02, 0.02] }
"#;
    let dir = setup(sweep);
    let d = dir.path();
    sam_ok(&["sweep", "sweep.toml", "-o", "mc.csv"], d);
    let csv = text(&read(d, "mc.csv"));
    let cols: Vec<(f64, f64)> = csv
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[1].parse().unwrap(), f[2].parse().unwrap())
        })
        .collect();
    let n = cols.len() as f64;
    let mean = cols.iter().map(|c| c.0).sum::<f64>() / n;
    let sd = (cols.iter().map(|c| (c.0 - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    // 400 draws: the mean within 4 standard errors, the SD within 15 %.
    assert!((mean - 0.1).abs() < 4.0 * 0.01 / n.sqrt(), "{mean}");
    assert!((sd / 0.01 - 1.0).abs() < 0.15, "{sd}");
    assert!(cols.iter().all(|c| (-0.02..0.02).contains(&c.1)));
    let below = cols.iter().filter(|c| c.1 < 0.0).count() as f64;
    assert!((below / n - 0.5).abs() < 0.1, "{below}");
}

#[test]
fn plots_of_grids_and_monte_carlo_are_written() {
    let dir = setup(GRID);
    let d = dir.path();
    sam_ok(
        &[
            "sweep",
            "sweep.toml",
            "-o",
            "grid.csv",
            "--plot",
            "heat.png",
            "--metric",
            "max_abs_x",
        ],
        d,
    );
    std::fs::write(
        d.join("line.toml"),
        "system = \"system.toml\"\nt_end = 50.0\n[vary]\nmu = { from = 10.0, to = 1000.0, n = 5, log = true }\n",
    )
    .unwrap();
    sam_ok(
        &["sweep", "line.toml", "-o", "line.csv", "--plot", "line.svg"],
        d,
    );
    std::fs::write(d.join("mc.toml"), MONTE_CARLO).unwrap();
    let summary = sam_ok(&["sweep", "mc.toml", "-o", "mc.csv", "--plot", "mc.png"], d);
    assert!(
        summary.contains("alpha_final_deg  min") && summary.contains("P99"),
        "{summary}"
    );
    for png in ["heat.png", "mc.png"] {
        let b = read(d, png);
        assert!(b.len() > 10_000 && b.starts_with(b"\x89PNG"), "{png}");
    }
    let svg = text(&read(d, "line.svg"));
    assert!(svg.contains("log10(mu)") && svg.contains("alpha_final_deg"));
    let out = sam(
        &["sweep", "sweep.toml", "-o", "x.csv", "--metric", "nope"],
        d,
    );
    assert!(text(&out.stderr).contains("--metric nope: not a numeric column"));
    assert!(!d.join("x.csv").exists());
}

#[test]
fn regress_the_documented_slurm_array_script_runs_and_merges() {
    // docs/slurm_sweep.sh as Slurm would run it: two array tasks, then the merge.
    let dir = setup(MONTE_CARLO);
    let d = dir.path();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/slurm_sweep.sh");
    let bin = Path::new(env!("CARGO_BIN_EXE_sam"))
        .parent()
        .unwrap()
        .to_path_buf();
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    for k in ["1", "2"] {
        let out = Command::new("bash")
            .arg(&script)
            .env("PATH", &path)
            .env("SWEEP", "sweep.toml")
            .env("SLURM_ARRAY_TASK_COUNT", "2")
            .env("SLURM_ARRAY_TASK_ID", k)
            .env("SLURM_CPUS_PER_TASK", "1")
            .current_dir(d)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", text(&out.stderr));
    }
    sam_ok(
        &[
            "sweep",
            "--merge",
            "-o",
            "merged.csv",
            "parts/part-1-of-2.csv",
            "parts/part-2-of-2.csv",
        ],
        d,
    );
    sam_ok(&["sweep", "sweep.toml", "-o", "single.csv"], d);
    assert_eq!(read(d, "single.csv"), read(d, "merged.csv"));
}

#[test]
fn val_model_both_matches_sam_compare_tables() {
    // The independent reference: `sam compare` on the unchanged file, and the differences
    // computed here from its two tables.
    let sweep =
        "system = \"system.toml\"\nmodel = \"both\"\nt_end = 60.0\n[vary]\nmu = [105.496]\n";
    let dir = setup(sweep);
    let d = dir.path();
    sam_ok(&["sweep", "sweep.toml", "-o", "both.csv"], d);
    sam_ok(
        &["compare", "system.toml", "--t-end", "60", "-o", "cmp", "-q"],
        d,
    );
    let table = |name: &str| read_table(&d.join(name));
    let (h, rows) = table("both.csv");
    let col = |name: &str| rows[0][h.iter().position(|c| c == name).unwrap()];
    let (lh, linear) = table("cmp/linear.csv");
    let (eh, exact) = table("cmp/exact.csv");
    let alpha_l = lh.iter().position(|c| c == "alpha_deg").unwrap();
    let alpha_e = eh.iter().position(|c| c == "alpha_deg").unwrap();
    let w = eh.iter().position(|c| c == "W_dissipated").unwrap();
    let max_dalpha = linear
        .iter()
        .zip(&exact)
        .map(|(a, b)| (a[alpha_l] - b[alpha_e]).abs())
        .fold(0.0, f64::max);
    assert!(
        (col("max_dalpha_deg") - max_dalpha).abs() < 1e-12,
        "{}",
        col("max_dalpha_deg")
    );
    // The figures are the exact model's: final alpha, and the work done by the dashpot.
    let last = exact.last().unwrap();
    assert_eq!(col("alpha_final_deg"), last[alpha_e]);
    let dissipated = col("dissipated_j");
    assert!(dissipated > 0.0);
    assert!(
        (dissipated - last[w].abs()).abs() <= 1e-9 * dissipated,
        "{dissipated} vs {}",
        last[w]
    );
}

/// A grid with one value on an axis is a line plot over the other (each case a point),
/// a 1 x 1 grid one point per metric, and a sweep whose cases all failed is refused
/// instead of drawn as empty axes (reviewer's R31: the 3 x 1 heat map had no cells and
/// lost a case; 1 x 1 was a blank frame; all-failed gave empty panels and exit 0).
#[test]
fn err_degenerate_grids_are_drawn_and_all_failed_is_refused() {
    let dir = setup("");
    let d = dir.path();
    let write = |name: &str, vary: &str| {
        let body = format!("system = \"system.toml\"\nt_end = 5.0\n[vary]\n{vary}\n");
        std::fs::write(d.join(name), body).unwrap();
    };
    write("g31.toml", "mu = [5.0, 50.0, 500.0]\nsigma = [1.0]");
    write("one.toml", "mu = [5.0]\nsigma = [1.0]");
    write("fail.toml", "m_P = [-1.0, -2.0]");
    // Five metric panels, one circle per case in each.
    for (file, cases) in [("g31", 3), ("one", 1)] {
        let fig = format!("{file}.svg");
        let args = [
            "sweep",
            &format!("{file}.toml"),
            "-o",
            &format!("{file}.csv"),
        ];
        sam_ok(&[&args[..], &["--plot", &fig]].concat(), d);
        let svg = text(&read(d, &fig));
        assert_eq!(svg.matches("<circle").count(), 5 * cases, "{file}");
        let n = if cases == 1 { "1 case" } else { "3 cases" };
        assert!(
            svg.contains(&format!("{file}.toml: {n} (sigma = 1)")),
            "{file}"
        );
    }
    let out = sam(
        &["sweep", "fail.toml", "-o", "fail.csv", "--plot", "fail.svg"],
        d,
    );
    assert!(!out.status.success());
    let err = text(&out.stderr);
    assert!(
        err.contains("--plot fail.svg: not drawn: no case finished: all 2 failed"),
        "{err}"
    );
    assert!(!d.join("fail.svg").exists() && d.join("fail.csv").exists());
}

/// Rerunning a table with another `--rtol` is refused as changed options, not changed files,
/// and names only the files that exist for deletion (reviewer's R17: "… or its system file
/// changed since … delete OUT.csv" for an OUT.csv that did not exist).
#[test]
fn err_resume_under_other_options_names_the_options_and_existing_files() {
    let dir = setup(GRID);
    let d = dir.path();
    sam_ok(&["sweep", "sweep.toml", "-o", "g.csv"], d);
    let out = sam(&["sweep", "sweep.toml", "-o", "g.csv", "--rtol", "1e-8"], d);
    assert!(!out.status.success());
    let err = text(&out.stderr);
    assert!(
        err.contains("was started with other integrator options")
            && err.contains("rtol = 1e-8")
            && err.contains("the files are unchanged"),
        "{err}"
    );
    assert!(
        err.contains("delete g.csv and g.csv.sweep") && !err.contains("g.csv.partial"),
        "{err}"
    );
    assert!(!err.contains("system file changed"), "{err}");
}

/// `--tables DIR` writes `DIR/case_I.csv` (through `case_I.csv.partial`) for every case:
/// when the system file lay in DIR under such a name, it was overwritten with case 0's
/// motion (or, named `case_0.csv.partial`, streamed over and renamed away). Every case's
/// names are now checked against the inputs before any case runs.
#[test]
fn err_case_tables_never_replace_an_input() {
    for name in ["case_0.csv", "case_1.csv.partial"] {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        std::fs::create_dir(d.join("t")).unwrap();
        copy_example("nutation_damper.toml", &d.join("t"), name);
        let sweep = format!("system = \"t/{name}\"\nt_end = 10.0\n[vary]\nmu = [1.0, 2.0]\n");
        std::fs::write(d.join("sweep.toml"), sweep).unwrap();
        let before = std::fs::read(d.join("t").join(name)).unwrap();
        let out = sam(&["sweep", "sweep.toml", "-o", "s.csv", "--tables", "t"], d);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{name}: {err}");
        assert!(err.contains("--tables"), "{name}: {err}");
        assert!(err.contains(&format!("t/{name}")), "{name}: {err}");
        assert!(err.contains("is the input file"), "{name}: {err}");
        assert_eq!(
            std::fs::read(d.join("t").join(name)).unwrap(),
            before,
            "{name}"
        );
        assert!(!d.join("s.csv").exists() && !d.join("s.csv.partial").exists());
    }
}

/// `stability = true` on a case at rest (ω(0) = 0): the case ran and kept its figures, but
/// failed as a whole on "the spin rate must be a positive number". Now its verdict is
/// `at_rest`, its other figures are kept, and a spinning case beside it is analysed.
#[test]
fn val_a_case_at_rest_keeps_its_figures_with_stability() {
    let sweep = r#"
system = "system.toml"
t_end = 10.0
stability = true
[vary]
omega1 = [0.0, 1.0]
omega2 = [0.0]
"#;
    let dir = setup(sweep);
    let d = dir.path();
    sam_ok(&["sweep", "sweep.toml", "-o", "s.csv"], d);
    let csv = String::from_utf8(read(d, "s.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    let header: Vec<&str> = lines[0].split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let cells = |row: usize| -> Vec<&str> { lines[row].split(',').collect() };
    let (status, stability, alpha) = (col("status"), col("stability"), col("alpha_final_deg"));
    assert_eq!(cells(1)[status], "ok", "{csv}");
    assert_eq!(cells(1)[stability], "at_rest", "{csv}");
    assert!(!cells(1)[alpha].is_empty(), "{csv}");
    assert_eq!(cells(2)[status], "ok", "{csv}");
    assert_eq!(cells(2)[stability], "unstable", "{csv}");
}

/// A table whose sidecar cannot be matched is refused in words that fit what the sidecar
/// records: a sidecar of an older sam (no `files` or `options`) was told "FILE or its
/// system file changed since" whatever changed; one of this sam whose files changed (the
/// options the same) names the files, not the options.
#[test]
fn err_a_resume_refusal_says_what_the_sidecar_can_tell() {
    let dir = setup(GRID);
    let d = dir.path();
    sam_ok(&["sweep", "sweep.toml", "-o", "g.csv"], d);
    // The files changed, the options not.
    std::fs::write(d.join("sweep.toml"), GRID.replace("n = 3", "n = 4")).unwrap();
    let out = sam(&["sweep", "sweep.toml", "-o", "g.csv"], d);
    assert!(!out.status.success());
    let err = text(&out.stderr);
    assert!(
        err.contains("g.csv: was started by a different sweep: sweep.toml or its system file changed since it was started (hash of the files sha256:")
            && !err.contains("options"),
        "{err}"
    );
    // A sidecar as sams before the files' own hash wrote it: the options under the same
    // hash, so which changed cannot be told, and the message says so.
    let side = d.join("g.csv.sweep");
    let old: String = std::fs::read_to_string(&side)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with("files") && !l.starts_with("options"))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(&side, old).unwrap();
    let out = sam(&["sweep", "sweep.toml", "-o", "g.csv", "--rtol", "1e-8"], d);
    assert!(!out.status.success());
    let err = text(&out.stderr);
    assert!(
        err.contains(
            "g.csv: cannot be matched with this sweep: g.csv.sweep records one hash of the \
             files and the integrator options together"
        ) && err.contains("either sweep.toml or its system file changed since it was started, or it ran under other --rtol, --atol or --method")
            && err.contains("delete g.csv and g.csv.sweep;")
            && !err.contains("g.csv.partial"),
        "{err}"
    );
}

/// A foreign or damaged `OUT.csv.sweep` (another program's JSON or TOML, a record cut
/// short, random bytes) was refused with the TOML reader's message ("missing field
/// `hash`", "invalid type"), naming Rust's types. It is told as "not a sam sweep record
/// (why)", with what to do, and nothing is written.
#[test]
fn err_a_foreign_or_damaged_sweep_record_is_named_not_parsed() {
    let dir = setup(GRID);
    let d = dir.path();
    sam_ok(&["sweep", "sweep.toml", "-o", "g.csv", "-q"], d);
    let record = std::fs::read(d.join("g.csv.sweep")).unwrap();
    let cut = record.len() - 9;
    let lost: Vec<u8> = text(&record)
        .lines()
        .take(3)
        .map(|l| format!("{l}\n"))
        .collect::<String>()
        .into_bytes();
    let system = read(d, "system.toml");
    let cases: [(&str, &[u8], &str); 6] = [
        (
            "json",
            br#"{"sweep": "s.toml", "hash": 1}"#,
            "line 1 is not TOML",
        ),
        ("toml", &system, "it has a field `"),
        ("cut", &record[..cut], "is cut short"),
        ("lines lost", &lost, "it has no `shard`"),
        (
            "bytes",
            &[0xff, 0xfe, 0x00, 0x9c, 0x12, 0x80],
            "it is not text",
        ),
        ("empty", b"", "it is empty"),
    ];
    for (what, bytes, why) in cases {
        std::fs::write(d.join("g.csv.sweep"), bytes).unwrap();
        let out = common::sam_fails(&["sweep", "sweep.toml", "-o", "g.csv"], d);
        let err = text(&out.stderr);
        assert!(
            err.contains("g.csv.sweep: not a sam sweep record (")
                && err.contains(why)
                && err.contains("); remove it or choose another -o"),
            "{what}: {err}"
        );
        for rust in [
            "missing field",
            "invalid type",
            "expected",
            "Sidecar",
            "usize",
            "TOML parse",
        ] {
            assert!(!err.contains(rust), "{what}: {err}");
        }
        assert_eq!(read(d, "g.csv.sweep"), bytes, "{what}");
        assert!(!d.join("g.csv.partial").exists(), "{what}");
    }
}

/// A sweep resumed with another `--tables` than it was started with (none at first, or
/// another folder) wrote tables for the cases still to run only: the folder lacked the
/// tables of the cases finished before, without a word (reviewer's S18). The record keeps
/// the folder, and such a resume is refused naming both; the same folder by another path
/// resumes.
#[test]
fn err_a_resume_under_other_tables_is_refused_naming_both() {
    let dir = setup(GRID);
    let d = dir.path();
    // An interrupted sweep: the first 3 of its 6 cases in g.csv.partial.
    let interrupt = |tables: &[&str]| {
        let mut args = vec!["sweep", "sweep.toml", "-o", "g.csv", "-q"];
        args.extend(tables);
        sam_ok(&args, d);
        let table = text(&read(d, "g.csv"));
        let kept: String = table.lines().take(4).map(|l| format!("{l}\n")).collect();
        std::fs::write(d.join("g.csv.partial"), kept).unwrap();
        std::fs::remove_file(d.join("g.csv")).unwrap();
    };
    interrupt(&[]);
    let partial = read(d, "g.csv.partial");
    let out = common::sam_fails(&["sweep", "sweep.toml", "-o", "g.csv", "--tables", "t"], d);
    let err = text(&out.stderr);
    assert!(
        err.contains(
            "g.csv: its 3 finished cases were run without --tables, and this run is with \
             --tables t: t would lack the tables of the 3 cases finished before. To resume, \
             rerun without --tables; to start over with --tables t, delete g.csv.partial and \
             g.csv.sweep"
        ),
        "{err}"
    );
    assert_eq!(read(d, "g.csv.partial"), partial);
    assert!(!d.join("g.csv").exists() && !d.join("t").join("case_0.csv").exists());
    // Resumed as started: done.
    sam_ok(&["sweep", "sweep.toml", "-o", "g.csv", "-q"], d);
    for f in ["g.csv", "g.csv.sweep"] {
        std::fs::remove_file(d.join(f)).unwrap();
    }
    // Started with --tables t, resumed with --tables u or none: refused.
    interrupt(&["--tables", "t"]);
    let out = common::sam_fails(&["sweep", "sweep.toml", "-o", "g.csv", "--tables", "u"], d);
    let err = text(&out.stderr);
    assert!(
        err.contains("were run with --tables t, and this run is with --tables u: u would lack")
            && err.contains("To resume, rerun with --tables t; to start over with --tables u"),
        "{err}"
    );
    let out = common::sam_fails(&["sweep", "sweep.toml", "-o", "g.csv"], d);
    let err = text(&out.stderr);
    assert!(
        err.contains(
            "were run with --tables t, and this run is without --tables: t would lack the \
             tables of the cases still to run"
        ),
        "{err}"
    );
    // The same folder by another path resumes, and writes the missing tables.
    for i in 3..6 {
        std::fs::remove_file(d.join("t").join(format!("case_{i}.csv"))).unwrap();
    }
    let ok = sam_ok(
        &["sweep", "sweep.toml", "-o", "g.csv", "--tables", "./t"],
        d,
    );
    assert!(ok.contains("resumed          3 cases"), "{ok}");
    for i in 0..6 {
        assert!(d.join("t").join(format!("case_{i}.csv")).exists(), "{i}");
    }
}
