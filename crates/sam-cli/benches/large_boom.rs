//! The whole run of the 1000-coordinate boom, `examples/large_boom.toml` (a hub with a 10 m,
//! 500-element lumped-mass beam, output every 0.1 s to 100 s), end to end as a user runs
//! it: `sam run FILE -q -o table.csv` as a child process, with the method "auto" chooses.
//! Prints the method line of the run summary, then one line of figures against the goal of
//! 60 s: wall time, the child's CPU time (the machine may be shared), steps (accepted,
//! rejected), right-hand-side evaluations, Jacobian
//! evaluations, LU factorizations (all from the run summary) and the child's peak resident
//! memory (getrusage of children, as `tests/memory.rs` measures it; this process starts no
//! other child).
//!
//! Usage (`scripts/bench_large_boom.sh` passes its arguments on):
//!
//! - no argument: `examples/large_boom.toml`;
//! - `--file PATH`: another system file;
//! - `--elements N`: the same boom with N elements (`sam::problems::boom`, fixed length and
//!   mass, lumped, damping ratio 0.01, rtol 1e-6, atol 1e-8), over `--t-end S` seconds
//!   (default 100);
//! - `--test` (what `cargo bench -- --test` passes, and CI runs): a smoke run of the
//!   50-element boom over 2 s, which is stiff too, so "auto" takes the same implicit path.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;

/// The goal for the 1000-coordinate run, s.
const GOAL_S: f64 = 60.0;

/// What to run.
struct Case {
    file: PathBuf,
    label: String,
}

/// The value after `flag`, if given.
fn value<'a>(args: &'a [String], flag: &str) -> Option<&'a str> {
    args.iter()
        .position(|a| a == flag)
        .and_then(|i| args.get(i + 1))
        .map(String::as_str)
}

/// Tolerances of the generated booms (the `[integration]` table is the text's last).
const GENERATED_TOLERANCES: &str = "rtol = 1e-6\natol = 1e-8\n";

/// A generated boom of `elements` lumped elements over `t_end_s`, at
/// [`GENERATED_TOLERANCES`], written into `dir`.
fn generated(dir: &Path, elements: usize, t_end_s: f64) -> Result<Case, String> {
    let text = sam::problems::boom(elements, "lumped", "damping_ratio = 0.01", t_end_s, 0.1)
        + GENERATED_TOLERANCES;
    let file = dir.join(format!("boom_{elements}.toml"));
    std::fs::write(&file, text).map_err(|e| format!("cannot write {}: {e}", file.display()))?;
    Ok(Case {
        file,
        label: format!(
            "generated boom, {elements} lumped elements, 0..{t_end_s} s, rtol 1e-6, atol 1e-8"
        ),
    })
}

/// The case the arguments ask for.
fn case(args: &[String], dir: &Path) -> Result<Case, String> {
    if args.iter().any(|a| a == "--test") {
        return generated(dir, 50, 2.0);
    }
    if let Some(n) = value(args, "--elements") {
        let elements = n
            .parse()
            .map_err(|_| format!("--elements: not a whole number: {n:?}"))?;
        let t_end_s = match value(args, "--t-end") {
            Some(t) => t
                .parse()
                .map_err(|_| format!("--t-end: not a number: {t:?}"))?,
            None => 100.0,
        };
        return generated(dir, elements, t_end_s);
    }
    let file = match value(args, "--file") {
        Some(f) => PathBuf::from(f),
        None => Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/large_boom.toml"),
    };
    if !file.exists() {
        return Err(format!(
            "{} does not exist; give --file PATH or --elements N",
            file.display()
        ));
    }
    let label = file.file_name().map_or_else(
        || file.display().to_string(),
        |n| n.to_string_lossy().into(),
    );
    Ok(Case { file, label })
}

/// The children's peak resident memory so far, kB, and their CPU time (user + system), s.
fn children_usage() -> Result<(i64, f64), String> {
    let mut usage = std::mem::MaybeUninit::<libc::rusage>::zeroed();
    // SAFETY: getrusage fills the struct it is given.
    let rc = unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, usage.as_mut_ptr()) };
    if rc != 0 {
        return Err("getrusage failed".into());
    }
    // SAFETY: initialized by the successful call above.
    let usage = unsafe { usage.assume_init() };
    let seconds = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    Ok((
        usage.ru_maxrss,
        seconds(usage.ru_utime) + seconds(usage.ru_stime),
    ))
}

/// The figures of the summary's "steps" line: accepted, rejected, evaluations, Jacobians,
/// LU factorizations.
fn counts(summary: &str) -> Option<[u64; 5]> {
    // The steps line and its continuation (the Jacobian and LU counts).
    let mut lines = summary.lines().skip_while(|l| !l.starts_with("steps "));
    let line = format!("{} {}", lines.next()?, lines.next().unwrap_or(""));
    let numbers: Vec<u64> = line
        .split(|c: char| !c.is_ascii_digit())
        .filter_map(|w| w.parse().ok())
        .collect();
    numbers.get(..5)?.try_into().ok()
}

fn run(args: &[String]) -> Result<(), String> {
    let dir = tempfile::tempdir().map_err(|e| format!("temp dir: {e}"))?;
    let case = case(args, dir.path())?;
    let file = case.file.to_str().ok_or("the file's path is not UTF-8")?;
    let started = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_sam"))
        .args(["run", file, "-q", "-o", "table.csv"])
        .current_dir(dir.path())
        .output()
        .map_err(|e| format!("cannot start sam: {e}"))?;
    let wall_s = started.elapsed().as_secs_f64();
    let summary = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() {
        return Err(format!(
            "sam run failed:\n{summary}{}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    let (peak_kb, cpu_s) = children_usage()?;
    let [accepted, rejected, rhs, jacobians, lus] =
        counts(&summary).ok_or_else(|| format!("no steps line in the summary:\n{summary}"))?;
    let method: Vec<&str> = summary
        .lines()
        .skip_while(|l| !l.starts_with("method "))
        .take_while(|l| !l.starts_with("steps "))
        .collect();
    println!("large boom: {}", case.label);
    println!("{}", method.join("\n"));
    println!(
        "wall {wall_s:.2} s (goal for the 1000-coordinate run: under {GOAL_S} s), CPU \
         {cpu_s:.2} s, steps \
         {accepted} accepted + {rejected} rejected, RHS {rhs}, Jacobians {jacobians}, LU \
         factorizations {lus}, peak memory {:.1} MB",
        peak_kb as f64 / 1024.0
    );
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("large_boom bench: {e}");
            ExitCode::FAILURE
        }
    }
}
