//! The whole chain, from a gestural score to sound, one control frame after another.
//!
//! Each control frame (about 2 ms: [`Voice::control_frame_samples`] audio samples):
//! 1. the [`Controller`] turns the score at this time into motor commands and phonation;
//! 2. the [`Plant`] moves the tongue, jaw, lips, velum and larynx one frame under them and
//!    measures the tract's [`AreaFunction`](tractus_core::AreaFunction);
//! 3. the [`Voice`] ramps toward that area function and phonation over the frame and renders
//!    its samples.
//!
//! This is the loop that offline rendering, real-time playback and the microcontroller build
//! all run; only where the samples go differs. `no_std`, no allocation, deterministic: the same
//! score and parameters give the same samples, bit for bit, on every target.

use crate::voice::{Voice, VoiceError, VoiceParams};
use tractus_core::control::Controller;
use tractus_core::postures::Library;
use tractus_core::{Phonation, Plant, PlantError, PlantParams, Score, Speaker};

/// The plant's mechanics step the synthesizer aims at, s: a whole number of control frames
/// (at least one) near this.
pub const MECHANICS_STEP_S: f32 = 0.002;

/// Why a [`Synthesizer`] could not be built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SynthesizerError {
    /// The acoustic parameters.
    Voice(VoiceError),
    /// The plant's parameters or the speaker.
    Plant(PlantError),
}

impl core::fmt::Display for SynthesizerError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SynthesizerError::Voice(e) => write!(f, "{e}"),
            SynthesizerError::Plant(e) => write!(f, "{e}"),
        }
    }
}

impl core::error::Error for SynthesizerError {}

/// Controller, plant and voice, stepped together. See the module doc.
#[derive(Clone, Debug)]
pub struct Synthesizer {
    controller: Controller,
    plant: Plant,
    voice: Voice,
    frame: usize,
    pos: usize,
    frames_done: u64,
    phonation: Phonation,
}

impl Synthesizer {
    /// A synthesizer for `speaker` with the postures of `library`. The plant's frame is set to
    /// the voice's control frame (and its mechanics step to two frames), whatever `plant` says.
    pub fn new(
        speaker: &Speaker,
        library: Library,
        voice: VoiceParams,
        plant: PlantParams,
    ) -> Result<Self, SynthesizerError> {
        let voice = Voice::new(voice).map_err(SynthesizerError::Voice)?;
        let frame = voice.control_frame_samples();
        let frame_s = frame as f32 / voice.sample_rate_hz() as f32;
        let plant = Plant::new(
            speaker,
            PlantParams {
                frame_s,
                mechanics_step_s: libm::roundf(MECHANICS_STEP_S / frame_s).max(1.0) * frame_s,
                ..plant
            },
        )
        .map_err(SynthesizerError::Plant)?;
        let controller = Controller::new(library, plant.command());
        Ok(Synthesizer {
            controller,
            plant,
            voice,
            frame,
            pos: 0,
            frames_done: 0,
            phonation: Phonation::default(),
        })
    }

    /// Back to the state after construction: rest, silence, time zero.
    pub fn reset(&mut self) {
        self.controller.reset();
        self.plant.reset();
        self.voice.reset();
        self.pos = 0;
        self.frames_done = 0;
    }

    /// Audio samples per control frame.
    pub fn frame_samples(&self) -> usize {
        self.frame
    }

    /// Audio sample rate, Hz.
    pub fn sample_rate_hz(&self) -> u32 {
        self.voice.sample_rate_hz()
    }

    /// Control frames rendered so far (a frame counts once it has started).
    pub fn frames(&self) -> u64 {
        self.frames_done
    }

    /// The plant.
    pub fn plant(&self) -> &Plant {
        &self.plant
    }

    /// The voice.
    pub fn voice(&self) -> &Voice {
        &self.voice
    }

    /// The controller.
    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    /// The phonation of the current frame.
    pub fn phonation(&self) -> &Phonation {
        &self.phonation
    }

    /// Runs the controller and the plant for the next frame and aims the voice at the result.
    fn start_frame<const G: usize, const B: usize>(&mut self, score: &Score<G, B>) {
        let fs = self.voice.sample_rate_hz() as f64;
        let dt = (self.frame as f64 / fs) as f32;
        let t_end = ((self.frames_done + 1) as f64 * self.frame as f64 / fs) as f32;
        let (cmd, phon) = self.controller.frame(score, t_end, dt);
        self.plant.step(&cmd);
        self.phonation = phon;
        let af = *self.plant.area_function();
        self.voice.set_target(&af, &phon);
        self.frames_done += 1;
    }

    /// Renders `out.len()` samples of `score` (radiated pressure at 1 m, Pa), continuing where
    /// the last call stopped; any block size.
    pub fn process<const G: usize, const B: usize>(
        &mut self,
        score: &Score<G, B>,
        out: &mut [f32],
    ) {
        for y in out.iter_mut() {
            if self.pos == 0 {
                self.start_frame(score);
            }
            *y = if self.plant.silenced() {
                // The plant's guard tripped this frame: the voice is held silent.
                let _ = self.voice.tick();
                0.0
            } else {
                self.voice.tick()
            };
            self.pos += 1;
            if self.pos == self.frame {
                self.pos = 0;
            }
        }
    }

    /// Whether the next sample starts a new control frame.
    pub fn at_frame_start(&self) -> bool {
        self.pos == 0
    }
}
