//! The phoneme notations: a text such as `aka`, `həˈlo | ˈmæsk`, X-SAMPA `h@"lo` or ARPAbet
//! `HH AH0 L OW1` to the phonemes of the front end ([`super::INVENTORY`]), with their length,
//! stress, syllables, words and phrases.
//!
//! ## IPA (the default)
//! IPA symbols, optionally separated by hyphens (`ma-na`), and ASCII spellings for the symbols
//! that are hard to type ([`ALIASES`]). The text is cut into symbols by the longest match among
//! the inventory's symbols and the spellings, so `tʃ` is one affricate and `sh` is \[ʃ\]; a hyphen
//! separates what would otherwise join (`s-h`). Marks:
//!
//! - `ˈ` (or `'`) before a syllable gives it primary stress, `ˌ` secondary. With any stress mark
//!   in the text, the syllables without one are unstressed; without any, every vowel but \[ə\]
//!   is stressed ([`super::durations`]). A primary stress carries a pitch accent
//!   ([`super::prosody`]); in a text without marks the first stressed vowel of each phrase does.
//! - `ː` (or `:`) after a phoneme adds a hold (`aː` is held twice as long, `akːa` a geminate).
//! - `.` is a syllable break (`ak.sa`), a space a word break.
//! - `|` is a minor phrase break (a short pause, a continuation rise), `‖` (or `||`) a major one
//!   (a long pause, a final fall). `↗` or `↘` before a break or at the end gives the phrase a
//!   final rise (a question) or fall.
//! - `ʰ` after a voiceless stop is accepted and changes nothing: English aspirates them anyway.
//!
//! ## X-SAMPA (`--sampa`)
//! Wells' (1995) ASCII transcription of the IPA ([`SAMPA`]): `S` \[ʃ\], `Z` \[ʒ\], `T` \[θ\], `D`
//! \[ð\], `N` \[ŋ\], `r\` \[ɹ\], `@` \[ə\], ``3` `` \[ɝ\], ``@` `` \[ɚ\], `I` \[ɪ\], `U` \[ʊ\], `{`
//! \[æ\], `?` \[ʔ\], `4` \[ɾ\], `n=` \[n̩\], `tS` \[tʃ\], … Stress `"` (primary) and `%`
//! (secondary), length `:`, syllable `.`, words by spaces, breaks `|` and `||`, tunes `<R>`
//! (rise) and `<F>` (fall), aspiration `_h`.
//!
//! ## ARPAbet (`--arpabet`)
//! The CMU Pronouncing Dictionary's symbols, separated by spaces, a vowel's stress in its digit:
//! 1 primary, 2 secondary, 0 unstressed (`HH AH0 L OW1`; [`ARPABET`]: `AH0` is \[ə\], `AH1`
//! \[ʌ\], `ER0` \[ɚ\], `ER1` \[ɝ\]). `#` is a word break, `,` or `|` a minor break, `.` `!` or
//! `||` a major one, `?` a major one with a final rise.
//!
//! ## Errors
//! Every symbol the notation does not know is reported at once, with its position (1-based, in
//! characters) and a hint right for the notation (an X-SAMPA `S` given as IPA is answered that
//! `--sampa` reads it as \[ʃ\]). A symbol of the notation whose phoneme the inventory lacks is
//! named as such.

use super::{INVENTORY, Phoneme};
use crate::error::{Error, Result};

/// The notation of a phoneme text.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Notation {
    /// IPA with the ASCII spellings of [`ALIASES`].
    #[default]
    Ipa,
    /// X-SAMPA.
    Sampa,
    /// ARPAbet, as in the CMU Pronouncing Dictionary.
    Arpabet,
}

/// How long a phrase break pauses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pause {
    /// A minor break (`|`, a comma): [`super::prosody::MINOR_PAUSE_S`].
    Minor,
    /// A major break (`‖`, a full stop): [`super::prosody::MAJOR_PAUSE_S`].
    Major,
}

/// The tune that ends a phrase: its phrase accent and boundary tone after Pierrehumbert (1980)
/// ([`super::prosody`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tune {
    /// L-L%: the declarative's final fall (`.`, `!`, `‖`, the end of the text).
    Fall,
    /// H-H%: the question's final rise (`?`, `↗`).
    Rise,
    /// L-H%: the continuation rise of a phrase inside a sentence (`,`, `|`).
    Continuation,
}

/// The end of a phrase: the pause after it and its tune.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Boundary {
    /// The pause that follows (none after the last phrase).
    pub pause: Pause,
    /// The phrase's final tune.
    pub tune: Tune,
}

/// Where a phoneme stands in the text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Marks {
    /// Its stress mark is primary (`ˈ`, `'`, X-SAMPA `"`, ARPAbet 1): its syllable carries a
    /// pitch accent. Set on the syllable's vowel.
    pub primary: bool,
    /// It begins a word: the first phoneme, or the first after a space or a phrase break.
    pub word_start: bool,
    /// It begins a word, or a syllable break (`.`) stands right before it.
    pub syllable_start: bool,
    /// It ends a phrase: a break follows it, or the text ends.
    pub boundary: Option<Boundary>,
}

impl Marks {
    /// A phoneme inside a word, syllable and phrase, without a primary stress.
    pub const NONE: Marks = Marks {
        primary: false,
        word_start: false,
        syllable_start: false,
        boundary: None,
    };
}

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

/// X-SAMPA spellings (Wells 1995): `(X-SAMPA, IPA)`. The lower-case letters that are the same in
/// both (p b m f v t d n s z l k g h i e a o u w j) are taken as they are.
pub const SAMPA: [(&str, &str); 28] = [
    ("E", "ɛ"),
    ("{", "æ"),
    ("A", "ɑ"),
    ("O", "ɔ"),
    ("U", "ʊ"),
    ("V", "ʌ"),
    ("@", "ə"),
    ("I", "ɪ"),
    ("3`", "ɝ"),
    ("@`", "ɚ"),
    ("aI", "aɪ"),
    ("aU", "aʊ"),
    ("OI", "ɔɪ"),
    ("eI", "eɪ"),
    ("oU", "oʊ"),
    ("r\\", "ɹ"),
    ("T", "θ"),
    ("D", "ð"),
    ("S", "ʃ"),
    ("Z", "ʒ"),
    ("tS", "tʃ"),
    ("dZ", "dʒ"),
    ("N", "ŋ"),
    ("?", "ʔ"),
    ("4", "ɾ"),
    ("n=", "n\u{329}"),
    ("l=", "l\u{329}"),
    ("g", "g"),
];

/// The letters X-SAMPA and IPA write alike.
const SAMPA_AS_IS: [&str; 21] = [
    "p", "b", "m", "f", "v", "t", "d", "n", "s", "z", "l", "k", "g", "h", "i", "e", "a", "o", "u",
    "w", "j",
];

/// ARPAbet (CMU Pronouncing Dictionary) symbols: `(ARPAbet, IPA, IPA when unstressed)`. Only
/// `AH` and `ER` change with stress: `AH0` is \[ə\], `ER0` \[ɚ\].
pub const ARPABET: [(&str, &str, &str); 39] = [
    ("AA", "ɑ", "ɑ"),
    ("AE", "æ", "æ"),
    ("AH", "ʌ", "ə"),
    ("AO", "ɔ", "ɔ"),
    ("AW", "aʊ", "aʊ"),
    ("AY", "aɪ", "aɪ"),
    ("EH", "ɛ", "ɛ"),
    ("ER", "ɝ", "ɚ"),
    ("EY", "eɪ", "eɪ"),
    ("IH", "ɪ", "ɪ"),
    ("IY", "i", "i"),
    ("OW", "oʊ", "oʊ"),
    ("OY", "ɔɪ", "ɔɪ"),
    ("UH", "ʊ", "ʊ"),
    ("UW", "u", "u"),
    ("B", "b", "b"),
    ("CH", "tʃ", "tʃ"),
    ("D", "d", "d"),
    ("DH", "ð", "ð"),
    ("F", "f", "f"),
    ("G", "g", "g"),
    ("HH", "h", "h"),
    ("JH", "dʒ", "dʒ"),
    ("K", "k", "k"),
    ("L", "l", "l"),
    ("M", "m", "m"),
    ("N", "n", "n"),
    ("NG", "ŋ", "ŋ"),
    ("P", "p", "p"),
    ("R", "ɹ", "ɹ"),
    ("S", "s", "s"),
    ("SH", "ʃ", "ʃ"),
    ("T", "t", "t"),
    ("TH", "θ", "θ"),
    ("V", "v", "v"),
    ("W", "w", "w"),
    ("Y", "j", "j"),
    ("Z", "z", "z"),
    ("ZH", "ʒ", "ʒ"),
];

/// The stress of an ARPAbet vowel from its digit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArpabetStress {
    /// No digit.
    Unmarked,
    /// 0.
    Unstressed,
    /// 1.
    Primary,
    /// 2.
    Secondary,
}

/// The IPA symbol of ARPAbet `symbol` (letters only) at `stress`, if ARPAbet has it.
pub fn arpabet_ipa(symbol: &str, stress: ArpabetStress) -> Option<&'static str> {
    ARPABET
        .iter()
        .find(|(a, ..)| *a == symbol)
        .map(|&(_, s, u)| {
            if stress == ArpabetStress::Unstressed {
                u
            } else {
                s
            }
        })
}

/// Whether ARPAbet `symbol` is a vowel (takes a stress digit).
fn arpabet_is_vowel(symbol: &str) -> bool {
    ARPABET
        .iter()
        .position(|(a, ..)| *a == symbol)
        .is_some_and(|i| i < 15)
}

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

/// The symbols of the inventory, as a sentence for messages.
fn symbols_text(notation: Notation) -> String {
    match notation {
        Notation::Ipa => inventory_text(),
        Notation::Sampa => {
            let known: Vec<String> = SAMPA
                .iter()
                .filter(|(_, s)| in_inventory(s))
                .map(|(a, s)| format!("{a}={s}"))
                .collect();
            format!(
                "X-SAMPA is case-sensitive; it writes {} as IPA does, and {}",
                SAMPA_AS_IS
                    .iter()
                    .copied()
                    .filter(|s| in_inventory(s))
                    .collect::<Vec<_>>()
                    .join(" "),
                known.join(" ")
            )
        }
        Notation::Arpabet => {
            let known: Vec<&str> = ARPABET
                .iter()
                .filter(|(_, s, u)| in_inventory(s) || in_inventory(u))
                .map(|(a, ..)| *a)
                .collect();
            format!(
                "the ARPAbet symbols of the inventory are {} (upper case, vowels with a stress \
                 digit 0, 1 or 2, separated by spaces)",
                known.join(" ")
            )
        }
    }
}

/// Whether the inventory has IPA `symbol`.
pub(super) fn in_inventory(symbol: &str) -> bool {
    INVENTORY.iter().any(|p| p.symbol == symbol)
}

fn phoneme(symbol: &str) -> Option<Phoneme> {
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

/// Stress marks: IPA primary `ˈ` and secondary `ˌ`, and ASCII `'` (primary). Each stands before
/// the syllable it stresses; with any in the text, the syllables without one are unstressed
/// ([`super::durations`]).
pub const STRESS_MARKS: [char; 3] = ['ˈ', 'ˌ', '\''];

/// Builds the phonemes of a text mark by mark, collecting every error.
struct Builder {
    out: Vec<Phoneme>,
    /// A stress mark that waits for its syllable's vowel: its position and whether primary.
    stress: Option<(usize, bool)>,
    word_start: bool,
    syllable_start: bool,
    /// A tune mark (`↗ ↘`, `<R> <F>`) that waits for the end of its phrase.
    tune: Option<Tune>,
    /// The unknown symbols, each with its position and hint.
    unknown: Vec<String>,
    /// The symbols whose phonemes the inventory does not have yet, each with its position.
    missing: Vec<String>,
    /// The other errors.
    errors: Vec<String>,
}

impl Builder {
    fn new() -> Builder {
        Builder {
            out: Vec::new(),
            stress: None,
            word_start: true,
            syllable_start: true,
            tune: None,
            unknown: Vec::new(),
            missing: Vec::new(),
            errors: Vec::new(),
        }
    }

    /// Appends the phoneme of IPA `symbol`, at character `at` (0-based) of the text.
    fn symbol(&mut self, symbol: &str, spelled: &str, at: usize) {
        let Some(mut p) = phoneme(symbol) else {
            self.missing
                .push(format!("`{spelled}` at character {} ([{symbol}])", at + 1));
            return;
        };
        if p.is_vowel()
            && let Some((_, primary)) = self.stress.take()
        {
            p.stress_mark = true;
            p.marks.primary = primary;
        }
        p.marks.word_start = std::mem::take(&mut self.word_start);
        p.marks.syllable_start = std::mem::take(&mut self.syllable_start) || p.marks.word_start;
        self.out.push(p);
    }

    fn stress(&mut self, primary: bool, at: usize) {
        if let Some((before, _)) = self.stress {
            self.errors.push(format!(
                "the stress mark at character {} is followed by another at character {} before \
                 a vowel",
                before + 1,
                at + 1
            ));
        }
        self.stress = Some((at, primary));
    }

    /// A length mark `c` at `at`; `attached` if it follows a phoneme directly.
    fn length(&mut self, c: &str, at: usize, attached: bool) {
        match self.out.last_mut() {
            Some(p) if attached => p.length = p.length.saturating_add(1).min(MAX_LENGTH_MARKS),
            _ => self.errors.push(format!(
                "the length mark `{c}` at character {} follows no phoneme",
                at + 1
            )),
        }
    }

    fn word_break(&mut self) {
        self.word_start = true;
        self.syllable_start = true;
    }

    fn syllable_break(&mut self) {
        self.syllable_start = true;
    }

    fn tune(&mut self, tune: Tune) {
        self.tune = Some(tune);
    }

    /// A phrase break `mark` at `at`, of `pause` with the tune `tune` unless a tune mark gave one.
    fn phrase_break(&mut self, mark: &str, at: usize, pause: Pause, tune: Tune) {
        let tune = self.tune.take().unwrap_or(tune);
        match self.out.last_mut() {
            Some(p) if p.marks.boundary.is_none() => {
                p.marks.boundary = Some(Boundary { pause, tune });
            }
            Some(_) => self.errors.push(format!(
                "the phrase break `{mark}` at character {} follows another break",
                at + 1
            )),
            None => self.errors.push(format!(
                "the phrase break `{mark}` at character {} follows no phoneme",
                at + 1
            )),
        }
        self.word_break();
    }

    fn finish(mut self, text: &str, notation: Notation) -> Result<Vec<Phoneme>> {
        if let Some((at, _)) = self.stress {
            self.errors.push(format!(
                "the stress mark at character {} is followed by no vowel",
                at + 1
            ));
        }
        let tune = self.tune.take();
        match self.out.last_mut() {
            Some(p) => {
                // The last phrase ends with the text, with its own tune or a fall.
                let given = p.marks.boundary.map(|b| b.tune);
                p.marks.boundary = Some(Boundary {
                    pause: Pause::Major,
                    tune: tune.or(given).unwrap_or(Tune::Fall),
                });
            }
            None if self.unknown.is_empty()
                && self.missing.is_empty()
                && self.errors.is_empty() =>
            {
                self.errors
                    .push(format!("no phonemes to say; {}", symbols_text(notation)));
            }
            None => {}
        }
        let mut parts = Vec::new();
        if !self.unknown.is_empty() {
            let what = if self.unknown.len() == 1 {
                "unknown phoneme"
            } else {
                "unknown phonemes"
            };
            parts.push(format!(
                "{what} {}; {}",
                self.unknown.join(", "),
                symbols_text(notation)
            ));
        }
        if !self.missing.is_empty() {
            parts.push(format!(
                "not in the inventory yet: {}",
                self.missing.join(", ")
            ));
        }
        parts.extend(self.errors);
        if parts.is_empty() {
            Ok(self.out)
        } else {
            Err(Error::Phonemes {
                text: shown(text),
                message: parts.join("; "),
            })
        }
    }
}

/// The longest spelling of `table` that `chars[i..]` starts with: `(IPA, length in chars)`.
fn longest<'a>(
    chars: &[char],
    i: usize,
    table: impl Iterator<Item = (&'a str, &'a str)>,
) -> Option<(&'a str, usize)> {
    let mut best: Option<(&str, usize)> = None;
    for (spelling, ipa) in table {
        let n = spelling.chars().count();
        let matches = n > 0
            && chars.len() >= i + n
            && spelling.chars().zip(&chars[i..]).all(|(a, &b)| a == b);
        if matches && best.is_none_or(|(_, m)| n > m) {
            best = Some((ipa, n));
        }
    }
    best
}

/// The IPA spellings: the inventory's symbols and [`ALIASES`].
fn ipa_spellings() -> impl Iterator<Item = (&'static str, &'static str)> {
    INVENTORY
        .iter()
        .map(|p| (p.symbol, p.symbol))
        .chain(ALIASES.iter().copied())
        // The tie bar of the affricates, which IPA keyboards may type.
        .chain([("t\u{361}ʃ", "tʃ"), ("d\u{361}ʒ", "dʒ"), ("ɜ\u{2de}", "ɝ")])
}

/// The X-SAMPA spellings: [`SAMPA`] and the letters written as in IPA.
fn sampa_spellings() -> impl Iterator<Item = (&'static str, &'static str)> {
    SAMPA
        .iter()
        .copied()
        .chain(SAMPA_AS_IS.iter().map(|&s| (s, s)))
}

/// The phonemes of IPA `text` (module doc).
pub fn parse(text: &str) -> Result<Vec<Phoneme>> {
    parse_in(text, Notation::Ipa)
}

/// The phonemes of `text` in `notation` (module doc).
pub fn parse_in(text: &str, notation: Notation) -> Result<Vec<Phoneme>> {
    match notation {
        Notation::Ipa | Notation::Sampa => parse_letters(text, notation),
        Notation::Arpabet => parse_arpabet(text),
    }
}

/// IPA or X-SAMPA.
fn parse_letters(text: &str, notation: Notation) -> Result<Vec<Phoneme>> {
    let sampa = notation == Notation::Sampa;
    let chars: Vec<char> = text.chars().collect();
    let mut b = Builder::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let next = chars.get(i + 1).copied();
        // A length mark must follow its phoneme directly, not a separator or a break.
        let attached = i > 0
            && !chars[i - 1].is_whitespace()
            && !matches!(chars[i - 1], '-' | '.' | '|' | '‖');
        let mark: Option<usize> = match (c, next) {
            (c, _) if c.is_whitespace() => {
                b.word_break();
                Some(1)
            }
            ('-', _) => Some(1),
            ('.', _) => {
                b.syllable_break();
                Some(1)
            }
            ('|', Some('|')) => {
                b.phrase_break("||", i, Pause::Major, Tune::Fall);
                Some(2)
            }
            ('|', _) => {
                b.phrase_break("|", i, Pause::Minor, Tune::Continuation);
                Some(1)
            }
            ('‖', _) if !sampa => {
                b.phrase_break("‖", i, Pause::Major, Tune::Fall);
                Some(1)
            }
            ('ː', _) if !sampa => {
                b.length("ː", i, attached);
                Some(1)
            }
            (':', _) => {
                b.length(":", i, attached);
                Some(1)
            }
            ('ˈ' | '\'', _) if !sampa => {
                b.stress(true, i);
                Some(1)
            }
            ('ˌ', _) if !sampa => {
                b.stress(false, i);
                Some(1)
            }
            ('"', _) if sampa => {
                b.stress(true, i);
                Some(1)
            }
            ('%', _) if sampa => {
                b.stress(false, i);
                Some(1)
            }
            ('↗', _) if !sampa => {
                b.tune(Tune::Rise);
                Some(1)
            }
            ('↘', _) if !sampa => {
                b.tune(Tune::Fall);
                Some(1)
            }
            ('<', Some('R' | 'F')) if sampa && chars.get(i + 2) == Some(&'>') => {
                b.tune(if next == Some('R') {
                    Tune::Rise
                } else {
                    Tune::Fall
                });
                Some(3)
            }
            ('ʰ', _) if !sampa && aspirated(&b) => Some(1),
            ('_', Some('h')) if sampa && aspirated(&b) => Some(2),
            _ => None,
        };
        if let Some(n) = mark {
            i += n;
            continue;
        }
        let found = if sampa {
            longest(&chars, i, sampa_spellings())
        } else {
            longest(&chars, i, ipa_spellings())
        };
        match found {
            Some((ipa, n)) => {
                let spelled: String = chars[i..i + n].iter().collect();
                b.symbol(ipa, &spelled, i);
                i += n;
            }
            None => {
                let hint = if sampa { sampa_hint(c) } else { ipa_hint(c) };
                b.unknown
                    .push(format!("`{c}` at character {}{hint}", i + 1));
                i += 1;
            }
        }
    }
    b.finish(text, notation)
}

/// Whether the last phoneme is a voiceless stop, which an aspiration mark may follow.
fn aspirated(b: &Builder) -> bool {
    b.out
        .last()
        .is_some_and(|p| matches!(p.symbol, "p" | "t" | "k"))
}

/// The hint for `c`, unknown in IPA: the X-SAMPA symbol it may be, the lower-case phoneme.
fn ipa_hint(c: char) -> String {
    let mut hints = Vec::new();
    let spelled = c.to_string();
    if let Some((_, ipa)) = SAMPA.iter().find(|(a, _)| *a == spelled) {
        hints.push(format!(
            "X-SAMPA `{c}` is [{ipa}]: give --sampa for X-SAMPA"
        ));
    }
    let lower: String = c.to_lowercase().collect();
    if hints.is_empty() && lower != spelled && phoneme(&lower).is_some() {
        hints.push(format!("phonemes are lower case: `{lower}`"));
    }
    match c {
        ',' | '?' | '!' | ';' => {
            hints.push("punctuation makes phrase breaks in --text; in IPA, write `|` or `‖`".into())
        }
        // IPA's [r] is a trill, [y] a rounded front vowel: not English's r and y.
        'r' | 'ɻ' => hints.push("English r is the approximant [ɹ]".into()),
        'y' => hints.push("English y is [j]".into()),
        _ => {}
    }
    if hints.is_empty() {
        String::new()
    } else {
        format!(" ({})", hints.join("; "))
    }
}

/// The hint for `c`, unknown in X-SAMPA.
fn sampa_hint(c: char) -> String {
    if let Some(p) = INVENTORY
        .iter()
        .find(|p| p.symbol.starts_with(c) && !c.is_ascii())
    {
        let sampa = SAMPA
            .iter()
            .find(|(_, s)| *s == p.symbol)
            .map_or(p.symbol, |(a, _)| a);
        return format!(
            " (an IPA symbol: X-SAMPA writes [{}] `{sampa}`; drop --sampa for IPA)",
            p.symbol
        );
    }
    let upper: String = c.to_uppercase().collect();
    if upper != c.to_string()
        && let Some((a, s)) = SAMPA.iter().find(|(a, _)| *a == upper)
    {
        return format!(" (X-SAMPA is case-sensitive: `{a}` is [{s}])");
    }
    String::new()
}

/// ARPAbet: symbols separated by spaces.
fn parse_arpabet(text: &str) -> Result<Vec<Phoneme>> {
    let mut b = Builder::new();
    for (at, token) in tokens(text) {
        match token {
            "#" => b.word_break(),
            "," | "|" => b.phrase_break(token, at, Pause::Minor, Tune::Continuation),
            "." | "!" | "||" | "‖" => b.phrase_break(token, at, Pause::Major, Tune::Fall),
            "?" => b.phrase_break(token, at, Pause::Major, Tune::Rise),
            _ => arpabet_symbol(&mut b, token, at),
        }
    }
    b.finish(text, Notation::Arpabet)
}

/// The tokens of an ARPAbet text with their 0-based character positions: its words split at
/// white space, and the punctuation at a word's end split from it (`OW1.` is `OW1` and `.`).
fn tokens(text: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut at = 0;
    for word in text.split(char::is_whitespace) {
        let n = word.chars().count();
        if !word.is_empty() {
            let body = word.trim_end_matches([',', '.', '?', '!']);
            if !body.is_empty() {
                out.push((at, body));
            }
            let tail = &word[body.len()..];
            for (k, (j, c)) in (at + body.chars().count()..).zip(tail.char_indices()) {
                out.push((k, &tail[j..j + c.len_utf8()]));
            }
        }
        at += n + 1;
    }
    out
}

/// One ARPAbet symbol, with its stress digit for a vowel.
fn arpabet_symbol(b: &mut Builder, token: &str, at: usize) {
    let (letters, digit) = match token.char_indices().last() {
        Some((j, d @ ('0' | '1' | '2'))) => (&token[..j], Some(d)),
        _ => (token, None),
    };
    let stress = match digit {
        None => ArpabetStress::Unmarked,
        Some('0') => ArpabetStress::Unstressed,
        Some('1') => ArpabetStress::Primary,
        Some(_) => ArpabetStress::Secondary,
    };
    let vowel = arpabet_is_vowel(letters);
    let Some(ipa) = arpabet_ipa(letters, stress).filter(|_| vowel || digit.is_none()) else {
        let upper = token.to_uppercase();
        let hint = if upper != token
            && arpabet_ipa(upper.trim_end_matches(['0', '1', '2']), stress).is_some()
        {
            format!(" (ARPAbet is upper case: `{upper}`)")
        } else if digit.is_some() && arpabet_ipa(letters, ArpabetStress::Unmarked).is_some() {
            format!(" (a consonant takes no stress digit: `{letters}`)")
        } else {
            String::new()
        };
        b.unknown
            .push(format!("`{token}` at character {}{hint}", at + 1));
        return;
    };
    match stress {
        ArpabetStress::Primary => b.stress(true, at),
        ArpabetStress::Secondary => b.stress(false, at),
        _ => {}
    }
    b.symbol(ipa, token, at);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn symbols(text: &str, notation: Notation) -> Vec<&'static str> {
        parse_in(text, notation)
            .unwrap()
            .iter()
            .map(|p| p.symbol)
            .collect()
    }

    fn message(text: &str, notation: Notation) -> String {
        match parse_in(text, notation) {
            Err(Error::Phonemes { message, .. }) => message,
            other => panic!("{text}: {other:?}"),
        }
    }

    #[test]
    fn x_sampa_and_arpabet_give_the_phonemes_of_ipa() {
        for (ipa, sampa, arpabet) in [
            ("ˈmæsk", "\"m{sk", "M AE1 S K"),
            ("ˈbæd | ˈkæt", "\"b{d | \"k{t", "B AE1 D , K AE1 T"),
            ("ˈsæd ˈnoʊz", "\"s{d \"noUz", "S AE1 D # N OW1 Z"),
            ("ðə ˈbɝtʃ", "D@ \"b3`tS", "DH AH0 # B ER1 CH"),
            (
                "ˈjɛloʊ ˈwɪndoʊ",
                "\"jEloU \"wIndoU",
                "Y EH1 L OW0 # W IH1 N D OW0",
            ),
            ("ˈmɛʒɚ ˈθɪŋ", "\"mEZ@` \"TIN", "M EH1 ZH ER0 # TH IH1 NG"),
            (
                "ˈdʒʌdʒ ˈaɪ ˈhaʊ ˈbɔɪ ˈɹeɪn",
                "\"dZVdZ \"aI \"haU \"bOI \"r\\eIn",
                "JH AH1 JH # AY1 # HH AW1 # B OY1 # R EY1 N",
            ),
            ("əˈbʌv", "@\"bVv", "AH0 B AH1 V"),
            ("ˌmænˈʃɔ", "%m{n\"SO", "M AE2 N SH AO1"),
        ] {
            let want = parse(ipa).unwrap();
            assert_eq!(parse_in(sampa, Notation::Sampa).unwrap(), want, "{sampa}");
            assert_eq!(
                parse_in(arpabet, Notation::Arpabet).unwrap(),
                want,
                "{arpabet}"
            );
        }
    }

    #[test]
    fn symbols_are_cut_by_the_longest_match() {
        assert_eq!(symbols("aʃa", Notation::Ipa), ["a", "ʃ", "a"]);
        assert_eq!(symbols("asha", Notation::Ipa), ["a", "ʃ", "a"]);
        assert_eq!(symbols("as-ha", Notation::Ipa), ["a", "s", "h", "a"]);
        assert_eq!(symbols("aSa", Notation::Sampa), ["a", "ʃ", "a"]);
        assert_eq!(symbols("{NE", Notation::Sampa), ["æ", "ŋ", "ɛ"]);
        assert_eq!(symbols("AA1 NG", Notation::Arpabet), ["ɑ", "ŋ"]);
        // An affricate is one symbol, a diphthong one, a syllabic consonant one.
        assert_eq!(symbols("atʃa", Notation::Ipa), ["a", "tʃ", "a"]);
        assert_eq!(symbols("at\u{361}ʃa", Notation::Ipa), ["a", "tʃ", "a"]);
        assert_eq!(symbols("atSa", Notation::Sampa), ["a", "tʃ", "a"]);
        assert_eq!(symbols("baɪt", Notation::Ipa), ["b", "aɪ", "t"]);
        assert_eq!(
            symbols("bVtn=", Notation::Sampa),
            ["b", "ʌ", "t", "n\u{329}"]
        );
        assert_eq!(symbols("CH ER1", Notation::Arpabet), ["tʃ", "ɝ"]);
    }

    #[test]
    fn every_symbol_of_the_notations_is_in_the_inventory() {
        for (sampa, ipa) in SAMPA {
            assert!(in_inventory(ipa), "X-SAMPA `{sampa}` names [{ipa}]");
        }
        for ipa in SAMPA_AS_IS {
            assert!(in_inventory(ipa), "X-SAMPA `{ipa}`");
        }
        for (arpabet, stressed, unstressed) in ARPABET {
            assert!(
                in_inventory(stressed),
                "ARPAbet `{arpabet}` names [{stressed}]"
            );
            assert!(
                in_inventory(unstressed),
                "ARPAbet `{arpabet}0` names [{unstressed}]"
            );
        }
        for (spelling, ipa) in ipa_spellings() {
            assert!(in_inventory(ipa), "IPA `{spelling}` names [{ipa}]");
        }
    }

    #[test]
    fn every_unknown_symbol_is_reported_at_once_with_a_hint_of_its_notation() {
        let m = message("aSa xQ", Notation::Ipa);
        assert!(
            m.contains(
                "unknown phonemes `S` at character 2 (X-SAMPA `S` is [ʃ]: give --sampa for \
                 X-SAMPA), `x` at character 5, `Q` at character 6"
            ),
            "{m}"
        );
        assert!(!m.contains("lower case: `s`"), "{m}");
        let m = message("aʃa s", Notation::Sampa);
        assert!(
            m.contains("`ʃ` at character 2 (an IPA symbol: X-SAMPA writes [ʃ] `S`"),
            "{m}"
        );
        assert!(m.contains("X-SAMPA is case-sensitive"), "{m}");
        let m = message("m ae1 S K2 QQ", Notation::Arpabet);
        assert!(
            m.contains("`m` at character 1 (ARPAbet is upper case: `M`)"),
            "{m}"
        );
        assert!(
            m.contains("`ae1` at character 3 (ARPAbet is upper case: `AE1`)"),
            "{m}"
        );
        assert!(
            m.contains("`K2` at character 9 (a consonant takes no stress digit: `K`)"),
            "{m}"
        );
        assert!(m.contains("`QQ` at character 12"), "{m}");
        let m = message("a,ka", Notation::Ipa);
        assert!(m.contains("in IPA, write `|` or `‖`"), "{m}");
        let m = message("ˈreɪn jes", Notation::Ipa);
        assert!(
            m.contains("`r` at character 2 (English r is the approximant [ɹ])"),
            "{m}"
        );
        let m = message("yes", Notation::Ipa);
        assert!(m.contains("`y` at character 1 (English y is [j])"), "{m}");
    }

    #[test]
    fn breaks_end_phrases_with_their_pause_and_tune() {
        let boundaries = |text: &str, notation| -> Vec<Option<Boundary>> {
            parse_in(text, notation)
                .unwrap()
                .iter()
                .map(|p| p.marks.boundary)
                .collect()
        };
        let minor = Boundary {
            pause: Pause::Minor,
            tune: Tune::Continuation,
        };
        let fall = Boundary {
            pause: Pause::Major,
            tune: Tune::Fall,
        };
        let rise = Boundary {
            pause: Pause::Major,
            tune: Tune::Rise,
        };
        assert_eq!(
            boundaries("ma | na ‖ la↗", Notation::Ipa),
            [None, Some(minor), None, Some(fall), None, Some(rise)]
        );
        assert_eq!(
            boundaries("ma | na || la<R>", Notation::Sampa),
            [None, Some(minor), None, Some(fall), None, Some(rise)]
        );
        assert_eq!(
            boundaries("M AA1 , N AA1 . L AA1?", Notation::Arpabet),
            [None, Some(minor), None, Some(fall), None, Some(rise)]
        );
        let p = parse("ma na.ka").unwrap();
        let words: Vec<bool> = p.iter().map(|p| p.marks.word_start).collect();
        let syllables: Vec<bool> = p.iter().map(|p| p.marks.syllable_start).collect();
        assert_eq!(words, [true, false, true, false, false, false]);
        assert_eq!(syllables, [true, false, true, false, true, false]);
        for (text, needle) in [
            ("| ma", "follows no phoneme"),
            (
                "ma |ː",
                "the length mark `ː` at character 5 follows no phoneme",
            ),
            ("ma | | na", "follows another break"),
        ] {
            let m = message(text, Notation::Ipa);
            assert!(m.contains(needle), "{text}: {m}");
        }
    }

    #[test]
    fn primary_and_secondary_stress() {
        let p = parse("ˌmanaˈka").unwrap();
        let marks: Vec<(bool, bool)> = p
            .iter()
            .filter(|p| p.is_vowel())
            .map(|p| (p.stress_mark, p.marks.primary))
            .collect();
        assert_eq!(marks, [(true, false), (false, false), (true, true)]);
        // Aspiration marks are accepted after voiceless stops only.
        assert_eq!(parse("akʰa").unwrap(), parse("aka").unwrap());
        assert_eq!(
            parse_in("ak_ha", Notation::Sampa).unwrap(),
            parse("aka").unwrap()
        );
        assert!(parse("agʰa").is_err());
    }
}
