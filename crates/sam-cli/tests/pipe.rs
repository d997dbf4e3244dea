//! A reader that stops early (`sam check FILE | head -2`) ends sam quietly: no panic, no
//! backtrace, no exit code 101.

mod common;

use std::io::Read;
use std::os::unix::process::ExitStatusExt;
use std::process::{Command, Stdio};

fn closed_early(args: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_sam"))
        .args(args)
        .current_dir(dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("sam starts");
    // Read one byte, then close the pipe as `head -c 1` would.
    let mut stdout = child.stdout.take().expect("stdout");
    let mut first = [0u8; 1];
    stdout.read_exact(&mut first).expect("some output");
    drop(stdout);
    let out = child.wait_with_output().expect("sam ends");
    let stderr = common::text(&out.stderr);
    assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    assert_ne!(out.status.code(), Some(101), "{args:?}: {stderr}");
    // Killed by SIGPIPE like other Unix tools, or finished before it noticed.
    assert!(
        out.status.signal() == Some(libc::SIGPIPE) || out.status.success(),
        "{args:?}: {:?} {stderr}",
        out.status
    );
}

#[test]
fn regress_closed_pipe_does_not_panic() {
    let f = common::example("spinning_booms_modal.toml");
    let f = f.to_str().unwrap();
    closed_early(&["check", f]);
    closed_early(&["run", f, "--t-end", "20", "-o", "out.csv"]);
}
