//! Helpers for tests that run the `tractus` binary: scratch directories, files, the command.
//!
//! Include it with `#[path = "support/cli.rs"] mod cli;`.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A scratch directory, removed again when the test ends.
pub struct Scratch(pub PathBuf);

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

pub fn scratch_dir(test: &str) -> Scratch {
    let dir = std::env::temp_dir().join(format!("tractus-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    Scratch(dir)
}

pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

pub fn tractus(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tractus"))
        .args(args)
        .output()
        .unwrap()
}

/// A uniform tube of `n` sections of `len` cm and `area` cm² as area CSV text.
pub fn tube_csv(n: usize, len: f64, area: f64) -> String {
    let mut s = String::from("length_cm,area_cm2\n");
    for _ in 0..n {
        s.push_str(&format!("{len},{area}\n"));
    }
    s
}

/// Runs `tractus args` and checks it refuses them: exit code 2, nothing on stdout, no panic,
/// and every needle in the message.
pub fn assert_refused(args: &[&str], needles: &[&str]) {
    let out = tractus(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(out.stdout.is_empty(), "{args:?}: nothing on stdout");
    assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    for n in needles {
        assert!(stderr.contains(n), "{args:?}: {n:?} not in {stderr:?}");
    }
}

/// Malformed area CSVs: file name, text, and the `:line:` the message must name.
pub const BAD_AREA_CSVS: [(&str, &str, &str); 9] = [
    // (file name, contents, what stderr must name besides the file)
    ("header.csv", "area,length\n1,0.5\n", ":1:"),
    (
        "letters.csv",
        "length_cm,area_cm2\n0.5,3\n0.5,three\n",
        ":3:",
    ),
    ("columns.csv", "length_cm,area_cm2\n0.5,3,1\n", ":2:"),
    ("zero_length.csv", "length_cm,area_cm2\n0.5,3\n0,3\n", ":3:"),
    ("negative_length.csv", "length_cm,area_cm2\n-0.5,3\n", ":2:"),
    (
        "negative_area.csv",
        "length_cm,area_cm2\n0.5,3\n0.5,3\n0.5,-1\n",
        ":4:",
    ),
    ("nan.csv", "length_cm,area_cm2\n0.5,NaN\n", ":2:"),
    ("empty.csv", "", ":1:"),
    ("no_rows.csv", "length_cm,area_cm2\n", ":1:"),
];
