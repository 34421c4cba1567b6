//! Messages a user gets for odd but possible input: a silent render says why, bounds are
//! printed as numbers a person would write, `play` without arguments names both ways to call it,
//! and control characters from the input never reach the terminal raw.

#[path = "support/cli.rs"]
mod cli;

use cli::{scratch_dir, tractus, tube_csv, write};

/// Row 13: a tier named with an escape sequence (it would retitle the terminal) is echoed
/// escaped in the error.
#[test]
fn control_characters_in_names_are_escaped_in_errors() {
    let dir = scratch_dir("escape");
    let score = write(&dir, "esc.json", r#"{"tiers": {"\u001b]0;x\u0007": []}}"#);
    let out = tractus(&["score", "--file", score.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !stderr.contains('\u{1b}') && !stderr.contains('\u{7}'),
        "{stderr:?}"
    );
    assert!(stderr.contains("\\u{1b}]0;x\\u{7}"), "{stderr}");
    let out = tractus(&[
        "say",
        "a\u{1b}[2Jb",
        "-o",
        dir.join("x.wav").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains('\u{1b}'), "{stderr:?}");
}

/// A render that comes out silent says why on stderr.
#[test]
fn a_silent_render_says_why() {
    let dir = scratch_dir("silent");
    let tube = write(&dir, "tube.csv", &tube_csv(20, 0.875, 3.0));
    let closed = write(&dir, "closed.csv", &tube_csv(20, 0.875, 0.0));
    let wav = dir.join("v.wav");
    let w = wav.to_str().unwrap();
    for (args, needle) in [
        (
            vec![
                "vowel",
                tube.to_str().unwrap(),
                "-o",
                w,
                "--lung-pressure",
                "0",
            ],
            "--lung-pressure is 0 Pa",
        ),
        (
            vec!["vowel", closed.to_str().unwrap(), "-o", w],
            "every section of the area function has area 0",
        ),
    ] {
        let out = tractus(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{stderr}");
        assert!(
            stderr.contains("is silent") && stderr.contains(needle),
            "{stderr}"
        );
    }
    let score = write(
        &dir,
        "quiet.json",
        r#"{"tiers": {"vowel": [{"start_s": 0.0, "end_s": 0.3, "target": "a", "transition_s": 0.05}]},
            "f0_hz": [{"t_s": 0.0, "value": 120.0}],
            "lung_pressure_pa": [{"t_s": 0.0, "value": 0.0}]}"#,
    );
    let out = tractus(&["render", score.to_str().unwrap(), "-o", w]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("quiet.json is silent: the lung pressure is 0 Pa"),
        "{stderr}"
    );
    // A render with sound says nothing of the kind.
    let out = tractus(&["say", "aka", "-o", w, "--rate", "16000"]);
    assert!(!String::from_utf8_lossy(&out.stderr).contains("silent"));
}

/// `posture --settle 0` states its bound as a person would, not as f32::MIN_POSITIVE.
#[test]
fn the_settle_bound_is_printed_plainly() {
    let out = tractus(&["posture", "--settle", "0"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("must be more than 0 and at most 10 s"),
        "{stderr}"
    );
    assert!(!stderr.contains("0.0000"), "{stderr}");
}

/// `play` without arguments names both ways to say what to play.
#[test]
fn play_without_arguments_mentions_say() {
    let out = tractus(&["play"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("--say"), "{stderr}");
}

/// JSON's missing NaN and infinities are named, and so is a TOML key given twice.
#[test]
fn nan_infinity_and_duplicate_toml_keys_are_named() {
    let dir = scratch_dir("names");
    for (name, text, needle) in [
        (
            "nan.json",
            r#"{"tiers": {}, "f0_hz": [{"t_s": 0.0, "value": NaN}]}"#,
            "`NaN` is not a JSON number",
        ),
        (
            "inf.json",
            r#"{"tiers": {}, "f0_hz": [{"t_s": 0.0, "value": -Infinity}]}"#,
            "`Infinity` is not a JSON number",
        ),
        (
            "dup.toml",
            "[tiers]\nvowel = []\nvowel = []\n",
            "dup.toml:3:1: duplicate key `vowel`",
        ),
    ] {
        let path = write(&dir, name, text);
        let out = tractus(&["score", "--file", path.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2));
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(needle), "{name}: {stderr}");
    }
}
