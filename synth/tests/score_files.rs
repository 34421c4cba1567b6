//! The score files that ship with Tractus: every example in `examples/scores/` and every JSON
//! and TOML example in `docs/scores.md` is a valid score against the front end's posture
//! inventory, and the seed study's VCVs have its Table 1 timing and its front and back [k].

#[path = "support/postures.rs"]
mod postures;

use postures::NAMES;
use std::path::{Path, PathBuf};
use tractus_core::PostureId;
use tractus_core::score::{Contour, Gesture, Target, Tier};
use tractus_synth::score_file::{Format, HostScore, parse, read_score};

const ATOL_S: f32 = 1e-6;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn example(name: &str) -> Box<HostScore> {
    let path = root().join("examples/scores").join(name);
    read_score(&path, NAMES).unwrap_or_else(|e| panic!("{e}"))
}

fn posture(g: &Gesture) -> &'static str {
    match g.target {
        Target::Posture(PostureId(i)) => NAMES[i as usize],
        Target::Value(v) => panic!("a posture, not {v}"),
        Target::Tract(tt) => panic!("a posture, not {tt:?}"),
        Target::Acoustic(at) => panic!("a posture, not {at:?}"),
    }
}

#[test]
fn every_example_score_is_valid() {
    let dir = root().join("examples/scores");
    let mut formats = Vec::new();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let format = Format::from_path(&path)
            .unwrap_or_else(|| panic!("{}: not a score file name", path.display()));
        let score = read_score(&path, NAMES).unwrap_or_else(|e| panic!("{e}"));
        assert!(score.duration_s() > 0.0, "{}", path.display());
        for contour in [Contour::F0, Contour::LungPressure] {
            assert!(
                score.breakpoints(contour).len() >= 2,
                "{}: a {contour:?} contour",
                path.display()
            );
        }
        formats.push(format);
    }
    assert!(formats.len() >= 6, "{formats:?}");
    assert!(formats.contains(&Format::Toml) && formats.contains(&Format::Json));
}

#[test]
fn the_seed_vcvs_have_table_1_timing_and_their_k() {
    // Table 1: vowel hold 200 ms, transitions 75 ms, [k] hold 150 ms; after a 50 ms rest.
    let (rest, vowel_hold, transition, k_hold) = (0.05f32, 0.2f32, 0.075f32, 0.15f32);
    for (file, v1, v2, k) in [
        ("aka.json", "ɑ", "ɑ", "k_back"),
        ("iki.json", "i", "i", "k_front"),
        ("uku.json", "u", "u", "k_back"),
        ("ika.json", "i", "ɑ", "k_back"),
    ] {
        let s = example(file);
        let tb = s.gestures(Tier::TongueBody);
        assert_eq!(tb.len(), 1, "{file}");
        assert_eq!(posture(&tb[0]), k, "{file}");
        let onset = rest + vowel_hold;
        assert!(
            (tb[0].start_s - onset).abs() < ATOL_S,
            "{file}: {:?}",
            tb[0]
        );
        assert!((tb[0].transition_s - transition).abs() < ATOL_S, "{file}");
        assert!(
            (tb[0].end_s - (onset + transition + k_hold)).abs() < ATOL_S,
            "{file}"
        );
        let end = onset + 2.0 * transition + k_hold + vowel_hold;
        assert!((s.duration_s() - end).abs() < ATOL_S, "{file}");
        let vowels: Vec<&str> = s.gestures(Tier::Vowel).iter().map(posture).collect();
        assert_eq!(vowels, [v1, v2], "{file}");
        // [k] is voiceless: the glottis opens from the approach to the end of the release.
        let voiceless: Vec<&Gesture> = s
            .gestures(Tier::Glottis)
            .iter()
            .filter(|g| posture(g) == "voiceless")
            .collect();
        assert_eq!(voiceless.len(), 1, "{file}");
        assert!((voiceless[0].start_s - onset).abs() < ATOL_S);
        assert!((voiceless[0].end_s - (tb[0].end_s + transition)).abs() < ATOL_S);
        for t in [Tier::Lips, Tier::TongueTip] {
            assert!(
                s.gestures(t).is_empty(),
                "{file}: only the tongue body closes"
            );
        }
    }
}

#[test]
fn the_nasal_and_fricative_examples_open_the_velum_and_devoice() {
    let s = example("manisha.json");
    let open: Vec<&Gesture> = s
        .gestures(Tier::Velum)
        .iter()
        .filter(|g| g.target == Target::Value(1.0))
        .collect();
    assert_eq!(open.len(), 2, "[m] and [n]");
    let tip: Vec<&str> = s.gestures(Tier::TongueTip).iter().map(posture).collect();
    assert_eq!(tip, ["t", "sh"]);
    let glottis: Vec<&str> = s.gestures(Tier::Glottis).iter().map(posture).collect();
    assert_eq!(glottis, ["modal", "voiceless", "modal"]);
}

#[test]
fn the_phrase_rises_and_falls() {
    let s = example("manasala.json");
    let f0 = s.breakpoints(Contour::F0);
    let (peak, top) = f0
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.value.total_cmp(&b.1.value))
        .unwrap();
    assert!(
        peak > 0 && peak + 1 < f0.len(),
        "the peak is inside: {f0:?}"
    );
    assert!(
        f0.windows(2).take(peak).all(|w| w[1].value > w[0].value),
        "a rise"
    );
    assert!(
        f0.windows(2).skip(peak).all(|w| w[1].value < w[0].value),
        "a fall"
    );
    assert!(top.value - f0[0].value >= 20.0 && top.value - f0.last().unwrap().value >= 20.0);
    assert_eq!(s.gestures(Tier::Vowel).len(), 4, "four syllables");
}

/// The fenced code blocks of `markdown` in language `lang`.
fn blocks<'a>(markdown: &'a str, lang: &str) -> Vec<&'a str> {
    let fence = format!("```{lang}\n");
    let mut out = Vec::new();
    let mut rest = markdown;
    while let Some(i) = rest.find(&fence) {
        let body = &rest[i + fence.len()..];
        let end = body.find("```").expect("closed fence");
        out.push(&body[..end]);
        rest = &body[end + 3..];
    }
    out
}

#[test]
fn the_documented_examples_are_valid_scores() {
    let doc = std::fs::read_to_string(root().join("docs/scores.md")).unwrap();
    let json = blocks(&doc, "json");
    let toml = blocks(&doc, "toml");
    assert!(!json.is_empty() && !toml.is_empty());
    let read = |text: &str, format| {
        parse(text, format, Path::new("docs/scores.md"), NAMES).unwrap_or_else(|e| panic!("{e}"))
    };
    let json: Vec<_> = json.iter().map(|t| read(t, Format::Json)).collect();
    let toml: Vec<_> = toml.iter().map(|t| read(t, Format::Toml)).collect();
    // The TOML version of the complete example is the same score.
    assert_eq!(json[0], toml[0]);
}
