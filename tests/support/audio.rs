//! Helpers for tests of the real audio path: ALSA's default device pointed at a file by the
//! repository's `tests/alsa/file-sink.conf`, and tests that run their body in a child process
//! with that environment (a process's environment is its own; setting it in a running test
//! binary would race with the other tests' threads).
//!
//! Include it with `#[path = "support/audio.rs"] mod audio;`.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// The ALSA configuration that makes the default device a file sink.
pub fn sink_config() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/alsa/file-sink.conf")
}

/// The variable that names the sink's file (read by the configuration).
pub const SINK_FILE_VAR: &str = "TRACTUS_ALSA_FILE";
/// The variable that tells a test binary it is the child running `test`'s body.
const CHILD_VAR: &str = "TRACTUS_AUDIO_TEST_CHILD";

/// Whether this process is the child that runs the body of `test`.
pub fn is_child(test: &str) -> bool {
    std::env::var(CHILD_VAR).is_ok_and(|v| v == test)
}

/// Runs test `test` of this test binary again, alone, in a child process whose ALSA default
/// device writes to `sink`, and fails unless the child passes. Its output is shown.
pub fn run_in_child(test: &str, sink: &Path) {
    let out = Command::new(std::env::current_exe().unwrap())
        .args([test, "--exact", "--nocapture", "--test-threads=1"])
        .env("ALSA_CONFIG_PATH", sink_config())
        .env(SINK_FILE_VAR, sink)
        .env(CHILD_VAR, test)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("--- child `{test}` ---\n{stdout}{stderr}--- end of child ---");
    assert!(out.status.success(), "the child running `{test}` failed");
    // The child really ran the test (a filter that matched nothing would pass too).
    assert!(
        stdout.contains("1 passed"),
        "the child ran no test named `{test}`"
    );
}

#[path = "cli.rs"]
mod cli;
pub use cli::scratch_dir;

/// Little-endian f32 samples of a raw file.
pub fn read_f32(path: &Path) -> Vec<f32> {
    std::fs::read(path)
        .unwrap()
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect()
}

/// Little-endian i16 samples of a raw file.
pub fn read_i16(path: &Path) -> Vec<i16> {
    std::fs::read(path)
        .unwrap()
        .chunks_exact(2)
        .map(|b| i16::from_le_bytes([b[0], b[1]]))
        .collect()
}
