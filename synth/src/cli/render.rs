//! `tractus render SCORE -o OUT.wav [--rate HZ] [--trace TRACE.csv] [--plot DIR [--plot-times
//! MS,...]]`: a gestural score file
//! (JSON or TOML, `docs/scores.md`) rendered to speech by the engine ([`crate::engine`]):
//! controller, biomechanical plant, area function and the time-domain acoustics, one control
//! frame after another.
//!
//! The WAV is mono 16-bit PCM at `--rate` (default 44 100 Hz); full scale is
//! [`FULL_SCALE_PA`] of radiated sound pressure at 1 m (a louder render is scaled down to fit
//! and the command says so). `--trace` writes one CSV row per control frame with every
//! internal signal (columns in [`crate::engine::trace_columns`] and the README). `--plot` writes
//! the SVG plots of [`crate::plots`] into a directory (created if missing): the midsagittal
//! shape at the instants of `--plot-times` (milliseconds, comma-separated; by default each
//! vowel's and consonant's hold middle), the tongue surface node trajectories, the area function
//! over time and the waveform with its spectrogram and formant track. On a terminal,
//! a progress bar on stderr follows long renders. The score is read and checked before anything
//! is rendered, and nothing is written unless the whole render succeeds.

use crate::cli::vowel::FULL_SCALE_PA;
use crate::engine::{self, EngineSettings, Rendering};
use crate::error::{Error, Result};
use crate::{output, plots, score_file};
use clap::Args as ClapArgs;
use std::io::IsTerminal;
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
    /// Also write SVG plots (midsagittal shapes, node trajectories, area function, waveform
    /// with spectrogram and formants) into this directory.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Instants of the midsagittal plots, ms, comma-separated (default: each vowel's and
    /// consonant's hold middle). Needs --plot.
    #[arg(long = "plot-times", value_name = "MS,...", requires = "plot")]
    pub plot_times: Option<String>,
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
        if let Some(d) = &self.plot
            && (d == &self.output || Some(d) == self.trace.as_ref())
        {
            return Err(Error::Usage(format!(
                "--plot names the directory {}, which is also an output file",
                d.display()
            )));
        }
        if let Some(t) = &self.plot_times {
            plots::parse_times_ms(t)?;
        }
        Ok(EngineSettings {
            sample_rate_hz: rate,
            ..EngineSettings::default()
        })
    }
}

/// A progress bar on stderr, drawn only when stderr is a terminal: a short label of the
/// utterance, the phase (synthesis, then with `--plot` analysis and plots) and the part of it
/// done.
struct Progress {
    bar: indicatif::ProgressBar,
}

/// Longest label of the bar, characters.
const LABEL_CHARS: usize = 24;

/// Steps of the bar per phase.
const BAR_STEPS: u64 = 1000;

impl Progress {
    fn new(label: &str) -> Self {
        use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
        // Set up hidden, then shown on a terminal only.
        let bar = ProgressBar::with_draw_target(Some(BAR_STEPS), ProgressDrawTarget::hidden());
        if let Ok(style) = ProgressStyle::with_template("{prefix} {msg:9} [{bar:30}] {percent:>3}%")
        {
            bar.set_style(style.progress_chars("#>-"));
        }
        let short: String = match label.char_indices().nth(LABEL_CHARS) {
            Some((i, _)) => format!("{}…", &label[..i]),
            None => label.to_owned(),
        };
        bar.set_message("synthesis");
        bar.set_prefix(short);
        if std::io::stderr().is_terminal() {
            bar.set_draw_target(ProgressDrawTarget::stderr());
            // Redrawn ten times a second, so that a phase without updates of its own (the
            // analysis) shows as soon as it starts.
            bar.enable_steady_tick(std::time::Duration::from_millis(100));
        }
        Progress { bar }
    }

    /// Shows `phase` with `fraction` of it done.
    fn update(&self, phase: &'static str, fraction: f32) {
        self.bar.set_message(phase);
        self.bar
            .set_position((fraction.clamp(0.0, 1.0) * BAR_STEPS as f32) as u64);
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// Renders `score` and writes the WAV (and the trace and plots) of `out`; `what` names the
/// utterance in messages. The plot directory and instants are checked before the render.
pub fn render_and_write<const G: usize, const B: usize>(
    score: &Score<G, B>,
    out: &OutputArgs,
    what: &str,
) -> Result<()> {
    let settings = out.settings()?;
    // Refuse an over-long utterance before any work.
    let n = engine::rendered_samples(score, &settings)?;
    let rendered_s = n as f32 / settings.sample_rate_hz as f32;
    let times = out
        .plot_times
        .as_deref()
        .map(plots::parse_times_ms)
        .transpose()?;
    let mut job = match &out.plot {
        Some(dir) => Some(plots::PlotJob::new(
            dir,
            times.as_deref(),
            score,
            rendered_s,
        )?),
        None => None,
    };
    let bar = Progress::new(what);
    let rendering = engine::render_observed(
        score,
        &settings,
        out.trace.is_some() || job.is_some(),
        &mut |s| {
            if let Some(j) = job.as_mut() {
                j.observe(s)
            }
        },
        &mut |f| bar.update("synthesis", f),
    );
    let rendering = rendering.inspect_err(|_| bar.finish())?;
    let plots = job
        .map(|j| {
            j.finish_observed(&rendering, &mut |stage, f| match stage {
                plots::Stage::Analysis => bar.update("analysis", f),
                plots::Stage::Drawing => bar.update("plots", f),
            })
        })
        .transpose()
        .inspect_err(|_| bar.finish())?;
    bar.finish();
    write_outputs(&rendering, out, what)?;
    if let Some(p) = plots
        && let Err(e) = p.write()
    {
        // All or nothing: the WAV and trace go too.
        let _ = std::fs::remove_file(&out.output);
        if let Some(path) = &out.trace {
            let _ = std::fs::remove_file(path);
        }
        return Err(e);
    }
    Ok(())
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
