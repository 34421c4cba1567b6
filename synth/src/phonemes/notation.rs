//! The phoneme notation: a text such as `aka`, `i k a`, `həˈlo` or `maniʃa` to the phonemes of
//! the front end ([`super::INVENTORY`]), with their length and stress marks (the syntax is in
//! the module doc of [`super`], "Text").

use super::{INVENTORY, Phoneme};
use crate::error::{Error, Result};

/// ASCII (and variant) spellings: `(spelling, IPA symbol)`.
pub const ALIASES: [(&str, &str); 10] = [
    ("sh", "ʃ"),
    ("ng", "ŋ"),
    ("ae", "æ"),
    ("aa", "ɑ"),
    ("@", "ə"),
    ("E", "ɛ"),
    ("O", "ɔ"),
    ("U", "ʊ"),
    ("V", "ʌ"),
    // The IPA letter script g, which IPA keyboards type.
    ("ɡ", "g"),
];

/// The inventory as a sentence for messages.
fn inventory_text() -> String {
    let list = |vowels: bool| {
        INVENTORY
            .iter()
            .filter(|p| p.is_vowel() == vowels)
            .map(|p| p.symbol)
            .collect::<Vec<_>>()
            .join(" ")
    };
    let aliases: Vec<String> = ALIASES
        .iter()
        .filter(|(a, _)| a.is_ascii())
        .map(|(a, s)| format!("{a}={s}"))
        .collect();
    format!(
        "the phonemes are: vowels {}; consonants {}; ASCII spellings {}",
        list(true),
        list(false),
        aliases.join(" ")
    )
}

fn phoneme(symbol: &str) -> Option<Phoneme> {
    let symbol = ALIASES
        .iter()
        .find(|(a, _)| *a == symbol)
        .map_or(symbol, |(_, s)| s);
    INVENTORY.iter().copied().find(|p| p.symbol == symbol)
}

/// `text` as an error shows it: cut short after 64 characters.
pub(super) fn shown(text: &str) -> String {
    match text.char_indices().nth(64) {
        Some((i, _)) => format!("{}…", &text[..i]),
        None => text.to_owned(),
    }
}

/// Most length marks counted on one phoneme.
pub const MAX_LENGTH_MARKS: u8 = 8;

/// Stress marks: IPA primary `ˈ` and secondary `ˌ`, and ASCII `'`. Each stands before the
/// syllable it stresses; with any in the text, the syllables without one are unstressed
/// ([`durations`]).
pub const STRESS_MARKS: [char; 3] = ['ˈ', 'ˌ', '\''];

/// Appends `p`; a vowel takes the stress mark that waits for it.
fn push(out: &mut Vec<Phoneme>, mut p: Phoneme, stress_at: &mut Option<usize>) {
    if p.is_vowel() && stress_at.take().is_some() {
        p.stress_mark = true;
    }
    out.push(p);
}

/// The phonemes of `text`.
pub fn parse(text: &str) -> Result<Vec<Phoneme>> {
    let err = |message: String| Error::Phonemes {
        text: shown(text),
        message,
    };
    let chars: Vec<char> = text.chars().collect();
    let mut out: Vec<Phoneme> = Vec::new();
    // The character of a stress mark that waits for its syllable's vowel.
    let mut stress_at: Option<usize> = None;
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() || c == '-' {
            i += 1;
            continue;
        }
        if STRESS_MARKS.contains(&c) {
            if let Some(at) = stress_at {
                return Err(err(format!(
                    "the stress mark at character {} is followed by another at character {} \
                     before a vowel",
                    at + 1,
                    i + 1
                )));
            }
            stress_at = Some(i);
            i += 1;
            continue;
        }
        if c == 'ː' || c == ':' {
            match out.last_mut() {
                Some(p) if i > 0 && !chars[i - 1].is_whitespace() && chars[i - 1] != '-' => {
                    p.length = p.length.saturating_add(1).min(MAX_LENGTH_MARKS);
                }
                _ => {
                    return Err(err(format!(
                        "the length mark `{c}` at character {} follows no phoneme",
                        i + 1
                    )));
                }
            }
            i += 1;
            continue;
        }
        if let Some(&next) = chars.get(i + 1) {
            let pair: String = [c, next].iter().collect();
            if let Some(p) = phoneme(&pair) {
                push(&mut out, p, &mut stress_at);
                i += 2;
                continue;
            }
        }
        match phoneme(c.encode_utf8(&mut [0; 4])) {
            Some(p) => push(&mut out, p, &mut stress_at),
            None => {
                let lower: String = c.to_lowercase().collect();
                let hint = if lower != c.to_string() && phoneme(&lower).is_some() {
                    format!(" (phonemes are lower case: `{lower}`)")
                } else {
                    String::new()
                };
                return Err(err(format!(
                    "unknown phoneme `{c}` at character {}{hint}; {}",
                    i + 1,
                    inventory_text()
                )));
            }
        }
        i += 1;
    }
    if let Some(at) = stress_at {
        return Err(err(format!(
            "the stress mark at character {} is followed by no vowel",
            at + 1
        )));
    }
    if out.is_empty() {
        return Err(err(format!("no phonemes to say; {}", inventory_text())));
    }
    Ok(out)
}
