//! Fitting the posture library: `tractus fit-postures` finds each articulatory posture of
//! [`tractus_core::postures`] by optimisation against its goals on the biomechanical plant, and
//! writes the table the core reads (`core/src/postures/table.rs`).
//!
//! # Goals
//! - **Vowels** (`i e ɛ æ ɑ ɔ o u ʊ ʌ`): the steady-state F1–F3 means of the men of Hillenbrand,
//!   Getty, Clark & Wheeler (1995, JASA 97:3099–3111; `synth/data/vowels_hillenbrand_1995.csv`),
//!   with their standard deviations as the scale. `a` has no row there and takes ɑ's; `ə` aims
//!   at the uniform tube's 500, 1500, 2500 Hz with ʌ's deviations. A vowel sets every muscle,
//!   the jaw rotation, the lip aperture and protrusion and the larynx height. It is reached
//!   from rest by a 75 ms constant-rate shift of the commands (the transition of the seed's
//!   Table 1, Perrier, Payan, Zandipour & Perkell 2003) and measured 0.3 s after the shift
//!   starts; its formants come from the frequency-domain reference
//!   ([`tractus_acoustics::transfer`], Sondhi–Schroeter losses, piston radiation, nasal port
//!   closed). Met when |z| ≤ 1 for F1 and F2, the formants at 0.25 s are within 0.5 SD of
//!   those at 0.5 s (the vowel is in place within the front end's 200 ms hold), the narrowest
//!   section stays at or above 0.25 cm² (not a fricative) and no section is closed.
//! - **Stops** (articulatory goals, after the seed's §3.1: virtual targets beyond the wall, so
//!   that contact, its force and duration come from the mechanics): from a context vowel
//!   settled 0.3 s, the consonant's channels shift to its posture in 75 ms and hold 150 ms; a
//!   section must close at the goal's place within the time, stay closed to the end of the hold,
//!   with at most 1 mm penetration, and the tract must not close elsewhere. `k_back` (only GGP
//!   and STY, as the seed's \[k\]) closes at the velum (it may extend onto the hard palate) from
//!   `a` and from `u`, `k_front` at the hard palate (it may extend onto the velum) from `i`, both
//!   within 100 ms; `t` (the tip muscles GGA SL IL, then with GGP, then with the jaw if those
//!   do not suffice) at the alveolar ridge from `a` within 75 ms; `p` (lip aperture only) at the
//!   lips from `a` within 50 ms.
//! - **Constrictions** from `a`, in every frame of the second half of the hold (150–225 ms after
//!   the shift starts), the narrowest section open and in range: `s` 0.05–0.15 cm², 1.5–2.5 cm
//!   behind the lip opening; `sh` 0.1–0.3 cm², 2.5–4 cm behind it, lips rounded (protruded 3–8 mm, 4–10 mm apart:
//!   the front cavity of a postalveolar); `l`
//!   (in the midsagittal area function a lateral is an open constriction) 0.2–0.4 cm² at the
//!   alveolar ridge; `f` (lip aperture only) 0.1–0.2 cm² at the lips.
//!
//! A wall place is the region of the outer wall a grid line meets, as [`tractus_core::geometry`]
//! classifies it: pharynx, velum (posterior nasal spine to uvula), hard palate, alveolar ridge
//! (within 15 mm of the upper incisor edge); the lip tube is the lips. Distances behind the lips
//! run along the area function from the lip opening to a section's centre.
//!
//! # Method
//! Each posture's free channels are scaled to the unit box and searched by CMA-ES
//! ([`cmaes`], Hansen 2016): a scan of random points finds the basins, runs start from rest and
//! from the three best scanned points that lie apart, and a narrow polish follows from the
//! best run; every random number comes from seeds fixed by the posture's name, so a fit is the
//! same, bit
//! for bit, on every run, alone (`--only`) or with the others, on any number of threads. The
//! objective is zero at the goal and grows smoothly away from it: for vowels
//! `z1² + z2² + 0.25 z3²` plus penalties for a settling drift above 0.5 SD, a section below
//! 0.25 cm² and a closure (the drift and the section as limits: a step of 5 within 2 % of
//! them); for stops the closure's lateness beyond a preferred time (75 ms for
//! \[k\], 60 ms for \[t\], 40 ms for \[p\]: a margin beyond the wall), frames open again,
//! closure elsewhere and penetration, and without closure the area left at the place (its
//! median over the hold); for
//! constrictions the log-area outside the range (narrowed by 10 % at each end) and a narrower
//! section elsewhere. Every objective adds a small effort term (3e-3 per mm of |Δλ| and of lip
//! protrusion and larynx height, 5e-3 per degree of jaw rotation, 1.5e-3 per mm of lip aperture
//! away from rest) so that of two postures that meet the goals the simpler one wins; after the
//! search each channel in turn is tried at rest and left there when that does not raise the
//! objective. Consonants try their channel sets from the fewest channels up and keep the first
//! that meets the goals. While searching, formants come from [`coarse_search`] and a vowel's
//! settling formants only near its goal. Fitted values are rounded to 0.01 mm (degree) and
//! re-evaluated as rounded on the 1 Hz grid; the table's comments and the report are that
//! evaluation. Consonants are fitted on the vowel postures of the same run (or of the
//! checked-in table for the vowels not refitted).
//!
//! A goal the plant cannot reach is reported as missed, the best posture found is written
//! anyway, and the command exits with code 1; `--check` evaluates the checked-in table (the
//! library compiled into the binary) without fitting and fails the same way.

pub mod cmaes;

use crate::engine::EngineSettings;
use crate::error::{Error, Result};
use std::fmt::Write as _;
use tractus_acoustics::transfer::{Config, Search, TransferFunction};
use tractus_core::area::{AreaFunction, MAX_SECTIONS};
use tractus_core::articulators::ArticulatorParams;
use tractus_core::postures::{LIBRARY, Posture, PostureKind, VOWELS};
use tractus_core::speaker::Region;
use tractus_core::{Articulator, MotorCommand, Muscle, Plant, Speaker, Tier};

use cmaes::{Outcome, Settings, minimize};

/// The commands' constant-rate transition toward a posture, s (Table 1 of the seed).
pub const TRANSITION_S: f32 = 0.075;
/// A vowel is measured this long after its transition starts, s.
pub const VOWEL_MEASURE_S: f32 = 0.3;
/// Settling check: the formants at this time, s, …
pub const VOWEL_EARLY_S: f32 = 0.25;
/// … against those at this time, s.
pub const VOWEL_LATE_S: f32 = 0.5;
/// Largest settling drift of F1 and F2 between [`VOWEL_EARLY_S`] and [`VOWEL_LATE_S`], SD.
pub const MAX_DRIFT_SD: f64 = 0.5;
/// Largest |z| of F1 and F2 that meets a vowel goal.
pub const MAX_Z: f64 = 1.0;
/// Smallest section a vowel may have, cm².
pub const MIN_VOWEL_AREA_CM2: f32 = 0.25;
/// Time a context vowel settles before the consonant starts, s.
pub const CONTEXT_SETTLE_S: f32 = 0.3;
/// Hold of a consonant after its transition, s (Table 1 of the seed).
pub const CONSONANT_HOLD_S: f32 = 0.15;
/// A constriction is checked from this long after its transition starts, s.
pub const CONSTRICTION_FROM_S: f32 = 0.15;
/// Deepest penetration of the tongue into a wall a stop may cause, mm.
pub const MAX_PENETRATION_MM: f32 = 1.0;

/// Hillenbrand et al. (1995), steady-state statistics by group and vowel.
const HILLENBRAND_CSV: &str = include_str!("../data/vowels_hillenbrand_1995.csv");

/// A region of the outer wall (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Place {
    /// The pharyngeal wall, below and behind the velum.
    Pharynx,
    /// The velum (soft palate).
    Velum,
    /// The hard palate behind the alveolar ridge.
    HardPalate,
    /// The alveolar ridge and the upper incisors' lingual face.
    Alveolar,
    /// Between the lips.
    Labial,
}

impl Place {
    /// The place of a wall region of [`tractus_core::geometry`]: every pharyngeal region is
    /// the pharynx.
    pub fn of(r: Region) -> Place {
        match r {
            Region::Larynx | Region::LowPharynx | Region::MidPharynx | Region::Oropharynx => {
                Place::Pharynx
            }
            Region::Velum => Place::Velum,
            Region::HardPalate => Place::HardPalate,
            Region::Alveolar => Place::Alveolar,
            Region::Labial => Place::Labial,
        }
    }

    /// Lower-case name for reports.
    pub fn name(self) -> &'static str {
        match self {
            Place::Pharynx => "pharynx",
            Place::Velum => "velum",
            Place::HardPalate => "hard palate",
            Place::Alveolar => "alveolar",
            Place::Labial => "lips",
        }
    }
}

/// A command channel a posture may set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Channel {
    /// λ shift of a muscle, mm.
    Lambda(Muscle),
    /// An articulator coordinate, in its unit.
    Articulator(Articulator),
}

impl Channel {
    /// Jaw rotation, degrees.
    pub const JAW: Channel = Channel::Articulator(Articulator::JawRotation);
    /// Forward translation of the condyle, mm.
    pub const JAW_TRANSLATION: Channel = Channel::Articulator(Articulator::JawTranslation);
    /// Lip aperture, mm.
    pub const LIP_APERTURE: Channel = Channel::Articulator(Articulator::LipAperture);
    /// Lip protrusion, mm.
    pub const LIP_PROTRUSION: Channel = Channel::Articulator(Articulator::LipProtrusion);
    /// Larynx height, mm.
    pub const LARYNX: Channel = Channel::Articulator(Articulator::Larynx);

    /// Short name for reports.
    pub fn name(self) -> &'static str {
        match self {
            Channel::Lambda(m) => m.name(),
            Channel::Articulator(a) => match a {
                Articulator::JawRotation => "jaw",
                Articulator::JawTranslation => "jaw translation",
                Articulator::LipAperture => "lip aperture",
                Articulator::LipProtrusion => "lip protrusion",
                Articulator::Velum => "velum",
                Articulator::Larynx => "larynx",
            },
        }
    }

    fn unit(self) -> &'static str {
        match self {
            Channel::Articulator(Articulator::JawRotation) => "°",
            Channel::Articulator(Articulator::Velum) => " cm²",
            _ => " mm",
        }
    }

    /// The value `p` sets on this channel.
    pub fn get(self, p: &Posture) -> Option<f32> {
        match self {
            Channel::Lambda(m) => p.delta_lambda_mm[m.index()],
            Channel::Articulator(a) => p.articulator(a),
        }
    }

    fn set(self, p: &mut Posture, v: f32) {
        match self {
            Channel::Lambda(m) => p.delta_lambda_mm[m.index()] = Some(v),
            Channel::Articulator(a) => p.set_articulator(a, Some(v)),
        }
    }

    /// Effort per unit of |value − rest| (see the module doc).
    fn effort_weight(self) -> f64 {
        match self {
            Channel::Articulator(Articulator::JawRotation) => 5e-3,
            Channel::Articulator(Articulator::LipAperture) => 1.5e-3,
            Channel::Lambda(_) | Channel::Articulator(_) => 3e-3,
        }
    }

    fn rest(self, rest: &MotorCommand) -> f32 {
        match self {
            Channel::Lambda(m) => rest.delta_lambda_mm[m.index()],
            Channel::Articulator(a) => rest[a],
        }
    }
}

/// A channel the fit may move, within `[lo, hi]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Free {
    /// Which channel.
    pub channel: Channel,
    /// Lowest value.
    pub lo: f32,
    /// Highest value.
    pub hi: f32,
}

/// Formant targets of a vowel, Hz.
#[derive(Clone, Debug, PartialEq)]
pub struct VowelGoal {
    /// F1..F3 means.
    pub mean_hz: [f64; 3],
    /// Their standard deviations.
    pub sd_hz: [f64; 3],
    /// Where the numbers come from.
    pub source: String,
}

/// A closure of the tract.
#[derive(Clone, Debug, PartialEq)]
pub struct ClosureGoal {
    /// Where a section must close.
    pub places: &'static [Place],
    /// Where else the closure may extend.
    pub spans: &'static [Place],
    /// The vowels it must close from.
    pub contexts: &'static [&'static str],
    /// Latest closure after the transition starts, s.
    pub max_time_s: f32,
    /// Closure time the objective aims at (a margin beyond the wall), s.
    pub preferred_time_s: f32,
}

/// An open constriction.
#[derive(Clone, Debug, PartialEq)]
pub struct ConstrictionGoal {
    /// Range of the narrowest area, cm².
    pub area_cm2: [f32; 2],
    /// Range of its distance behind the lip opening, cm, if constrained.
    pub behind_lips_cm: Option<[f32; 2]>,
    /// Places allowed for it (empty: any).
    pub places: &'static [Place],
    /// The vowel it is made from.
    pub context: &'static str,
    /// Whether the constriction is the lips' (else the narrowest grid line).
    pub at_lips: bool,
}

/// What a posture must achieve.
#[derive(Clone, Debug, PartialEq)]
pub enum Goal {
    /// Formants.
    Vowel(VowelGoal),
    /// A closure.
    Closure(ClosureGoal),
    /// A narrow opening.
    Constriction(ConstrictionGoal),
}

/// One posture to fit: its goal and the channels it may set (sets tried in order).
#[derive(Clone, Debug, PartialEq)]
pub struct Spec {
    /// Posture name.
    pub name: &'static str,
    /// Its kind.
    pub kind: PostureKind,
    /// Its goal.
    pub goal: Goal,
    /// Candidate channel sets, simplest first.
    pub channel_sets: Vec<Vec<Free>>,
    /// A known command that meets the goal from rest on the plant (found with `tractus
    /// posture`), searched from as well: the channels of a set it names start at its values,
    /// the others at rest. Empty when there is none.
    pub hint: Vec<(Channel, f32)>,
}

/// A muscle's λ shift over the plant's whole command range: negative recruits the muscle, positive
/// relaxes it further (its threshold above its length, so that being stretched by the others
/// does not recruit it: a reciprocal command).
fn lam(m: Muscle) -> Free {
    let r = m.lambda_range_mm();
    Free {
        channel: Channel::Lambda(m),
        lo: -r,
        hi: r,
    }
}

fn free(channel: Channel, lo: f32, hi: f32) -> Free {
    Free { channel, lo, hi }
}

/// An articulator channel over the plant's whole command range ([`ArticulatorParams`]).
fn whole(channel: Channel) -> Free {
    let r = ArticulatorParams::default();
    let [lo, hi] = match channel {
        Channel::Lambda(m) => return lam(m),
        Channel::Articulator(a) => r.range(a),
    };
    free(channel, lo, hi)
}

/// The men's F1–F3 means and SDs of one vowel (IPA) in the Hillenbrand table.
pub fn hillenbrand_men(ipa: &str) -> Result<VowelGoal> {
    let path = "synth/data/vowels_hillenbrand_1995.csv";
    let mut lines = HILLENBRAND_CSV.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| Error::Parse {
                path: path.into(),
                line: 1,
                message: format!("no column {name:?}"),
            })
    };
    let (g, v) = (col("group")?, col("vowel_ipa")?);
    let cols = [
        (col("F1_mean")?, col("F1_sd")?),
        (col("F2_mean")?, col("F2_sd")?),
        (col("F3_mean")?, col("F3_sd")?),
    ];
    for (i, line) in lines.enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        if f.get(g) != Some(&"men") || f.get(v) != Some(&ipa) {
            continue;
        }
        let num = |k: usize| -> Result<f64> {
            f.get(k)
                .and_then(|s| s.trim().parse::<f64>().ok())
                .filter(|x| x.is_finite() && *x > 0.0)
                .ok_or_else(|| Error::Parse {
                    path: path.into(),
                    line: i + 2,
                    message: format!("column {} is not a positive number", header[k]),
                })
        };
        let mut mean_hz = [0.0; 3];
        let mut sd_hz = [0.0; 3];
        for (k, (m, s)) in cols.iter().enumerate() {
            mean_hz[k] = num(*m)?;
            sd_hz[k] = num(*s)?;
        }
        return Ok(VowelGoal {
            mean_hz,
            sd_hz,
            source: format!("Hillenbrand et al. 1995, men, {ipa}"),
        });
    }
    Err(Error::Internal(format!(
        "{path}: no row for the men's {ipa:?}"
    )))
}

/// The vowel channels: every muscle, the jaw, the lips' protrusion and the larynx over the
/// plant's command ranges, the lip aperture from 2 mm (a vowel's lips stay apart) to 25 mm.
fn vowel_channels() -> Vec<Free> {
    let r = ArticulatorParams::default();
    let mut v: Vec<Free> = Muscle::ALL.into_iter().map(lam).collect();
    v.push(whole(Channel::JAW));
    v.push(free(
        Channel::LIP_APERTURE,
        2.0,
        25.0_f32.min(r.lip_aperture_mm[1]),
    ));
    v.push(whole(Channel::LIP_PROTRUSION));
    v.push(whole(Channel::LARYNX));
    v
}

/// Tongue-tip channel sets: the tip muscles, then with GGP, then with the jaw, then the whole
/// tongue with the jaw's rotation and translation and the larynx (the tip's place depends on
/// the body under it: an apical stop or channel is braced by the other muscles, some relaxed
/// beyond rest so that the stretch does not recruit them); `extra` is in every set.
fn tip_channels(extra: &[Free]) -> Vec<Vec<Free>> {
    let tip = [lam(Muscle::Gga), lam(Muscle::Sl), lam(Muscle::Il)];
    let mut a: Vec<Free> = tip.to_vec();
    a.extend_from_slice(extra);
    let mut b = vec![lam(Muscle::Ggp)];
    b.extend_from_slice(&a);
    let mut c = b.clone();
    c.push(whole(Channel::JAW));
    let mut d: Vec<Free> = Muscle::ALL.into_iter().map(lam).collect();
    d.extend_from_slice(extra);
    d.push(whole(Channel::JAW));
    d.push(whole(Channel::JAW_TRANSLATION));
    d.push(whole(Channel::LARYNX));
    vec![a, b, c, d]
}

/// Dorsal stop channel sets, after the seed's \[k\] (Perrier et al. 2003, §3.1): GGP and STY
/// recruited (λ below rest) and the other tongue muscles not recruited (λ at or above rest, so
/// that the vowel's activation is withdrawn); then with the jaw and the larynx (the hyoid rises
/// with the dorsum).
fn dorsal_channels() -> Vec<Vec<Free>> {
    let mut a = Vec::new();
    for m in Muscle::ALL {
        let r = m.lambda_range_mm();
        a.push(match m {
            Muscle::Ggp | Muscle::Sty => free(Channel::Lambda(m), -r, 0.0),
            _ => free(Channel::Lambda(m), 0.0, r),
        });
    }
    let mut b = a.clone();
    b.push(whole(Channel::JAW));
    b.push(whole(Channel::LARYNX));
    vec![a, b]
}

/// A hint as channel–value pairs: `(muscle, Δλ mm)` for the muscles named, then the jaw's
/// rotation (°) and translation (mm) and the larynx height (mm).
fn hint(lambda: &[(Muscle, f32)], jaw: [f32; 2], larynx: f32) -> Vec<(Channel, f32)> {
    let mut h: Vec<(Channel, f32)> = lambda
        .iter()
        .map(|&(m, v)| (Channel::Lambda(m), v))
        .collect();
    h.push((Channel::JAW, jaw[0]));
    h.push((Channel::JAW_TRANSLATION, jaw[1]));
    h.push((Channel::LARYNX, larynx));
    h
}

/// Every posture of the table with its goal, in table order.
pub fn specs() -> Result<Vec<Spec>> {
    let mut out = Vec::new();
    let vowel = |name: &'static str, goal: VowelGoal| Spec {
        name,
        kind: PostureKind::Vowel,
        goal: Goal::Vowel(goal),
        channel_sets: vec![vowel_channels()],
        hint: Vec::new(),
    };
    // Every vowel but ə from the table; ə after them.
    for name in VOWELS.into_iter().filter(|&v| v != "ə") {
        let ipa = if name == "a" { "ɑ" } else { name };
        let mut g = hillenbrand_men(ipa)?;
        if name == "a" {
            g.source = "Hillenbrand et al. 1995, men, ɑ (no row for a)".into();
        }
        out.push(vowel(name, g));
    }
    let uh = hillenbrand_men("ʌ")?;
    out.push(vowel(
        "ə",
        VowelGoal {
            mean_hz: [500.0, 1500.0, 2500.0],
            sd_hz: uh.sd_hz,
            source: "uniform tube, with the SDs of ʌ (Hillenbrand et al. 1995, men)".into(),
        },
    ));
    use Muscle::{Gga, Ggp, Hyo, Il, Sl, Sty, Ver};
    let body = |name, places, spans, contexts, hint| Spec {
        name,
        kind: PostureKind::Consonant(Tier::TongueBody),
        goal: Goal::Closure(ClosureGoal {
            places,
            spans,
            contexts,
            max_time_s: 0.1,
            preferred_time_s: 0.075,
        }),
        channel_sets: dorsal_channels(),
        hint,
    };
    out.push(body(
        "k_front",
        &[Place::HardPalate],
        &[Place::Velum],
        &["i"],
        hint(&[(Ggp, -11.0), (Sty, -10.0)], [-2.0, 1.0], 11.0),
    ));
    out.push(body(
        "k_back",
        &[Place::Velum],
        &[Place::HardPalate],
        &["a", "u"],
        hint(
            &[
                (Ggp, -3.0),
                (Sty, -20.0),
                (Gga, 10.0),
                (Hyo, 10.0),
                (Sl, 10.0),
                (Il, 10.0),
                (Ver, 5.0),
            ],
            [-2.0, 0.0],
            14.0,
        ),
    ));
    out.push(Spec {
        name: "t",
        kind: PostureKind::Consonant(Tier::TongueTip),
        goal: Goal::Closure(ClosureGoal {
            places: &[Place::Alveolar],
            spans: &[Place::HardPalate],
            contexts: &["a"],
            max_time_s: 0.075,
            preferred_time_s: 0.06,
        }),
        channel_sets: tip_channels(&[]),
        hint: hint(
            &[
                (Sl, -20.0),
                (Ver, -3.0),
                (Gga, 20.0),
                (Sty, 15.0),
                (Il, 15.0),
            ],
            [-3.0, 0.0],
            8.0,
        ),
    });
    let tip = |name, area_cm2, behind_lips_cm, places, extra: &[Free], hint| Spec {
        name,
        kind: PostureKind::Consonant(Tier::TongueTip),
        goal: Goal::Constriction(ConstrictionGoal {
            area_cm2,
            behind_lips_cm,
            places,
            context: "a",
            at_lips: false,
        }),
        channel_sets: tip_channels(extra),
        hint,
    };
    out.push(tip(
        "s",
        [0.05, 0.15],
        Some([1.5, 2.5]),
        &[],
        &[],
        hint(
            &[
                (Ggp, -15.2),
                (Gga, -14.6),
                (Hyo, 14.9),
                (Sty, 10.8),
                (Ver, -6.4),
                (Sl, -14.9),
                (Il, 14.6),
            ],
            [-2.1, 4.5],
            6.9,
        ),
    ));
    out.push(tip(
        "sh",
        [0.1, 0.3],
        Some([2.5, 4.0]),
        &[],
        &[
            free(Channel::LIP_PROTRUSION, 3.0, 8.0),
            free(Channel::LIP_APERTURE, 4.0, 10.0),
        ],
        hint(
            &[
                (Ggp, -6.6),
                (Gga, 15.3),
                (Hyo, 3.6),
                (Sty, 18.4),
                (Ver, 5.5),
                (Sl, 12.1),
                (Il, 15.8),
            ],
            [-2.3, 5.8],
            3.7,
        ),
    ));
    out.push(tip(
        "l",
        [0.2, 0.4],
        None,
        &[Place::Alveolar],
        &[],
        Vec::new(),
    ));
    // A bilateral closure from an open vowel takes the lips most of the 75 ms transition (the
    // command crosses zero aperture about 55 ms in); a stop aims beyond it, so closing within
    // 100 ms, as the dorsal stops, is the goal.
    out.push(Spec {
        name: "p",
        kind: PostureKind::Consonant(Tier::Lips),
        goal: Goal::Closure(ClosureGoal {
            places: &[Place::Labial],
            spans: &[],
            contexts: &["a"],
            max_time_s: 0.1,
            preferred_time_s: 0.075,
        }),
        channel_sets: vec![vec![free(Channel::LIP_APERTURE, -10.0, 0.0)]],
        hint: Vec::new(),
    });
    out.push(Spec {
        name: "f",
        kind: PostureKind::Consonant(Tier::Lips),
        goal: Goal::Constriction(ConstrictionGoal {
            area_cm2: [0.1, 0.2],
            behind_lips_cm: None,
            places: &[Place::Labial],
            context: "a",
            at_lips: true,
        }),
        channel_sets: vec![vec![free(Channel::LIP_APERTURE, 0.0, 8.0)]],
        hint: Vec::new(),
    });
    Ok(out)
}

/// The generic male plant at rest, on which postures are fitted and checked.
#[derive(Clone, Debug)]
pub struct Rig {
    plant: Plant,
    rest: MotorCommand,
    section_place: Vec<Place>,
}

impl Rig {
    /// The generic male speaker's plant, with the parameters the speech engine runs it with
    /// ([`crate::engine`]: its control frame and mechanics step at the default sample rate).
    pub fn new() -> Result<Rig> {
        let speaker = Speaker::generic_male();
        let synth = EngineSettings::default().synthesizer()?;
        let params = *synth.plant().params();
        let plant = Plant::new(&speaker, params)
            .map_err(|e| Error::Internal(format!("the generic plant: {e}")))?;
        let rest = MotorCommand::rest(&speaker);
        let mut section_place: Vec<Place> = plant
            .geometry()
            .regions()
            .iter()
            .map(|&r| Place::of(r))
            .collect();
        section_place.resize(plant.area_function().len(), Place::Labial);
        Ok(Rig {
            plant,
            rest,
            section_place,
        })
    }

    /// The control frame, s.
    pub fn frame_s(&self) -> f32 {
        self.plant.params().frame_s
    }

    /// The rest command.
    pub fn rest(&self) -> &MotorCommand {
        &self.rest
    }

    /// The wall place of each section of the area function, glottis first (the lip tube's
    /// sections are [`Place::Labial`]).
    pub fn section_places(&self) -> &[Place] {
        &self.section_place
    }

    fn frames(&self, t_s: f32) -> usize {
        (t_s / self.plant.params().frame_s).round() as usize
    }

    /// Runs from rest toward `target` (a 75 ms constant-rate shift, then held) and takes the
    /// area function at 0.25, 0.3 and 0.5 s.
    pub fn run_vowel(&self, target: &MotorCommand) -> VowelRun {
        let mut plant = self.plant.clone();
        let dt = plant.params().frame_s;
        let at = [
            self.frames(VOWEL_EARLY_S),
            self.frames(VOWEL_MEASURE_S),
            self.frames(VOWEL_LATE_S),
        ];
        let mut snaps = [Snapshot {
            area: *plant.area_function(),
            contact: false,
        }; 3];
        for k in 1..=at[2] {
            plant.step(&ramp(&self.rest, target, k as f32 * dt / TRANSITION_S));
            for (s, &f) in snaps.iter_mut().zip(&at) {
                if k == f {
                    *s = Snapshot {
                        area: *plant.area_function(),
                        contact: plant.tongue_wall_contact(),
                    };
                }
            }
        }
        VowelRun {
            early: snaps[0],
            measure: snaps[1],
            late: snaps[2],
            fault: plant.fault().is_some() || plant.silenced(),
        }
    }

    /// The plant after [`CONTEXT_SETTLE_S`] from rest toward the vowel command `vowel`.
    pub fn settle(&self, vowel: &MotorCommand) -> Plant {
        let mut plant = self.plant.clone();
        let dt = plant.params().frame_s;
        for k in 1..=self.frames(CONTEXT_SETTLE_S) {
            plant.step(&ramp(&self.rest, vowel, k as f32 * dt / TRANSITION_S));
        }
        plant
    }

    /// From `settled` (holding `from`), a 75 ms shift to `to` and a 150 ms hold, observed
    /// every frame.
    pub fn run_consonant(
        &self,
        settled: &Plant,
        from: &MotorCommand,
        to: &MotorCommand,
    ) -> ConsonantRun {
        let mut plant = settled.clone();
        let dt = plant.params().frame_s;
        let n = self.frames(TRANSITION_S + CONSONANT_HOLD_S);
        let mut frames = Vec::with_capacity(n);
        for k in 1..=n {
            plant.step(&ramp(from, to, k as f32 * dt / TRANSITION_S));
            frames.push(self.observe(&plant, k as f32 * dt));
        }
        ConsonantRun {
            frames,
            fault: plant.fault().is_some() || plant.silenced(),
        }
    }

    fn observe(&self, plant: &Plant, t_s: f32) -> Obs {
        let af = plant.area_function();
        let n = af.len().min(MAX_SECTIONS);
        let mut area_cm2 = [0.0; MAX_SECTIONS];
        let mut behind = [0.0; MAX_SECTIONS];
        area_cm2[..n].copy_from_slice(&af.areas_cm2()[..n]);
        behind[..n].copy_from_slice(&behind_lips_cm(af)[..n]);
        Obs {
            t_s,
            area_cm2,
            behind_lips_cm: behind,
            sections: n,
            penetration_mm: plant.max_penetration_mm(),
            force_n: plant.contact_force_n(),
        }
    }
}

/// Distance from the lip opening to the centre of each section, cm.
fn behind_lips_cm(af: &AreaFunction) -> Vec<f32> {
    let l = af.lengths_cm();
    let mut out = vec![0.0; l.len()];
    let mut acc = 0.0;
    for i in (0..l.len()).rev() {
        out[i] = acc + 0.5 * l[i];
        acc += l[i];
    }
    out
}

/// `base` with the channels `p` sets.
pub fn command(base: &MotorCommand, p: &Posture) -> MotorCommand {
    let mut c = *base;
    for (o, v) in c.delta_lambda_mm.iter_mut().zip(&p.delta_lambda_mm) {
        if let Some(v) = v {
            *o = *v;
        }
    }
    for a in Articulator::ALL {
        if let Some(v) = p.articulator(a) {
            c[a] = v;
        }
    }
    c
}

/// The constant-rate shift from `from` to `to`, a fraction `frac` of the way (held at `to`
/// from `frac` = 1 on), as the controller's level 1 moves every channel.
pub fn ramp(from: &MotorCommand, to: &MotorCommand, frac: f32) -> MotorCommand {
    if frac >= 1.0 {
        return *to;
    }
    let f = frac.max(0.0);
    let l = |a: f32, b: f32| a + (b - a) * f;
    let mut c = *to;
    for (o, (a, b)) in c
        .delta_lambda_mm
        .iter_mut()
        .zip(from.delta_lambda_mm.iter().zip(&to.delta_lambda_mm))
    {
        *o = l(*a, *b);
    }
    for a in Articulator::ALL {
        c[a] = l(from[a], to[a]);
    }
    c
}

/// The tract at one moment of a vowel run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Snapshot {
    /// The area function.
    pub area: AreaFunction,
    /// Whether the tongue touched a wall.
    pub contact: bool,
}

/// A vowel run: the tract at 0.25, 0.3 and 0.5 s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VowelRun {
    /// At [`VOWEL_EARLY_S`].
    pub early: Snapshot,
    /// At [`VOWEL_MEASURE_S`].
    pub measure: Snapshot,
    /// At [`VOWEL_LATE_S`].
    pub late: Snapshot,
    /// Whether the plant's guard tripped.
    pub fault: bool,
}

/// One frame of a consonant run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Obs {
    /// Time since the consonant's transition started, s.
    pub t_s: f32,
    /// Area of each section, glottis first, cm² (the first `sections`).
    pub area_cm2: [f32; MAX_SECTIONS],
    /// Distance of each section's centre behind the lip opening, cm.
    pub behind_lips_cm: [f32; MAX_SECTIONS],
    /// Number of sections.
    pub sections: usize,
    /// Deepest penetration in the frame, mm.
    pub penetration_mm: f32,
    /// Total tongue contact force, N.
    pub force_n: f32,
}

impl Obs {
    /// The section areas, cm².
    pub fn areas(&self) -> &[f32] {
        &self.area_cm2[..self.sections]
    }

    /// Index of the narrowest section (the first of equals).
    pub fn narrowest(&self) -> usize {
        let a = self.areas();
        (1..a.len()).fold(0, |k, j| if a[j] < a[k] { j } else { k })
    }

    /// Whether any section is closed.
    pub fn closed(&self) -> bool {
        self.areas().contains(&0.0)
    }
}

/// A consonant run.
#[derive(Clone, Debug, PartialEq)]
pub struct ConsonantRun {
    /// Every frame.
    pub frames: Vec<Obs>,
    /// Whether the plant's guard tripped.
    pub fault: bool,
}

/// The formant search used while fitting: an 8 Hz grid to 4 kHz, whose parabolic peaks are
/// within about 1 Hz of the 1 Hz grid of [`Search::default`] that the report and `--check`
/// use.
pub fn coarse_search() -> Search {
    Search {
        f_min_hz: 20.0,
        f_max_hz: 4000.0,
        step_hz: 8.0,
    }
}

/// While searching, a vowel's settling drift is measured only when its z² summed over F1–F3
/// is at most this.
const DRIFT_NEAR_Z2: f64 = 16.0;

/// F1–F3 of an open area function, Hz; `None` when a section is closed or fewer than three
/// formants lie on the grid.
pub fn formants(af: &AreaFunction, search: &Search) -> Option<[f64; 3]> {
    if af.areas_cm2().contains(&0.0) {
        return None;
    }
    let tf = TransferFunction::new(af, &Config::lossy()).ok()?;
    let r = tf.resonances(search).ok()?;
    Some([r.formant_hz(1)?, r.formant_hz(2)?, r.formant_hz(3)?])
}

/// A vowel posture's measurements.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VowelEval {
    /// F1–F3 at [`VOWEL_MEASURE_S`], Hz.
    pub formants_hz: Option<[f64; 3]>,
    /// At [`VOWEL_EARLY_S`].
    pub early_hz: Option<[f64; 3]>,
    /// At [`VOWEL_LATE_S`].
    pub late_hz: Option<[f64; 3]>,
    /// Smallest section area over the three moments, cm².
    pub narrowest_cm2: f32,
    /// Its distance behind the lip opening, cm.
    pub narrowest_behind_lips_cm: f32,
    /// Tongue–wall contact at the measuring time.
    pub contact: bool,
    /// The plant's guard tripped.
    pub fault: bool,
}

impl VowelEval {
    /// From a run, with formants on `search`.
    pub fn new(run: &VowelRun, search: &Search) -> Self {
        Self::measured(run, search, None)
    }

    /// As [`VowelEval::new`], but the settling formants are computed only when those at the
    /// measuring time are within `near` (z² summed over F1–F3 against `goal`) of the goal:
    /// far from it the drift does not matter, and the search saves two formant searches.
    pub fn measured(run: &VowelRun, search: &Search, near: Option<(&VowelGoal, f64)>) -> Self {
        let mut narrowest = (f32::MAX, 0.0);
        for s in [&run.early, &run.measure, &run.late] {
            let (i, a) = s.area.narrowest();
            if a < narrowest.0 {
                narrowest = (a, behind_lips_cm(&s.area)[i]);
            }
        }
        let f = formants(&run.measure.area, search);
        let settle = match (near, f) {
            (Some((g, limit)), Some(f)) => {
                (0..3)
                    .map(|k| ((f[k] - g.mean_hz[k]) / g.sd_hz[k]).powi(2))
                    .sum::<f64>()
                    <= limit
            }
            _ => true,
        };
        let (early_hz, late_hz) = if settle {
            (
                formants(&run.early.area, search),
                formants(&run.late.area, search),
            )
        } else {
            (f, f)
        };
        VowelEval {
            formants_hz: f,
            early_hz,
            late_hz,
            narrowest_cm2: narrowest.0,
            narrowest_behind_lips_cm: narrowest.1,
            contact: run.measure.contact,
            fault: run.fault,
        }
    }

    /// z-scores of F1–F3 against `goal`.
    pub fn z(&self, goal: &VowelGoal) -> Option<[f64; 3]> {
        let f = self.formants_hz?;
        Some([0, 1, 2].map(|k| (f[k] - goal.mean_hz[k]) / goal.sd_hz[k]))
    }

    /// |F(0.5 s) − F(0.25 s)| of F1 and F2, in SDs.
    pub fn drift_sd(&self, goal: &VowelGoal) -> Option<[f64; 2]> {
        let (e, l) = (self.early_hz?, self.late_hz?);
        Some([0, 1].map(|k| (l[k] - e[k]).abs() / goal.sd_hz[k]))
    }
}

/// A stop's closure from one context vowel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContextClosure {
    /// The context vowel.
    pub context: &'static str,
    /// First frame with a section closed at the goal's place, s after the transition starts.
    pub closure_s: Option<f32>,
    /// Frames open at the place again after the first closure, and frames after it in all.
    pub reopened: [usize; 2],
    /// Frames in the run.
    pub frames: usize,
    /// Frames with a section closed outside the places the closure may span, and the first
    /// such place.
    pub elsewhere: (usize, Option<Place>),
    /// Place of the closure's centre at its last closed frame.
    pub place: Option<Place>,
    /// Its distance behind the lip opening, cm.
    pub behind_lips_cm: Option<f32>,
    /// Smallest area at the goal's place over the run, cm².
    pub narrowest_cm2: f32,
    /// Median over the hold of the smallest area at the goal's place, cm² (what the objective
    /// closes when there is no closure: robust to a frame's glitch).
    pub hold_median_cm2: f32,
    /// Deepest penetration over the run, mm.
    pub penetration_mm: f32,
    /// Contact force at the end of the hold, N.
    pub force_n: f32,
    /// The plant's guard tripped.
    pub fault: bool,
}

impl ContextClosure {
    /// From a run; `places` is the wall place of each section.
    pub fn new(
        context: &'static str,
        run: &ConsonantRun,
        goal: &ClosureGoal,
        places: &[Place],
    ) -> Self {
        let at = |k: usize| goal.places.contains(&places[k]);
        let spans = |k: usize| at(k) || goal.spans.contains(&places[k]);
        let closed_at = |o: &Obs| (0..o.sections).any(|k| at(k) && o.area_cm2[k] == 0.0);
        let first = run.frames.iter().position(closed_at);
        let (mut open, mut after) = (0, 0);
        let mut last = None;
        if let Some(i) = first {
            for o in &run.frames[i..] {
                after += 1;
                if closed_at(o) {
                    last = Some(o);
                } else {
                    open += 1;
                }
            }
        }
        let mut elsewhere = (0, None);
        for o in &run.frames {
            if let Some(k) = (0..o.sections).find(|&k| !spans(k) && o.area_cm2[k] == 0.0) {
                elsewhere.0 += 1;
                elsewhere.1 = elsewhere.1.or(Some(places[k]));
            }
        }
        let centre = last.map(|o| {
            let closed: Vec<usize> = (0..o.sections)
                .filter(|&k| spans(k) && o.area_cm2[k] == 0.0)
                .collect();
            let c = closed.iter().map(|&k| o.behind_lips_cm[k]).sum::<f32>() / closed.len() as f32;
            let k = closed
                .iter()
                .copied()
                .min_by(|&a, &b| {
                    (o.behind_lips_cm[a] - c)
                        .abs()
                        .total_cmp(&(o.behind_lips_cm[b] - c).abs())
                })
                .unwrap_or(0);
            (c, places[k])
        });
        let at_place = |o: &Obs| {
            (0..o.sections)
                .filter(|&k| at(k))
                .map(|k| o.area_cm2[k])
                .fold(f32::MAX, f32::min)
        };
        let narrowest = run.frames.iter().map(at_place).fold(f32::MAX, f32::min);
        let mut hold: Vec<f32> = run
            .frames
            .iter()
            .filter(|o| o.t_s > TRANSITION_S)
            .map(at_place)
            .collect();
        hold.sort_by(f32::total_cmp);
        let hold_median = hold.get(hold.len() / 2).copied().unwrap_or(narrowest);
        ContextClosure {
            context,
            closure_s: first.map(|i| run.frames[i].t_s),
            reopened: [open, after],
            frames: run.frames.len(),
            elsewhere,
            place: centre.map(|c| c.1),
            behind_lips_cm: centre.map(|c| c.0),
            narrowest_cm2: narrowest,
            hold_median_cm2: hold_median,
            penetration_mm: run
                .frames
                .iter()
                .map(|o| o.penetration_mm)
                .fold(0.0, f32::max),
            force_n: run.frames.last().map_or(0.0, |o| o.force_n),
            fault: run.fault,
        }
    }
}

/// A constriction's measurements over the checked window.
#[derive(Clone, Debug, PartialEq)]
pub struct ConstrictionEval {
    /// The context vowel.
    pub context: &'static str,
    /// Smallest and largest area of the narrowest section in the window, cm².
    pub area_cm2: [f32; 2],
    /// Its nearest and farthest position behind the lips, cm.
    pub behind_lips_cm: [f32; 2],
    /// The places it took.
    pub places: Vec<Place>,
    /// Frames in the window with the tract closed anywhere.
    pub closed_frames: usize,
    /// Frames in the window.
    pub frames: usize,
    /// Objective of the window (see [`constriction_cost`]).
    pub cost: f64,
    /// The plant's guard tripped.
    pub fault: bool,
}

/// Factor by which the constriction objective's area range lies inside the goal's at each end,
/// so that the effort term does not settle the area on the range's edge.
const LIMIT_MARGIN: f64 = 1.1;

/// Factor by which a vowel's limits (smallest section, largest drift) lie inside the goal's in
/// the objective.
const VOWEL_LIMIT_MARGIN: f64 = 1.02;

/// Cost of crossing a vowel's limit.
const LIMIT_STEP: f64 = 5.0;

/// Whether section `k` of frame `o` lies where `goal` wants its constriction.
fn in_region(o: &Obs, k: usize, goal: &ConstrictionGoal, places: &[Place]) -> bool {
    let p = places[k];
    (p == Place::Labial) == goal.at_lips
        && (goal.places.is_empty() || goal.places.contains(&p))
        && goal
            .behind_lips_cm
            .is_none_or(|[n, f]| (n..=f).contains(&o.behind_lips_cm[k]))
}

/// Objective of one frame against a constriction goal: with `a` the smallest area where the
/// goal wants it and `b` the smallest elsewhere, the squared log-excess of `a` over the area
/// range (narrowed by 10 % at each end) and of `a` over `b`, in units of ln 1.5, plus 10 for a
/// closure and 20 when no section lies where the goal wants one.
pub fn constriction_cost(o: &Obs, goal: &ConstrictionGoal, places: &[Place]) -> f64 {
    let (mut inside, mut outside) = (f32::MAX, f32::MAX);
    for (k, &a) in o.areas().iter().enumerate() {
        if in_region(o, k, goal, places) {
            inside = inside.min(a);
        } else {
            outside = outside.min(a);
        }
    }
    let mut c = if o.closed() { 10.0 } else { 0.0 };
    if inside == f32::MAX {
        return c + 20.0;
    }
    let log_unit = 1.5f64.ln();
    let a = f64::from(inside.max(0.005));
    // The objective aims inside the range by a margin, so that the effort term does not
    // settle the area on the range's edge.
    let [lo, hi] = goal.area_cm2.map(f64::from);
    let (lo, hi) = (lo * LIMIT_MARGIN, hi / LIMIT_MARGIN);
    let da = (lo / a).ln().max((a / hi).ln()).max(0.0) / log_unit;
    c += da * da;
    let b = f64::from(outside.max(0.005));
    let db = (a / b).ln().max(0.0) / log_unit;
    c + db * db
}

impl ConstrictionEval {
    /// From a run; `places` is the wall place of each section.
    pub fn new(
        context: &'static str,
        run: &ConsonantRun,
        goal: &ConstrictionGoal,
        places: &[Place],
    ) -> Self {
        let window: Vec<&Obs> = run
            .frames
            .iter()
            .filter(|o| o.t_s >= CONSTRICTION_FROM_S - 1e-6)
            .collect();
        let mut area = [f32::MAX, f32::MIN];
        let mut behind = [f32::MAX, f32::MIN];
        let mut seen = Vec::new();
        let mut closed = 0;
        let (mut sum, mut worst) = (0.0, 0.0f64);
        for o in &window {
            let k = o.narrowest();
            let (a, d) = (o.area_cm2[k], o.behind_lips_cm[k]);
            area = [area[0].min(a), area[1].max(a)];
            behind = [behind[0].min(d), behind[1].max(d)];
            if !seen.contains(&places[k]) {
                seen.push(places[k]);
            }
            if o.closed() {
                closed += 1;
            }
            let c = constriction_cost(o, goal, places);
            sum += c;
            worst = worst.max(c);
        }
        let n = window.len().max(1) as f64;
        ConstrictionEval {
            context,
            area_cm2: area,
            behind_lips_cm: behind,
            places: seen,
            closed_frames: closed,
            frames: window.len(),
            cost: 0.5 * (sum / n + worst),
            fault: run.fault,
        }
    }
}

/// What an evaluation measured.
#[derive(Clone, Debug, PartialEq)]
pub enum Eval {
    /// A vowel.
    Vowel(VowelEval),
    /// A stop, per context.
    Closure(Vec<ContextClosure>),
    /// A constriction.
    Constriction(ConstrictionEval),
}

/// Cost of closing at `t_s`: 0 up to the preferred time, 2 at the latest, quadratic between,
/// then rising on linearly with the same slope.
fn lateness(g: &ClosureGoal, t_s: f32) -> f64 {
    let span = f64::from(g.max_time_s - g.preferred_time_s);
    let late = f64::from(t_s - g.preferred_time_s).max(0.0) / span;
    if late <= 1.0 {
        2.0 * late * late
    } else {
        2.0 + 4.0 * (late - 1.0)
    }
}

/// Weight of an infeasible posture (closed vowel, guard tripped): far above any goal term.
const INFEASIBLE: f64 = 100.0;

/// The objective of `eval` against `goal`, without the effort term (see the module doc).
pub fn goal_cost(goal: &Goal, eval: &Eval) -> f64 {
    match (goal, eval) {
        (Goal::Vowel(g), Eval::Vowel(e)) => {
            if e.fault {
                return 100.0 * INFEASIBLE;
            }
            // The smallest section and the drift are limits, not aims: crossing one (or coming
            // within 2 % of it) costs a step of 5, more than any formant term of a posture
            // that meets its goals, and then grows.
            let floor = MIN_VOWEL_AREA_CM2 * VOWEL_LIMIT_MARGIN as f32;
            let mut c = 0.0;
            if e.narrowest_cm2 < floor {
                let short = f64::from(floor - e.narrowest_cm2) / f64::from(floor);
                c += LIMIT_STEP + 50.0 * short * short;
            }
            match (e.z(g), e.drift_sd(g)) {
                (Some(z), Some(d)) => {
                    c += z[0] * z[0] + z[1] * z[1] + 0.25 * z[2] * z[2];
                    for v in d {
                        let x = v - MAX_DRIFT_SD / VOWEL_LIMIT_MARGIN;
                        if x > 0.0 {
                            c += LIMIT_STEP + 20.0 * x * x;
                        }
                    }
                }
                _ => c += INFEASIBLE,
            }
            c
        }
        (Goal::Closure(g), Eval::Closure(cs)) => {
            let mut total = 0.0;
            for e in cs {
                if e.fault {
                    total += 100.0 * INFEASIBLE;
                    continue;
                }
                total += 5.0 * e.elsewhere.0 as f64 / e.frames.max(1) as f64;
                let pen = f64::from((e.penetration_mm - MAX_PENETRATION_MM).max(0.0));
                total += 10.0 * pen;
                total += match e.closure_s {
                    // Worse than the latest closure the run could see.
                    None => {
                        lateness(g, TRANSITION_S + CONSONANT_HOLD_S)
                            + 10.0
                            + 40.0 * f64::from(e.hold_median_cm2)
                    }
                    Some(t) => {
                        let [open, after] = e.reopened;
                        lateness(g, t) + 10.0 * open as f64 / after.max(1) as f64
                    }
                };
            }
            total / cs.len().max(1) as f64
        }
        (Goal::Constriction(_), Eval::Constriction(e)) => {
            if e.fault {
                100.0 * INFEASIBLE
            } else {
                e.cost
            }
        }
        _ => 100.0 * INFEASIBLE,
    }
}

/// What `eval` misses of `goal`, in words (empty: every goal met).
pub fn misses(goal: &Goal, eval: &Eval) -> Vec<String> {
    let mut out = Vec::new();
    match (goal, eval) {
        (Goal::Vowel(g), Eval::Vowel(e)) => {
            if e.fault {
                out.push("the plant's guard tripped".into());
            }
            match e.z(g) {
                Some(z) => {
                    for (k, z) in z.iter().take(2).enumerate() {
                        if z.abs() > MAX_Z {
                            out.push(format!("F{} z = {z:+.2} (|z| > {MAX_Z})", k + 1));
                        }
                    }
                }
                None => out.push("no formants (closed tract)".into()),
            }
            match e.drift_sd(g) {
                Some(d) => {
                    for (k, d) in d.iter().enumerate() {
                        if *d > MAX_DRIFT_SD {
                            out.push(format!(
                                "F{} still moves {d:.2} SD between {VOWEL_EARLY_S} and \
                                 {VOWEL_LATE_S} s",
                                k + 1
                            ));
                        }
                    }
                }
                None => out.push("closed while settling".into()),
            }
            if e.narrowest_cm2 < MIN_VOWEL_AREA_CM2 {
                out.push(format!(
                    "narrowest section {:.3} cm² < {MIN_VOWEL_AREA_CM2} cm²",
                    e.narrowest_cm2
                ));
            }
        }
        (Goal::Closure(g), Eval::Closure(cs)) => {
            for e in cs {
                let from = e.context;
                if e.fault {
                    out.push(format!("from {from}: the plant's guard tripped"));
                }
                match e.closure_s {
                    None => out.push(format!(
                        "from {from}: no closure at the {} (narrowest there {:.3} cm²)",
                        names(g.places),
                        e.narrowest_cm2
                    )),
                    Some(t) => {
                        if t > g.max_time_s + 1e-6 {
                            out.push(format!(
                                "from {from}: closes at {:.0} ms > {:.0} ms",
                                t * 1e3,
                                g.max_time_s * 1e3
                            ));
                        }
                        if e.reopened[0] > 0 {
                            out.push(format!(
                                "from {from}: open again in {} of {} frames after closing",
                                e.reopened[0], e.reopened[1]
                            ));
                        }
                    }
                }
                if let (n, Some(p)) = e.elsewhere
                    && n > 0
                {
                    out.push(format!(
                        "from {from}: also closed at the {} in {n} frames",
                        p.name()
                    ));
                }
                if e.penetration_mm > MAX_PENETRATION_MM {
                    out.push(format!(
                        "from {from}: penetration {:.2} mm > {MAX_PENETRATION_MM} mm",
                        e.penetration_mm
                    ));
                }
            }
        }
        (Goal::Constriction(g), Eval::Constriction(e)) => {
            let from = e.context;
            if e.fault {
                out.push(format!("from {from}: the plant's guard tripped"));
            }
            if e.closed_frames > 0 {
                out.push(format!(
                    "from {from}: closed in {} of {} frames",
                    e.closed_frames, e.frames
                ));
            }
            if e.area_cm2[0] < g.area_cm2[0] || e.area_cm2[1] > g.area_cm2[1] {
                out.push(format!(
                    "from {from}: narrowest {:.3}–{:.3} cm², not within {}–{} cm²",
                    e.area_cm2[0], e.area_cm2[1], g.area_cm2[0], g.area_cm2[1]
                ));
            }
            if let Some([n, f]) = g.behind_lips_cm
                && (e.behind_lips_cm[0] < n || e.behind_lips_cm[1] > f)
            {
                out.push(format!(
                    "from {from}: {:.2}–{:.2} cm behind the lips, not within {n}–{f} cm",
                    e.behind_lips_cm[0], e.behind_lips_cm[1]
                ));
            }
            if !g.places.is_empty() && e.places.iter().any(|p| !g.places.contains(p)) {
                out.push(format!(
                    "from {from}: at the {}, not the {}",
                    names(&e.places),
                    names(g.places)
                ));
            }
        }
        _ => out.push("the evaluation does not match the goal".into()),
    }
    out
}

fn names(places: &[Place]) -> String {
    places
        .iter()
        .map(|p| p.name())
        .collect::<Vec<_>>()
        .join(" or ")
}

/// Effort of a posture: Σ w·|value − rest| over the channels it sets (module doc).
pub fn effort(p: &Posture, rest: &MotorCommand) -> f64 {
    let mut e = 0.0;
    for ch in all_channels() {
        if let Some(v) = ch.get(p) {
            e += ch.effort_weight() * f64::from((v - ch.rest(rest)).abs());
        }
    }
    e
}

fn all_channels() -> impl Iterator<Item = Channel> {
    // The velum is the velum tier's: no articulatory posture sets it.
    let fitted = Articulator::ALL
        .into_iter()
        .filter(|&a| a != Articulator::Velum);
    Muscle::ALL
        .into_iter()
        .map(Channel::Lambda)
        .chain(fitted.map(Channel::Articulator))
}

/// A context vowel, settled.
#[derive(Clone, Debug)]
struct Context {
    name: &'static str,
    command: MotorCommand,
    settled: Plant,
}

/// A posture's goal on a rig, with its context vowels settled once.
#[derive(Clone, Debug)]
pub struct Problem<'a> {
    rig: &'a Rig,
    spec: &'a Spec,
    contexts: Vec<Context>,
}

impl<'a> Problem<'a> {
    /// The problem of `spec`, its context vowels taken from `table`.
    pub fn new(rig: &'a Rig, spec: &'a Spec, table: &[Posture]) -> Result<Self> {
        let names: &[&'static str] = match &spec.goal {
            Goal::Vowel(_) => &[],
            Goal::Closure(g) => g.contexts,
            Goal::Constriction(g) => std::slice::from_ref(&g.context),
        };
        let mut contexts = Vec::new();
        for &name in names {
            let v = table.iter().find(|p| p.name == name).ok_or_else(|| {
                Error::Internal(format!("{}: no context vowel {name:?}", spec.name))
            })?;
            let cmd = command(rig.rest(), v);
            contexts.push(Context {
                name,
                command: cmd,
                settled: rig.settle(&cmd),
            });
        }
        Ok(Problem {
            rig,
            spec,
            contexts,
        })
    }

    /// Measures posture `p`: `fine` with formants on the 1 Hz grid and the settling drift in
    /// full (reports, `--check`), else as the search does (the [`coarse_search`] grid, the
    /// drift only near the goal).
    pub fn evaluate(&self, p: &Posture, fine: bool) -> Eval {
        match &self.spec.goal {
            Goal::Vowel(g) => {
                let run = self.rig.run_vowel(&command(self.rig.rest(), p));
                Eval::Vowel(if fine {
                    VowelEval::new(&run, &Search::default())
                } else {
                    VowelEval::measured(&run, &coarse_search(), Some((g, DRIFT_NEAR_Z2)))
                })
            }
            Goal::Closure(g) => Eval::Closure(
                self.contexts
                    .iter()
                    .map(|c| {
                        let run =
                            self.rig
                                .run_consonant(&c.settled, &c.command, &command(&c.command, p));
                        ContextClosure::new(c.name, &run, g, self.rig.section_places())
                    })
                    .collect(),
            ),
            Goal::Constriction(g) => {
                let c = &self.contexts[0];
                let run = self
                    .rig
                    .run_consonant(&c.settled, &c.command, &command(&c.command, p));
                Eval::Constriction(ConstrictionEval::new(
                    c.name,
                    &run,
                    g,
                    self.rig.section_places(),
                ))
            }
        }
    }

    /// The objective at `p`: goal terms plus effort (`fine` as for [`Problem::evaluate`]).
    pub fn cost(&self, p: &Posture, fine: bool) -> f64 {
        goal_cost(&self.spec.goal, &self.evaluate(p, fine)) + effort(p, self.rig.rest())
    }
}

/// The posture of `spec` that sets nothing yet (a vowel: no jaw translation).
fn template(spec: &Spec) -> Posture {
    let mut p = Posture {
        name: spec.name,
        kind: spec.kind,
        ..Posture::EMPTY
    };
    if spec.kind == PostureKind::Vowel {
        p.jaw_translation_mm = Some(0.0);
    }
    p
}

/// `template` with the free channels at the unit-box point `x`.
fn decode(template: &Posture, frees: &[Free], x: &[f64]) -> Posture {
    let mut p = *template;
    for (f, &u) in frees.iter().zip(x) {
        let v = f.lo + (f.hi - f.lo) * u.clamp(0.0, 1.0) as f32;
        f.channel.set(&mut p, v);
    }
    p
}

fn encode(frees: &[Free], values: impl Fn(Channel) -> f32) -> Vec<f64> {
    frees
        .iter()
        .map(|f| f64::from((values(f.channel) - f.lo) / (f.hi - f.lo)).clamp(0.0, 1.0))
        .collect()
}

/// A value as the table writes it: rounded to 0.01, no negative zero.
pub fn quantize(v: f32) -> f32 {
    let q: f32 = format!("{v:.2}").parse().unwrap_or(v);
    if q == 0.0 { 0.0 } else { q }
}

fn quantized(p: &Posture) -> Posture {
    let mut q = *p;
    for ch in all_channels() {
        if let Some(v) = ch.get(p) {
            ch.set(&mut q, quantize(v));
        }
    }
    q.jaw_translation_mm = p.jaw_translation_mm.map(quantize);
    q
}

/// How hard the fitter searches.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitSettings {
    /// Threads that evaluate a generation. Default 1.
    pub threads: usize,
    /// Scale of the evaluation budget (1: the full fit). Default 1.
    pub budget: f64,
}

impl Default for FitSettings {
    fn default() -> Self {
        FitSettings {
            threads: 1,
            budget: 1.0,
        }
    }
}

/// The result of fitting (or checking) one posture.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Its spec.
    pub spec: Spec,
    /// The posture as written to the table.
    pub posture: Posture,
    /// Its measurements (formants on the 1 Hz grid).
    pub eval: Eval,
    /// Goals missed, in words.
    pub misses: Vec<String>,
    /// Objective value (goal terms plus effort).
    pub cost: f64,
    /// Objective evaluations used by the fit (0 when only checked).
    pub evals: usize,
    /// Wall-clock time of the fit, s.
    pub seconds: f64,
}

/// FNV-1a of the name: each posture's search has its own fixed seed.
fn seed_of(name: &str, set: usize, run: usize) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in name.bytes().chain([set as u8, run as u8]) {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// Evaluates `posture` as the table holds it (no search).
pub fn evaluate_row(rig: &Rig, spec: &Spec, posture: &Posture, table: &[Posture]) -> Result<Row> {
    let problem = Problem::new(rig, spec, table)?;
    let eval = problem.evaluate(posture, true);
    Ok(Row {
        spec: spec.clone(),
        posture: *posture,
        misses: misses(&spec.goal, &eval),
        cost: goal_cost(&spec.goal, &eval) + effort(posture, rig.rest()),
        eval,
        evals: 0,
        seconds: 0.0,
    })
}

/// Tries each coordinate of `x` at its rest value `rest`, largest move first, and keeps it
/// there when the objective does not rise; returns the point and the evaluations used.
fn prune<F: Fn(&[f64]) -> f64>(
    f: &F,
    mut x: Vec<f64>,
    mut value: f64,
    rest: &[f64],
) -> (Vec<f64>, usize) {
    let mut order: Vec<usize> = (0..x.len()).collect();
    order.sort_by(|&i, &j| {
        (x[j] - rest[j])
            .abs()
            .total_cmp(&(x[i] - rest[i]).abs())
            .then(i.cmp(&j))
    });
    let mut evals = 0;
    for i in order {
        if x[i] == rest[i] {
            continue;
        }
        let mut y = x.clone();
        y[i] = rest[i];
        let v = f(&y);
        evals += 1;
        if v <= value {
            x = y;
            value = v;
        }
    }
    (x, evals)
}

/// Fits `spec` with the context vowels of `table`.
pub fn fit_one(rig: &Rig, spec: &Spec, table: &[Posture], s: &FitSettings) -> Result<Row> {
    let start = std::time::Instant::now();
    let problem = Problem::new(rig, spec, table)?;
    let base = template(spec);
    let vowel = spec.kind == PostureKind::Vowel;
    // Evaluations of the scan, of each run from a start, and of the polish.
    let (scan, wide, polish) = if vowel {
        (300.0, 500.0, 300.0)
    } else {
        (150.0, 400.0, 200.0)
    };
    let budget = |n: f64| ((n * s.budget) as usize).max(8);
    let mut best: Option<Row> = None;
    let mut evals = 0;
    for (si, frees) in spec.channel_sets.iter().enumerate() {
        let objective = |x: &[f64]| problem.cost(&decode(&base, frees, x), false);
        let settings = |run: usize, sigma0: f64, max: usize| Settings {
            sigma0,
            max_evals: max,
            seed: seed_of(spec.name, si, run),
            threads: s.threads,
            ..Settings::default()
        };
        // A scan of points drawn with the posture's seed finds the basins; runs start from
        // rest and from the three best scanned points that lie apart, and a narrow polish
        // follows from the best run.
        let from_rest = encode(frees, |c| c.rest(rig.rest()));
        let mut draw = cmaes::Rng::new(seed_of(spec.name, si, 99));
        let points: Vec<Vec<f64>> = (0..budget(scan))
            .map(|_| frees.iter().map(|_| draw.uniform()).collect())
            .collect();
        let values = cmaes::evaluate_all(&objective, &points, s.threads);
        evals += points.len();
        let mut order: Vec<usize> = (0..points.len()).collect();
        order.sort_by(|&i, &j| values[i].total_cmp(&values[j]).then(i.cmp(&j)));
        let mut starts = vec![from_rest.clone()];
        if !spec.hint.is_empty() {
            let hinted = encode(frees, |c| {
                spec.hint
                    .iter()
                    .find(|h| h.0 == c)
                    .map_or(c.rest(rig.rest()), |h| h.1)
            });
            starts.push(hinted);
        }
        for &i in &order {
            let apart = starts[1..].iter().all(|q| {
                let d2: f64 = q
                    .iter()
                    .zip(&points[i])
                    .map(|(a, b)| (a - b) * (a - b))
                    .sum();
                d2 > 0.09 * frees.len() as f64
            });
            if apart {
                starts.push(points[i].clone());
            }
            if starts.len() == 4 + usize::from(!spec.hint.is_empty()) {
                break;
            }
        }
        let mut runs: Vec<Outcome> = starts
            .iter()
            .enumerate()
            .map(|(k, x0)| {
                let sigma0 = if k == 0 { 0.3 } else { 0.15 };
                minimize(&objective, x0, &settings(k, sigma0, budget(wide)))
            })
            .collect();
        let start_x = runs
            .iter()
            .min_by(|p, q| p.value.total_cmp(&q.value))
            .map_or(from_rest.clone(), |o| o.x.clone());
        runs.push(minimize(
            &objective,
            &start_x,
            &settings(starts.len(), 0.05, budget(polish)),
        ));
        evals += runs.iter().map(|o| o.evals).sum::<usize>();
        let best_run = runs
            .into_iter()
            .min_by(|p, q| p.value.total_cmp(&q.value))
            .unwrap_or(Outcome {
                x: from_rest.clone(),
                value: f64::INFINITY,
                evals: 0,
                generations: 0,
            });
        let (x, pruned) = prune(&objective, best_run.x, best_run.value, &from_rest);
        evals += pruned;
        let posture = quantized(&decode(&base, frees, &x));
        let eval = problem.evaluate(&posture, true);
        let row = Row {
            spec: spec.clone(),
            posture,
            misses: misses(&spec.goal, &eval),
            cost: goal_cost(&spec.goal, &eval) + effort(&posture, rig.rest()),
            eval,
            evals: 0,
            seconds: 0.0,
        };
        let done = row.misses.is_empty();
        if best.as_ref().is_none_or(|b| {
            (row.misses.is_empty() && !b.misses.is_empty())
                || (row.misses.is_empty() == b.misses.is_empty() && row.cost < b.cost)
        }) {
            best = Some(row);
        }
        if done {
            break;
        }
    }
    let mut row = best.ok_or_else(|| Error::Internal(format!("{}: no channels", spec.name)))?;
    row.evals = evals;
    row.seconds = start.elapsed().as_secs_f64();
    Ok(row)
}

/// The checked-in table (the library compiled in), in spec order.
pub fn checked_in_table(specs: &[Spec]) -> Result<Vec<Posture>> {
    specs
        .iter()
        .map(|s| {
            LIBRARY
                .articulatory
                .iter()
                .find(|p| p.name == s.name)
                .copied()
                .ok_or_else(|| Error::Internal(format!("the library has no posture {:?}", s.name)))
        })
        .collect()
}

/// The names `--only` may use, for messages.
pub fn valid_names(specs: &[Spec]) -> String {
    specs.iter().map(|s| s.name).collect::<Vec<_>>().join(" ")
}

/// Checks that every name in `only` is a posture of `specs`.
pub fn check_names(specs: &[Spec], only: &[String]) -> Result<()> {
    for n in only {
        if !specs.iter().any(|s| s.name == n) {
            return Err(Error::Usage(format!(
                "--only {n:?}: no such posture; valid names: {}",
                valid_names(specs)
            )));
        }
    }
    Ok(())
}

/// Fits the postures named in `only` (all when empty), vowels first so that consonants are
/// fitted on them, and evaluates the rest as they are; `progress` sees each row as it is done.
pub fn fit_table(
    only: &[String],
    s: &FitSettings,
    mut progress: impl FnMut(&Row),
) -> Result<Vec<Row>> {
    let specs = specs()?;
    check_names(&specs, only)?;
    let rig = Rig::new()?;
    let mut table = checked_in_table(&specs)?;
    let selected = |n: &str| only.is_empty() || only.iter().any(|o| o == n);
    let mut rows: Vec<Option<Row>> = vec![None; specs.len()];
    for (i, spec) in specs.iter().enumerate() {
        if selected(spec.name) {
            let row = fit_one(&rig, spec, &table, s)?;
            table[i] = row.posture;
            progress(&row);
            rows[i] = Some(row);
        }
    }
    for (i, spec) in specs.iter().enumerate() {
        if rows[i].is_none() {
            rows[i] = Some(evaluate_row(&rig, spec, &table[i], &table)?);
        }
    }
    Ok(rows.into_iter().flatten().collect())
}

/// Evaluates the checked-in postures named in `only` (all when empty) against their goals.
pub fn check_table(only: &[String], mut progress: impl FnMut(&Row)) -> Result<Vec<Row>> {
    let specs = specs()?;
    check_names(&specs, only)?;
    let rig = Rig::new()?;
    let table = checked_in_table(&specs)?;
    let mut rows = Vec::new();
    for (spec, p) in specs.iter().zip(&table) {
        if only.is_empty() || only.iter().any(|o| o == spec.name) {
            let row = evaluate_row(&rig, spec, p, &table)?;
            progress(&row);
            rows.push(row);
        }
    }
    Ok(rows)
}

/// The goal of `spec` in words.
pub fn goal_text(spec: &Spec) -> String {
    match &spec.goal {
        Goal::Vowel(g) => format!(
            "F1 {:.0} ± {:.0}, F2 {:.0} ± {:.0}, F3 {:.0} ± {:.0} Hz ({})",
            g.mean_hz[0], g.sd_hz[0], g.mean_hz[1], g.sd_hz[1], g.mean_hz[2], g.sd_hz[2], g.source
        ),
        Goal::Closure(g) => format!(
            "closure at the {} from {} within {:.0} ms, held {:.0} ms",
            names(g.places),
            g.contexts.join(" and "),
            g.max_time_s * 1e3,
            CONSONANT_HOLD_S * 1e3
        ),
        Goal::Constriction(g) => {
            let mut t = format!(
                "{}narrowest {}–{} cm²",
                if g.at_lips { "at the lips, " } else { "" },
                g.area_cm2[0],
                g.area_cm2[1]
            );
            if let Some([n, f]) = g.behind_lips_cm {
                let _ = write!(t, ", {n}–{f} cm behind the lip opening");
            }
            if !g.places.is_empty() && !g.at_lips {
                let _ = write!(t, ", at the {}", names(g.places));
            }
            let _ = write!(t, ", open, from {}", g.context);
            t
        }
    }
}

/// What `row` achieved, in words.
pub fn achieved_text(row: &Row) -> String {
    match (&row.spec.goal, &row.eval) {
        (Goal::Vowel(g), Eval::Vowel(e)) => {
            let mut t = String::new();
            match (e.formants_hz, e.z(g)) {
                (Some(f), Some(z)) => {
                    for k in 0..3 {
                        let _ = write!(t, "F{} {:.0} (z {:+.2}), ", k + 1, f[k], z[k]);
                    }
                }
                _ => t.push_str("closed, "),
            }
            if let Some(d) = e.drift_sd(g) {
                let _ = write!(t, "drift 0.25–0.5 s F1 {:.2} F2 {:.2} SD, ", d[0], d[1]);
            }
            let _ = write!(
                t,
                "narrowest {:.2} cm² {:.1} cm behind the lips",
                e.narrowest_cm2, e.narrowest_behind_lips_cm
            );
            if e.contact {
                t.push_str(", tongue–wall contact");
            }
            t
        }
        (_, Eval::Closure(cs)) => cs
            .iter()
            .map(|c| match (c.closure_s, c.place, c.behind_lips_cm) {
                (Some(t), Some(p), Some(d)) => format!(
                    "from {}: closed at {:.0} ms at the {} {:.1} cm behind the lips{}, \
                     penetration {:.2} mm, force {:.2} N",
                    c.context,
                    t * 1e3,
                    p.name(),
                    d,
                    if c.reopened[0] == 0 {
                        ", held"
                    } else {
                        ", reopens"
                    },
                    c.penetration_mm,
                    c.force_n
                ),
                _ => format!(
                    "from {}: open (narrowest {:.3} cm²)",
                    c.context, c.narrowest_cm2
                ),
            })
            .collect::<Vec<_>>()
            .join("; "),
        (_, Eval::Constriction(c)) => format!(
            "from {}: narrowest {:.3}–{:.3} cm², {:.2}–{:.2} cm behind the lips, at the {}{}",
            c.context,
            c.area_cm2[0],
            c.area_cm2[1],
            c.behind_lips_cm[0],
            c.behind_lips_cm[1],
            names(&c.places),
            if c.closed_frames == 0 {
                ", open".to_string()
            } else {
                format!(", closed in {} frames", c.closed_frames)
            }
        ),
        _ => String::new(),
    }
}

/// The channels `p` sets, in words.
pub fn channels_text(p: &Posture) -> String {
    let mut parts = Vec::new();
    for ch in all_channels() {
        if let Some(v) = ch.get(p) {
            parts.push(format!("{} {:.2}{}", ch.name(), v, ch.unit()));
        }
    }
    parts.join(", ")
}

/// The report of one row: name, channels, goal, achievement, verdict.
pub fn report(row: &Row) -> String {
    let mut t = format!("{}: {}\n", row.spec.name, channels_text(&row.posture));
    let _ = writeln!(t, "  goal: {}", goal_text(&row.spec));
    let _ = writeln!(t, "  achieved: {}", achieved_text(row));
    if row.misses.is_empty() {
        t.push_str("  goals met");
    } else {
        let _ = write!(t, "  MISSED: {}", row.misses.join("; "));
    }
    if row.evals > 0 {
        let _ = write!(
            t,
            " (objective {:.3}; {} evaluations, {:.1} s)",
            row.cost, row.evals, row.seconds
        );
    } else {
        let _ = write!(t, " (objective {:.3})", row.cost);
    }
    t.push('\n');
    t
}

/// `text` as `//` comment lines of at most 100 columns after `indent`; a list item (`- `)
/// continues indented under its text.
fn comment(out: &mut String, indent: &str, prefix: &str, text: &str) {
    let width = 100 - indent.len() - prefix.len() - 1;
    let hang = if text.starts_with("- ") { "  " } else { "" };
    let mut line = String::new();
    for word in text.split(' ') {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width {
            let _ = writeln!(out, "{indent}{prefix} {line}");
            line.clear();
            line.push_str(hang);
        }
        if !line.trim().is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    let _ = writeln!(out, "{indent}{prefix} {line}");
}

fn opt(v: Option<f32>) -> String {
    match v {
        Some(v) => format!("Some({v:.2})"),
        None => "None".into(),
    }
}

fn kind_source(k: PostureKind) -> String {
    match k {
        PostureKind::Vowel => "PostureKind::Vowel".into(),
        PostureKind::Consonant(t) => format!("PostureKind::Consonant(Tier::{t:?})"),
        PostureKind::Glottal => "PostureKind::Glottal".into(),
    }
}

/// The table as Rust source (`core/src/postures/table.rs`), with a header naming the command
/// line and the goals and, per posture, what it achieved.
pub fn table_source(command_line: &str, rows: &[Row]) -> String {
    let mut s = String::new();
    comment(
        &mut s,
        "",
        "//!",
        "The fitted articulatory postures, generated by `tractus fit-postures`; do not edit by \
         hand, re-run it.",
    );
    s.push_str("//!\n");
    comment(&mut s, "", "//!", &format!("Command: `{command_line}`"));
    s.push_str("//!\n");
    comment(
        &mut s,
        "",
        "//!",
        &format!(
            "Goals (see `tractus_synth::fit` and `docs/postures.md`): vowels reached from rest by \
             a {:.0} ms constant-rate shift and measured at {} s, formants by the \
             frequency-domain reference, |z| ≤ {MAX_Z} for F1 and F2, F1 and F2 within \
             {MAX_DRIFT_SD} SD between {VOWEL_EARLY_S} and {VOWEL_LATE_S} s, narrowest section \
             ≥ {MIN_VOWEL_AREA_CM2} cm², never closed; consonants from a context vowel settled \
             {CONTEXT_SETTLE_S} s, a {:.0} ms shift of the channels they set and a {:.0} ms \
             hold, stops closing at their place in time and holding with at most \
             {MAX_PENETRATION_MM} mm penetration, constrictions in range from {:.0} ms to the \
             end of the hold. Per posture:",
            TRANSITION_S * 1e3,
            VOWEL_MEASURE_S,
            TRANSITION_S * 1e3,
            CONSONANT_HOLD_S * 1e3,
            CONSTRICTION_FROM_S * 1e3,
        ),
    );
    for row in rows {
        comment(
            &mut s,
            "",
            "//!",
            &format!("- `{}`: {}.", row.spec.name, goal_text(&row.spec)),
        );
    }
    s.push_str("//!\n");
    comment(
        &mut s,
        "",
        "//!",
        "Each posture's comment says what it achieves on the plant it was fitted on; `MISSED` \
         marks a goal it does not meet (`tractus fit-postures --check` fails then).",
    );
    s.push_str("\nuse super::{Posture, PostureKind};\nuse crate::score::Tier;\n\n");
    s.push_str("/// Vowels and consonants.\n");
    let _ = writeln!(s, "pub const ARTICULATORY: [Posture; {}] = [", rows.len());
    let i4 = "    ";
    let i8 = "        ";
    for row in rows {
        let p = &row.posture;
        let verdict = if row.misses.is_empty() {
            "goals met".to_string()
        } else {
            format!("MISSED: {}", row.misses.join("; "))
        };
        comment(
            &mut s,
            i4,
            "//",
            &format!("{}: {}; {}.", p.name, achieved_text(row), verdict),
        );
        let _ = writeln!(s, "{i4}Posture {{");
        let _ = writeln!(s, "{i8}name: {:?},", p.name);
        let _ = writeln!(s, "{i8}kind: {},", kind_source(p.kind));
        let _ = writeln!(s, "{i8}delta_lambda_mm: [");
        // One muscle a line, its name in a comment aligned as rustfmt aligns them.
        let items: Vec<String> = p.delta_lambda_mm.iter().map(|v| opt(*v) + ",").collect();
        let width = items.iter().map(String::len).max().unwrap_or(0);
        for (item, m) in items.iter().zip(Muscle::ALL) {
            let _ = writeln!(s, "{i8}    {item:width$} // {}", m.name());
        }
        let _ = writeln!(s, "{i8}],");
        if p.kind == PostureKind::Vowel {
            let _ = writeln!(s, "{i8}jaw_rotation_deg: {},", opt(p.jaw_rotation_deg));
            let _ = writeln!(s, "{i8}jaw_translation_mm: {},", opt(p.jaw_translation_mm));
            let _ = writeln!(s, "{i8}lip_aperture_mm: {},", opt(p.lip_aperture_mm));
            let _ = writeln!(s, "{i8}lip_protrusion_mm: {},", opt(p.lip_protrusion_mm));
            let _ = writeln!(s, "{i8}larynx_height_mm: {},", opt(p.larynx_height_mm));
            let _ = writeln!(s, "{i8}velum_cm2: {},", opt(p.velum_cm2));
            let _ = writeln!(s, "{i8}glottis: None,");
        } else {
            for (field, v) in [
                ("jaw_rotation_deg", p.jaw_rotation_deg),
                ("jaw_translation_mm", p.jaw_translation_mm),
                ("lip_aperture_mm", p.lip_aperture_mm),
                ("lip_protrusion_mm", p.lip_protrusion_mm),
                ("larynx_height_mm", p.larynx_height_mm),
                ("velum_cm2", p.velum_cm2),
            ] {
                if v.is_some() {
                    let _ = writeln!(s, "{i8}{field}: {},", opt(v));
                }
            }
            let _ = writeln!(s, "{i8}..Posture::EMPTY");
        }
        let _ = writeln!(s, "{i4}}},");
    }
    s.push_str("];\n");
    s
}

/// Whether every row meets its goals.
pub fn all_met(rows: &[Row]) -> bool {
    rows.iter().all(|r| r.misses.is_empty())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hillenbrand_rows_are_read_by_ipa() {
        // The men's /i/ and /u/ rows of the statistics file.
        let i = hillenbrand_men("i").unwrap();
        assert_eq!(i.mean_hz, [342.689, 2322.778, 3000.651]);
        assert_eq!(i.sd_hz, [28.231, 136.311, 201.129]);
        let u = hillenbrand_men("u").unwrap();
        assert_eq!(u.mean_hz[1], 992.244);
        assert!(hillenbrand_men("a").is_err());
    }

    #[test]
    fn every_posture_of_the_library_has_a_spec_in_table_order() {
        let specs = specs().unwrap();
        let names: Vec<&str> = specs.iter().map(|s| s.name).collect();
        let lib: Vec<&str> = LIBRARY.articulatory.iter().map(|p| p.name).collect();
        assert_eq!(names, lib);
        for (s, p) in specs.iter().zip(LIBRARY.articulatory) {
            assert_eq!(s.kind, p.kind, "{}", s.name);
        }
        // `a` takes ɑ's goal; schwa the uniform tube's.
        let goal = |n: &str| specs.iter().find(|s| s.name == n).unwrap().goal.clone();
        assert!(matches!(
            (goal("a"), goal("ɑ")),
            (Goal::Vowel(a), Goal::Vowel(b)) if a.mean_hz == b.mean_hz
        ));
        // The seed's [k] recruits only GGP and STY: only theirs may go below rest, the other
        // muscles stay at or above it.
        for name in ["k_back", "k_front"] {
            let k = specs.iter().find(|s| s.name == name).unwrap();
            for set in &k.channel_sets {
                let lambdas: Vec<&Free> = set
                    .iter()
                    .filter(|f| matches!(f.channel, Channel::Lambda(_)))
                    .collect();
                assert_eq!(lambdas.len(), Muscle::ALL.len(), "{name}");
                for f in lambdas {
                    let recruits = matches!(
                        f.channel,
                        Channel::Lambda(Muscle::Ggp) | Channel::Lambda(Muscle::Sty)
                    );
                    assert_eq!(f.lo < 0.0, recruits, "{name}: {f:?}");
                    assert!(f.hi >= 0.0, "{name}: {f:?}");
                }
            }
        }
    }

    #[test]
    fn quantize_rounds_to_what_the_table_reads_back() {
        assert_eq!(quantize(-12.3449), -12.34);
        assert_eq!(quantize(0.006), 0.01);
        let z = quantize(-0.004);
        assert!(z == 0.0 && z.is_sign_positive());
        for v in [-19.996f32, 3.04159, 7.125, -0.5] {
            let q = quantize(v);
            let back: f32 = format!("{q:.2}").parse().unwrap();
            assert_eq!(back.to_bits(), q.to_bits());
        }
    }

    #[test]
    fn ramps_shift_at_constant_rate_and_land_exactly() {
        let from = MotorCommand::rest(&Speaker::generic_male());
        let mut to = from;
        to.delta_lambda_mm[0] = -12.0;
        to.jaw_rotation_deg = 6.0;
        to.lip_aperture_mm = 0.1 + 0.2;
        assert_eq!(ramp(&from, &to, 0.0), from);
        let mid = ramp(&from, &to, 0.5);
        assert_eq!(mid.delta_lambda_mm[0], -6.0);
        assert_eq!(mid.jaw_rotation_deg, 3.0);
        assert_eq!(ramp(&from, &to, 1.0), to);
        assert_eq!(ramp(&from, &to, 7.0), to);
    }

    #[test]
    fn a_posture_sets_only_its_channels() {
        let base = MotorCommand::rest(&Speaker::generic_male());
        let k = Posture {
            delta_lambda_mm: [Some(-15.0), None, None, Some(-10.0), None, None, None],
            lip_protrusion_mm: Some(4.0),
            ..Posture::EMPTY
        };
        let c = command(&base, &k);
        assert_eq!(c.delta_lambda_mm, [-15.0, 0.0, 0.0, -10.0, 0.0, 0.0, 0.0]);
        assert_eq!(c.lip_protrusion_mm, 4.0);
        assert_eq!(c.lip_aperture_mm, base.lip_aperture_mm);
        assert_eq!(c.jaw_rotation_deg, base.jaw_rotation_deg);
        // Effort counts the set channels' distance from rest.
        assert!((effort(&k, &base) - 3e-3 * (15.0 + 10.0 + 4.0)).abs() < 1e-9);
    }

    #[test]
    fn lateness_is_zero_then_grows_continuously() {
        let g = ClosureGoal {
            places: &[Place::Velum],
            spans: &[],
            contexts: &["a"],
            max_time_s: 0.1,
            preferred_time_s: 0.075,
        };
        assert_eq!(lateness(&g, 0.05), 0.0);
        assert!((lateness(&g, 0.1) - 2.0).abs() < 1e-6);
        assert!((lateness(&g, 0.1 + 1e-4) - 2.0).abs() < 0.05);
        let mut last = 0.0;
        for ms in 75..=225 {
            let v = lateness(&g, ms as f32 * 1e-3);
            assert!(v >= last, "{ms} ms");
            last = v;
        }
    }

    fn frame(areas: &[f32], behind: &[f32]) -> Obs {
        let mut o = Obs {
            t_s: 0.2,
            area_cm2: [0.0; MAX_SECTIONS],
            behind_lips_cm: [0.0; MAX_SECTIONS],
            sections: areas.len(),
            penetration_mm: 0.0,
            force_n: 0.0,
        };
        o.area_cm2[..areas.len()].copy_from_slice(areas);
        o.behind_lips_cm[..behind.len()].copy_from_slice(behind);
        o
    }

    #[test]
    fn the_constriction_objective_is_zero_only_at_the_goal() {
        let goal = ConstrictionGoal {
            area_cm2: [0.05, 0.15],
            behind_lips_cm: Some([1.5, 2.5]),
            places: &[],
            context: "a",
            at_lips: false,
        };
        let places = [
            Place::Pharynx,
            Place::HardPalate,
            Place::Alveolar,
            Place::Labial,
        ];
        let behind = [12.0, 3.0, 2.0, 0.5];
        let at = |a: f32, elsewhere: f32| {
            constriction_cost(&frame(&[elsewhere, 2.0, a, 3.0], &behind), &goal, &places)
        };
        assert_eq!(at(0.09, 0.5), 0.0);
        assert!(at(0.3, 0.5) > 0.5, "too wide");
        assert!(at(0.02, 0.5) > 0.5, "too narrow");
        assert!(at(0.09, 0.05) > 0.5, "narrower elsewhere");
        assert!(at(0.0, 0.5) >= 10.0, "closed");
        // Nothing where the goal wants it: the constriction sits 3 cm behind the lips.
        let far = constriction_cost(
            &frame(&[0.5, 0.09, 2.0, 3.0], &[12.0, 3.0, 2.7, 0.5]),
            &goal,
            &places,
        );
        assert!(far >= 20.0);
    }

    #[test]
    fn unknown_names_are_refused_with_the_valid_list() {
        let specs = specs().unwrap();
        assert!(check_names(&specs, &["k_back".into(), "ə".into()]).is_ok());
        let e = check_names(&specs, &["k_middle".into()]).unwrap_err();
        let msg = e.to_string();
        assert_eq!(e.exit_code(), 2);
        assert!(
            msg.contains("k_middle") && msg.contains("k_front k_back"),
            "{msg}"
        );
    }
}
