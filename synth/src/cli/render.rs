//! `tractus render SCORE -o OUT.wav [--rate HZ] [--trace TRACE.csv]`: a gestural score file
//! (JSON or TOML, `docs/scores.md`) rendered to speech by the engine ([`crate::engine`]):
//! controller, biomechanical plant, area function and the time-domain acoustics, one control
//! frame after another.
//!
//! The WAV is mono 16-bit PCM at `--rate` (default 44 100 Hz); full scale is
//! [`FULL_SCALE_PA`] of radiated sound pressure at 1 m (a louder render is scaled down to fit
//! and the command says so). `--trace` writes one CSV row per control frame with every
//! internal signal (columns in [`crate::engine::trace_columns`] and the README). On a terminal,
//! a progress bar on stderr follows long renders. The score is read and checked before anything
//! is rendered, and nothing is written unless the whole render succeeds.

use crate::cli::vowel::FULL_SCALE_PA;
use crate::engine::{self, EngineSettings, Rendering};
use crate::error::{Error, Result};
use crate::{output, score_file};
use clap::Args as ClapArgs;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use tractus_core::{LIBRARY, Score};

/// Output options shared by `render` and `say`.
#[derive(Clone, Debug, ClapArgs)]
pub struct OutputArgs {
    /// Output WAV file.
    #[arg(short = 'o', long = "output", value_name = "OUT.wav")]
    pub output: PathBuf,
    /// Sample rate, Hz: 16000, 22050, 44100 or 48000.
    #[arg(long, allow_negative_numbers = true, default_value_t = 44_100)]
    pub rate: i64,
    /// Also write the per-frame trace of every internal signal as CSV.
    #[arg(long, value_name = "TRACE.csv")]
    pub trace: Option<PathBuf>,
}

/// Arguments of `tractus render`.
#[derive(Clone, Debug, ClapArgs)]
pub struct Args {
    /// The gestural score, `.json` or `.toml`.
    #[arg(value_name = "SCORE")]
    pub score: PathBuf,
    /// Where the results go.
    #[command(flatten)]
    pub out: OutputArgs,
}

impl OutputArgs {
    /// The engine settings, after checking the values.
    pub fn settings(&self) -> Result<EngineSettings> {
        let rate = match self.rate {
            16_000 | 22_050 | 44_100 | 48_000 => self.rate as u32,
            r => {
                return Err(Error::Usage(format!(
                    "--rate {r} Hz is not supported: use 16000, 22050, 44100 or 48000"
                )));
            }
        };
        if let Some(t) = &self.trace
            && t == &self.output
        {
            return Err(Error::Usage(format!(
                "--trace and -o name the same file, {}",
                t.display()
            )));
        }
        Ok(EngineSettings {
            sample_rate_hz: rate,
            ..EngineSettings::default()
        })
    }
}

/// A progress bar on stderr, drawn only when stderr is a terminal.
struct Progress {
    on: bool,
    last: i32,
}

impl Progress {
    fn new(label: &str) -> Self {
        let on = std::io::stderr().is_terminal();
        if on {
            eprint!("{label}");
        }
        Progress { on, last: -1 }
    }

    fn update(&mut self, fraction: f32) {
        if !self.on {
            return;
        }
        let pct = (fraction * 100.0).floor() as i32;
        if pct == self.last {
            return;
        }
        self.last = pct;
        let filled = (fraction * 30.0).round() as usize;
        let mut e = std::io::stderr().lock();
        let _ = write!(
            e,
            "\r  [{}{}] {pct:3}%",
            "#".repeat(filled.min(30)),
            "-".repeat(30 - filled.min(30))
        );
        let _ = e.flush();
    }

    fn finish(&self) {
        if self.on {
            eprintln!();
        }
    }
}

/// Renders `score` and writes the WAV (and the trace) of `out`; `what` names the utterance in
/// messages.
pub fn render_and_write<const G: usize, const B: usize>(
    score: &Score<G, B>,
    out: &OutputArgs,
    what: &str,
) -> Result<()> {
    let settings = out.settings()?;
    // Refuse an over-long utterance before any work.
    engine::rendered_samples(score, &settings)?;
    let mut bar = Progress::new(&format!("rendering {what}"));
    let rendering = engine::render(score, &settings, out.trace.is_some(), &mut |f| {
        bar.update(f)
    });
    bar.finish();
    let rendering = rendering?;
    write_outputs(&rendering, out, what)
}

fn write_outputs(r: &Rendering, out: &OutputArgs, what: &str) -> Result<()> {
    let peak = r.samples.iter().fold(0.0f32, |m, &p| m.max(p.abs()));
    let scale = if peak > FULL_SCALE_PA {
        eprintln!(
            "tractus: {what} peaks at {peak:.3} Pa, above the {FULL_SCALE_PA} Pa full scale; \
             scaled down by {:.1} dB",
            20.0 * (peak / FULL_SCALE_PA).log10()
        );
        1.0 / peak
    } else {
        1.0 / FULL_SCALE_PA
    };
    let samples: Vec<f32> = r.samples.iter().map(|p| p * scale).collect();
    if let (Some(path), Some(trace)) = (&out.trace, &r.trace) {
        output::write_atomic(path, trace.to_csv().as_bytes())?;
    }
    if let Err(e) = output::write_wav(&out.output, &samples, r.sample_rate_hz) {
        if let Some(path) = &out.trace {
            let _ = std::fs::remove_file(path);
        }
        return Err(e);
    }
    Ok(())
}

/// Runs `tractus render`.
pub fn run(args: &Args) -> Result<()> {
    args.out.settings()?;
    let score = score_file::read_score(&args.score, &LIBRARY)?;
    let name = display_name(&args.score);
    render_and_write(&*score, &args.out, &name)
}

fn display_name(p: &Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| p.display().to_string())
}
