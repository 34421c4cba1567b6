//! `tractus score PHONEMES`: the gestural score the phoneme front end
//! ([`crate::phonemes`]) makes of a text, printed in the score-file format
//! ([`crate::score_file`], `docs/scores.md`), so that
//!
//! ```text
//! tractus score aka > aka.json
//! ```
//!
//! gives a file to edit and render. `--format toml` prints TOML instead.
//!
//! `tractus score --file SCORE.json` reads a score file instead, validates it (errors name the
//! file, line, column, tier and gesture; exit code 2) and prints it in the same layout — a
//! checker, and with `--format` a converter between JSON and TOML.

use crate::error::{Error, Result};
use crate::phonemes;
use crate::score_file::{self, Format};
use clap::{Args as ClapArgs, ValueEnum};
use std::io::Write;
use std::path::PathBuf;
use tractus_core::{LIBRARY, Library};

/// The syntax to print.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum OutputFormat {
    /// JSON.
    Json,
    /// TOML.
    Toml,
}

impl From<OutputFormat> for Format {
    fn from(f: OutputFormat) -> Format {
        match f {
            OutputFormat::Json => Format::Json,
            OutputFormat::Toml => Format::Toml,
        }
    }
}

/// Arguments of `tractus score`.
#[derive(Clone, Debug, ClapArgs)]
pub struct Args {
    /// Phonemes: IPA symbols or their ASCII spellings (sh ng @ ae aa E O U V), spaces and
    /// hyphens optional, e.g. `aka`, `i k a`, `ma-ni-sha`.
    #[arg(
        value_name = "PHONEMES",
        required_unless_present = "file",
        conflicts_with = "file"
    )]
    pub phonemes: Option<String>,
    /// Read, validate and print this score file (.json or .toml) instead.
    #[arg(long, value_name = "SCORE")]
    pub file: Option<PathBuf>,
    /// Format to print.
    #[arg(long, value_enum, default_value_t = OutputFormat::Json)]
    pub format: OutputFormat,
    /// The speaking rate of PHONEMES.
    #[command(flatten)]
    pub tempo: crate::cli::say::TempoArgs,
}

/// The posture library that `tractus score` resolves names against: the one the engine
/// renders with, so that a printed score renders as it reads.
pub fn library() -> &'static Library {
    &LIBRARY
}

/// Runs `tractus score`, printing to `out`.
pub fn run(args: &Args, out: &mut dyn Write) -> Result<()> {
    let lib = library();
    let score = match (&args.file, &args.phonemes) {
        (Some(path), _) => score_file::read_score(path, lib)?,
        (None, Some(text)) => phonemes::score_with(text, &args.tempo.timing()?, lib)?,
        (None, None) => {
            return Err(Error::Usage("give PHONEMES or --file SCORE".to_owned()));
        }
    };
    let text = score_file::to_text(&*score, args.format.into(), lib)?;
    out.write_all(text.as_bytes())
        .map_err(|e| Error::io("<stdout>", e))
}
