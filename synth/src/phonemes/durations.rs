//! Segment durations by rule, after Klatt (1979), "Synthesis by rule of segmental durations in
//! English sentences" (in Lindblom & Öhman, eds., *Frontiers of Speech Communication Research*,
//! Academic Press, pp. 287–299; the rules as used in MITalk, Allen, Hunnicutt & Klatt 1987,
//! *From Text to Speech*, ch. 9).
//!
//! Each segment has an inherent duration INHDUR (its duration in a stressed, phrase-final-free
//! reference context) and a minimum MINDUR below which no rule compresses it
//! ([`inherent_and_minimum_ms`]). Every rule that applies multiplies a percentage PRCNT (from
//! 100) by its PRCNT1, and
//!
//! ```text
//! DUR = (INHDUR − MINDUR) · PRCNT / 100 + MINDUR
//! ```
//!
//! so that only the compressible part above the minimum shrinks or grows. The rules applied here,
//! numbered as in the paper, with its percentages:
//!
//! - **2, clause-final lengthening**, 140: the vowel of the phrase's last syllable and any
//!   consonant after it.
//! - **3, non-phrase-final shortening**, 60: a vowel not in the phrase's last syllable.
//! - **4, non-word-final shortening**, 85: a vowel not in the word's last syllable.
//! - **5, polysyllabic shortening**, 80: a vowel in a word of more than one syllable.
//! - **6, non-initial consonant shortening**, 85: a consonant not at the start of its word.
//! - **7, unstressed shortening**: an unstressed segment's MINDUR is halved, and PRCNT1 is 50
//!   for a vowel inside the word, 70 for one in the word's last syllable and 70 for a
//!   consonant of an unstressed syllable.
//! - **9, postvocalic context of vowels** (a vowel followed by a consonant of its word): 160
//!   before a voiced fricative (v z), 120 before a voiced plosive (b d g), 85 before a nasal
//!   (m n ŋ), 70 before a voiceless plosive (p t k), 100 before the others; 120 for a vowel that
//!   ends its word and the phrase (an open final syllable). Klatt finds the effect largest at
//!   the phrase boundary and smaller before it; here it applies in full in the phrase's last
//!   syllable and at half strength (PRCNT1 = 100 + (PRCNT1 − 100) / 2) in the others.
//! - **10, shortening in clusters**: a vowel followed by a vowel 120, a vowel preceded by a
//!   vowel 70; a consonant between two consonants 50, a consonant beside one consonant 70.
//! - **11, lengthening by aspiration**: a stressed vowel or sonorant after a voiceless plosive
//!   lasts 25 ms longer (the aspiration belongs to it).
//!
//! Not applied: rule 1 (pauses between clauses: an utterance here is one phrase) and rule 8
//! (emphasis: the text has no mark for it).
//!
//! What the text tells: the phoneme front end gives these rules one phrase at a time (phrase
//! breaks split the text), each taken as one word (word breaks do not reach them). Each vowel is a syllable's nucleus; a single
//! consonant between vowels opens the next syllable, of two or more the first closes the
//! previous one (the others open the next); consonants before the first vowel open the first
//! syllable, those after the last close the last. A text with stress marks (`ˈ ˌ '`) stresses
//! the marked syllables only; in one without, the syllables of \[ə\] are unstressed and all
//! others stressed.

use super::{Kind, Phoneme};

/// Klatt's (1979) inherent and minimum durations, ms, of a segment of the inventory (`None`
/// for any other symbol). The vowel `a`, which the posture library makes as an open back vowel,
/// takes \[ɑ\]'s. Where his table has no segment of the inventory:
/// - \[ɚ\] takes \[ɝ\]'s (it is the unstressed ɝ: rule 7 shortens it);
/// - an affricate is its closure, Klatt's \[t\] (75/50), then its frication, his CH or JH
///   (70/50): 145/100;
/// - the flap: Klatt's DX is 20 ms inherent and minimum alike; here 25/20, the about 25 ms of a
///   flap's closure (Zue & Laferriere 1979, "Acoustic study of medial /t, d/ in American
///   English", JASA 66:1039–1050), so that the rules have a part to compress;
/// - \[ʔ\] takes Klatt's \[t\] (75/50), the stop it replaces in English;
/// - the syllabic \[n̩ l̩\] take \[ɝ\]'s (180/80), a syllabic sonorant's nucleus as \[ɝ\] is.
pub fn inherent_and_minimum_ms(symbol: &str) -> Option<(f64, f64)> {
    Some(match symbol {
        "ɪ" => (135.0, 40.0),
        "ɝ" | "ɚ" => (180.0, 80.0),
        "aɪ" => (250.0, 150.0),
        "aʊ" => (240.0, 100.0),
        "ɔɪ" => (280.0, 150.0),
        "eɪ" => (180.0, 100.0),
        "oʊ" => (220.0, 80.0),
        "θ" => (90.0, 60.0),
        "ð" => (50.0, 30.0),
        "ʒ" => (70.0, 40.0),
        "tʃ" | "dʒ" => (145.0, 100.0),
        "ɹ" => (80.0, 30.0),
        "w" => (80.0, 60.0),
        "j" => (80.0, 40.0),
        "ɾ" => (25.0, 20.0),
        "ʔ" => (75.0, 50.0),
        "n\u{329}" | "l\u{329}" => (180.0, 80.0),
        "i" => (155.0, 55.0),
        "e" => (180.0, 100.0),
        "ɛ" => (150.0, 70.0),
        "æ" => (230.0, 80.0),
        "a" | "ɑ" => (240.0, 100.0),
        "ɔ" => (240.0, 100.0),
        "o" => (220.0, 80.0),
        "u" => (210.0, 70.0),
        "ʊ" => (160.0, 60.0),
        "ʌ" => (140.0, 60.0),
        "ə" => (120.0, 60.0),
        "p" => (90.0, 50.0),
        "b" => (85.0, 60.0),
        "m" => (70.0, 60.0),
        "f" => (100.0, 80.0),
        "v" => (60.0, 40.0),
        "t" => (75.0, 50.0),
        "d" => (75.0, 50.0),
        "n" => (60.0, 50.0),
        "s" => (105.0, 60.0),
        "z" => (75.0, 40.0),
        "ʃ" => (105.0, 80.0),
        "l" => (80.0, 40.0),
        "k" => (80.0, 60.0),
        "g" => (80.0, 60.0),
        "ŋ" => (95.0, 60.0),
        "h" => (80.0, 20.0),
        _ => return None,
    })
}

/// The durations of a segment outside the table, ms: Klatt's \[l\] (every phoneme of the
/// inventory is in the table; a test checks it).
const UNLISTED_MS: (f64, f64) = (80.0, 40.0);

/// Lengthening of a stressed vowel or sonorant after a voiceless plosive (rule 11), ms.
pub const ASPIRATION_MS: f64 = 25.0;

/// The manner classes rule 9 tells apart.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Manner {
    VoicedFricative,
    VoicedPlosive,
    Nasal,
    VoicelessPlosive,
    Other,
}

fn manner(symbol: &str) -> Manner {
    match symbol {
        "v" | "z" | "ð" | "ʒ" => Manner::VoicedFricative,
        "b" | "d" | "g" => Manner::VoicedPlosive,
        "m" | "n" | "ŋ" => Manner::Nasal,
        "p" | "t" | "k" => Manner::VoicelessPlosive,
        _ => Manner::Other,
    }
}

/// Sonorants other than vowels, which rule 11 lengthens after a voiceless plosive.
fn is_sonorant_consonant(symbol: &str) -> bool {
    matches!(
        symbol,
        "m" | "n" | "ŋ" | "l" | "ɹ" | "w" | "j" | "n\u{329}" | "l\u{329}"
    )
}

/// Each phoneme's syllable (0-based) and the number of syllables, by the module doc's
/// syllabification. Without a vowel every phoneme is in syllable 0 of 1.
fn syllables(phonemes: &[Phoneme]) -> (Vec<usize>, usize) {
    let nuclei: Vec<usize> = (0..phonemes.len())
        .filter(|&i| phonemes[i].is_nucleus())
        .collect();
    let count = nuclei.len().max(1);
    let mut syllable = vec![0; phonemes.len()];
    for (s, pair) in nuclei.windows(2).enumerate() {
        let (a, b) = (pair[0], pair[1]);
        let consonants = b - a - 1;
        // The first of two or more consonants closes syllable s; a lone one opens s + 1.
        let coda = usize::from(consonants >= 2);
        for (k, slot) in syllable.iter_mut().enumerate().take(b).skip(a + 1) {
            *slot = if k - a <= coda { s } else { s + 1 };
        }
    }
    for (k, &n) in nuclei.iter().enumerate() {
        syllable[n] = k;
    }
    if let Some(&last) = nuclei.last() {
        for slot in syllable.iter_mut().skip(last + 1) {
            *slot = nuclei.len() - 1;
        }
    }
    (syllable, count)
}

/// Klatt's duration of each of `phonemes`, ms, spoken as one word and one phrase (module doc).
pub fn durations_ms(phonemes: &[Phoneme]) -> Vec<f64> {
    let (syllable, count) = syllables(phonemes);
    let last_syllable = count - 1;
    // With stress marks, the marked syllables are stressed; without, all but those of [ə].
    let marked = phonemes.iter().any(|p| p.stress_mark);
    let mut stressed = vec![true; count];
    for (i, p) in phonemes.iter().enumerate() {
        if p.is_nucleus() {
            // [ɚ] and the syllabic consonants are unstressed as [ə] is.
            stressed[syllable[i]] = if marked {
                p.stress_mark
            } else {
                p.is_vowel() && !matches!(p.symbol, "ə" | "ɚ")
            };
        }
    }
    let is_vowel = |i: usize| phonemes.get(i).is_some_and(Phoneme::is_nucleus);
    let is_consonant = |i: usize| phonemes.get(i).is_some_and(|p| !p.is_nucleus());
    let mut out = Vec::with_capacity(phonemes.len());
    for (i, p) in phonemes.iter().enumerate() {
        let (inherent, mut minimum) = inherent_and_minimum_ms(p.symbol).unwrap_or(UNLISTED_MS);
        let s = syllable[i];
        let phrase_final = s == last_syllable;
        let mut percent = 100.0;
        let mut apply = |prcnt1: f64| percent *= prcnt1 / 100.0;
        let vowel = p.is_nucleus();
        // Rule 2: the last syllable's vowel and the consonants after it.
        let after_last_vowel = !phonemes[i + 1..].iter().any(Phoneme::is_nucleus)
            && phonemes[..i].iter().any(Phoneme::is_nucleus);
        if phrase_final && (vowel || after_last_vowel) {
            apply(140.0);
        }
        if vowel {
            // Rules 3 and 4: one word, one phrase, so both follow the last syllable.
            if !phrase_final {
                apply(60.0);
                apply(85.0);
            }
            // Rule 5.
            if count > 1 {
                apply(80.0);
            }
        } else if i > 0 {
            // Rule 6.
            apply(85.0);
        }
        // Rule 7.
        if !stressed[s] {
            minimum /= 2.0;
            apply(match (vowel, phrase_final) {
                (true, false) => 50.0,
                _ => 70.0,
            });
        }
        // Rule 9.
        if vowel {
            let context = match phonemes.get(i + 1) {
                Some(next) if !next.is_nucleus() => match manner(next.symbol) {
                    Manner::VoicedFricative => 160.0,
                    Manner::VoicedPlosive => 120.0,
                    Manner::Nasal => 85.0,
                    Manner::VoicelessPlosive => 70.0,
                    Manner::Other => 100.0,
                },
                Some(_) => 100.0,
                None => 120.0,
            };
            apply(if phrase_final {
                context
            } else {
                100.0 + (context - 100.0) / 2.0
            });
        }
        // Rule 10.
        if vowel {
            if is_vowel(i + 1) {
                apply(120.0);
            }
            if i > 0 && is_vowel(i - 1) {
                apply(70.0);
            }
        } else {
            let before = i > 0 && is_consonant(i - 1);
            let after = is_consonant(i + 1);
            if before && after {
                apply(50.0);
            } else if before || after {
                apply(70.0);
            }
        }
        let mut ms = (inherent - minimum) * percent / 100.0 + minimum;
        // Rule 11.
        let after_voiceless_plosive = i > 0
            && matches!(phonemes[i - 1].kind, Kind::Consonant { .. })
            && manner(phonemes[i - 1].symbol) == Manner::VoicelessPlosive;
        if after_voiceless_plosive && stressed[s] && (vowel || is_sonorant_consonant(p.symbol)) {
            ms += ASPIRATION_MS;
        }
        out.push(ms);
    }
    out
}
