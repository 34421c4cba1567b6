//! The checks both the property tests and the fuzz target run on the score reader: what it
//! accepts satisfies the score invariants and reads back equal after writing in both formats;
//! what it refuses is a located score error; nothing panics.
//!
//! Include it with `#[path = "support/score_check.rs"] mod score_check;`.

#![allow(dead_code)]

use std::path::Path;
use tractus_core::score::{MAX_DURATION_S, MAX_TRANSITION_S, TIERS, Target, Tier};
use tractus_synth::Error;
use tractus_synth::score_file::{CONTOURS, Format, HostScore, parse, to_json, to_toml};

/// The invariants of every score the reader accepts.
pub fn assert_invariants(s: &HostScore, names: &[&str]) {
    assert!(!s.is_empty());
    for tier in TIERS {
        let mut previous_end = 0.0f32;
        for g in s.gestures(tier) {
            for t in [g.start_s, g.end_s, g.transition_s] {
                assert!(t.is_finite() && t >= 0.0, "{tier:?} {g:?}");
            }
            assert!(g.start_s < g.end_s, "{tier:?} {g:?}");
            assert!(g.start_s >= previous_end, "{tier:?} ordered and disjoint");
            assert!(g.end_s <= MAX_DURATION_S);
            assert!(g.transition_s <= MAX_TRANSITION_S);
            previous_end = g.end_s;
            match g.target {
                Target::Posture(id) => assert!((id.0 as usize) < names.len()),
                Target::Value(v) => {
                    let max = tier.max_value().expect("a value only on velum and glottis");
                    assert!(v.is_finite() && (0.0..=max).contains(&v), "{v}");
                }
                Target::Tract(tt) => {
                    assert!(!tt.is_empty(), "{tt:?}");
                    for (var, x) in tt.iter() {
                        let (lo, hi) = tractus_core::score::tract_range(var);
                        assert!(
                            tractus_core::score::tier_sets(tier, var),
                            "{tier:?} {var:?}"
                        );
                        assert!(x.is_finite() && (lo..=hi).contains(&x), "{var:?} {x}");
                    }
                    assert!(tt.weight > 0.0 && tt.damping > 0.0, "{tt:?}");
                }
                Target::Acoustic(at) => {
                    assert_eq!(tier, Tier::Vowel, "{at:?}");
                    assert!(!at.is_empty(), "{at:?}");
                    for (n, x, w) in at.iter() {
                        let (lo, hi) = tractus_core::score::formant_range(n);
                        assert!(x.is_finite() && (lo..=hi).contains(&x), "F{} {x}", n + 1);
                        assert!(w > 0.0, "{at:?}");
                    }
                    assert!(at.damping > 0.0, "{at:?}");
                }
            }
        }
    }
    for contour in CONTOURS {
        let (min, max) = contour.range();
        let mut previous = 0.0f32;
        for bp in s.breakpoints(contour) {
            assert!(bp.t_s.is_finite() && bp.t_s >= previous && bp.t_s <= MAX_DURATION_S);
            assert!(bp.value.is_finite() && (min..=max).contains(&bp.value));
            previous = bp.t_s;
        }
    }
}

/// Reads `text` in both formats: a refusal must be a located score error, an acceptance a
/// consistent score that survives writing in both formats. Returns whether either accepted.
pub fn check(names: &[&str], text: &str) -> bool {
    let mut accepted = false;
    for format in [Format::Json, Format::Toml] {
        match parse(text, format, Path::new("p.score"), names) {
            Ok(s) => {
                accepted = true;
                assert_invariants(&s, names);
                let json = to_json(&*s, names).unwrap();
                let toml_text = to_toml(&*s, names).unwrap();
                assert_eq!(
                    parse(&json, Format::Json, Path::new("j"), names).unwrap(),
                    s
                );
                assert_eq!(
                    parse(&toml_text, Format::Toml, Path::new("t"), names).unwrap(),
                    s
                );
            }
            Err(Error::Score {
                line,
                column,
                message,
                ..
            }) => {
                assert!(line >= 1 && column >= 1 && !message.is_empty());
                assert!(line <= text.lines().count().max(1) + 1, "{line}: {message}");
            }
            Err(e) => panic!("not a score error: {e}"),
        }
    }
    accepted
}
