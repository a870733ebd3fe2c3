//! Helpers of the tests that drive the `monofrac` binary.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// The repository root (cases are given relative to it).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs the binary with `args` from the repository root.
pub fn monofrac(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_monofrac"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("run monofrac")
}

/// A fresh, empty temporary folder for this test process.
pub fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("monofrac-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The shipped case `cases/NAME.toml` with `--set` overrides.
pub fn case(name: &str, sets: &[&str]) -> monofrac::case::Case {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    monofrac::case::Case::load(&root().join("cases").join(format!("{name}.toml")), &sets).unwrap()
}
