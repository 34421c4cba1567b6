//! The gestural score: what each articulatory tier aims at, and when.
//!
//! After Browman & Goldstein's articulatory phonology and the gestural scores of VocalTractLab
//! (Birkholz 2007), a score has six gesture tiers — [`Tier::Vowel`], [`Tier::Lips`],
//! [`Tier::TongueTip`], [`Tier::TongueBody`], [`Tier::Velum`], [`Tier::Glottis`] — and two
//! contours, f0 and lung pressure, given as time/value breakpoints.
//!
//! A [`Gesture`] is active from `start_s` to `end_s` (s); it aims at a [`Target`] — a posture of
//! the posture library, on the velum and glottis tiers a value (port area, glottal abduction,
//! cm²), values of tract variables ([`TractTarget`], the controller's level 2), or formants
//! ([`AcousticTarget`], level 3) — and reaches it over `transition_s`, the time of the constant-rate shift of
//! its commands (Payan & Perrier 1997). Gestures on one tier are ordered and never overlap;
//! gestures on different tiers overlap freely, and the controller blends them (a consonant on
//! `tongue_body` takes over the muscles it needs from the vowel underneath, then hands them
//! back).
//!
//! The score is `no_std` with bounded capacity: `G` gestures per tier and `B` breakpoints per
//! contour. Every `push_*` validates its input, so a built score is always consistent: times
//! finite and non-negative, gestures ordered and disjoint per tier, f0 within
//! [`MIN_F0_HZ`]..[`MAX_F0_HZ`], lung
//! pressure within 0..[`MAX_LUNG_PRESSURE_PA`], the whole
//! at most [`MAX_DURATION_S`].

use crate::phonation::{MAX_F0_HZ, MAX_LUNG_PRESSURE_PA, MIN_F0_HZ};
use crate::tract::{TRACT_VARIABLES, TractVariable};
use core::fmt;
use heapless::Vec;

/// Longest score accepted, s (ten minutes).
pub const MAX_DURATION_S: f32 = 600.0;
/// Longest transition accepted, s.
pub const MAX_TRANSITION_S: f32 = 5.0;
/// Largest velopharyngeal port a velum gesture may ask for, cm².
pub const MAX_VELUM_CM2: f32 = 5.0;
/// Largest glottal abduction a glottis gesture may ask for, cm².
pub const MAX_GLOTTIS_CM2: f32 = crate::phonation::MAX_ABDUCTION_CM2;

/// A gesture tier.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Tier {
    /// Vowels: the base posture of the whole tract.
    Vowel,
    /// Lip gestures: closures, rounding, labiodental constrictions.
    Lips,
    /// Tongue-tip gestures: alveolar and postalveolar closures and constrictions, laterals.
    TongueTip,
    /// Tongue-body gestures: velar and palatal closures.
    TongueBody,
    /// The velum: the velopharyngeal port.
    Velum,
    /// The glottis: voicing, abduction.
    Glottis,
}

/// The gesture tiers, in their canonical order.
pub const TIERS: [Tier; 6] = [
    Tier::Vowel,
    Tier::Lips,
    Tier::TongueTip,
    Tier::TongueBody,
    Tier::Velum,
    Tier::Glottis,
];

impl Tier {
    /// The tier's name in score files: `vowel`, `lips`, `tongue_tip`, `tongue_body`, `velum`,
    /// `glottis`.
    pub const fn name(self) -> &'static str {
        match self {
            Tier::Vowel => "vowel",
            Tier::Lips => "lips",
            Tier::TongueTip => "tongue_tip",
            Tier::TongueBody => "tongue_body",
            Tier::Velum => "velum",
            Tier::Glottis => "glottis",
        }
    }

    /// The tier of a score-file name.
    pub fn from_name(name: &str) -> Option<Tier> {
        TIERS.iter().copied().find(|t| t.name() == name)
    }

    /// Position in [`TIERS`].
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The largest numeric target this tier accepts, or `None` where only postures make sense.
    pub const fn max_value(self) -> Option<f32> {
        match self {
            Tier::Velum => Some(MAX_VELUM_CM2),
            Tier::Glottis => Some(MAX_GLOTTIS_CM2),
            _ => None,
        }
    }
}

/// A contour of the score.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Contour {
    /// Fundamental frequency, Hz.
    F0,
    /// Lung pressure, Pa.
    LungPressure,
}

impl Contour {
    /// The contour's name in score files: `f0`, `lung_pressure`.
    pub const fn name(self) -> &'static str {
        match self {
            Contour::F0 => "f0",
            Contour::LungPressure => "lung_pressure",
        }
    }

    /// The accepted range of values.
    pub const fn range(self) -> (f32, f32) {
        match self {
            Contour::F0 => (MIN_F0_HZ, MAX_F0_HZ),
            Contour::LungPressure => (0.0, MAX_LUNG_PRESSURE_PA),
        }
    }
}

/// Index of a posture in a posture library.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PostureId(pub u16);

/// The names of a posture library, as scores refer to them.
pub trait PostureNames {
    /// Number of postures.
    fn len(&self) -> usize;
    /// The name of posture `id`, or `None` past the end.
    fn name(&self, id: PostureId) -> Option<&str>;
    /// Whether the library is empty.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The posture called `name`.
    fn find(&self, name: &str) -> Option<PostureId> {
        (0..self.len())
            .map(|i| PostureId(i as u16))
            .find(|&id| self.name(id) == Some(name))
    }
    /// The tier posture `id` is made for, where the library knows it (`None`: any tier).
    fn tier_of(&self, _id: PostureId) -> Option<Tier> {
        None
    }
}

/// A posture library given as a slice of names (posture `i` is `names[i]`).
impl PostureNames for [&str] {
    fn len(&self) -> usize {
        <[&str]>::len(self)
    }
    fn name(&self, id: PostureId) -> Option<&str> {
        self.get(id.0 as usize).copied()
    }
}

/// What a gesture aims at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Target {
    /// A posture of the library.
    Posture(PostureId),
    /// A value: the port area on the velum tier, the glottal abduction on the glottis tier,
    /// cm².
    Value(f32),
    /// Values of tract variables (level 2 of the controller, `docs/hierarchy.md`).
    Tract(TractTarget),
    /// Formants (level 3 of the controller, `docs/hierarchy.md`); vowel tier only.
    Acoustic(AcousticTarget),
}

/// Number of formants an acoustic target may set (F1, F2, F3).
pub const TARGET_FORMANTS: usize = 3;

/// The range an acoustic target may ask of formant `n` (0 for F1), Hz: F1 150–1200, F2
/// 500–3000, F3 1500–4000 (wider than any adult vowel of Hillenbrand et al. 1995).
pub const fn formant_range(n: usize) -> (f32, f32) {
    match n {
        0 => (150.0, 1200.0),
        1 => (500.0, 3000.0),
        _ => (1500.0, 4000.0),
    }
}

/// An acoustic target: values for some of F1, F2, F3 (Hz), each with its weight in the
/// controller's least-squares step, and the damping ratio of the planned formant trajectory.
///
/// Each set formant is planned as a damped second-order system from the formant the forward
/// model predicts at the present commands toward its value, as a tract variable is
/// ([`TractTarget`], `ω = 4.744 / transition_s`); the commands follow the plan through the
/// learned formant model ([`crate::acoustic_goal`]). A formant's error counts in units of
/// 10 Hz divided by the square root of its weight: weight 4 makes 5 Hz of that formant count as
/// much as 10 Hz of a formant of weight 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AcousticTarget {
    values: [f32; TARGET_FORMANTS],
    /// Weight of each formant, > 0 (used only where the formant is set). Default 1.
    pub weights: [f32; TARGET_FORMANTS],
    set: u8,
    /// Damping ratio ζ, > 0. Default 1 (critically damped).
    pub damping: f32,
}

impl Default for AcousticTarget {
    fn default() -> Self {
        AcousticTarget::new()
    }
}

impl AcousticTarget {
    /// A target that sets nothing yet, weights 1, critically damped.
    pub const fn new() -> Self {
        AcousticTarget {
            values: [0.0; TARGET_FORMANTS],
            weights: [1.0; TARGET_FORMANTS],
            set: 0,
            damping: 1.0,
        }
    }

    /// This target with formant `n` (0 for F1) aimed at `hz`.
    pub const fn with(mut self, n: usize, hz: f32) -> Self {
        if n < TARGET_FORMANTS {
            self.values[n] = hz;
            self.set |= 1 << n;
        }
        self
    }

    /// This target with formant `n`'s weight `w`.
    pub const fn weighted(mut self, n: usize, w: f32) -> Self {
        if n < TARGET_FORMANTS {
            self.weights[n] = w;
        }
        self
    }

    /// The value formant `n` aims at, Hz, if it is set.
    pub const fn get(&self, n: usize) -> Option<f32> {
        if n < TARGET_FORMANTS && self.set & (1 << n) != 0 {
            Some(self.values[n])
        } else {
            None
        }
    }

    /// Whether no formant is set.
    pub const fn is_empty(&self) -> bool {
        self.set == 0
    }

    /// The set formants: index (0 for F1), value (Hz) and weight.
    pub fn iter(&self) -> impl Iterator<Item = (usize, f32, f32)> + '_ {
        (0..TARGET_FORMANTS).filter_map(|n| self.get(n).map(|x| (n, x, self.weights[n])))
    }
}

/// The range a tract-variable target may ask for, in the variable's unit.
pub const fn tract_range(v: TractVariable) -> (f32, f32) {
    match v {
        TractVariable::LipAperture => (-10.0, 40.0),
        TractVariable::LipProtrusion => (-10.0, 20.0),
        TractVariable::TipLocation | TractVariable::BodyLocation => (0.0, 18.0),
        TractVariable::TipDegree | TractVariable::BodyDegree => (-5.0, 40.0),
        TractVariable::Velic => (0.0, MAX_VELUM_CM2),
        TractVariable::Glottal => (0.0, MAX_GLOTTIS_CM2),
    }
}

/// The tract variables a gesture on `tier` may set: the lips LA and LP, the tongue tip TTCL and
/// TTCD, the tongue body TBCL and TBCD, the velum VEL, the glottis GLO; a vowel any of the six
/// that the tongue, jaw and lips make.
pub const fn tier_sets(tier: Tier, v: TractVariable) -> bool {
    use TractVariable as V;
    match tier {
        Tier::Vowel => !matches!(v, V::Velic | V::Glottal),
        Tier::Lips => matches!(v, V::LipAperture | V::LipProtrusion),
        Tier::TongueTip => matches!(v, V::TipLocation | V::TipDegree),
        Tier::TongueBody => matches!(v, V::BodyLocation | V::BodyDegree),
        Tier::Velum => matches!(v, V::Velic),
        Tier::Glottis => matches!(v, V::Glottal),
    }
}

/// A tract-variable target: a value for some of the tract variables, the gesture's weight in the
/// blend with other gestures that set the same variable, and its damping ratio.
///
/// Each set variable moves as a damped second-order system toward its value,
/// `z̈ = ω² (z* − z) − 2 ζ ω ż`, with `ω` from the gesture's transition (the time in which a
/// critically damped system covers 95 % of a step: `ω = 4.744 / transition_s`) and `ζ` the
/// damping ratio (1 by default: critically damped). Where gestures overlap on one variable the
/// target is the weighted mean `Σ w z* / Σ w` (Saltzman & Munhall 1989's blending).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TractTarget {
    values: [f32; TRACT_VARIABLES],
    set: u8,
    /// Weight in the blend, > 0. Default 1.
    pub weight: f32,
    /// Damping ratio ζ, > 0. Default 1 (critically damped).
    pub damping: f32,
}

impl Default for TractTarget {
    fn default() -> Self {
        TractTarget::new()
    }
}

impl TractTarget {
    /// A target that sets nothing yet, weight 1, critically damped.
    pub const fn new() -> Self {
        TractTarget {
            values: [0.0; TRACT_VARIABLES],
            set: 0,
            weight: 1.0,
            damping: 1.0,
        }
    }

    /// This target with `v` aimed at `value` (in `v`'s unit).
    pub const fn with(mut self, v: TractVariable, value: f32) -> Self {
        self.values[v as usize] = value;
        self.set |= 1 << v as usize;
        self
    }

    /// The value `v` aims at, if it is set.
    pub const fn get(&self, v: TractVariable) -> Option<f32> {
        if self.set & (1 << v as usize) != 0 {
            Some(self.values[v as usize])
        } else {
            None
        }
    }

    /// Whether no variable is set.
    pub const fn is_empty(&self) -> bool {
        self.set == 0
    }

    /// The set variables with their values, in [`TractVariable::ALL`] order.
    pub fn iter(&self) -> impl Iterator<Item = (TractVariable, f32)> + '_ {
        TractVariable::ALL
            .into_iter()
            .filter_map(|v| self.get(v).map(|x| (v, x)))
    }
}

/// The natural frequency of a tract-variable gesture whose transition is `transition_s`,
/// rad/s: a critically damped system covers 95 % of a step in `4.744 / ω` (at most 1000 rad/s
/// for a transition of 0).
pub fn tract_omega(transition_s: f32) -> f32 {
    if transition_s > 4.744e-3 {
        4.744 / transition_s
    } else {
        1000.0
    }
}

/// One gesture on a tier.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gesture {
    /// Onset, s from the start of the score.
    pub start_s: f32,
    /// Offset, s; after it the tier hands its commands back.
    pub end_s: f32,
    /// What it aims at.
    pub target: Target,
    /// Time of the constant-rate shift toward the target (and back after `end_s`), s.
    pub transition_s: f32,
}

/// One breakpoint of a contour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Breakpoint {
    /// Time, s from the start of the score.
    pub t_s: f32,
    /// Value: Hz for f0, Pa for lung pressure.
    pub value: f32,
}

/// Which field of a gesture or breakpoint was wrong.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    /// `start_s`.
    Start,
    /// `end_s`.
    End,
    /// `transition_s`.
    Transition,
    /// The target value.
    Value,
    /// A breakpoint's time.
    Time,
}

impl Field {
    /// The field's name in score files.
    pub const fn name(self) -> &'static str {
        match self {
            Field::Start => "start",
            Field::End => "end",
            Field::Transition => "transition",
            Field::Value => "value",
            Field::Time => "t",
        }
    }
}

/// Why a score was refused. Indices are 0-based positions on their tier or contour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ScoreError {
    /// A NaN or infinite number.
    NonFinite {
        /// Where: a tier or a contour.
        place: Place,
        /// Index of the gesture or breakpoint.
        index: usize,
        /// The field.
        field: Field,
    },
    /// A negative time or transition.
    Negative {
        /// Where.
        place: Place,
        /// Index.
        index: usize,
        /// The field.
        field: Field,
        /// The value.
        value: f32,
    },
    /// A gesture that ends before (or when) it starts.
    EndNotAfterStart {
        /// The tier.
        tier: Tier,
        /// Index.
        index: usize,
        /// Its start and end, s.
        start_s: f32,
        /// End, s.
        end_s: f32,
    },
    /// A gesture that starts before the previous one on its tier has ended.
    Overlap {
        /// The tier.
        tier: Tier,
        /// Index of the later gesture.
        index: usize,
        /// Its start, s.
        start_s: f32,
        /// The previous gesture's end, s.
        previous_end_s: f32,
    },
    /// Breakpoints out of time order.
    Unordered {
        /// The contour.
        contour: Contour,
        /// Index of the breakpoint that comes too early.
        index: usize,
    },
    /// A contour value outside its range.
    ValueOutOfRange {
        /// Where.
        place: Place,
        /// Index.
        index: usize,
        /// The value.
        value: f32,
        /// The accepted range.
        min: f32,
        /// Upper end.
        max: f32,
    },
    /// A numeric target on a tier that only takes postures.
    ValueNotAllowed {
        /// The tier.
        tier: Tier,
        /// Index.
        index: usize,
    },
    /// A tract-variable target that sets nothing.
    TractEmpty {
        /// The tier.
        tier: Tier,
        /// Index.
        index: usize,
    },
    /// An acoustic target that sets no formant.
    AcousticEmpty {
        /// The tier.
        tier: Tier,
        /// Index.
        index: usize,
    },
    /// An acoustic target on a tier other than the vowel tier.
    AcousticNotOnTier {
        /// The tier.
        tier: Tier,
        /// Index.
        index: usize,
    },
    /// A tract variable the tier does not own (see [`tier_sets`]).
    TractNotOnTier {
        /// The tier.
        tier: Tier,
        /// Index.
        index: usize,
        /// The variable.
        variable: TractVariable,
    },
    /// A tract variable's or a formant's value, a weight or a damping ratio out of range (or
    /// not finite).
    TractOutOfRange {
        /// The tier.
        tier: Tier,
        /// Index.
        index: usize,
        /// The key: a variable's name, `f1_hz`.., `weight`, `f1_weight`.. or `damping`.
        key: &'static str,
        /// The value.
        value: f32,
        /// The accepted range.
        min: f32,
        /// Upper end.
        max: f32,
    },
    /// A transition longer than [`MAX_TRANSITION_S`].
    TransitionTooLong {
        /// The tier.
        tier: Tier,
        /// Index.
        index: usize,
        /// The value, s.
        value: f32,
    },
    /// More gestures or breakpoints than the score holds.
    Full {
        /// Where.
        place: Place,
        /// Capacity.
        capacity: usize,
    },
    /// A score longer than [`MAX_DURATION_S`].
    TooLong {
        /// Where the time was found.
        place: Place,
        /// The time, s.
        t_s: f32,
    },
}

/// A tier or a contour, for error messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Place {
    /// A gesture tier.
    Tier(Tier),
    /// A contour.
    Contour(Contour),
}

impl Place {
    /// Its name in score files.
    pub const fn name(self) -> &'static str {
        match self {
            Place::Tier(t) => t.name(),
            Place::Contour(c) => c.name(),
        }
    }
}

impl fmt::Display for ScoreError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            ScoreError::NonFinite {
                place,
                index,
                field,
            } => write!(
                f,
                "{} #{}: `{}` must be a finite number",
                place.name(),
                index + 1,
                field.name()
            ),
            ScoreError::Negative {
                place,
                index,
                field,
                value,
            } => write!(
                f,
                "{} #{}: `{}` is {value}, it must not be negative",
                place.name(),
                index + 1,
                field.name()
            ),
            ScoreError::EndNotAfterStart {
                tier,
                index,
                start_s,
                end_s,
            } => write!(
                f,
                "{} #{}: it ends at {end_s} s, not after its start at {start_s} s",
                tier.name(),
                index + 1
            ),
            ScoreError::Overlap {
                tier,
                index,
                start_s,
                previous_end_s,
            } => write!(
                f,
                "{} #{}: it starts at {start_s} s, before the previous gesture on the tier ends \
                 at {previous_end_s} s (gestures on one tier must not overlap)",
                tier.name(),
                index + 1
            ),
            ScoreError::Unordered { contour, index } => write!(
                f,
                "{} #{}: breakpoints must be in time order",
                contour.name(),
                index + 1
            ),
            ScoreError::ValueOutOfRange {
                place,
                index,
                value,
                min,
                max,
            } => write!(
                f,
                "{} #{}: value {value} is outside {min}..{max}",
                place.name(),
                index + 1
            ),
            ScoreError::ValueNotAllowed { tier, index } => write!(
                f,
                "{} #{}: this tier takes a posture name, not a number",
                tier.name(),
                index + 1
            ),
            ScoreError::TractEmpty { tier, index } => write!(
                f,
                "{} #{}: a tract target must set at least one tract variable",
                tier.name(),
                index + 1
            ),
            ScoreError::AcousticEmpty { tier, index } => write!(
                f,
                "{} #{}: an acoustic target must set at least one of f1_hz, f2_hz, f3_hz",
                tier.name(),
                index + 1
            ),
            ScoreError::AcousticNotOnTier { tier, index } => write!(
                f,
                "{} #{}: acoustic targets are for the `vowel` tier, not `{}`",
                tier.name(),
                index + 1,
                tier.name()
            ),
            ScoreError::TractNotOnTier {
                tier,
                index,
                variable,
            } => write!(
                f,
                "{} #{}: tract variable `{}` is not one the `{}` tier sets",
                tier.name(),
                index + 1,
                variable.name(),
                tier.name()
            ),
            ScoreError::TractOutOfRange {
                tier,
                index,
                key,
                value,
                min,
                max,
            } => write!(
                f,
                "{} #{}: `{key}` is {value}, it must be a finite number within {min}..{max}",
                tier.name(),
                index + 1
            ),
            ScoreError::TransitionTooLong { tier, index, value } => write!(
                f,
                "{} #{}: transition {value} s is longer than {MAX_TRANSITION_S} s",
                tier.name(),
                index + 1
            ),
            ScoreError::Full { place, capacity } => {
                write!(f, "{}: more than {capacity} entries", place.name())
            }
            ScoreError::TooLong { place, t_s } => write!(
                f,
                "{}: time {t_s} s is beyond the longest score, {MAX_DURATION_S} s",
                place.name()
            ),
        }
    }
}

impl core::error::Error for ScoreError {}

/// A gestural score with room for `G` gestures per tier and `B` breakpoints per contour.
#[derive(Clone, Debug, PartialEq)]
pub struct Score<const G: usize, const B: usize> {
    tiers: [Vec<Gesture, G>; 6],
    f0: Vec<Breakpoint, B>,
    lung: Vec<Breakpoint, B>,
    /// Some gesture has a [`Target::Tract`].
    tract: bool,
    /// Some gesture has a [`Target::Acoustic`].
    acoustic: bool,
}

impl<const G: usize, const B: usize> Default for Score<G, B> {
    fn default() -> Self {
        Self::new()
    }
}

fn check_time(place: Place, index: usize, field: Field, v: f32) -> Result<(), ScoreError> {
    if !v.is_finite() {
        return Err(ScoreError::NonFinite {
            place,
            index,
            field,
        });
    }
    if v < 0.0 {
        return Err(ScoreError::Negative {
            place,
            index,
            field,
            value: v,
        });
    }
    if v > MAX_DURATION_S + MAX_TRANSITION_S {
        return Err(ScoreError::TooLong { place, t_s: v });
    }
    Ok(())
}

fn check_acoustic(tier: Tier, index: usize, at: &AcousticTarget) -> Result<(), ScoreError> {
    if tier != Tier::Vowel {
        return Err(ScoreError::AcousticNotOnTier { tier, index });
    }
    if at.is_empty() {
        return Err(ScoreError::AcousticEmpty { tier, index });
    }
    const HZ: [&str; TARGET_FORMANTS] = ["f1_hz", "f2_hz", "f3_hz"];
    const W: [&str; TARGET_FORMANTS] = ["f1_weight", "f2_weight", "f3_weight"];
    let out = |key, value, (min, max): (f32, f32)| ScoreError::TractOutOfRange {
        tier,
        index,
        key,
        value,
        min,
        max,
    };
    for (n, x, w) in at.iter() {
        let (min, max) = formant_range(n);
        if !(x.is_finite() && (min..=max).contains(&x)) {
            return Err(out(HZ[n], x, (min, max)));
        }
        if !(w.is_finite() && w > 0.0 && w <= 100.0) {
            return Err(out(W[n], w, (0.0, 100.0)));
        }
    }
    let d = at.damping;
    if !(d.is_finite() && d > 0.0 && d <= 100.0) {
        return Err(out("damping", d, (0.0, 100.0)));
    }
    Ok(())
}

fn check_tract(tier: Tier, index: usize, tt: &TractTarget) -> Result<(), ScoreError> {
    if tt.is_empty() {
        return Err(ScoreError::TractEmpty { tier, index });
    }
    let out = |key, value, (min, max): (f32, f32)| ScoreError::TractOutOfRange {
        tier,
        index,
        key,
        value,
        min,
        max,
    };
    for (v, x) in tt.iter() {
        if !tier_sets(tier, v) {
            return Err(ScoreError::TractNotOnTier {
                tier,
                index,
                variable: v,
            });
        }
        let (min, max) = tract_range(v);
        if !(x.is_finite() && (min..=max).contains(&x)) {
            return Err(out(v.name(), x, (min, max)));
        }
    }
    for (key, x) in [("weight", tt.weight), ("damping", tt.damping)] {
        if !(x.is_finite() && x > 0.0 && x <= 100.0) {
            return Err(out(key, x, (0.0, 100.0)));
        }
    }
    Ok(())
}

impl<const G: usize, const B: usize> Score<G, B> {
    /// An empty score.
    pub const fn new() -> Self {
        Score {
            tiers: [
                Vec::new(),
                Vec::new(),
                Vec::new(),
                Vec::new(),
                Vec::new(),
                Vec::new(),
            ],
            f0: Vec::new(),
            lung: Vec::new(),
            tract: false,
            acoustic: false,
        }
    }

    /// Appends a gesture to `tier`, after the ones already there.
    pub fn push_gesture(&mut self, tier: Tier, g: Gesture) -> Result<(), ScoreError> {
        let place = Place::Tier(tier);
        let list = &self.tiers[tier.index()];
        let index = list.len();
        check_time(place, index, Field::Start, g.start_s)?;
        check_time(place, index, Field::End, g.end_s)?;
        if !g.transition_s.is_finite() {
            return Err(ScoreError::NonFinite {
                place,
                index,
                field: Field::Transition,
            });
        }
        if g.transition_s < 0.0 {
            return Err(ScoreError::Negative {
                place,
                index,
                field: Field::Transition,
                value: g.transition_s,
            });
        }
        if g.transition_s > MAX_TRANSITION_S {
            return Err(ScoreError::TransitionTooLong {
                tier,
                index,
                value: g.transition_s,
            });
        }
        if g.end_s <= g.start_s {
            return Err(ScoreError::EndNotAfterStart {
                tier,
                index,
                start_s: g.start_s,
                end_s: g.end_s,
            });
        }
        if g.end_s > MAX_DURATION_S {
            return Err(ScoreError::TooLong {
                place,
                t_s: g.end_s,
            });
        }
        if let Target::Value(v) = g.target {
            let Some(max) = tier.max_value() else {
                return Err(ScoreError::ValueNotAllowed { tier, index });
            };
            if !v.is_finite() {
                return Err(ScoreError::NonFinite {
                    place,
                    index,
                    field: Field::Value,
                });
            }
            if !(0.0..=max).contains(&v) {
                return Err(ScoreError::ValueOutOfRange {
                    place,
                    index,
                    value: v,
                    min: 0.0,
                    max,
                });
            }
        }
        if let Target::Tract(tt) = g.target {
            check_tract(tier, index, &tt)?;
        }
        if let Target::Acoustic(at) = g.target {
            check_acoustic(tier, index, &at)?;
        }
        if let Some(prev) = list.last()
            && g.start_s < prev.end_s
        {
            return Err(ScoreError::Overlap {
                tier,
                index,
                start_s: g.start_s,
                previous_end_s: prev.end_s,
            });
        }
        self.tiers[tier.index()]
            .push(g)
            .map_err(|_| ScoreError::Full { place, capacity: G })?;
        match g.target {
            Target::Tract(_) => self.tract = true,
            Target::Acoustic(_) => self.acoustic = true,
            _ => {}
        }
        Ok(())
    }

    /// Whether any gesture has a tract-variable target (the controller's level 2 runs only
    /// then).
    pub const fn has_tract_targets(&self) -> bool {
        self.tract
    }

    /// Whether any gesture has an acoustic target (the controller's level 3 runs only then).
    pub const fn has_acoustic_targets(&self) -> bool {
        self.acoustic
    }

    /// Appends a breakpoint to `contour`, after the ones already there.
    pub fn push_breakpoint(&mut self, contour: Contour, bp: Breakpoint) -> Result<(), ScoreError> {
        let place = Place::Contour(contour);
        let list = match contour {
            Contour::F0 => &self.f0,
            Contour::LungPressure => &self.lung,
        };
        let index = list.len();
        check_time(place, index, Field::Time, bp.t_s)?;
        if bp.t_s > MAX_DURATION_S {
            return Err(ScoreError::TooLong { place, t_s: bp.t_s });
        }
        if !bp.value.is_finite() {
            return Err(ScoreError::NonFinite {
                place,
                index,
                field: Field::Value,
            });
        }
        let (min, max) = contour.range();
        if !(min..=max).contains(&bp.value) {
            return Err(ScoreError::ValueOutOfRange {
                place,
                index,
                value: bp.value,
                min,
                max,
            });
        }
        if list.last().is_some_and(|prev| bp.t_s < prev.t_s) {
            return Err(ScoreError::Unordered { contour, index });
        }
        let list = match contour {
            Contour::F0 => &mut self.f0,
            Contour::LungPressure => &mut self.lung,
        };
        list.push(bp)
            .map_err(|_| ScoreError::Full { place, capacity: B })
    }

    /// The gestures of `tier`, in time order.
    pub fn gestures(&self, tier: Tier) -> &[Gesture] {
        &self.tiers[tier.index()]
    }

    /// The breakpoints of `contour`, in time order.
    pub fn breakpoints(&self, contour: Contour) -> &[Breakpoint] {
        match contour {
            Contour::F0 => &self.f0,
            Contour::LungPressure => &self.lung,
        }
    }

    /// The contour's value at `t_s`: linear between breakpoints, held before the first and after
    /// the last; `None` for a contour without breakpoints.
    pub fn contour_at(&self, contour: Contour, t_s: f32) -> Option<f32> {
        let bps = self.breakpoints(contour);
        let first = bps.first()?;
        if t_s <= first.t_s {
            return Some(first.value);
        }
        for w in bps.windows(2) {
            let (a, b) = (w[0], w[1]);
            if t_s <= b.t_s {
                let span = b.t_s - a.t_s;
                if span <= 0.0 {
                    return Some(b.value);
                }
                let x = (t_s - a.t_s) / span;
                return Some(a.value + x * (b.value - a.value));
            }
        }
        bps.last().map(|b| b.value)
    }

    /// The time the score lasts, s: the last gesture's end plus its hand-back transition, or the
    /// last breakpoint, whichever is later.
    pub fn duration_s(&self) -> f32 {
        let mut d = 0.0f32;
        for tier in &self.tiers {
            if let Some(g) = tier.last() {
                d = d.max(g.end_s);
            }
        }
        for bp in self.f0.iter().chain(self.lung.iter()) {
            d = d.max(bp.t_s);
        }
        d
    }

    /// Whether the score has nothing in it.
    pub fn is_empty(&self) -> bool {
        self.tiers.iter().all(|t| t.is_empty()) && self.f0.is_empty() && self.lung.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type S = Score<8, 8>;

    fn g(start_s: f32, end_s: f32) -> Gesture {
        Gesture {
            start_s,
            end_s,
            target: Target::Posture(PostureId(0)),
            transition_s: 0.075,
        }
    }

    #[test]
    fn builds_and_measures_a_score() {
        let mut s = S::new();
        s.push_gesture(Tier::Vowel, g(0.0, 0.2)).unwrap();
        s.push_gesture(Tier::Vowel, g(0.2, 0.6)).unwrap();
        s.push_gesture(Tier::TongueBody, g(0.275, 0.425)).unwrap();
        s.push_breakpoint(
            Contour::F0,
            Breakpoint {
                t_s: 0.0,
                value: 120.0,
            },
        )
        .unwrap();
        s.push_breakpoint(
            Contour::F0,
            Breakpoint {
                t_s: 0.6,
                value: 100.0,
            },
        )
        .unwrap();
        assert_eq!(s.duration_s(), 0.6);
        assert_eq!(s.contour_at(Contour::F0, 0.3), Some(110.0));
        assert_eq!(s.contour_at(Contour::F0, 1.0), Some(100.0));
        assert_eq!(s.contour_at(Contour::LungPressure, 0.3), None);
        assert_eq!(s.gestures(Tier::Vowel).len(), 2);
    }

    #[test]
    fn refuses_inconsistent_input_naming_where() {
        let mut s = S::new();
        s.push_gesture(Tier::Vowel, g(0.0, 0.2)).unwrap();
        assert!(matches!(
            s.push_gesture(Tier::Vowel, g(0.1, 0.3)),
            Err(ScoreError::Overlap {
                tier: Tier::Vowel,
                index: 1,
                ..
            })
        ));
        assert!(matches!(
            s.push_gesture(Tier::Lips, g(-0.1, 0.3)),
            Err(ScoreError::Negative {
                field: Field::Start,
                ..
            })
        ));
        assert!(matches!(
            s.push_gesture(Tier::Lips, g(0.3, 0.3)),
            Err(ScoreError::EndNotAfterStart { .. })
        ));
        assert!(matches!(
            s.push_gesture(Tier::Lips, g(f32::NAN, 0.3)),
            Err(ScoreError::NonFinite { .. })
        ));
        assert!(matches!(
            s.push_gesture(Tier::Lips, g(0.0, 700.0)),
            Err(ScoreError::TooLong { .. })
        ));
        let value = |v| Gesture {
            target: Target::Value(v),
            ..g(0.0, 0.1)
        };
        assert!(matches!(
            s.push_gesture(Tier::TongueTip, value(1.0)),
            Err(ScoreError::ValueNotAllowed { .. })
        ));
        assert!(matches!(
            s.push_gesture(Tier::Velum, value(9.0)),
            Err(ScoreError::ValueOutOfRange { .. })
        ));
        assert!(s.push_gesture(Tier::Velum, value(1.0)).is_ok());
        assert!(matches!(
            s.push_breakpoint(
                Contour::F0,
                Breakpoint {
                    t_s: 0.0,
                    value: 20.0
                }
            ),
            Err(ScoreError::ValueOutOfRange { .. })
        ));
        assert!(matches!(
            s.push_breakpoint(
                Contour::LungPressure,
                Breakpoint {
                    t_s: 0.0,
                    value: 3500.0
                }
            ),
            Err(ScoreError::ValueOutOfRange { .. })
        ));
        s.push_breakpoint(
            Contour::F0,
            Breakpoint {
                t_s: 0.5,
                value: 100.0,
            },
        )
        .unwrap();
        assert!(matches!(
            s.push_breakpoint(
                Contour::F0,
                Breakpoint {
                    t_s: 0.4,
                    value: 100.0
                }
            ),
            Err(ScoreError::Unordered { .. })
        ));
        let msg = format!(
            "{}",
            ScoreError::Overlap {
                tier: Tier::TongueBody,
                index: 2,
                start_s: 0.3,
                previous_end_s: 0.4
            }
        );
        assert!(msg.starts_with("tongue_body #3"), "{msg}");
    }

    #[test]
    fn capacity_is_enforced() {
        let mut s: Score<2, 2> = Score::new();
        s.push_gesture(Tier::Lips, g(0.0, 0.1)).unwrap();
        s.push_gesture(Tier::Lips, g(0.1, 0.2)).unwrap();
        assert!(matches!(
            s.push_gesture(Tier::Lips, g(0.2, 0.3)),
            Err(ScoreError::Full { capacity: 2, .. })
        ));
    }

    #[test]
    fn a_slice_of_names_is_a_library() {
        let names: &[&str] = &["a", "k_back", "modal"];
        assert_eq!(names.find("k_back"), Some(PostureId(1)));
        assert_eq!(names.find("x"), None);
        assert_eq!(PostureNames::name(names, PostureId(2)), Some("modal"));
    }

    #[test]
    fn tier_names_round_trip() {
        for t in TIERS {
            assert_eq!(Tier::from_name(t.name()), Some(t));
        }
        assert_eq!(Tier::from_name("tongue"), None);
    }
}
