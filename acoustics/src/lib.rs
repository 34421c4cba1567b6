//! # tractus-acoustics
//!
//! From an [`AreaFunction`](tractus_core::AreaFunction) and [`Phonation`](tractus_core::Phonation)
//! to sound, `no_std` and allocation-free.
//!
//! Time domain:
//! - [`synthesizer`]: the whole chain, score → controller → plant → [`voice`], frame by frame;
//! - [`voice`]: the acoustic synthesizer that runs all of the below, sample by sample;
//! - [`tube`]: the branched lumped-element transmission line (trachea, oral and nasal tracts);
//! - [`glottis`]: parametric glottal area and the pressure-driven glottal flow;
//! - [`noise`]: turbulence noise sources (frication, aspiration);
//! - [`radiation`]: lip and nostril radiation loads and the far-field pressure;
//! - [`nasal`]: the nasal tract (speaker data) joined at the velopharyngeal port;
//! - [`port`]: the velopharyngeal port, its place on the tube's grid and its junction;
//! - [`constants`]: air, the Sondhi & Schroeter loss model, the piston radiation load.
//!
//! Frequency domain and analysis:
//! - [`transfer`]: the frequency-domain reference, chain matrices of the branched tube, formants,
//!   bandwidths and antiresonances;
//! - [`lpc`]: formant estimation from audio by linear prediction: frames, tracks, steady vowels;
//! - [`roots`]: polynomial roots (Aberth–Ehrlich), for the LPC analysis;
//! - [`complex`]: complex arithmetic for the frequency-domain models.

#![cfg_attr(not(any(test, feature = "std")), no_std)]
// Unsafe code in one place only: the tube's sweeps written in x86-64's vector lanes (`tube`'s
// `lanes!`: unaligned loads and stores inside slices whose lengths are checked, and the calls
// into code compiled for SSE2, which every x86-64 has, or for AVX2, made only where the CPU was
// found to have it: `voice::Voice::set_avx2`). Every such item says why it is sound; elsewhere
// the lint forbids it.
#![deny(unsafe_code)]

pub mod complex;
pub mod constants;
pub mod glottis;
pub mod lpc;
pub mod nasal;
pub mod noise;
pub mod port;
pub mod radiation;
pub mod roots;
pub mod synthesizer;
pub mod transfer;
pub mod tube;
pub mod voice;

pub use complex::Complex;
pub use constants::{Air, SondhiSchroeter};
pub use glottis::GlottisParams;
pub use lpc::{Formants, Lpc, LpcError};
pub use nasal::NasalTract;
pub use synthesizer::{Synthesizer, SynthesizerError};
pub use transfer::{
    Config as TransferConfig, Resonances, Search as FormantSearch, TransferError, TransferFunction,
};
pub use voice::{Fault, Probe, SourceMode, Voice, VoiceError, VoiceParams};
