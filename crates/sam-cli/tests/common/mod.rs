//! Helpers shared by the CLI tests.
#![allow(dead_code, reason = "each test binary uses a different subset")]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Runs the built `sam` with `args` in `dir`.
pub fn sam(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sam"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("sam runs")
}

/// The built `sam` with `args` in `dir`, stdout and stderr piped, not yet started (a test
/// may set more, e.g. a signal disposition, before [`Command::spawn`]).
pub fn sam_command(args: &[&str], dir: &Path) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_sam"));
    command
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    command
}

/// Starts the built `sam` with `args` in `dir` as a child (stdout and stderr piped), for
/// a test that signals it midway.
pub fn spawn_sam(args: &[&str], dir: &Path) -> Child {
    sam_command(args, dir).spawn().expect("sam starts")
}

/// Sends `signal` to `child` (kill(2)).
pub fn send(child: &Child, signal: libc::c_int) {
    let pid = libc::pid_t::try_from(child.id()).expect("pid fits");
    // SAFETY: kill(2) with the pid of our own child and a valid signal number.
    let rc = unsafe { libc::kill(pid, signal) };
    assert_eq!(rc, 0, "kill failed");
}

/// Waits until `ready()` holds, checking every `poll`; fails naming `what` after `most`.
pub fn wait_until(what: &str, most: Duration, poll: Duration, ready: impl Fn() -> bool) {
    let start = Instant::now();
    while !ready() {
        assert!(start.elapsed() < most, "{what}");
        std::thread::sleep(poll);
    }
}

/// The names of the entries of `dir`, sorted (hidden ones too).
pub fn names_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().to_string())
        .collect();
    names.sort();
    names
}

/// The size of `path` in bytes (0 if absent).
pub fn file_len(path: &Path) -> u64 {
    std::fs::metadata(path).map_or(0, |m| m.len())
}

/// The path of the shipped example `name`.
pub fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
}

/// Process output as text.
pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).to_string()
}

/// Runs the built `sam` with `args` in `dir`, expecting success; returns stdout.
pub fn sam_ok(args: &[&str], dir: &Path) -> String {
    let out = sam(args, dir);
    assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
    text(&out.stdout)
}

/// Runs the built `sam` expecting exit code 1 with a message and no panic.
pub fn sam_fails(args: &[&str], dir: &Path) -> Output {
    let out = sam(args, dir);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    out
}

/// A CSV table of numbers: the header and the rows (a cell that is no number is NaN).
pub fn read_table(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let csv = std::fs::read_to_string(path).expect("the table exists");
    let mut lines = csv.lines();
    let header = lines
        .next()
        .unwrap_or_default()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|c| c.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (header, rows)
}

/// Copies the shipped example `name` into `dir` as `as_name`.
pub fn copy_example(name: &str, dir: &Path, as_name: &str) {
    std::fs::copy(example(name), dir.join(as_name)).expect("the example copies");
}

/// `s` without ANSI escape sequences (ESC [ … final byte, and ESC + one character).
pub fn strip_escapes(s: &str) -> String {
    let mut out = String::new();
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        if c != '\u{1b}' {
            out.push(c);
            continue;
        }
        if chars.next_if_eq(&'[').is_some() {
            // Parameters and intermediates, then one final byte in @..~.
            for k in chars.by_ref() {
                if ('@'..='~').contains(&k) {
                    break;
                }
            }
        } else {
            chars.next();
        }
    }
    out
}

/// Asserts that no line of `s` is wider than 80 columns.
pub fn fits_80_columns(s: &str) {
    for line in s.lines() {
        assert!(
            line.chars().count() <= 80,
            "wider than 80 columns ({}): {line}",
            line.chars().count()
        );
    }
}

/// No `-0`, no `e0` exponents, no padded mantissas like `1.500000e3`.
pub fn no_unreadable_numbers(s: &str) {
    for word in s.split(|c: char| c.is_whitespace() || "[],()".contains(c)) {
        assert!(
            word.parse::<f64>() != Ok(0.0) || !word.starts_with('-'),
            "negative zero `{word}` in {s}"
        );
        if let Some((mantissa, _)) = word.split_once('e') {
            if mantissa.parse::<f64>().is_ok() {
                assert!(!word.ends_with("e0"), "`{word}` in {s}");
                assert!(!mantissa.ends_with('0'), "padded `{word}` in {s}");
            }
        }
    }
}

/// Peak resident memory of the largest child this process has waited for, kB
/// (`getrusage(RUSAGE_CHILDREN)`). A memory test keeps one test per binary, so no other
/// child is counted.
pub fn children_peak_rss_kb() -> i64 {
    let mut usage = std::mem::MaybeUninit::<libc::rusage>::zeroed();
    // SAFETY: getrusage fills the struct it is given.
    let rc = unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, usage.as_mut_ptr()) };
    assert_eq!(rc, 0, "getrusage failed");
    // SAFETY: initialized by the successful call above.
    unsafe { usage.assume_init() }.ru_maxrss
}
