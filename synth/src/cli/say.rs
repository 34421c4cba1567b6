//! `tractus say PHONEMES -o OUT.wav [--rate HZ] [--trace TRACE.csv] [--plot DIR [--plot-times
//! MS,...]]`: speech from a phoneme
//! text. The phoneme front end ([`crate::phonemes`]) builds the gestural score with the timing
//! of the seed's Table 1 and natural f0 and lung-pressure contours (`tractus score PHONEMES`
//! prints it), and the engine renders it as `tractus render` does, with the same trace and
//! plots.
//!
//! `PHONEMES` may be one word (`aka`, `aʃa`) or several arguments (`i k a`), which are joined
//! with spaces.

use crate::cli::render::{OutputArgs, render_and_write};
use crate::error::Result;
use crate::phonemes;
use clap::Args as ClapArgs;
use tractus_core::LIBRARY;

/// Arguments of `tractus say`.
#[derive(Clone, Debug, ClapArgs)]
pub struct Args {
    /// Phonemes: IPA symbols or their ASCII spellings (sh ng @ ae aa E O U V), e.g. `aka`,
    /// `i k a`, `mama`, `aʃa`.
    #[arg(value_name = "PHONEMES", required = true, num_args = 1..)]
    pub phonemes: Vec<String>,
    /// Where the results go.
    #[command(flatten)]
    pub out: OutputArgs,
}

/// Runs `tractus say`.
pub fn run(args: &Args) -> Result<()> {
    args.out.settings()?;
    let text = args.phonemes.join(" ");
    let score = phonemes::score(&text, &LIBRARY)?;
    render_and_write(&*score, &args.out, &format!("[{text}]"), &[])
}
