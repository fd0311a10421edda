//! What the command-line tests share: running the `valve` binary and a scratch folder per test
//! process. Each test binary uses only part of it.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs `valve` with `args` and returns what it did, whatever its exit status.
pub fn valve(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_valve"))
        .args(args)
        .output()
        .unwrap()
}

/// A folder of this test process under the temporary directory: `valve-{prefix}-{pid}-{name}`.
pub fn scratch(prefix: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("valve-{prefix}-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
