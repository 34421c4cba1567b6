//! Praat as an independent formant and F0 meter for tests.
//!
//! Runs the repository's `scripts/praat-formants.sh -c CEILING WAV`, which prints `F1=.. F2=..
//! F3=.. F0=..` in Hz (`nan` when undefined) for the middle half of the voiced part of a WAV file:
//! the medians of Praat's Burg formants and the mean of its autocorrelation pitch
//! (`scripts/praat/formants.praat` names the settings).
//!
//! When Praat is missing, [`measure_vowel`] returns `None` and the caller skips its
//! check, unless `TRACTUS_REQUIRE_PRAAT=1` is set (CI sets it): then it panics, so that a CI
//! machine without Praat fails instead of passing silently.
//!
//! Include it with `#[path = "support/praat.rs"] mod praat;`.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The measuring script, relative to the repository root.
pub const SCRIPT: &str = "scripts/praat-formants.sh";

fn required() -> bool {
    std::env::var("TRACTUS_REQUIRE_PRAAT").is_ok_and(|v| v == "1")
}

fn unavailable(why: &str) -> Option<(f64, f64, f64, f64)> {
    if required() {
        panic!("TRACTUS_REQUIRE_PRAAT=1 but Praat cannot be used: {why}");
    }
    eprintln!("skipping the Praat cross-check: {why}");
    None
}

fn script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(SCRIPT)
}

/// Formants F1–F3 and F0 (Hz) of the steady vowel in `wav`, measured by Praat with the formant
/// ceiling `ceiling_hz` (5000 for a male voice). `None` when Praat is not available (see the
/// module doc). Panics when the script runs but fails or prints something unexpected.
pub fn measure_vowel(wav: &Path, ceiling_hz: f64) -> Option<(f64, f64, f64, f64)> {
    let script = script();
    if !script.is_file() {
        return unavailable(&format!("{} not found", script.display()));
    }
    if Command::new("praat").arg("--version").output().is_err() {
        return unavailable("the `praat` program is not on PATH");
    }
    let out = Command::new(&script)
        .arg("-c")
        .arg(format!("{ceiling_hz}"))
        .arg(wav)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", script.display()));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{} {} failed: {}{}",
        script.display(),
        wav.display(),
        stdout,
        String::from_utf8_lossy(&out.stderr)
    );
    let value = |key: &str| -> f64 {
        stdout
            .split_whitespace()
            .find_map(|field| field.strip_prefix(key)?.strip_prefix('='))
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("no {key}=<number> in Praat's output {stdout:?}"))
    };
    Some((value("F1"), value("F2"), value("F3"), value("F0")))
}
