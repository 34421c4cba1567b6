//! What the Cortex-M4F firmware renders, shared with the host build of the same code.
//!
//! Two utterances at 16 kHz, from gestural scores built in code (no files on a microcontroller):
//! - `a`: 0.5 s of the vowel \[a\];
//! - `aka`: \[aka\] with the timing of Table 1 of "On loops and articulatory biomechanics"
//!   (Perrier, Payan, Zandipour & Perkell), the study of velar loops Tractus starts from:
//!   vowel hold 200 ms, transition 75 ms, \[k\] hold 150 ms, transition 75 ms, vowel hold 200 ms
//!   (0.7 s in all), the glottis abducted (`voiceless`) while the tongue body makes the closure.
//!
//! Both have a falling f0 (120 to 100 Hz) and a lung pressure that rises from 0 to 800 Pa over
//! the first 50 ms and falls back to 0 over the last 50 ms.
//!
//! [`render`] runs the [`Synthesizer`] over a score block by block and digests the samples
//! (FNV-1a, 64 bit, over the bytes of each `f32`, little-endian), reading a [`Clock`] around
//! each block so that the firmware can count the instructions of the synthesis alone. The
//! firmware and the host call the very same functions; equal digests show that the target
//! renders bit for bit what the host renders.

#![no_std]
#![forbid(unsafe_code)]

use tractus_acoustics::{SourceMode, Synthesizer, SynthesizerError, VoiceParams};
use tractus_core::{
    Breakpoint, Contour, Gesture, LIBRARY, PlantParams, Score, ScoreError, Speaker, Target, Tier,
};

/// Audio sample rate of the firmware, Hz.
pub const SAMPLE_RATE_HZ: u32 = 16_000;
/// Samples per call of [`Synthesizer::process`].
pub const BLOCK_SAMPLES: usize = 64;

/// Vowel hold, s (Table 1).
pub const VOWEL_HOLD_S: f32 = 0.2;
/// Vowel-to-consonant and consonant-to-vowel transition, s (Table 1).
pub const TRANSITION_S: f32 = 0.075;
/// Consonant hold, s (Table 1).
pub const CONSONANT_HOLD_S: f32 = 0.15;
/// Lung pressure during the utterance, Pa.
pub const LUNG_PRESSURE_PA: f32 = 800.0;
/// Rise and fall of the lung pressure at the ends of an utterance, s.
pub const LUNG_RAMP_S: f32 = 0.05;
/// Length of the \[a\] utterance, s.
pub const VOWEL_S: f32 = 0.5;

/// The scores of this crate: up to 4 gestures per tier, 4 breakpoints per contour.
pub type UtteranceScore = Score<4, 4>;

/// An utterance the firmware renders.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Utterance {
    /// 0.5 s of \[a\].
    A,
    /// \[aka\] with the seed's Table 1 timing.
    Aka,
}

impl Utterance {
    /// Both utterances, in the order they are rendered.
    pub const ALL: [Utterance; 2] = [Utterance::A, Utterance::Aka];

    /// Its name in the output.
    pub const fn name(self) -> &'static str {
        match self {
            Utterance::A => "a",
            Utterance::Aka => "aka",
        }
    }

    /// Its gestural score.
    pub fn score(self) -> Result<UtteranceScore, BuildError> {
        match self {
            Utterance::A => vowel_score(),
            Utterance::Aka => aka_score(),
        }
    }
}

/// Why a score could not be built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BuildError {
    /// The posture library has no posture of this name.
    UnknownPosture(&'static str),
    /// The score refused a gesture or breakpoint.
    Score(ScoreError),
}

impl From<ScoreError> for BuildError {
    fn from(e: ScoreError) -> Self {
        BuildError::Score(e)
    }
}

impl core::fmt::Display for BuildError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            BuildError::UnknownPosture(name) => write!(f, "no posture called {name:?}"),
            BuildError::Score(e) => write!(f, "{e}"),
        }
    }
}

impl core::error::Error for BuildError {}

fn gesture(
    start_s: f32,
    end_s: f32,
    posture: &'static str,
    transition_s: f32,
) -> Result<Gesture, BuildError> {
    let id = LIBRARY
        .id(posture)
        .ok_or(BuildError::UnknownPosture(posture))?;
    Ok(Gesture {
        start_s,
        end_s,
        target: Target::Posture(id),
        transition_s,
    })
}

/// f0 falling from 120 to 100 Hz and the lung pressure's rise, plateau and fall, over
/// `duration_s`.
fn contours(s: &mut UtteranceScore, duration_s: f32) -> Result<(), ScoreError> {
    for (t_s, value) in [(0.0, 120.0), (duration_s, 100.0)] {
        s.push_breakpoint(Contour::F0, Breakpoint { t_s, value })?;
    }
    for (t_s, value) in [
        (0.0, 0.0),
        (LUNG_RAMP_S, LUNG_PRESSURE_PA),
        (duration_s - LUNG_RAMP_S, LUNG_PRESSURE_PA),
        (duration_s, 0.0),
    ] {
        s.push_breakpoint(Contour::LungPressure, Breakpoint { t_s, value })?;
    }
    Ok(())
}

/// 0.5 s of \[a\], modal voice.
pub fn vowel_score() -> Result<UtteranceScore, BuildError> {
    let mut s = UtteranceScore::new();
    s.push_gesture(Tier::Vowel, gesture(0.0, VOWEL_S, "a", TRANSITION_S)?)?;
    s.push_gesture(Tier::Glottis, gesture(0.0, VOWEL_S, "modal", TRANSITION_S)?)?;
    contours(&mut s, VOWEL_S)?;
    Ok(s)
}

/// \[aka\]: the \[k\] (`k_back` on the tongue body) starts after the first vowel hold, reaches
/// its target one transition later, holds, and hands the tongue back to the vowel over one
/// more transition; the glottis is abducted for the \[k\] over the same span.
pub fn aka_score() -> Result<UtteranceScore, BuildError> {
    let k_start = VOWEL_HOLD_S;
    let k_end = k_start + TRANSITION_S + CONSONANT_HOLD_S;
    let end = k_end + TRANSITION_S + VOWEL_HOLD_S;
    let mut s = UtteranceScore::new();
    s.push_gesture(Tier::Vowel, gesture(0.0, end, "a", TRANSITION_S)?)?;
    s.push_gesture(
        Tier::TongueBody,
        gesture(k_start, k_end, "k_back", TRANSITION_S)?,
    )?;
    s.push_gesture(Tier::Glottis, gesture(0.0, k_start, "modal", TRANSITION_S)?)?;
    s.push_gesture(
        Tier::Glottis,
        gesture(k_start, k_end, "voiceless", TRANSITION_S)?,
    )?;
    s.push_gesture(Tier::Glottis, gesture(k_end, end, "modal", TRANSITION_S)?)?;
    contours(&mut s, end)?;
    Ok(s)
}

/// The synthesizer both builds run: the generic male speaker, the fitted postures, the
/// aerodynamic source at [`SAMPLE_RATE_HZ`], default plant.
pub fn synthesizer() -> Result<Synthesizer, SynthesizerError> {
    Synthesizer::new(
        &Speaker::generic_male(),
        LIBRARY,
        VoiceParams {
            sample_rate_hz: SAMPLE_RATE_HZ,
            source: SourceMode::Aerodynamic,
            ..VoiceParams::default()
        },
        PlantParams::default(),
    )
}

/// FNV-1a, 64 bit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Fnv1a(pub u64);

impl Default for Fnv1a {
    fn default() -> Self {
        Fnv1a(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv1a {
    /// Adds `bytes`.
    pub fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    /// Adds the bit patterns of `samples`, little-endian.
    pub fn write_samples(&mut self, samples: &[f32]) {
        for s in samples {
            self.write(&s.to_bits().to_le_bytes());
        }
    }
}

/// A monotonic counter read around each block of synthesis: SysTick ticks on the firmware,
/// nothing on the host.
pub trait Clock {
    /// The count now.
    fn now(&mut self) -> u64;
}

/// A clock that does not count, for builds that only want the samples.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoClock;

impl Clock for NoClock {
    fn now(&mut self) -> u64 {
        0
    }
}

/// What [`render`] measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rendered {
    /// Samples rendered.
    pub samples: usize,
    /// FNV-1a of the samples' bits.
    pub digest: u64,
    /// Largest magnitude of the radiated pressure, Pa.
    pub peak_pa: f32,
    /// Clock counts spent inside [`Synthesizer::process`].
    pub ticks: u64,
    /// Whether the plant's or the voice's guard tripped.
    pub faulted: bool,
}

/// Samples of `score` at [`SAMPLE_RATE_HZ`]: the score's length.
pub fn samples_of(score: &UtteranceScore) -> usize {
    libm::roundf(score.duration_s() * SAMPLE_RATE_HZ as f32) as usize
}

/// Resets `synth` and renders `score` from its start to its end in blocks of
/// [`BLOCK_SAMPLES`], reading `clock` around each call of [`Synthesizer::process`].
pub fn render(synth: &mut Synthesizer, score: &UtteranceScore, clock: &mut impl Clock) -> Rendered {
    synth.reset();
    let total = samples_of(score);
    let mut block = [0.0f32; BLOCK_SAMPLES];
    let mut digest = Fnv1a::default();
    let mut peak_pa = 0.0f32;
    let mut ticks = 0;
    let mut done = 0;
    while done < total {
        let n = BLOCK_SAMPLES.min(total - done);
        let out = &mut block[..n];
        let t0 = clock.now();
        synth.process(score, out);
        ticks += clock.now() - t0;
        digest.write_samples(out);
        peak_pa = out.iter().fold(peak_pa, |m, y| m.max(libm::fabsf(*y)));
        done += n;
    }
    Rendered {
        samples: total,
        digest: digest.0,
        peak_pa,
        ticks,
        faulted: synth.plant().fault().is_some() || synth.voice().fault().is_some(),
    }
}

/// What [`render_all`] found over every utterance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Summary {
    /// FNV-1a of the utterances' digests (little-endian), in the order of [`Utterance::ALL`].
    pub digest: u64,
    /// Whether a guard tripped in any of them.
    pub faulted: bool,
}

/// Renders every utterance of [`Utterance::ALL`] in turn with [`render`], hands each result to
/// `report`, and sums them up.
pub fn render_all(
    synth: &mut Synthesizer,
    clock: &mut impl Clock,
    mut report: impl FnMut(Utterance, &Rendered),
) -> Result<Summary, BuildError> {
    let mut all = Fnv1a::default();
    let mut faulted = false;
    for u in Utterance::ALL {
        let r = render(synth, &u.score()?, clock);
        report(u, &r);
        all.write(&r.digest.to_le_bytes());
        faulted |= r.faulted;
    }
    Ok(Summary {
        digest: all.0,
        faulted,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_the_published_vectors() {
        // From the FNV reference (Fowler, Noll, Vo): "" and "a".
        assert_eq!(Fnv1a::default().0, 0xcbf2_9ce4_8422_2325);
        let mut h = Fnv1a::default();
        h.write(b"a");
        assert_eq!(h.0, 0xaf63_dc4c_8601_ec8c);
        let mut h = Fnv1a::default();
        h.write(b"foobar");
        assert_eq!(h.0, 0x8594_4171_f739_67e8);
    }

    #[test]
    fn scores_follow_table_1() {
        let aka = aka_score().unwrap();
        let k = aka.gestures(Tier::TongueBody)[0];
        assert!((k.start_s - 0.2).abs() < 1e-6);
        assert!((k.end_s - 0.425).abs() < 1e-6);
        assert!((aka.duration_s() - 0.7).abs() < 1e-6);
        assert_eq!(samples_of(&aka), 11_200);
        let a = vowel_score().unwrap();
        assert_eq!(samples_of(&a), 8_000);
        assert_eq!(a.contour_at(Contour::LungPressure, 0.0), Some(0.0));
        assert_eq!(a.contour_at(Contour::LungPressure, 0.25), Some(800.0));
    }
}
