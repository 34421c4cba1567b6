//! `tractus say PHONEMES -o OUT.wav [--rate HZ] [--trace TRACE.csv] [--plot DIR [--plot-times
//! MS,...]]`: speech from a phoneme
//! text. The phoneme front end ([`crate::phonemes`]) builds the gestural score with Klatt's
//! (1979) segment durations (`--tempo FACTOR` multiplies them) and natural f0 and lung-pressure
//! contours (`tractus score PHONEMES` prints it), and the engine renders it as `tractus render`
//! does, with the same trace and plots.
//!
//! `PHONEMES` may be one word (`aka`, `aʃa`) or several arguments (`i k a`), which are joined
//! with spaces.

use crate::cli::render::{OutputArgs, render_and_write};
use crate::error::Result;
use crate::phonemes::{self, TEMPO_RANGE, Timing};
use clap::Args as ClapArgs;
use tractus_core::LIBRARY;

/// Arguments of `tractus say`.
#[derive(Clone, Debug, ClapArgs)]
pub struct Args {
    /// Phonemes: IPA symbols or their ASCII spellings (sh ng @ ae aa E O U V), e.g. `aka`,
    /// `i k a`, `mama`, `aʃa`.
    #[arg(value_name = "PHONEMES", required = true, num_args = 1..)]
    pub phonemes: Vec<String>,
    /// The speaking rate.
    #[command(flatten)]
    pub tempo: TempoArgs,
    /// Where the results go.
    #[command(flatten)]
    pub out: OutputArgs,
}

/// `--tempo`, on `say` and `score`.
#[derive(Clone, Copy, Debug, ClapArgs)]
pub struct TempoArgs {
    /// Multiplies every duration of the front end's timing (holds, transitions, rest): 0.5
    /// halves them (twice as fast), 2 doubles them; 0.25 to 4.
    #[arg(
        long,
        value_name = "FACTOR",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub tempo: f32,
}

impl TempoArgs {
    /// The front end's default timing at this tempo, or a usage error for a tempo out of range.
    pub fn timing(&self) -> Result<Timing> {
        let tempo = crate::cli::in_range("--tempo", self.tempo, TEMPO_RANGE, "")?;
        Ok(Timing {
            tempo,
            ..Timing::default()
        })
    }
}

/// Runs `tractus say`.
pub fn run(args: &Args) -> Result<()> {
    args.out.settings()?;
    let timing = args.tempo.timing()?;
    let text = args.phonemes.join(" ");
    let score = phonemes::score_with(&text, &timing, &LIBRARY)?;
    render_and_write(&*score, &args.out, &format!("[{text}]"), &[])
}
