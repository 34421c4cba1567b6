//! Property tests of the score reader: random bytes, token soup and valid files with random
//! edits (deleted, duplicated and inserted text, swapped numbers, huge, tiny and NaN-like
//! numbers) never panic, every refusal is a located score error, and every score accepted
//! satisfies the score invariants and reads back equal after writing, in both formats. A
//! generated tier is accepted exactly when its gestures are in range, ordered and disjoint.
//!
//! The same checks run without bounds under `cargo fuzz` (`fuzz/`).

#[path = "support/postures.rs"]
mod postures;
#[path = "../../tests/support/props.rs"]
mod props;
#[path = "support/score_check.rs"]
mod score_check;

use postures::NAMES;
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;
use score_check::check;
use std::path::Path;
use tractus_core::score::Tier;
use tractus_synth::Error;
use tractus_synth::score_file::{Format, parse};

const SEEDS: [(&str, Format); 5] = [
    (include_str!("../../examples/scores/aka.json"), Format::Json),
    (
        include_str!("../../examples/scores/manasala.json"),
        Format::Json,
    ),
    (
        include_str!("../../examples/scores/manisha.json"),
        Format::Json,
    ),
    (include_str!("../../examples/scores/ala.toml"), Format::Toml),
    (include_str!("../../examples/scores/aha.toml"), Format::Toml),
];

/// An edit of a valid file.
#[derive(Clone, Debug)]
enum Edit {
    Delete { at: usize, len: usize },
    Duplicate { at: usize, len: usize },
    Insert { at: usize, text: String },
    SwapNumbers { a: usize, b: usize },
    ReplaceNumber { which: usize, with: String },
}

/// Byte ranges of the number literals in `text`.
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts =
            b[i].is_ascii_digit() || (b[i] == b'-' && b.get(i + 1).is_some_and(u8::is_ascii_digit));
        if starts && (i == 0 || !b[i - 1].is_ascii_alphanumeric() && b[i - 1] != b'_') {
            let start = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_digit() || b"+-.eE".contains(&b[i])) {
                i += 1;
            }
            out.push((start, i));
        } else {
            i += 1;
        }
    }
    out
}

/// The char boundary at or before `at % (len + 1)`.
fn boundary(text: &str, at: usize) -> usize {
    let mut at = at % (text.len() + 1);
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

fn apply(text: &str, edit: &Edit) -> String {
    let mut s = text.to_owned();
    match edit {
        Edit::Delete { at, len } | Edit::Duplicate { at, len } => {
            let a = boundary(&s, *at);
            let b = boundary(&s, a + len.min(&(s.len() - a)));
            let b = b.max(a);
            if matches!(edit, Edit::Delete { .. }) {
                s.replace_range(a..b, "");
            } else {
                let piece = s[a..b].to_owned();
                s.insert_str(b, &piece);
            }
        }
        Edit::Insert { at, text } => {
            let a = boundary(&s, *at);
            s.insert_str(a, text);
        }
        Edit::SwapNumbers { a, b } => {
            let n = numbers(&s);
            if n.len() >= 2 {
                let (x, y) = (n[a % n.len()], n[b % n.len()]);
                let (first, second) = if x.0 <= y.0 { (x, y) } else { (y, x) };
                if first.1 <= second.0 {
                    let (p, q) = (
                        s[first.0..first.1].to_owned(),
                        s[second.0..second.1].to_owned(),
                    );
                    s.replace_range(second.0..second.1, &p);
                    s.replace_range(first.0..first.1, &q);
                }
            }
        }
        Edit::ReplaceNumber { which, with } => {
            let n = numbers(&s);
            if !n.is_empty() {
                let (a, b) = n[which % n.len()];
                s.replace_range(a..b, with);
            }
        }
    }
    s
}

/// Numbers and words that stress a reader.
const ODD_NUMBERS: [&str; 22] = [
    "0",
    "-0",
    "-0.0",
    "1e999",
    "-1e999",
    "1e38",
    "3.5e38",
    "1e-46",
    "nan",
    "-nan",
    "inf",
    "+inf",
    "NaN",
    "Infinity",
    "9007199254740993",
    "18446744073709551616",
    "600",
    "600.0001",
    "5.000001",
    "0.0000001",
    "1_000",
    "0x10",
];

const TOKENS: [&str; 24] = [
    "{",
    "}",
    "[",
    "]",
    "[[",
    "]]",
    ",",
    ":",
    "=",
    "\"",
    "\n",
    " ",
    "\"tiers\"",
    "\"vowel\"",
    "tiers",
    "vowel",
    "start_s",
    "\"target\"",
    "\"a\"",
    "0.5",
    "-1",
    "1e999",
    "nan",
    "#",
];

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        1 => (any::<usize>(), 1usize..40).prop_map(|(at, len)| Edit::Delete { at, len }),
        1 => (any::<usize>(), 1usize..40).prop_map(|(at, len)| Edit::Duplicate { at, len }),
        1 => (any::<usize>(), prop::sample::select(TOKENS.to_vec()))
            .prop_map(|(at, t)| Edit::Insert { at, text: t.to_owned() }),
        1 => (any::<usize>(), "\\PC{0,6}").prop_map(|(at, text)| Edit::Insert { at, text }),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::SwapNumbers { a, b }),
        1 => (any::<usize>(), prop::sample::select(ODD_NUMBERS.to_vec()))
            .prop_map(|(which, w)| Edit::ReplaceNumber { which, with: w.to_owned() }),
        1 => (any::<usize>(), any::<f64>())
            .prop_map(|(which, x)| Edit::ReplaceNumber { which, with: format!("{x:e}") }),
        // Gentle edits, which often leave the file valid.
        3 => (any::<usize>(), 0.0f64..2.0)
            .prop_map(|(which, x)| Edit::ReplaceNumber { which, with: format!("{x}") }),
        1 => (any::<usize>(), prop::sample::select(vec![" ", "\n", "\t", "\r\n"]))
            .prop_map(|(at, t)| Edit::Insert { at, text: t.to_owned() }),
    ]
}

/// A value from `valid` nine times in ten, else one from `invalid`.
fn mostly(valid: &[f64], invalid: &[f64]) -> impl Strategy<Value = f64> {
    prop_oneof![
        9 => prop::sample::select(valid.to_vec()),
        1 => prop::sample::select(invalid.to_vec()),
    ]
}

/// Where a generated gesture starts after the previous one ends, s (negative: overlap).
fn gap() -> impl Strategy<Value = f64> {
    mostly(&[0.0, 0.0, 0.1, 0.3], &[-0.05, -1.0])
}

/// How long it lasts, s (zero and negative: refused; 700 s: beyond ten minutes).
fn duration() -> impl Strategy<Value = f64> {
    mostly(&[0.2, 0.35, 0.5], &[-0.1, 0.0, 700.0])
}

/// Its transition, s (negative and over 5 s: refused).
fn transition() -> impl Strategy<Value = f64> {
    mostly(&[0.0, 0.05, 0.075, 5.0], &[-0.01, 5.5])
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: props::cases(300),
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "tests/score_parser_props.proptest-regressions",
        ))),
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        check(NAMES, &String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn token_soup_never_panics(tokens in prop::collection::vec(prop::sample::select(TOKENS.to_vec()), 0..60)) {
        check(NAMES, &tokens.concat());
    }

    #[test]
    fn edited_valid_files_never_panic(
        seed in 0..SEEDS.len(),
        edits in prop::collection::vec(edit(), 1..5),
    ) {
        let (text, format) = SEEDS[seed];
        prop_assert!(parse(text, format, Path::new("seed"), NAMES).is_ok());
        let edited = edits.iter().fold(text.to_owned(), |t, e| apply(&t, e));
        check(NAMES, &edited);
    }

    #[test]
    fn a_tier_is_accepted_exactly_when_it_is_consistent(
        first in mostly(&[0.0, 0.2], &[-0.1]),
        steps in prop::collection::vec((gap(), duration(), transition()), 1..5),
        velum in any::<bool>(),
    ) {
        let mut gestures = Vec::new();
        let mut end = first;
        for (i, &(gap, duration, transition)) in steps.iter().enumerate() {
            let start = if i == 0 { first } else { end + gap };
            end = start + duration;
            gestures.push((start, end, transition));
        }
        let tier = if velum { Tier::Velum } else { Tier::Lips };
        let target = if velum { "0.5".to_owned() } else { "\"p\"".to_owned() };
        let rows: Vec<String> = gestures
            .iter()
            .map(|(s, e, t)| format!(
                "{{\"start_s\": {s:?}, \"end_s\": {e:?}, \"target\": {target}, \"transition_s\": {t:?}}}"
            ))
            .collect();
        let text = format!("{{\"tiers\": {{\"{}\": [\n{}\n]}}}}", tier.name(), rows.join(",\n"));
        // The rules of docs/scores.md, stated independently of the reader.
        let mut previous_end = f64::NEG_INFINITY;
        let mut consistent = true;
        for &(s, e, t) in &gestures {
            consistent &= s >= 0.0 && s < e && e <= 600.0 && (0.0..=5.0).contains(&t)
                && s >= previous_end;
            previous_end = e;
        }
        let accepted = check(NAMES, &text);
        prop_assert_eq!(accepted, consistent, "{}", text);
    }
}

#[test]
fn deep_nesting_and_long_inputs_are_refused_without_a_crash() {
    for depth in [200, 10_000, 100_000] {
        check(NAMES, &"[".repeat(depth));
        check(NAMES, &"{\"tiers\": ".repeat(depth));
        check(NAMES, &format!("x = {}", "[".repeat(depth)));
        check(NAMES, &"a = { b = ".repeat(depth));
    }
    check(
        NAMES,
        &format!(
            "{{\"tiers\": {{\"vowel\": [{{\"target\": \"{}\"}}]}}}}",
            "a".repeat(1 << 20)
        ),
    );
}

#[test]
fn more_gestures_than_a_tier_holds_are_refused_at_the_first_extra_one() {
    let n = tractus_synth::score_file::MAX_GESTURES_PER_TIER + 1;
    let rows: Vec<String> = (0..n)
        .map(|i| {
            format!(
                "{{\"start_s\": {}, \"end_s\": {}, \"target\": \"a\", \"transition_s\": 0.01}}",
                i as f64 * 0.1,
                i as f64 * 0.1 + 0.1
            )
        })
        .collect();
    let text = format!("{{\"tiers\": {{\"vowel\": [\n{}\n]}}}}", rows.join(",\n"));
    match parse(&text, Format::Json, Path::new("many.json"), NAMES) {
        Err(Error::Score { line, message, .. }) => {
            assert_eq!(line, n + 1, "{message}");
            assert!(message.contains(&format!("gesture {n}")), "{message}");
            assert!(message.contains("more than 4096 gestures"), "{message}");
        }
        other => panic!("{:?}", other.map(|_| ())),
    }
}
