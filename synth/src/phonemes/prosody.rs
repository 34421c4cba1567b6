//! Prosody: the f0 and lung-pressure contours of an utterance, and its pauses.
//!
//! f0 follows the tonal analysis of English intonation of Pierrehumbert (1980), *The phonology
//! and phonetics of English intonation* (PhD thesis, MIT), synthesised as in Anderson,
//! Pierrehumbert & Liberman (1984), "Synthesis by rule of English intonation patterns" (Proc.
//! ICASSP 84, 2.8.1–2.8.4): a phrase is a string of pitch accents on its stressed syllables
//! followed by a phrase accent and a boundary tone, each tone a target placed in time and scaled
//! to a declining baseline, with straight lines (in Hz) between the targets.
//!
//! - **Baseline and declination.** The baseline `b(t)` starts each phrase at the base pitch
//!   (`--f0`, [`DEFAULT_F0_HZ`]) and falls linearly to [`DECLINATION`] of it at the phrase's
//!   end; every target below is a multiple of it, so that later accents come out lower (the
//!   declination of Pierrehumbert's ch. 3). The phrase opens at [`ONSET`] × `b`.
//! - **Pitch accents.** Each syllable with a primary stress carries a H\* accent: a low target
//!   at the start of its vowel's approach ([`VALLEY`] × `b`) and a peak of [`PEAK`] × `b`
//!   [`PEAK_ALIGNMENT`] of the way through the vowel's hold (the late peak of a H\* in
//!   American English). A text without stress marks accents the first stressed vowel (any but
//!   \[ə\]) of each phrase.
//! - **Tunes.** The boundary tone is reached at the end of the phrase's last voiced sound (the
//!   hold of its last vowel or sonorant consonant) and held through a voiceless end, where it
//!   could not be heard. A declarative phrase (`.`, `‖`, the end of the text) ends H\* L-L%: a fall to
//!   [`LOW_END`] × `b` at its end (the declined baseline, 90 % of the base pitch). A question (`?`, `↗`) ends L\* H-H%: its last
//!   accent is a L\* (a low of [`VALLEY`] × `b` at the peak's place) and f0 rises from there to
//!   [`HIGH_END`] × the base pitch at the end. A phrase inside a sentence (`,`, `|`) ends
//!   H\* L-H%, the continuation rise: a low of [`VALLEY`] × `b` halfway from the last peak to
//!   the end, then [`CONTINUATION_END`] × `b`.
//! - **Lung pressure** rises from 0 to [`LUNG_PRESSURE_PA`] over the rest before each phrase,
//!   holds, and falls to 0 over the last [`super::Timing::final_fall_s`] of it, so that each
//!   pause is silent (a breath group per phrase).
//! - **Pauses**: [`MINOR_PAUSE_S`] after a minor break, [`MAJOR_PAUSE_S`] after a major one,
//!   between the end of one phrase's sound and the start of the next one's rest. Campione &
//!   Véronis (2002), "A large-scale multilingual study of silent pause duration" (Speech
//!   Prosody 2002, 199–202), find the silent pauses of read speech in a brief (< 200 ms), a
//!   medium (200–1000 ms) and a long category; both pauses here are medium ones, the minor near
//!   its short end.
//!
//! The multiples are this front end's choice for an adult male voice at a 100 Hz base (an
//! accent peak about 30 % above the baseline, a final low 10 % below the base, a
//! question's end 50 % above it), chosen by ear and not fitted to recordings.
//! Times are s before the tempo, which scales them with the rest of the plan.

use super::notation::Tune;
use crate::error::{Error, Result};
use tractus_core::score::Contour;

/// Lung pressure during speech, Pa (VocalTractLab's examples use 800 Pa; Maeda 8 cmH₂O).
pub const LUNG_PRESSURE_PA: f32 = 800.0;
/// Base pitch by default, Hz: the baseline at the start of a phrase (an adult male voice).
pub const DEFAULT_F0_HZ: f32 = 100.0;
/// Smallest and largest base pitch, Hz (`--f0`): from a low male voice to a child's.
pub const F0_RANGE: [f32; 2] = [50.0, 300.0];
/// The baseline at a phrase's end, relative to its start.
pub const DECLINATION: f64 = 0.9;
/// f0 at a phrase's start, relative to the baseline.
pub const ONSET: f64 = 1.2;
/// A H\* accent's peak, relative to the baseline.
pub const PEAK: f64 = 1.25;
/// Where a H\* peak stands in its vowel's hold, as a fraction of the hold.
pub const PEAK_ALIGNMENT: f64 = 0.5;
/// The low before an accent, a L\* and a L- phrase accent, relative to the baseline.
pub const VALLEY: f64 = 0.95;
/// The end of L-L%, relative to the baseline: the bottom of the range, where the declined
/// baseline ends.
pub const LOW_END: f64 = 1.0;
/// The end of H-H%, relative to the base pitch.
pub const HIGH_END: f64 = 1.5;
/// The end of L-H%, relative to the baseline.
pub const CONTINUATION_END: f64 = 1.1;
/// Pause after a minor break (`|`, `,`), s.
pub const MINOR_PAUSE_S: f64 = 0.25;
/// Pause after a major break (`‖`, `.`, `?`, `!`), s.
pub const MAJOR_PAUSE_S: f64 = 0.5;

/// The voice of the prosody.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prosody {
    /// The base pitch, Hz, within [`F0_RANGE`].
    pub f0_hz: f32,
}

impl Default for Prosody {
    fn default() -> Self {
        Prosody {
            f0_hz: DEFAULT_F0_HZ,
        }
    }
}

impl Prosody {
    /// Checks the base pitch.
    pub fn validate(&self) -> Result<()> {
        let f = self.f0_hz;
        if (F0_RANGE[0]..=F0_RANGE[1]).contains(&f) {
            Ok(())
        } else {
            Err(Error::Usage(format!(
                "--f0 {f}: the base pitch must be within {} to {} Hz",
                F0_RANGE[0], F0_RANGE[1]
            )))
        }
    }
}

/// An accented vowel: the start of its approach and its hold, s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Accent {
    pub onset_s: f64,
    pub hold_start_s: f64,
    pub hold_end_s: f64,
}

/// A phrase of the plan, s.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Phrase {
    /// Start of the rest before its first phoneme.
    pub start_s: f64,
    /// End of its sound (its last phoneme's hold, or a final consonant's release).
    pub end_s: f64,
    /// End of its last voiced sound (the hold of its last vowel or sonorant), where the
    /// boundary tone is reached; at most `end_s`.
    pub voiced_end_s: f64,
    /// Its final tune.
    pub tune: Tune,
    /// Its accented vowels, in time order.
    pub accents: Vec<Accent>,
}

/// The f0 and lung-pressure breakpoints of `phrases`, in time order per contour: `(contour,
/// t_s, value)`. `rest_s` and `final_fall_s` are the lung pressure's rise and fall.
pub(super) fn contours(
    phrases: &[Phrase],
    prosody: &Prosody,
    rest_s: f64,
    final_fall_s: f64,
) -> Vec<(Contour, f64, f64)> {
    let base = f64::from(prosody.f0_hz);
    let mut f0: Vec<(f64, f64)> = Vec::new();
    let mut lung: Vec<(f64, f64)> = Vec::new();
    let p = f64::from(LUNG_PRESSURE_PA);
    for phrase in phrases {
        let (t0, t1) = (phrase.start_s, phrase.voiced_end_s.min(phrase.end_s));
        let span = (t1 - t0).max(1e-6);
        let b = |t: f64| base * (1.0 - (1.0 - DECLINATION) * ((t - t0) / span).clamp(0.0, 1.0));
        let mut targets = vec![(t0, ONSET * b(t0))];
        let n = phrase.accents.len();
        let mut last_peak = None;
        for (k, a) in phrase.accents.iter().enumerate() {
            let peak_s = a.hold_start_s + PEAK_ALIGNMENT * (a.hold_end_s - a.hold_start_s);
            if k + 1 == n && phrase.tune == Tune::Rise {
                // The nuclear L* of a question.
                targets.push((peak_s, VALLEY * b(peak_s)));
            } else {
                if a.onset_s > t0 {
                    targets.push((a.onset_s, VALLEY * b(a.onset_s)));
                }
                targets.push((peak_s, PEAK * b(peak_s)));
            }
            last_peak = Some(peak_s);
        }
        match phrase.tune {
            Tune::Fall => targets.push((t1, LOW_END * b(t1))),
            Tune::Rise => targets.push((t1, HIGH_END * base)),
            Tune::Continuation => {
                let low_s = 0.5 * (last_peak.unwrap_or(t0) + t1);
                targets.push((low_s, VALLEY * b(low_s)));
                targets.push((t1, CONTINUATION_END * b(t1)));
            }
        }
        // f0 stays at the boundary tone through a voiceless end.
        targets.push((phrase.end_s, targets.last().map_or(base, |t| t.1)));
        // A target at or before the one before it (an accent on the phrase's first phoneme, a
        // voiced end) replaces it.
        for (t, v) in targets {
            match f0.last_mut() {
                Some(last) if t <= last.0 => *last = (last.0, v),
                _ => f0.push((t, v)),
            }
        }
        let rise_end = (t0 + rest_s).min(phrase.end_s);
        let fall_start = (phrase.end_s - final_fall_s).max(rise_end);
        for point in [
            (t0, 0.0),
            (rise_end, p),
            (fall_start, p),
            (phrase.end_s, 0.0),
        ] {
            match lung.last_mut() {
                Some(last) if point.0 <= last.0 => *last = (last.0, point.1),
                _ => lung.push(point),
            }
        }
    }
    f0.into_iter()
        .map(|(t, v)| (Contour::F0, t, v))
        .chain(lung.into_iter().map(|(t, v)| (Contour::LungPressure, t, v)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn phrase(tune: Tune, accents: &[(f64, f64, f64)]) -> Phrase {
        Phrase {
            start_s: 0.0,
            end_s: 1.0,
            voiced_end_s: 1.0,
            tune,
            accents: accents
                .iter()
                .map(|&(onset_s, hold_start_s, hold_end_s)| Accent {
                    onset_s,
                    hold_start_s,
                    hold_end_s,
                })
                .collect(),
        }
    }

    fn f0(phrases: &[Phrase], base: f32) -> Vec<(f64, f64)> {
        contours(phrases, &Prosody { f0_hz: base }, 0.05, 0.06)
            .into_iter()
            .filter(|c| c.0 == Contour::F0)
            .map(|c| (c.1, c.2))
            .collect()
    }

    #[test]
    fn accents_peak_in_their_vowels_and_decline() {
        let c = f0(
            &[phrase(Tune::Fall, &[(0.1, 0.15, 0.25), (0.5, 0.55, 0.65)])],
            100.0,
        );
        let peaks: Vec<(f64, f64)> = c.iter().skip(1).copied().filter(|p| p.1 > 115.0).collect();
        assert_eq!(peaks.len(), 2, "{c:?}");
        assert!(
            (peaks[0].0 - (0.15 + PEAK_ALIGNMENT * 0.1)).abs() < 1e-9,
            "{c:?}"
        );
        // Declination: the second peak is lower than the first.
        assert!(peaks[1].1 < peaks[0].1, "{c:?}");
        // The declarative's final fall ends on the declined baseline.
        assert_eq!(c.last().copied(), Some((1.0, 90.0)));
    }

    #[test]
    fn a_question_rises_to_its_end_from_a_low_accent() {
        let c = f0(&[phrase(Tune::Rise, &[(0.4, 0.5, 0.8)])], 120.0);
        let n = c.len();
        assert!(c[n - 2].1 < 120.0, "{c:?}");
        assert_eq!(c[n - 1], (1.0, 180.0));
        let c = f0(&[phrase(Tune::Continuation, &[(0.4, 0.5, 0.8)])], 100.0);
        let n = c.len();
        assert!(c[n - 1].1 > c[n - 2].1, "{c:?}");
    }

    #[test]
    fn the_boundary_tone_is_reached_where_the_voice_ends() {
        let mut p = phrase(Tune::Rise, &[(0.2, 0.3, 0.6)]);
        p.voiced_end_s = 0.6;
        let c = f0(&[p], 100.0);
        let n = c.len();
        assert_eq!(c[n - 2], (0.6, 150.0), "{c:?}");
        assert_eq!(c[n - 1], (1.0, 150.0), "{c:?}");
    }

    #[test]
    fn each_phrase_has_its_breath() {
        let mut second = phrase(Tune::Fall, &[]);
        second.start_s = 1.5;
        second.end_s = 2.5;
        second.voiced_end_s = 2.5;
        let all = contours(
            &[phrase(Tune::Continuation, &[]), second],
            &Prosody::default(),
            0.05,
            0.06,
        );
        let lung: Vec<(f64, f64)> = all
            .iter()
            .filter(|c| c.0 == Contour::LungPressure)
            .map(|c| (c.1, c.2))
            .collect();
        let want = [
            (0.0, 0.0),
            (0.05, 800.0),
            (0.94, 800.0),
            (1.0, 0.0),
            (1.5, 0.0),
            (1.55, 800.0),
            (2.44, 800.0),
            (2.5, 0.0),
        ];
        assert_eq!(lung.len(), want.len());
        for (a, b) in lung.iter().zip(want) {
            assert!((a.0 - b.0).abs() < 1e-9 && a.1 == b.1, "{lung:?}");
        }
    }

    #[test]
    fn the_base_pitch_is_validated() {
        assert!(Prosody { f0_hz: 120.0 }.validate().is_ok());
        for bad in [49.0, 301.0, f32::NAN] {
            let e = Prosody { f0_hz: bad }.validate().unwrap_err().to_string();
            assert!(e.contains("--f0") && e.contains("50 to 300 Hz"), "{e}");
        }
    }
}
