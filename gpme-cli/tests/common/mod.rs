//! What the CLI tests share: running the built `gpme`.

use std::process::Command;

/// Runs the `gpme` binary of this build: its exit code (-1 when killed), stdout and stderr.
pub fn gpme(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_gpme")).args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}
