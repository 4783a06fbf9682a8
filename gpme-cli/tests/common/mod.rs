//! What the CLI tests share: running the built `gpme`, and scratch paths that do not outlive
//! their test.

// Each test file compiles this module into its own crate and uses only part of it.
#![allow(dead_code)]

use std::ops::Deref;
use std::path::{Path, PathBuf};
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

/// A path in the temporary directory, named by the process and `name` (whose characters other
/// than letters, digits, `-`, `_` and `.` become `_`, so that it is one entry; the tests give
/// names that stay distinct), removed (file or folder) when dropped, so that a test run leaves
/// nothing behind, and at creation, should an earlier process of the same id have left it. A
/// test that fails keeps its files only while it unwinds.
pub struct Scratch(PathBuf);

impl Scratch {
    pub fn new(kind: &str, name: &str) -> Self {
        let name: String =
            name.chars().map(|c| if c.is_ascii_alphanumeric() || "-_.".contains(c) { c } else { '_' }).collect();
        let p = std::env::temp_dir().join(format!("gpme-{kind}-{}-{name}", std::process::id()));
        remove(&p);
        Scratch(p)
    }

    /// The path as a command-line argument.
    pub fn arg(&self) -> &str {
        self.0.to_str().expect("the temporary directory's path is UTF-8")
    }
}

fn remove(p: &Path) {
    let _ = std::fs::remove_dir_all(p).or_else(|_| std::fs::remove_file(p));
}

impl Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        remove(&self.0);
    }
}
