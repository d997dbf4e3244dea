//! Helpers shared by the CLI tests.
#![allow(dead_code, reason = "each test binary uses a different subset")]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the built `sam` with `args` in `dir`.
pub fn sam(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sam"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("sam runs")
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
