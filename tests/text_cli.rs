//! The front end's notations, text and prosody as a user meets them: `tractus score` and
//! `tractus say` with IPA, `--sampa`, `--arpabet` and `--text`, their errors, the f0 of a
//! question measured on the audio, stressed and unstressed vowels, and `--f0`.

#[path = "support/cli.rs"]
mod cli;

use cli::{assert_refused, scratch_dir, tractus};
use serde_json::Value;
use std::path::Path;

/// Runs `tractus args`, expecting success, and returns stdout.
fn ok(args: &[&str]) -> String {
    let out = tractus(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn json(args: &[&str]) -> Value {
    serde_json::from_str(&ok(args)).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("a number: {v}"))
}

/// The vowel tier's gestures: (posture, start, end), s.
fn vowels(score: &Value) -> Vec<(String, f64, f64)> {
    score["tiers"]["vowel"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| {
            (
                g["target"].as_str().unwrap().to_owned(),
                f(&g["start_s"]),
                f(&g["end_s"]),
            )
        })
        .collect()
}

/// The f0 breakpoints: (t, Hz).
fn f0(score: &Value) -> Vec<(f64, f64)> {
    score["f0_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| (f(&b["t_s"]), f(&b["value"])))
        .collect()
}

#[test]
fn x_sampa_arpabet_and_text_give_the_score_of_ipa() {
    for (ipa, sampa, arpabet, text) in [
        ("ˈmæsk", "\"m{sk", "M AE1 S K", "mask"),
        (
            "ˈbæd ˈkæt | ˈsæd",
            "\"b{d \"k{t | \"s{d",
            "B AE1 D # K AE1 T , S AE1 D",
            "Bad cat, sad.",
        ),
        (
            "əˈbʌv ˈmæsk↗",
            "@\"bVv \"m{sk<R>",
            "AH0 B AH1 V # M AE1 S K ?",
            "above mask?",
        ),
    ] {
        let want = ok(&["score", ipa]);
        assert_eq!(ok(&["score", "--sampa", sampa]), want, "{sampa}");
        assert_eq!(ok(&["score", "--arpabet", arpabet]), want, "{arpabet}");
        assert_eq!(ok(&["score", "--text", text]), want, "{text}");
    }
}

#[test]
fn every_unknown_symbol_is_named_at_once_with_a_hint_of_its_notation() {
    assert_refused(
        &["score", "aSaQ"],
        &[
            "`S` at character 2 (X-SAMPA `S` is [ʃ]: give --sampa",
            "`Q` at character 4",
        ],
    );
    assert_refused(
        &["score", "--sampa", "aʃa x"],
        &["`ʃ` at character 2 (an IPA symbol", "`x` at character 5"],
    );
    assert_refused(
        &["score", "--arpabet", "m AE1 K2"],
        &[
            "`m` at character 1 (ARPAbet is upper case: `M`)",
            "`K2` at character 7 (a consonant takes no stress digit",
        ],
    );
}

#[test]
fn unknown_words_are_named_in_one_error_and_nothing_is_written() {
    let dir = scratch_dir("text-unknown");
    let wav = dir.join("x.wav");
    let w = wav.to_str().unwrap();
    assert_refused(
        &["say", "--text", "The mask blorfed the zquib.", "-o", w],
        &[
            "not in the CMU Pronouncing Dictionary: `blorfed` at character 10, `zquib` at character 22",
        ],
    );
    assert!(!wav.exists(), "no output file");
    assert_refused(&["say", "--text", " ?! ", "-o", w], &["no words"]);
    assert_refused(
        &["say", "--text", "mask", "aka", "-o", w],
        &["cannot be used with"],
    );
    assert!(!wav.exists(), "no output file");
}

#[test]
fn the_score_of_a_text_renders_as_the_text_is_said() {
    let dir = scratch_dir("text-render");
    let args = [
        "--text",
        "Bad cat, sad man?",
        "--f0",
        "120",
        "--tempo",
        "1.2",
    ];
    let score = dir.join("s.json");
    std::fs::write(&score, ok(&[&["score"][..], &args].concat())).unwrap();
    let (a, b) = (dir.join("a.wav"), dir.join("b.wav"));
    ok(&[&["say"][..], &args, &["-o", a.to_str().unwrap()]].concat());
    ok(&["render", score.to_str().unwrap(), "-o", b.to_str().unwrap()]);
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}

#[test]
fn the_base_pitch_is_set_and_checked() {
    let low = f0(&json(&["score", "--text", "bad mask", "--f0", "80"]));
    let high = f0(&json(&["score", "--text", "bad mask", "--f0", "160"]));
    assert_eq!(low.len(), high.len());
    for (a, b) in low.iter().zip(&high) {
        assert!((b.1 / a.1 - 2.0).abs() < 1e-4, "{low:?} {high:?}");
    }
    for bad in ["49", "301", "nan"] {
        assert_refused(&["score", "aka", "--f0", bad], &["--f0", "50 to 300 Hz"]);
    }
}

#[test]
fn phrases_pause_and_take_a_breath() {
    let one = json(&["score", "--text", "Bad cat sad"]);
    let three = json(&["score", "--text", "Bad. Cat, sad"]);
    let end = |s: &Value| vowels(s).last().unwrap().2;
    // A major (500 ms) and a minor (250 ms) pause, and a longer final syllable before each.
    assert!(
        end(&three) > end(&one) + 0.75,
        "{} {}",
        end(&one),
        end(&three)
    );
    let lung: Vec<(f64, f64)> = three["lung_pressure_pa"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| (f(&b["t_s"]), f(&b["value"])))
        .collect();
    let silent_gaps = lung
        .windows(2)
        .filter(|w| w[0].1 == 0.0 && w[1].1 == 0.0 && w[1].0 - w[0].0 >= 0.25 - 1e-6)
        .count();
    assert_eq!(silent_gaps, 2, "{lung:?}");
}

#[test]
fn stressed_vowels_last_longer_than_their_unstressed_selves() {
    // The same final [æ] of the same word, stressed and unstressed: Klatt's (1979) rule 7
    // shortens the unstressed one, whatever notation brings the stress.
    for (stressed, unstressed) in [
        (
            ["--arpabet", "B AE0 D AE1 D"],
            ["--arpabet", "B AE1 D AE0 D"],
        ),
        (["--sampa", "b{\"d{d"], ["--sampa", "\"b{d{d"]),
    ] {
        let a = vowels(&json(&[&["score"][..], &stressed].concat()));
        let b = vowels(&json(&[&["score"][..], &unstressed].concat()));
        let last = |v: &[(String, f64, f64)]| v[1].2 - v[1].1;
        assert!(
            last(&a) > 1.15 * last(&b),
            "{stressed:?}: {a:?}; {unstressed:?}: {b:?}"
        );
    }
}

/// f0 of the voiced 40 ms frames of `x`, every 10 ms, by autocorrelation: (centre s, Hz), the
/// frames whose normalised autocorrelation peak between 60 and 400 Hz is at least 0.5.
fn f0_track(x: &[f64], fs: f64) -> Vec<(f64, f64)> {
    let (win, hop) = ((0.04 * fs) as usize, (0.01 * fs) as usize);
    let (lo, hi) = ((fs / 400.0) as usize, (fs / 60.0) as usize);
    let mut out = Vec::new();
    let mut i = 0;
    while i + win + hi < x.len() {
        let frame = &x[i..i + win + hi];
        let mean = frame[..win].iter().sum::<f64>() / win as f64;
        let d: Vec<f64> = frame.iter().map(|v| v - mean).collect();
        let energy: f64 = d[..win].iter().map(|v| v * v).sum();
        if (energy / win as f64).sqrt() > 0.01 {
            let r = |k: usize| {
                let num: f64 = (0..win).map(|n| d[n] * d[n + k]).sum();
                let e2: f64 = (0..win).map(|n| d[n + k] * d[n + k]).sum();
                num / (energy * e2).sqrt().max(1e-12)
            };
            let (k, best) = (lo..hi)
                .map(|k| (k, r(k)))
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap();
            if best >= 0.5 {
                out.push(((i + win / 2) as f64 / fs, fs / k as f64));
            }
        }
        i += hop;
    }
    out
}

fn audio(wav: &Path) -> (Vec<f64>, f64) {
    let mut r = hound::WavReader::open(wav).unwrap();
    let fs = f64::from(r.spec().sample_rate);
    let x = r
        .samples::<i16>()
        .map(|s| f64::from(s.unwrap()) / 32768.0)
        .collect();
    (x, fs)
}

/// The ratio of f0 at the end of the voiced audio to f0 200 ms before it, and the track.
fn final_rise(text: &str) -> (f64, Vec<(f64, f64)>) {
    let dir = scratch_dir(&format!("text-rise-{}", text.len()));
    let wav = dir.join("q.wav");
    ok(&["say", "--text", text, "-o", wav.to_str().unwrap()]);
    let (x, fs) = audio(&wav);
    let track = f0_track(&x, fs);
    let end = track.last().unwrap().0;
    let last: Vec<f64> = track
        .iter()
        .filter(|p| p.0 >= end - 0.2)
        .map(|p| p.1)
        .collect();
    (last[last.len() - 1] / last[0], track)
}

#[test]
fn a_question_rises_at_its_end_and_a_statement_falls() {
    let (rise, track) = final_rise("Sad man?");
    assert!(
        rise >= 1.15,
        "the last 200 ms of f0 rise by {rise}: {track:?}"
    );
    let (fall, track) = final_rise("Sad man.");
    assert!(
        fall < 1.0,
        "the last 200 ms of f0 change by {fall}: {track:?}"
    );
}

#[test]
fn the_harvard_sentence_is_said_and_hello_world_rises_at_its_end() {
    let dir = scratch_dir("text-harvard");
    let wav = dir.join("h.wav");
    ok(&[
        "say",
        "--text",
        "The birch canoe slid on the smooth planks.",
        "-o",
        wav.to_str().unwrap(),
    ]);
    let (x, fs) = audio(&wav);
    assert!(
        x.len() as f64 / fs > 1.5,
        "a sentence lasts: {} s",
        x.len() as f64 / fs
    );
    let (rise, track) = final_rise("Hello, world?");
    assert!(
        rise >= 1.15,
        "the last 200 ms of f0 rise by {rise}: {track:?}"
    );
}
