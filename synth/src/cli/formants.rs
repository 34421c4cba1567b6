//! `tractus formants AREA.csv`: formants, bandwidths and antiresonances of an area function by
//! the frequency-domain reference (chain matrices, Fant 1960; losses of Sondhi & Schroeter 1987;
//! piston radiation, Flanagan 1972 — see `tractus_acoustics::transfer`).
//!
//! Output on stdout, frequencies in Hz with one decimal:
//!
//! ```text
//! F1=507.1 F2=1427.9 F3=2377.2 F4=3336.6
//! B1=36.0 B2=60.0 B3=100.0 B4=145.0
//! ```
//!
//! A formant that does not exist below `--max-freq` (or a bandwidth that cannot be measured)
//! prints as `nan`; a tract with no resonance at all in the search range (one 0.035 cm long,
//! or a sound speed of 10³⁰ cm/s) is refused with its length and the quarter-wave resonance it
//! would have. With the velopharyngeal port open a third line lists the antiresonances,
//! `Z1=... Z2=...`. `--spectrum OUT.csv` also writes the gain `20·log10|U_out/U_glottis|` on the
//! search grid as `f_hz,gain_db`.

use crate::error::{Error, Result};
use crate::{area_csv, output};
use clap::{Args as ClapArgs, ValueEnum};
use std::fmt::Write as _;
use std::io::Write;
use std::path::PathBuf;
use tractus_acoustics::constants::SondhiSchroeter;
use tractus_acoustics::transfer::{
    Config, Losses, Radiation, Resonances, Search, TransferFunction,
};

/// Wall and air losses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum LossModel {
    /// Sondhi & Schroeter (1987): viscous, thermal and yielding-wall losses.
    SondhiSchroeter,
    /// No losses.
    None,
}

/// Termination of the lips and nostrils.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum RadiationModel {
    /// Parallel R–L piston in an infinite baffle (Flanagan 1972).
    Piston,
    /// Ideal open end, P = 0.
    Open,
}

/// Arguments of `tractus formants`.
#[derive(Clone, Debug, ClapArgs)]
pub struct Args {
    /// Area-function CSV: header `length_cm,area_cm2`, one row per section from glottis to lips.
    #[arg(value_name = "AREA.csv")]
    pub area: PathBuf,
    /// No losses and ideal open ends, the classic lossless reference: the same as
    /// `--losses none --radiation open`.
    #[arg(long, conflicts_with_all = ["losses", "radiation"])]
    pub lossless: bool,
    /// Loss model.
    #[arg(long, value_enum, default_value_t = LossModel::SondhiSchroeter)]
    pub losses: LossModel,
    /// Lip (and nostril) radiation.
    #[arg(long, value_enum, default_value_t = RadiationModel::Piston)]
    pub radiation: RadiationModel,
    /// Velopharyngeal port area, cm² (0 = velum raised, no nasal branch).
    #[arg(
        long = "nasal-coupling",
        allow_negative_numbers = true,
        value_name = "CM2",
        default_value_t = 0.0
    )]
    pub nasal_coupling_cm2: f32,
    /// Upper end of the formant search, Hz.
    #[arg(
        long = "max-freq",
        allow_negative_numbers = true,
        value_name = "HZ",
        default_value_t = 5000.0
    )]
    pub max_freq_hz: f64,
    /// Lower end of the formant search, Hz.
    #[arg(
        long = "min-freq",
        allow_negative_numbers = true,
        value_name = "HZ",
        default_value_t = 20.0
    )]
    pub min_freq_hz: f64,
    /// Grid step of the search, Hz.
    #[arg(
        long = "step",
        allow_negative_numbers = true,
        value_name = "HZ",
        default_value_t = 1.0
    )]
    pub step_hz: f64,
    /// Areas below this are raised to it, cm².
    #[arg(
        long = "min-area",
        allow_negative_numbers = true,
        value_name = "CM2",
        default_value_t = 0.001
    )]
    pub min_area_cm2: f64,
    /// Speed of sound, cm/s.
    #[arg(
        long = "sound-speed",
        allow_negative_numbers = true,
        value_name = "CM_S",
        default_value_t = 35_000.0
    )]
    pub sound_speed_cm_s: f64,
    /// Air density, g/cm³.
    #[arg(
        long = "density",
        allow_negative_numbers = true,
        value_name = "G_CM3",
        default_value_t = 1.14e-3
    )]
    pub density_g_cm3: f64,
    /// Also write the gain on the search grid to this CSV (`f_hz,gain_db`).
    #[arg(long, value_name = "OUT.csv")]
    pub spectrum: Option<PathBuf>,
}

impl Args {
    fn config(&self) -> Config {
        let mut cfg = Config::lossy();
        cfg.losses = match (self.lossless, self.losses) {
            (true, _) | (false, LossModel::None) => Losses::Lossless,
            (false, LossModel::SondhiSchroeter) => {
                Losses::SondhiSchroeter(SondhiSchroeter::default())
            }
        };
        cfg.radiation = match (self.lossless, self.radiation) {
            (true, _) | (false, RadiationModel::Open) => Radiation::OpenEnd,
            (false, RadiationModel::Piston) => Radiation::Piston,
        };
        cfg.min_area_cm2 = self.min_area_cm2;
        cfg.air.sound_speed_cm_s = self.sound_speed_cm_s;
        cfg.air.density_g_cm3 = self.density_g_cm3;
        cfg
    }

    fn search(&self) -> Result<Search> {
        let s = Search {
            f_min_hz: self.min_freq_hz,
            f_max_hz: self.max_freq_hz,
            step_hz: self.step_hz,
        };
        s.validate().map_err(|e| {
            Error::Usage(format!(
                "--min-freq {} --max-freq {} --step {}: {e}",
                s.f_min_hz, s.f_max_hz, s.step_hz
            ))
        })?;
        Ok(s)
    }
}

fn hz(v: Option<f64>) -> String {
    match v {
        Some(v) if v.is_finite() => format!("{v:.1}"),
        _ => "nan".into(),
    }
}

/// The text `tractus formants` prints for `res`.
pub fn report(res: &Resonances) -> String {
    let f = res.formants();
    let mut s = String::new();
    let line = |s: &mut String, key: char, value: &dyn Fn(usize) -> Option<f64>| {
        let fields: Vec<String> = (0..4)
            .map(|i| format!("{key}{}={}", i + 1, hz(value(i))))
            .collect();
        s.push_str(&fields.join(" "));
        s.push('\n');
    };
    line(&mut s, 'F', &|i| f.get(i).map(|x| x.f_hz));
    line(&mut s, 'B', &|i| f.get(i).and_then(|x| x.bandwidth_hz));
    if !res.antiresonances().is_empty() {
        let fields: Vec<String> = res
            .antiresonances()
            .iter()
            .enumerate()
            .map(|(i, a)| format!("Z{}={}", i + 1, hz(Some(a.f_hz))))
            .collect();
        s.push_str(&fields.join(" "));
        s.push('\n');
    }
    s
}

/// Runs `tractus formants`, printing to `out`.
pub fn run(args: &Args, out: &mut dyn Write) -> Result<()> {
    let search = args.search()?;
    let cfg = args.config();
    cfg.validate().map_err(|e| {
        Error::Usage(format!(
            "--sound-speed {} --density {} --min-area {}: {e}",
            args.sound_speed_cm_s, args.density_g_cm3, args.min_area_cm2
        ))
    })?;
    let mut outs = output::Outputs::new(&[&args.area])?;
    let spectrum = args.spectrum.as_deref().map(|p| outs.add(p)).transpose()?;
    let mut af = area_csv::read(&args.area)?;
    af.set_nasal_coupling_cm2(args.nasal_coupling_cm2)
        .map_err(|e| Error::Usage(format!("--nasal-coupling: {e}")))?;
    let tf = TransferFunction::new(&af, &cfg)
        .map_err(|e| Error::Usage(format!("{}: {e}", args.area.display())))?;
    let res = tf
        .resonances(&search)
        .map_err(|e| Error::Usage(e.to_string()))?;
    if res.formants().is_empty() {
        // Not even F1 below the search's top: a tract far from a vocal tract (or air far from
        // air). A uniform tube closed at the glottis resonates first at c/4L.
        let length_cm = af.total_length_cm() as f64;
        let quarter_wave_hz = args.sound_speed_cm_s / (4.0 * length_cm);
        return Err(Error::Usage(format!(
            "{}: no resonance between {} and {} Hz: the tract is {length_cm:.3} cm long, and at \
             {} cm/s a uniform tube that long first resonates near {quarter_wave_hz:.0} Hz \
             (a vocal tract is about 10 to 25 cm long, at about 35 000 cm/s)",
            args.area.display(),
            search.f_min_hz,
            search.f_max_hz,
            args.sound_speed_cm_s
        )));
    }
    if let Some(id) = spectrum {
        let mut csv = String::from("f_hz,gain_db\n");
        for f in search.grid_hz() {
            // Writing to a String cannot fail.
            let _ = writeln!(csv, "{f},{:.4}", tf.gain_db(f));
        }
        outs.write_all(id, csv.as_bytes())?;
    }
    out.write_all(report(&res).as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| Error::io("<stdout>", e))?;
    outs.commit()
}
