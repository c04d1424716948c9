//! Helpers shared by the top-level integration tests.

use std::process::Command;

/// Runs the `switchblade` binary with `args`: (exit code, stdout, stderr).
#[allow(dead_code)]
pub fn cli(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_switchblade")).args(args).output().expect("the switchblade binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}
