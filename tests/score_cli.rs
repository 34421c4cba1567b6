//! `tractus score` as a user runs it: the front end's score on stdout in JSON and TOML, score
//! files checked and converted, and every class of bad input refused with the file, line,
//! tier and gesture, exit code 2, nothing on stdout and never a panic.

#[path = "support/cli.rs"]
mod cli;
#[path = "../synth/tests/support/postures.rs"]
mod postures;

use cli::{Scratch, assert_refused, tractus, write};
use postures::NAMES;
use serde_json::Value;
use std::path::Path;
use tractus_synth::phonemes;
use tractus_synth::score_file::{parse_json, parse_toml};

fn scratch_dir(test: &str) -> Scratch {
    cli::scratch_dir(&format!("score-{test}"))
}

/// Runs `tractus args`, expecting success, and returns stdout.
fn ok(args: &[&str]) -> String {
    let out = tractus(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stderr.is_empty(), "{args:?}: quiet on success");
    String::from_utf8(out.stdout).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("a number: {v}"))
}

const ATOL_S: f64 = 1e-6;

#[test]
fn prints_the_front_end_score_of_aka_as_json() {
    let text = ok(&["score", "aka"]);
    // Read with serde_json alone, not the project's reader.
    let v: Value = serde_json::from_str(&text).unwrap();
    let tiers = v["tiers"].as_object().unwrap();
    let names: Vec<&str> = tiers.keys().map(String::as_str).collect();
    for t in [
        "vowel",
        "lips",
        "tongue_tip",
        "tongue_body",
        "velum",
        "glottis",
    ] {
        assert!(names.contains(&t), "tier {t} in {names:?}");
    }
    // Klatt's (1979) durations: [aka] lasts 0.45 to 0.7 s, its [k] approached over 50 ms and
    // held inside the utterance.
    let k = tiers["tongue_body"].as_array().unwrap();
    assert_eq!(k.len(), 1);
    assert_eq!(k[0]["target"], "k_back");
    assert!((f(&k[0]["transition_s"]) - 0.05).abs() < ATOL_S);
    let vowels = tiers["vowel"].as_array().unwrap();
    assert!(vowels.iter().all(|g| g["target"] == "a"));
    let end = f(&vowels.last().unwrap()["end_s"]);
    assert!((0.45..=0.7).contains(&end), "{end}");
    assert!(f(&k[0]["start_s"]) > 0.05 && f(&k[0]["end_s"]) < end);
    let f0: Vec<f64> = v["f0_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| f(&b["value"]))
        .collect();
    assert!(f0.iter().all(|hz| (30.0..=1000.0).contains(hz)));
    let lung: Vec<f64> = v["lung_pressure_pa"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| f(&b["value"]))
        .collect();
    assert_eq!(lung.first(), Some(&0.0));
    assert_eq!(lung.last(), Some(&0.0));
    assert!(lung.iter().all(|pa| (0.0..=3000.0).contains(pa)));
    // It is the front end's score.
    let parsed = parse_json(&text, Path::new("stdout.json"), NAMES).unwrap();
    assert_eq!(parsed, phonemes::score("aka", NAMES).unwrap());
}

#[test]
fn tempo_multiplies_every_time_of_the_score() {
    let times = |args: &[&str]| -> Vec<f64> {
        let v: Value = serde_json::from_str(&ok(args)).unwrap();
        let mut t = Vec::new();
        for (_, gestures) in v["tiers"].as_object().unwrap() {
            for g in gestures.as_array().unwrap() {
                t.extend(["start_s", "end_s", "transition_s"].map(|k| f(&g[k])));
            }
        }
        t
    };
    let one = times(&["score", "h ə l o"]);
    for (tempo, factor) in [("0.5", 0.5), ("2", 2.0)] {
        let scaled = times(&["score", "--tempo", tempo, "h ə l o"]);
        assert_eq!(one.len(), scaled.len());
        for (a, b) in one.iter().zip(&scaled) {
            assert!((b - factor * a).abs() < 2e-6, "--tempo {tempo}: {a} -> {b}");
        }
    }
    assert_refused(
        &["score", "--tempo", "0.1", "aka"],
        &["--tempo 0.1", "0.25 to 4"],
    );
    let wav = std::env::temp_dir().join(format!("tractus-tempo-{}.wav", std::process::id()));
    let wav = wav.to_str().unwrap();
    assert_refused(&["say", "--tempo", "nan", "aka", "-o", wav], &["--tempo"]);
    assert!(!Path::new(wav).exists(), "no output for a refused tempo");
}

#[test]
fn front_and_back_k_by_context() {
    for (text, posture) in [
        ("iki", "k_front"),
        ("aka", "k_back"),
        ("uku", "k_back"),
        ("ika", "k_back"),
        ("i k a", "k_back"),
    ] {
        let v: Value = serde_json::from_str(&ok(&["score", text])).unwrap();
        assert_eq!(v["tiers"]["tongue_body"][0]["target"], posture, "{text}");
    }
}

#[test]
fn toml_output_reads_as_the_same_score() {
    for text in ["aka", "maniʃa", "ma-na-sa-la", "aha"] {
        let json = ok(&["score", text]);
        let toml_text = ok(&["score", text, "--format", "toml"]);
        toml::from_str::<toml::Table>(&toml_text).expect("valid TOML");
        let a = parse_json(&json, Path::new("a.json"), NAMES).unwrap();
        let b = parse_toml(&toml_text, Path::new("a.toml"), NAMES).unwrap();
        assert_eq!(a, b, "{text}");
    }
}

#[test]
fn a_saved_score_checks_and_converts() {
    let dir = scratch_dir("saved");
    let json = ok(&["score", "asa"]);
    let path = write(&dir, "asa.json", &json);
    assert_eq!(ok(&["score", "--file", path.to_str().unwrap()]), json);
    let toml_text = ok(&[
        "score",
        "--file",
        path.to_str().unwrap(),
        "--format",
        "toml",
    ]);
    let toml_path = write(&dir, "asa.toml", &toml_text);
    assert_eq!(ok(&["score", "--file", toml_path.to_str().unwrap()]), json);
}

#[test]
fn bad_phonemes_are_refused_naming_them() {
    assert_refused(
        &["score", "akxa"],
        &["unknown phoneme `x` at character 3", "vowels i e ɛ", "sh=ʃ"],
    );
    assert_refused(&["score", ""], &["no phonemes"]);
    assert_refused(&["score", " - "], &["no phonemes"]);
    assert_refused(&["score", "AKA"], &["lower case"]);
    // Neither or both of PHONEMES and --file: a usage error.
    assert_refused(&["score"], &["PHONEMES"]);
    assert_refused(
        &["score", "aka", "--file", "x.json"],
        &["cannot be used with"],
    );
    assert_refused(&["score", "aka", "--format", "yaml"], &["yaml"]);
}

/// One line per gesture, so that line numbers in the cases below are easy to read off.
const GOOD_JSON: &str = r#"{
  "tiers": {
    "vowel": [
      {"start_s": 0.0, "end_s": 0.4, "target": "a", "transition_s": 0.05},
      {"start_s": 0.4, "end_s": 0.75, "target": "a", "transition_s": 0.075}
    ],
    "tongue_body": [
      {"start_s": 0.25, "end_s": 0.475, "target": "k_back", "transition_s": 0.075}
    ],
    "velum": [
      {"start_s": 0.0, "end_s": 0.75, "target": 0.0, "transition_s": 0.05}
    ]
  },
  "f0_hz": [
    {"t_s": 0.0, "value": 120.0},
    {"t_s": 0.75, "value": 100.0}
  ],
  "lung_pressure_pa": [
    {"t_s": 0.0, "value": 0.0},
    {"t_s": 0.05, "value": 800.0},
    {"t_s": 0.75, "value": 0.0}
  ]
}
"#;

const GOOD_TOML: &str = r#"f0_hz = [
  { t_s = 0.0, value = 120.0 },
  { t_s = 0.75, value = 100.0 },
]
lung_pressure_pa = [
  { t_s = 0.0, value = 0.0 },
  { t_s = 0.05, value = 800.0 },
  { t_s = 0.75, value = 0.0 },
]

[tiers]
vowel = [
  { start_s = 0.0, end_s = 0.4, target = "a", transition_s = 0.05 },
  { start_s = 0.4, end_s = 0.75, target = "a", transition_s = 0.075 },
]
tongue_body = [
  { start_s = 0.25, end_s = 0.475, target = "k_back", transition_s = 0.075 },
]
"#;

/// `good` with the first `from` replaced by `to` (which must change it).
fn edit(good: &str, from: &str, to: &str) -> String {
    assert!(good.contains(from), "{from:?}");
    good.replacen(from, to, 1)
}

#[test]
fn the_good_files_are_good() {
    let dir = scratch_dir("good");
    ok(&[
        "score",
        "--file",
        write(&dir, "g.json", GOOD_JSON).to_str().unwrap(),
    ]);
    ok(&[
        "score",
        "--file",
        write(&dir, "g.toml", GOOD_TOML).to_str().unwrap(),
    ]);
}

#[test]
fn every_class_of_bad_score_file_is_refused_with_its_place() {
    let dir = scratch_dir("bad");
    // (file name, contents, what stderr must hold besides the file name)
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "malformed.json",
            edit(
                GOOD_JSON,
                "\"a\", \"transition_s\": 0.075}",
                "\"a\" \"transition_s\": 0.075}",
            ),
            vec![":5:", "expected"],
        ),
        (
            "malformed.toml",
            edit(
                GOOD_TOML,
                "{ t_s = 0.05, value = 800.0 },",
                "{ t_s = 0.05 value = 800.0 },",
            ),
            vec![":7:"],
        ),
        (
            "unknown_field.json",
            edit(
                GOOD_JSON,
                "\"end_s\": 0.475,",
                "\"end_s\": 0.475, \"slope\": 1,",
            ),
            vec![
                ":8:",
                "tier `tongue_body`, gesture 1",
                "unknown field `slope`",
            ],
        ),
        (
            "unknown_top_field.toml",
            format!("tempo = 1\n{GOOD_TOML}"),
            vec![":1:", "unknown field `tempo`"],
        ),
        (
            "unknown_tier.json",
            edit(GOOD_JSON, "\"velum\": [", "\"velic\": ["),
            vec![":10:", "unknown tier `velic`", "did you mean `velum`?"],
        ),
        (
            "unknown_tier.toml",
            edit(GOOD_TOML, "tongue_body = [", "tonguebody = ["),
            vec![
                ":16:",
                "unknown tier `tonguebody` — did you mean `tongue_body`?",
            ],
        ),
        (
            "unknown_posture.json",
            edit(GOOD_JSON, "\"k_back\"", "\"kback\""),
            vec![
                ":8:",
                "tier `tongue_body`, gesture 1",
                "unknown posture `kback` — did you mean `k_back`?",
            ],
        ),
        (
            "unknown_posture.toml",
            edit(
                GOOD_TOML,
                "target = \"a\", transition_s = 0.075",
                "target = \"ä\", transition_s = 0.075",
            ),
            vec![":14:", "tier `vowel`, gesture 2", "unknown posture `ä`"],
        ),
        (
            "overlap.json",
            edit(
                GOOD_JSON,
                "{\"start_s\": 0.4, \"end_s\": 0.75",
                "{\"start_s\": 0.3, \"end_s\": 0.75",
            ),
            vec![
                ":5:",
                "tier `vowel`, gesture 2",
                "before the end of gesture 1",
                "overlap",
            ],
        ),
        (
            "overlap.toml",
            edit(GOOD_TOML, "{ start_s = 0.4,", "{ start_s = 0.1,"),
            vec![":14:", "tier `vowel`, gesture 2", "overlap"],
        ),
        (
            "negative.json",
            edit(GOOD_JSON, "{\"start_s\": 0.25,", "{\"start_s\": -0.25,"),
            vec![
                ":8:",
                "tier `tongue_body`, gesture 1",
                "must not be negative",
            ],
        ),
        (
            "negative_time.toml",
            edit(
                GOOD_TOML,
                "{ t_s = 0.75, value = 100.0 }",
                "{ t_s = -0.75, value = 100.0 }",
            ),
            vec![":3:", "`f0_hz`, breakpoint 2", "must not be negative"],
        ),
        (
            "nan.toml",
            edit(GOOD_TOML, "end_s = 0.475", "end_s = nan"),
            vec![
                ":17:",
                "tier `tongue_body`, gesture 1",
                "must be a finite number",
            ],
        ),
        (
            "inf.toml",
            edit(GOOD_TOML, "transition_s = 0.05 }", "transition_s = inf }"),
            vec![":13:", "tier `vowel`, gesture 1", "must be a finite number"],
        ),
        (
            "number_target.json",
            edit(GOOD_JSON, "\"k_back\"", "0.5"),
            vec![
                ":8:",
                "tier `tongue_body`, gesture 1",
                "`target` must be a posture name",
            ],
        ),
        (
            "velum_too_wide.json",
            edit(GOOD_JSON, "\"target\": 0.0,", "\"target\": 12.0,"),
            vec![":11:", "tier `velum`, gesture 1", "outside 0..5 cm²"],
        ),
        (
            "f0_low.json",
            edit(GOOD_JSON, "\"value\": 100.0", "\"value\": 20.0"),
            vec![":16:", "`f0_hz`, breakpoint 2", "outside 30..1000 Hz"],
        ),
        (
            "f0_high.toml",
            edit(GOOD_TOML, "value = 120.0", "value = 1200.0"),
            vec![":2:", "`f0_hz`, breakpoint 1", "outside 30..1000 Hz"],
        ),
        (
            "lung_high.json",
            edit(GOOD_JSON, "\"value\": 800.0", "\"value\": 4000.0"),
            vec![
                ":20:",
                "`lung_pressure_pa`, breakpoint 2",
                "outside 0..3000 Pa",
            ],
        ),
        (
            "lung_negative.toml",
            edit(GOOD_TOML, "value = 800.0", "value = -1.0"),
            vec![
                ":7:",
                "`lung_pressure_pa`, breakpoint 2",
                "outside 0..3000 Pa",
            ],
        ),
        (
            "too_long.json",
            edit(
                GOOD_JSON,
                "\"end_s\": 0.75, \"target\": \"a\"",
                "\"end_s\": 750, \"target\": \"a\"",
            ),
            vec![":5:", "tier `vowel`, gesture 2", "600 s (10 minutes)"],
        ),
        (
            "too_long.toml",
            edit(
                GOOD_TOML,
                "{ t_s = 0.75, value = 0.0 }",
                "{ t_s = 3600, value = 0.0 }",
            ),
            vec![
                ":8:",
                "`lung_pressure_pa`, breakpoint 3",
                "600 s (10 minutes)",
            ],
        ),
        (
            "unordered.json",
            edit(
                GOOD_JSON,
                "{\"t_s\": 0.0, \"value\": 120.0}",
                "{\"t_s\": 0.9, \"value\": 120.0}",
            ),
            vec![
                ":16:",
                "`f0_hz`, breakpoint 2",
                "before the previous breakpoint at 0.9 s",
            ],
        ),
        (
            "wrong_type.json",
            edit(GOOD_JSON, "\"end_s\": 0.475", "\"end_s\": \"late\""),
            vec![
                ":8:",
                "tier `tongue_body`, gesture 1",
                "invalid type: string \"late\"",
            ],
        ),
        (
            "missing_field.toml",
            edit(GOOD_TOML, ", transition_s = 0.075 },\n]\n", " },\n]\n"),
            vec![
                ":14:",
                "tier `vowel`, gesture 2",
                "missing field `transition_s`",
            ],
        ),
        (
            "empty.json",
            "{}".to_owned(),
            vec![":1:1:", "the score is empty"],
        ),
        (
            "empty.toml",
            String::new(),
            vec![":1:1:", "the score is empty"],
        ),
        ("array.json", "[]".to_owned(), vec![":1:", "invalid type"]),
        ("score.txt", GOOD_JSON.to_owned(), vec!["*.json or *.toml"]),
    ];
    for (name, text, needles) in &cases {
        let path = write(&dir, name, text);
        let path = path.to_str().unwrap();
        let mut all = vec![path];
        all.extend(needles.iter().copied());
        assert_refused(&["score", "--file", path], &all);
    }
    // Nothing was written beside the inputs.
    let files = std::fs::read_dir(&*dir).unwrap().count();
    assert_eq!(files, cases.len());
}

#[test]
fn unreadable_files_are_refused() {
    let dir = scratch_dir("unreadable");
    let missing = dir.join("missing.json");
    assert_refused(
        &["score", "--file", missing.to_str().unwrap()],
        &["missing.json"],
    );
    let latin1 = dir.join("latin1.json");
    std::fs::write(
        &latin1,
        b"{\"tiers\": {\n\"vowel\": [{\"target\": \"\xe4\"}]}}",
    )
    .unwrap();
    assert_refused(
        &["score", "--file", latin1.to_str().unwrap()],
        &["latin1.json:2:", "not UTF-8"],
    );
}
