//! A posture library of names for tests: the phoneme front end's inventory (the vowels by their
//! IPA symbols, the consonant constrictions) and the glottal settings.
//!
//! Include it with `#[path = "support/postures.rs"] mod postures;`.

#![allow(dead_code)]

/// The names, posture `i` being `NAMES[i]`.
pub const NAMES: &[&str] = &tractus_synth::phonemes::POSTURE_NAMES;
