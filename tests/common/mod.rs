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

/// Runs the shipped case `cases/NAME.toml` in-process with `--set` overrides into a fresh
/// temporary folder (`tag`), quiet and without field output; returns the result and the folder
/// (the caller removes it).
pub fn run_quiet(name: &str, sets: &[&str], tag: &str) -> (monofrac::run::RunResult, PathBuf) {
    let out = tmp(tag);
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let opts = monofrac::run::RunOptions {
        quiet: true,
        no_fields: true,
        ..Default::default()
    };
    let path = root().join("cases").join(format!("{name}.toml"));
    let r = monofrac::run::run_case(&path, &sets, &out, &opts).unwrap_or_else(|e| panic!("{e}"));
    (r, out)
}
