//! The acoustic synthesizer: tube network, glottis, noise sources and radiation, run together.
//!
//! A [`Voice`] takes, once per control frame, an [`AreaFunction`] and a [`Phonation`] command
//! and renders the radiated sound pressure sample by sample:
//!
//! 1. the area function is resampled onto the internal grid of the [`tube`] and the
//!    section quantities (compliances, inertances, resistances) ramp linearly toward it over the
//!    frame, refreshed every few samples, so that movements never click;
//! 2. the glottal area follows the phonation command ([`glottis`](crate::glottis)); the glottal
//!    flow is driven by the pressure across it;
//! 3. turbulence noise is injected downstream of the narrowest supraglottal constriction
//!    (frication) and at the glottis (aspiration), with a strength set by the local flow
//!    ([`noise`](crate::noise));
//! 4. the tube runs at an internal rate of `k` times the audio rate (`k = ⌈64 kHz / fs⌉`) to
//!    satisfy its Courant limit with sections of about 0.4–0.55 cm;
//! 5. the lips and nostrils radiate through piston loads, and the output is the far-field sound
//!    pressure at `listening_distance_cm` ([`radiation`](crate::radiation)).
//!
//! Real-time contract: after [`Voice::new`] nothing allocates, locks or panics; `process` on a
//! block equals `tick` sample by sample; `reset` reproduces a run bit for bit; a non-finite value
//! anywhere resets the acoustic state to silence and raises [`Voice::fault`].
//!
//! Instruction sets: on x86-64 with the `std` feature the sample loop is compiled twice, for
//! the baseline (the tube's sweeps in SSE2's four lanes) and for AVX2 (eight), and the voice
//! runs the AVX2 one where [`Voice::new`] finds the CPU has it ([`Voice::set_avx2`]). Both do
//! the same operations in the same order, so they give the same samples to the bit, as does the
//! scalar build of a Cortex-M4F.
//!
//! Units: output in Pa; inside, cgs as in [`tube`].

use crate::constants::{Air, PA_PER_DYN_CM2, SondhiSchroeter};
use crate::glottis::{
    FlowConstants, GlottalFlow, GlottisParams, GlottisState, PulseShape, vibration_factor,
};
use crate::nasal::{NasalTract, PORT_LENGTH_CM};
use crate::noise::{Shaper, SourceParams, WhiteNoise, source_amplitude};
use crate::radiation::{LoadCoefficients, LoadConstants, far_field_gain};
use crate::tube::{
    self, CLOSED_AREA_CM2, ChainGeometry, Layout, MAX_NASAL, MAX_ORAL, Network, ORAL_START,
    OralGeometry, StepConstants, TRACHEA_SECTIONS, TRACHEA_START,
};
use tractus_core::{AreaFunction, Phonation};

/// How the glottal flow is obtained.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SourceMode {
    /// The flow follows from the pressure drop across the glottal area (Bernoulli, viscous and
    /// inertive terms; see [`glottis`](crate::glottis)): voicing, devoicing, pressure build-up
    /// and source–tract interaction emerge from the aerodynamics. The default.
    #[default]
    Aerodynamic,
    /// An ideal flow source: the glottal area pulse times the Bernoulli velocity of the lung
    /// pressure, `U = A_g sqrt(2 P_lung / (k_c ρ))`, independent of the tract, and a tract
    /// without flow-dependent (kinetic) losses. This is the linear acoustics the
    /// frequency-domain transfer function assumes, so the tract's formants come out as the area
    /// function has them; there is no source–tract interaction.
    Flow,
}

/// Parameters of a [`Voice`], fixed at construction. Defaults: an adult male at 44.1 kHz.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VoiceParams {
    /// Audio sample rate, Hz, in `8000..=192000` (16 000, 22 050, 44 100 and 48 000 are tested).
    pub sample_rate_hz: u32,
    /// Air properties.
    pub air: Air,
    /// Wall and viscous/thermal losses.
    pub walls: SondhiSchroeter,
    /// Frequency at which the viscous/thermal loss `Re sqrt(jω c1)` is evaluated, Hz.
    /// Default 1000.
    pub loss_reference_hz: f32,
    /// The glottis.
    pub glottis: GlottisParams,
    /// How the glottal flow is obtained. Default [`SourceMode::Aerodynamic`].
    pub source: SourceMode,
    /// The frication source at the narrowest supraglottal constriction.
    pub frication: SourceParams,
    /// Corner frequency of the turbulence noise spectrum, Hz. Default 5000 (see
    /// [`Shaper`]).
    pub noise_cutoff_hz: f32,
    /// How far downstream of the constriction the frication source sits, cm. Default 1.0:
    /// the jet meets an obstacle (teeth, lips) about a centimetre on (Shadle 1985).
    pub frication_offset_cm: f32,
    /// The nasal tract (speaker data).
    pub nasal: NasalTract,
    /// The shortest oral tract the voice will be given, cm; sets the internal section count.
    /// A shorter tract is rendered as this long. Default 14.0.
    pub min_tract_length_cm: f32,
    /// Most internal oral sections. Default 40.
    pub max_oral_sections: usize,
    /// Most internal nasal sections. Default 20.
    pub max_nasal_sections: usize,
    /// Trachea cross-section, cm². Default 2.5 (VocalTractLab's trachea).
    pub trachea_area_cm2: f32,
    /// Trachea length, cm. Default 12.
    pub trachea_length_cm: f32,
    /// Flow resistance of the lungs and bronchi, g/(s·cm⁴). Default 1.0 (about 1 cmH₂O per
    /// litre per second, a typical airway resistance).
    pub lung_resistance: f32,
    /// Distance at which the radiated pressure is given, cm. Default 100.
    pub listening_distance_cm: f32,
    /// Samples over which a new target is approached (the control frame). Default 0 = about 4 ms
    /// (`round(fs / 250)`): fast enough for the quickest articulatory events (a release opens over
    /// several milliseconds; the shape between frames is interpolated, and a closing
    /// constriction step by step), slow enough that measuring the tract and resampling it each
    /// frame stays a small part of the cost.
    pub control_frame_samples: usize,
    /// Seed of the noise generators.
    pub seed: u32,
}

impl Default for VoiceParams {
    fn default() -> Self {
        VoiceParams {
            sample_rate_hz: 44_100,
            air: Air::default(),
            walls: SondhiSchroeter::default(),
            loss_reference_hz: 1000.0,
            glottis: GlottisParams::default(),
            source: SourceMode::Aerodynamic,
            frication: SourceParams {
                efficiency: 0.05,
                critical_reynolds: 1800.0,
            },
            noise_cutoff_hz: 5000.0,
            frication_offset_cm: 1.0,
            nasal: NasalTract::generic_male(),
            min_tract_length_cm: 14.0,
            max_oral_sections: 40,
            max_nasal_sections: 20,
            trachea_area_cm2: 2.5,
            trachea_length_cm: 12.0,
            lung_resistance: 1.0,
            listening_distance_cm: 100.0,
            control_frame_samples: 0,
            seed: 0x5EED_0001,
        }
    }
}

/// Why a [`Voice`] could not be built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VoiceError {
    /// The sample rate is outside `8000..=192000` Hz.
    SampleRate(u32),
    /// A parameter is non-finite or out of range; the name says which.
    Parameter(&'static str),
}

impl core::fmt::Display for VoiceError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            VoiceError::SampleRate(r) => {
                write!(f, "sample rate {r} Hz is outside 8000..=192000 Hz")
            }
            VoiceError::Parameter(name) => write!(f, "voice parameter `{name}` is out of range"),
        }
    }
}

impl core::error::Error for VoiceError {}

/// Why the voice went silent.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fault {
    /// A non-finite or runaway value appeared; the acoustic state was reset.
    NonFinite,
}

/// Signals of the last sample, for traces and tests.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Probe {
    /// Glottal flow, cm³/s.
    pub glottal_flow_cm3_s: f32,
    /// Glottal area, cm².
    pub glottal_area_cm2: f32,
    /// Flow out of the lips, averaged over the sample, cm³/s.
    pub lip_flow_cm3_s: f32,
    /// Flow out of the nostrils, averaged over the sample, cm³/s.
    pub nostril_flow_cm3_s: f32,
    /// Pressure just below the glottis, Pa.
    pub subglottal_pressure_pa: f32,
    /// Pressure just upstream of the narrowest supraglottal constriction, Pa.
    pub constriction_pressure_pa: f32,
    /// Area of the narrowest supraglottal constriction, cm².
    pub constriction_area_cm2: f32,
    /// Amplitude of the frication source, Pa.
    pub frication_pa: f32,
    /// Amplitude of the aspiration source, Pa.
    pub aspiration_pa: f32,
    /// DC flow of the low-frequency model that sets the kinetic losses, cm³/s.
    pub dc_flow_cm3_s: f32,
}

/// Smallest mean area of the oral node the velopharyngeal port opens into, cm²: where the
/// tract is closed at the velum, the port opens behind the closure instead.
const PORT_NODE_MIN_AREA_CM2: f32 = 0.05;

/// Mean area the nodes between a port moved behind a closure and its place at the velum must
/// have for it to move back, cm² (four times [`PORT_NODE_MIN_AREA_CM2`]: a hysteresis).
const PORT_NODE_RETURN_AREA_CM2: f32 = 0.2;

/// Largest output magnitude accepted before the guard trips, Pa (a 194 dB sound).
const RUNAWAY_PA: f32 = 1e5;

/// Rate at which geometry-dependent coefficients, glottal amplitude and noise-source
/// strengths are refreshed, Hz (every 32 samples at 44.1 kHz, 0.73 ms: about 11 times per
/// period at f0 = 120 Hz, five or six times per 4 ms control frame; a closing constriction's
/// coefficients are interpolated between refreshes step by step).
const REFRESH_RATE_HZ: f64 = 1378.125;

/// Rate at which the yielding walls are updated, Hz (every 4 samples at 44.1 kHz). The walls'
/// coupled resonance is at 203 Hz, so this resolves them well; faster would cost more, slower
/// lets the hold between updates act as a negative damping of the formants.
const WALL_RATE_HZ: f64 = 11_025.0;

/// sqrt(3): scales uniform noise on [−1, 1) to unit variance.
const SQRT_3: f32 = 1.732_050_8;

/// Nasal pressure below which a closed-off nasal branch is put to sleep, dyn/cm² (154 dB below
/// 1 Pa: far below anything audible).
const NASAL_SLEEP_DYN_CM2: f32 = 1e-3;

/// Tiny alternating pressure (dyn/cm²) fed in at the lungs and lips so that no state decays into
/// subnormal numbers (which stall some FPUs); 1e-6 dyn/cm² is 260 dB below speech.
const DITHER_DYN_CM2: f32 = 1e-6;

/// Ramps of the per-section quantities between control frames.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Ramp<const N: usize> {
    cur: [f32; N],
    inc: [f32; N],
    to: [f32; N],
}

impl<const N: usize> Ramp<N> {
    const fn new() -> Self {
        Ramp {
            cur: [0.0; N],
            inc: [0.0; N],
            to: [0.0; N],
        }
    }

    fn aim(&mut self, to: &[f32; N], n: usize, steps: usize) {
        self.to[..n].copy_from_slice(&to[..n]);
        let inv = 1.0 / steps as f32;
        for ((inc, &t), &c) in self.inc[..n].iter_mut().zip(&to[..n]).zip(&self.cur[..n]) {
            *inc = (t - c) * inv;
        }
    }

    fn snap(&mut self, n: usize) {
        self.cur[..n].copy_from_slice(&self.to[..n]);
        self.inc[..n].fill(0.0);
    }

    #[inline]
    fn advance(&mut self, n: usize) {
        for (c, &i) in self.cur[..n].iter_mut().zip(&self.inc[..n]) {
            *c += i;
        }
    }
}

/// A scalar ramp.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Scalar {
    cur: f32,
    inc: f32,
    to: f32,
}

impl Scalar {
    fn aim(&mut self, to: f32, steps: usize) {
        self.to = to;
        self.inc = (to - self.cur) / steps as f32;
    }
    fn snap(&mut self) {
        self.cur = self.to;
        self.inc = 0.0;
    }
    #[inline]
    fn advance(&mut self) {
        self.cur += self.inc;
    }
}

/// Smallest loss coefficient a junction ramps from or to (viscous in g/(s·cm⁴), kinetic in
/// g/cm⁷): far below any section's (a 10 cm² section's viscous loss is about 2e-5, its kinetic
/// loss as an orifice 6e-6), so that a junction without a loss has a finite opening.
const MIN_LOSS: f32 = 1e-9;

/// The opening of a junction with loss coefficient `x` (viscous `8πμ∫dx/A²` or kinetic
/// `ρ/2 (1/A_min − 1/A_down)²`): `x^(−1/2)`, which goes as the area. A shape change ramps the
/// openings linearly over the frame, as the plant's area does between frames, so a closing
/// constriction narrows and its flow falls off through the frame instead of stopping at its
/// first refresh (a ramp of the coefficients themselves, which go as `1/A²`, is all but closed
/// a fraction of the way from an open section to a closed one: the flow stopped within a
/// refresh and the closure clicked).
#[inline]
fn opening(x: f32) -> f32 {
    1.0 / libm::sqrtf(x.max(MIN_LOSS))
}

/// Where the constriction and the port are on the internal grid. A new shape's places take effect
/// at the next coefficient refresh, together with the coefficients they go with (a port moved
/// onto a node whose coefficients are still the old shape's could break the stability bound).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Places {
    constriction_entry: usize,
    constriction_junction: usize,
    frication_junction: usize,
    port_node: usize,
    /// The share of the port on the node after `port_node`, in [0, 1).
    port_weight: f32,
}

/// Everything derived from the parameters and the sample rate.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Derived {
    fs: f32,
    inv_fs: f32,
    oversample: usize,
    inv_oversample: f32,
    sc: StepConstants,
    layout: Layout,
    min_dx_cm: f32,
    nasal_dx_cm: f32,
    trachea_half_inertance: f32,
    refresh_every: usize,
    wall_every: usize,
    drop_smoothing: f32,
    ramp_refreshes: usize,
    ramp_samples: usize,
    flow: FlowConstants,
    load: LoadConstants,
    nostril: LoadCoefficients,
    nostril_gain: f32,
    port_half_inertance: f32,
    far_field: f32,
    rho: f32,
    rho_over_c: f32,
    nu: f32,
    mu8pi: f32,
}

/// The acoustic synthesizer. See the module doc.
#[derive(Clone, Debug, PartialEq)]
pub struct Voice {
    params: VoiceParams,
    d: Derived,
    net: Network,
    oral_c: Ramp<MAX_ORAL>,
    oral_y: Ramp<{ MAX_ORAL + 1 }>,
    /// The junctions' viscous and kinetic loss coefficients ramp as openings
    /// ([`opening`]), which go linearly with the area, and are read back each refresh.
    oral_r_opening: Ramp<{ MAX_ORAL + 1 }>,
    oral_k_opening: Ramp<{ MAX_ORAL + 1 }>,
    oral_r: [f32; MAX_ORAL + 1],
    oral_k: [f32; MAX_ORAL + 1],
    /// Per internal step changes of the constriction junction's `α` and `β` while it closes
    /// (see [`Voice::refresh`]); zero otherwise.
    closing_dalpha: f32,
    closing_dbeta: f32,
    /// The closing constriction junction's resistance at the last refresh, g/(s·cm⁴): its
    /// steady drop in the shifted variables ([`Network::set_dc_flow`]) is this times `U_dc`.
    /// (`junction_r` holds it too; this copy keeps the lookup off the internal step, which is
    /// cheaper on a Cortex-M4F.)
    closing_r: f32,
    /// Junction resistances of the series path, g/(s·cm⁴), for [`Network::set_dc_flow`]: the
    /// trachea's fixed, the oral tract's set at each refresh (viscous plus kinetic at `U_dc`).
    junction_r: [f32; tube::MAX_JUNCTIONS],
    lip_area: Scalar,
    port_area: Scalar,
    constriction_area: Scalar,
    f0: Scalar,
    lung: Scalar,
    abduction: Scalar,
    voicing: Scalar,
    oq: Scalar,
    target_geo: OralGeometry,
    constriction_entry: usize,
    constriction_junction: usize,
    frication_junction: usize,
    pending: Places,
    ramp_left: usize,
    refreshes_left: usize,
    refresh_countdown: usize,
    wall_countdown: usize,
    fresh: bool,
    glottis: GlottisState,
    glottal_area: f32,
    /// The glottal flow equation at this sample's area.
    glottal_flow: GlottalFlow,
    lip_inertance_flow: f32,
    lip_load: LoadCoefficients,
    nostril_inertance_flow: f32,
    glottis_adjoining: f32,
    prev_out_flow: f32,
    dither: f32,
    noise_frication: WhiteNoise,
    noise_aspiration: WhiteNoise,
    shape_frication: Shaper,
    shape_aspiration: Shaper,
    p_frication: f32,
    p_aspiration: f32,
    port_node: usize,
    port_weight: f32,
    flow_source: Option<f32>,
    last_tract: AreaFunction,
    last_phonation: Phonation,
    fault: Option<Fault>,
    active_nodes: usize,
    nasal_awake: bool,
    lip_gain: f32,
    vibration_area: f32,
    pulse: PulseShape,
    amp_aspiration: f32,
    amp_frication: f32,
    bernoulli_velocity: f32,
    dc_flow: f32,
    lip_flow_sum: f32,
    nostril_flow_sum: f32,
    lip_flow: f32,
    nostril_flow: f32,
    /// Whether the internal step runs its AVX2 instantiation ([`Voice::set_avx2`]).
    avx2: bool,
}

/// Whether this CPU can run the AVX2 instantiation of the sample loop: detected at run time on
/// x86-64 with the `std` feature; never elsewhere (a Cortex-M4F, a `no_std` build).
fn avx2_detected() -> bool {
    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    {
        std::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(all(feature = "std", target_arch = "x86_64")))]
    {
        false
    }
}

/// Holds a node's `Δt/C` to the leapfrog's bound `c·b ≤ 1.98` (see
/// [`Voice::enforce_courant`]), `b` the gains of the junctions that meet at it.
#[inline]
fn hold_node(c: &mut f32, b: f32) {
    const LIMIT: f32 = 1.98;
    // `b.max(1e-12)` written out (the same for every `b`, a NaN included): on a Cortex-M4F
    // `f32::max` is a library call, and the select vectorises.
    let max_c = LIMIT / if b > 1e-12 { b } else { 1e-12 };
    if *c > max_c {
        *c = max_c;
    }
}

/// [`hold_node`] for nodes `c[k]` between junctions `beta[k]` and `beta[k + 1]`.
#[inline]
fn hold_to_courant(c: &mut [f32], beta: &[f32]) {
    for ((c, &up), &down) in c.iter_mut().zip(beta).zip(&beta[1..]) {
        hold_node(c, up + down);
    }
}

fn check(ok: bool, name: &'static str) -> Result<(), VoiceError> {
    if ok {
        Ok(())
    } else {
        Err(VoiceError::Parameter(name))
    }
}

impl VoiceParams {
    /// Checks every parameter.
    pub fn validate(&self) -> Result<(), VoiceError> {
        if !(8000..=192_000).contains(&self.sample_rate_hz) {
            return Err(VoiceError::SampleRate(self.sample_rate_hz));
        }
        let pos = |v: f64| v.is_finite() && v > 0.0;
        check(
            pos(self.air.sound_speed_cm_s) && self.air.sound_speed_cm_s < 1e6,
            "air.sound_speed_cm_s",
        )?;
        check(
            pos(self.air.density_g_cm3) && self.air.density_g_cm3 < 1.0,
            "air.density_g_cm3",
        )?;
        check(
            pos(self.air.viscosity_dyn_s_cm2) && self.air.viscosity_dyn_s_cm2 < 1.0,
            "air.viscosity_dyn_s_cm2",
        )?;
        check(
            self.walls.a_rad_s.is_finite() && self.walls.a_rad_s >= 0.0,
            "walls.a_rad_s",
        )?;
        check(
            self.walls.b_rad2_s2.is_finite() && self.walls.b_rad2_s2 >= 0.0,
            "walls.b_rad2_s2",
        )?;
        check(
            self.walls.c1_rad_s.is_finite() && self.walls.c1_rad_s >= 0.0,
            "walls.c1_rad_s",
        )?;
        check(
            self.walls.omega0_sq.is_finite() && self.walls.omega0_sq >= 0.0,
            "walls.omega0_sq",
        )?;
        check(
            pos(self.loss_reference_hz as f64) && self.loss_reference_hz < 20_000.0,
            "loss_reference_hz",
        )?;
        self.glottis
            .validate()
            .map_err(|_| VoiceError::Parameter("glottis"))?;
        check(
            self.frication.efficiency.is_finite() && self.frication.efficiency >= 0.0,
            "frication.efficiency",
        )?;
        check(
            pos(self.frication.critical_reynolds as f64),
            "frication.critical_reynolds",
        )?;
        check(
            self.noise_cutoff_hz.is_finite()
                && self.noise_cutoff_hz >= 100.0
                && self.noise_cutoff_hz < 0.5 * self.sample_rate_hz as f32,
            "noise_cutoff_hz",
        )?;
        check(
            self.frication_offset_cm.is_finite() && (0.0..=5.0).contains(&self.frication_offset_cm),
            "frication_offset_cm",
        )?;
        check(
            pos(self.min_tract_length_cm as f64) && self.min_tract_length_cm <= 30.0,
            "min_tract_length_cm",
        )?;
        check(
            (8..=MAX_ORAL).contains(&self.max_oral_sections),
            "max_oral_sections",
        )?;
        check(
            (1..=MAX_NASAL).contains(&self.max_nasal_sections),
            "max_nasal_sections",
        )?;
        check(
            pos(self.trachea_area_cm2 as f64) && self.trachea_area_cm2 < 20.0,
            "trachea_area_cm2",
        )?;
        check(
            pos(self.trachea_length_cm as f64) && self.trachea_length_cm < 50.0,
            "trachea_length_cm",
        )?;
        check(
            self.lung_resistance.is_finite() && self.lung_resistance >= 0.0,
            "lung_resistance",
        )?;
        check(
            pos(self.listening_distance_cm as f64),
            "listening_distance_cm",
        )?;
        check(
            self.control_frame_samples <= 100_000,
            "control_frame_samples",
        )?;
        Ok(())
    }

    fn derive(&self) -> Derived {
        let fs = self.sample_rate_hz as f64;
        let c = self.air.sound_speed_cm_s;
        let oversample = libm::ceil(64_000.0 / fs).max(1.0) as usize;
        let dt = 1.0 / (fs * oversample as f64);
        let min_dx = c * dt;
        let oral =
            ((self.min_tract_length_cm as f64 / min_dx) as usize).clamp(8, self.max_oral_sections);
        let nasal_len = self.nasal.total_length_cm() as f64;
        let nasal = ((nasal_len / min_dx) as usize).clamp(1, self.max_nasal_sections);
        let nasal_dx = nasal_len / nasal as f64;
        let refresh_every = libm::round(fs / REFRESH_RATE_HZ).max(1.0) as usize;
        let wall_every = libm::round(fs / WALL_RATE_HZ).max(1.0) as usize;
        let ramp_samples = if self.control_frame_samples == 0 {
            libm::round(fs / 250.0).max(1.0) as usize
        } else {
            self.control_frame_samples.max(1)
        };
        let ramp_refreshes = ramp_samples.div_ceil(refresh_every);
        let rho = self.air.density_g_cm3;
        let trachea_dx = self.trachea_length_cm as f64 / TRACHEA_SECTIONS as f64;
        let load = LoadConstants::new(&self.air);
        let nostril = load.coefficients(self.nasal.nostril_area_cm2(), dt as f32);
        let sc = StepConstants::new(
            &self.walls,
            dt,
            wall_every * oversample,
            self.loss_reference_hz as f64,
        );
        Derived {
            fs: fs as f32,
            inv_fs: (1.0 / fs) as f32,
            oversample,
            inv_oversample: 1.0 / oversample as f32,
            sc,
            layout: Layout { oral, nasal },
            min_dx_cm: min_dx as f32,
            nasal_dx_cm: nasal_dx as f32,
            trachea_half_inertance: (rho * 0.5 * trachea_dx / self.trachea_area_cm2 as f64) as f32,
            refresh_every,
            wall_every,
            drop_smoothing: (refresh_every as f64
                / (self.glottis.pressure_time_constant_s as f64 * fs))
                .min(1.0) as f32,
            ramp_refreshes,
            ramp_samples,
            flow: FlowConstants::new(
                &self.glottis,
                rho as f32,
                self.air.viscosity_dyn_s_cm2 as f32,
            ),
            load,
            nostril,
            nostril_gain: 0.0,
            port_half_inertance: 0.0,
            far_field: far_field_gain(&self.air, self.listening_distance_cm as f64) as f32,
            rho: rho as f32,
            rho_over_c: (rho / c) as f32,
            nu: (self.air.viscosity_dyn_s_cm2 / rho) as f32,
            mu8pi: (8.0 * core::f64::consts::PI * self.air.viscosity_dyn_s_cm2) as f32,
        }
    }
}

impl Voice {
    /// A voice at rest (a neutral 17.5 cm tube, no lung pressure) with `params`.
    pub fn new(params: VoiceParams) -> Result<Voice, VoiceError> {
        params.validate()?;
        let mut v = Voice {
            params,
            d: params.derive(),
            net: Network::new(Layout { oral: 8, nasal: 1 }),
            oral_c: Ramp::new(),
            oral_y: Ramp::new(),
            oral_r_opening: Ramp::new(),
            oral_k_opening: Ramp::new(),
            oral_r: [0.0; MAX_ORAL + 1],
            oral_k: [0.0; MAX_ORAL + 1],
            closing_dalpha: 0.0,
            closing_dbeta: 0.0,
            closing_r: 0.0,
            junction_r: [0.0; tube::MAX_JUNCTIONS],
            lip_area: Scalar::default(),
            port_area: Scalar::default(),
            constriction_area: Scalar::default(),
            f0: Scalar::default(),
            lung: Scalar::default(),
            abduction: Scalar::default(),
            voicing: Scalar::default(),
            oq: Scalar::default(),
            target_geo: OralGeometry::default(),
            constriction_entry: 1,
            constriction_junction: 1,
            frication_junction: 1,
            pending: Places {
                constriction_entry: 1,
                constriction_junction: 1,
                frication_junction: 1,
                port_node: 0,
                port_weight: 0.0,
            },
            ramp_left: 0,
            refreshes_left: 0,
            refresh_countdown: 0,
            wall_countdown: 0,
            fresh: true,
            glottis: GlottisState::default(),
            glottal_area: 0.0,
            glottal_flow: GlottalFlow::CLOSED,
            lip_inertance_flow: 0.0,
            lip_load: LoadCoefficients {
                a1: 0.0,
                a2: 0.0,
                r_eq: 0.0,
            },
            nostril_inertance_flow: 0.0,
            glottis_adjoining: 0.0,
            prev_out_flow: 0.0,
            dither: DITHER_DYN_CM2,
            noise_frication: WhiteNoise::new(params.seed),
            noise_aspiration: WhiteNoise::new(params.seed.wrapping_mul(0x9E37_79B9) ^ 0xA5A5),
            shape_frication: Shaper::new(params.noise_cutoff_hz, params.sample_rate_hz as f32),
            shape_aspiration: Shaper::new(params.noise_cutoff_hz, params.sample_rate_hz as f32),
            p_frication: 0.0,
            p_aspiration: 0.0,
            port_node: 0,
            port_weight: 0.0,
            flow_source: None,
            last_tract: AreaFunction::neutral(),
            last_phonation: Phonation {
                lung_pressure_pa: 0.0,
                ..Phonation::default()
            },
            fault: None,
            active_nodes: 0,
            nasal_awake: true,
            lip_gain: 0.0,
            vibration_area: 0.0,
            pulse: PulseShape::new(0.6, 0.6, 0.0),
            amp_aspiration: 0.0,
            amp_frication: 0.0,
            bernoulli_velocity: 0.0,
            dc_flow: 0.0,
            avx2: avx2_detected(),
            lip_flow_sum: 0.0,
            nostril_flow_sum: 0.0,
            lip_flow: 0.0,
            nostril_flow: 0.0,
        };
        v.configure();
        v.reset();
        Ok(v)
    }

    /// The parameters.
    pub fn params(&self) -> &VoiceParams {
        &self.params
    }

    /// The audio sample rate, Hz.
    pub fn sample_rate_hz(&self) -> u32 {
        self.params.sample_rate_hz
    }

    /// Internal steps per audio sample.
    pub fn oversample(&self) -> usize {
        self.d.oversample
    }

    /// Internal oral and nasal section counts.
    pub fn sections(&self) -> (usize, usize) {
        (self.d.layout.oral, self.d.layout.nasal)
    }

    /// Samples over which a new target is approached.
    pub fn control_frame_samples(&self) -> usize {
        self.d.ramp_samples
    }

    /// Changes the sample rate and resets the voice (keeping its current target).
    pub fn set_sample_rate(&mut self, sample_rate_hz: u32) -> Result<(), VoiceError> {
        let mut p = self.params;
        p.sample_rate_hz = sample_rate_hz;
        p.validate()?;
        let (tract, phon) = (self.last_tract, self.last_phonation);
        self.params = p;
        self.configure();
        self.last_tract = tract;
        self.last_phonation = phon;
        self.set_target(&tract, &phon);
        Ok(())
    }
}

impl Voice {
    /// Builds the network for the current parameters and sample rate; state is zeroed.
    fn configure(&mut self) {
        let d = self.params.derive();
        let mut net = Network::new(d.layout);
        let air = &self.params.air;
        let rho = d.rho;
        let rho_c2 = (air.density_g_cm3 * air.sound_speed_cm_s * air.sound_speed_cm_s) as f32;
        let sc = d.sc;
        // Trachea: uniform, fixed.
        let at = self.params.trachea_area_cm2;
        let dxt = self.params.trachea_length_cm / TRACHEA_SECTIONS as f32;
        for k in TRACHEA_START..ORAL_START {
            net.set_compliance(k, at * dxt / rho_c2, &sc);
        }
        for j in TRACHEA_START + 1..ORAL_START {
            self.junction_r[j] = d.mu8pi * dxt / (at * at);
            net.set_junction(j, at / (rho * dxt), self.junction_r[j], &sc);
        }
        // Lungs to the first trachea section: the airway resistance and a half-section.
        self.junction_r[TRACHEA_START] =
            self.params.lung_resistance + d.mu8pi * 0.5 * dxt / (at * at);
        net.set_junction(
            TRACHEA_START,
            2.0 * at / (rho * dxt),
            self.junction_r[TRACHEA_START],
            &sc,
        );
        // Nasal tract: fixed, resampled.
        let mut ng: ChainGeometry<MAX_NASAL, { MAX_NASAL + 1 }> = ChainGeometry::default();
        let nasal = &self.params.nasal;
        let nn = d.layout.nasal;
        tube::resample(
            air,
            nasal.areas_cm2(),
            nasal.lengths_cm(),
            nn,
            d.nasal_dx_cm,
            &mut ng,
        );
        let ns = d.layout.nasal_start();
        for i in 0..nn {
            net.set_compliance(ns + i, ng.compliance[i], &sc);
        }
        for j in 1..=nn {
            net.set_junction(ns + j, ng.admittance[j], ng.poiseuille[j], &sc);
        }
        let nostril_gain = 1.0 / (1.0 + net.beta[d.layout.nodes()] * d.nostril.r_eq);
        self.d = Derived {
            port_half_inertance: 1.0 / ng.admittance[0],
            nostril_gain,
            ..d
        };
        self.net = net;
        self.reset_dynamics();
        self.fresh = true;
    }

    /// Zeroes every dynamic state (acoustic, glottal, radiation, noise, output history).
    fn reset_dynamics(&mut self) {
        self.net.reset_state();
        self.glottis = GlottisState::default();
        self.glottal_area = 0.0;
        self.glottal_flow = GlottalFlow::CLOSED;
        self.lip_inertance_flow = 0.0;
        self.nostril_inertance_flow = 0.0;
        self.prev_out_flow = 0.0;
        self.dither = DITHER_DYN_CM2;
        self.noise_frication = WhiteNoise::new(self.params.seed);
        self.noise_aspiration =
            WhiteNoise::new(self.params.seed.wrapping_mul(0x9E37_79B9) ^ 0xA5A5);
        self.shape_frication = Shaper::new(
            self.params.noise_cutoff_hz,
            self.params.sample_rate_hz as f32,
        );
        self.shape_aspiration = Shaper::new(
            self.params.noise_cutoff_hz,
            self.params.sample_rate_hz as f32,
        );
        self.p_frication = 0.0;
        self.p_aspiration = 0.0;
        self.refresh_countdown = 0;
        self.closing_dalpha = 0.0;
        self.closing_dbeta = 0.0;
        self.wall_countdown = 0;
        self.nasal_awake = true;
        self.active_nodes = tube::padded(self.d.layout.nodes());
        self.vibration_area = 0.0;
        self.amp_aspiration = 0.0;
        self.amp_frication = 0.0;
        self.dc_flow = 0.0;
        self.lip_flow_sum = 0.0;
        self.nostril_flow_sum = 0.0;
        self.lip_flow = 0.0;
        self.nostril_flow = 0.0;
    }

    /// Back to the state right after [`Voice::new`]: silence and the neutral tube. The same
    /// inputs then give the same output, bit for bit.
    pub fn reset(&mut self) {
        self.reset_dynamics();
        self.fault = None;
        self.fresh = true;
        let silent = Phonation {
            lung_pressure_pa: 0.0,
            ..Phonation::default()
        };
        self.set_target(&AreaFunction::neutral(), &silent);
        // The neutral tube is only the state to start from: the first target given is taken
        // at once, as it would be from construction.
        self.fresh = true;
    }

    /// Why the voice last went silent, if it did. Cleared by [`Voice::reset`].
    pub fn fault(&self) -> Option<Fault> {
        self.fault
    }

    /// Imposes the glottal volume velocity (cm³/s) instead of computing it from the pressure
    /// drop: an ideal flow source at the glottis, as in flow-driven synthesizers and in the
    /// frequency-domain reference. `None` returns to the aerodynamic glottis. The value holds
    /// until changed.
    pub fn set_glottal_flow(&mut self, flow_cm3_s: Option<f32>) {
        self.flow_source = flow_cm3_s.map(|f| if f.is_finite() { f } else { 0.0 });
    }

    /// Signals of the last sample, read from the state.
    pub fn probe(&self) -> Probe {
        let o = ORAL_START;
        let pa = PA_PER_DYN_CM2 as f32;
        let jc = o + self.constriction_entry;
        Probe {
            glottal_flow_cm3_s: self.net.flow(o),
            glottal_area_cm2: self.glottal_area,
            lip_flow_cm3_s: self.lip_flow,
            nostril_flow_cm3_s: self.nostril_flow,
            subglottal_pressure_pa: self.net.pressure(o - 1) * pa,
            constriction_pressure_pa: self.net.pressure(jc - 1) * pa,
            constriction_area_cm2: self.constriction_area.cur,
            frication_pa: self.amp_frication * pa,
            aspiration_pa: self.amp_aspiration * pa,
            dc_flow_cm3_s: self.dc_flow,
        }
    }

    /// Aims at a new tract shape and phonation, reached over one control frame
    /// ([`Voice::control_frame_samples`]); the first target after construction or reset is
    /// taken at once. Phonation values out of range are clamped.
    pub fn set_target(&mut self, tract: &AreaFunction, phonation: &Phonation) {
        let phon = phonation.clamped();
        let same_shape = !self.fresh && *tract == self.last_tract;
        self.last_tract = *tract;
        self.last_phonation = phon;
        let d = self.d;
        let n = d.layout.oral;
        let length = tract.total_length_cm();
        let dx = (length / n as f32).max(d.min_dx_cm * 1.000_1);
        if !same_shape {
            tube::resample(
                &self.params.air,
                tract.areas_cm2(),
                tract.lengths_cm(),
                n,
                dx,
                &mut self.target_geo,
            );
        }
        // The narrowest supraglottal junction; where several are (nearly) as narrow, the most
        // downstream one, the exit of the constriction, where the jet forms. The frication
        // source sits downstream of it.
        let kin = &self.target_geo.kinetic;
        let kmax = kin[1..=n].iter().fold(0.0f32, |m, &k| m.max(k));
        let mut jc = 1;
        let mut entry = 0;
        for (j, &k) in kin.iter().enumerate().take(n + 1).skip(1) {
            if k >= 0.98 * kmax {
                jc = j;
                if entry == 0 {
                    entry = j;
                }
            }
        }
        self.pending.constriction_entry = entry.max(1);
        let a_c = libm::sqrtf(0.5 * d.rho / self.target_geo.kinetic[jc]);
        let offset = libm::roundf(self.params.frication_offset_cm / dx) as usize;
        self.pending.constriction_junction = jc;
        self.pending.frication_junction = (jc + offset).min(n);
        // The port opens at the velum; where the tongue closes the tract there (a dorsal
        // closure on the velum), it opens into the first open node behind the closure, the
        // pharynx: a node inside the closure has almost no volume, and flow from the nasal
        // branch into it would have nowhere to go.
        // The velum's place counted in node centres: the port is shared by the two nodes around
        // it in proportion to its place between them, so that it moves smoothly as the tract's
        // length changes (on a single node it stepped from node to node, and clicked).
        let at = self.params.nasal.port_from_glottis_cm / dx - 0.5;
        let velum = (at.max(0.0) as usize).min(n - 1);
        let mut port = velum;
        let c = self.params.air.sound_speed_cm_s as f32;
        let rho_c2 = d.rho * c * c;
        // A node's mean area, cm², from its compliance.
        let area = |k: usize| self.target_geo.compliance[k] * rho_c2 / dx;
        if let Some(k) = (0..=port)
            .rev()
            .find(|&k| area(k) >= PORT_NODE_MIN_AREA_CM2)
        {
            port = k;
        }
        // Back toward the velum only over nodes open wide: a dorsum grazing the velum closes
        // the tract one frame and not the next, and the port would jump between the nodes on
        // either side of it, each jump a step in the pressure that drives the nasal branch.
        let current = self.pending.port_node;
        let wide = |k: usize| area(k) >= PORT_NODE_RETURN_AREA_CM2;
        if port > current && !self.fresh && !(current + 1..=port).all(wide) {
            port = current;
        }
        self.pending.port_node = port;
        // Shared only where the port is at the velum, and with the next node only as far as
        // that node is open (in full from the return area up), so that the share grows and
        // shrinks with it rather than switching.
        self.pending.port_weight = if port == velum && port + 1 < n {
            let opened = (area(port + 1) / PORT_NODE_RETURN_AREA_CM2).clamp(0.0, 1.0);
            (at - velum as f32).clamp(0.0, 1.0) * opened
        } else {
            0.0
        };
        let lip_area = tract.areas_cm2()[tract.len() - 1];

        let steps = d.ramp_refreshes;
        self.oral_c.aim(&self.target_geo.compliance, n, steps);
        self.oral_y.aim(&self.target_geo.admittance, n + 1, steps);
        let mut to = [0.0; MAX_ORAL + 1];
        for (o, &r) in to[..=n].iter_mut().zip(&self.target_geo.poiseuille[..=n]) {
            *o = opening(r);
        }
        self.oral_r_opening.aim(&to, n + 1, steps);
        for (o, &k) in to[..=n].iter_mut().zip(&self.target_geo.kinetic[..=n]) {
            *o = opening(k);
        }
        self.oral_k_opening.aim(&to, n + 1, steps);
        self.lip_area.aim(lip_area, steps);
        self.port_area.aim(tract.nasal_coupling_cm2(), steps);
        self.constriction_area.aim(a_c, steps);
        let ps = d.ramp_samples;
        self.f0.aim(phon.f0_hz, ps);
        self.lung
            .aim(phon.lung_pressure_pa / PA_PER_DYN_CM2 as f32, ps);
        self.abduction.aim(phon.abduction_cm2, ps);
        self.voicing.aim(phon.voicing, ps);
        self.oq.aim(phon.open_quotient, ps);
        if self.fresh {
            self.snap_all();
            self.fresh = false;
            self.ramp_left = 0;
            self.refreshes_left = 0;
            self.refresh_countdown = 0;
        } else {
            self.ramp_left = ps;
            self.refreshes_left = steps;
            // The frame's refreshes start with it, so its ramp ends within it and each
            // interval between refreshes ends where the next refresh takes it up (a closing
            // constriction, interpolated step by step toward the next refresh, would otherwise
            // jump when a new frame re-aims the ramp in the middle of an interval).
            self.refresh_countdown = 0;
        }
    }

    /// The loss coefficients from their ramped openings.
    fn read_losses(&mut self) {
        let n = self.d.layout.oral;
        for (r, &o) in self.oral_r[..=n]
            .iter_mut()
            .zip(&self.oral_r_opening.cur[..=n])
        {
            *r = 1.0 / (o * o);
        }
        for (k, &o) in self.oral_k[..=n]
            .iter_mut()
            .zip(&self.oral_k_opening.cur[..=n])
        {
            *k = 1.0 / (o * o);
        }
    }

    fn snap_all(&mut self) {
        let n = self.d.layout.oral;
        self.oral_c.snap(n);
        self.oral_y.snap(n + 1);
        self.oral_r_opening.snap(n + 1);
        self.oral_k_opening.snap(n + 1);
        self.read_losses();
        self.lip_area.snap();
        self.port_area.snap();
        self.constriction_area.snap();
        self.f0.snap();
        self.lung.snap();
        self.abduction.snap();
        self.voicing.snap();
        self.oq.snap();
    }

    /// Steps the geometry ramps once and recomputes every geometry-dependent coefficient; runs
    /// the walls, the slow glottal dynamics and the noise-source amplitudes at this sub-rate.
    fn refresh(&mut self) {
        let n = self.d.layout.oral;
        self.constriction_entry = self.pending.constriction_entry;
        self.constriction_junction = self.pending.constriction_junction;
        self.frication_junction = self.pending.frication_junction;
        self.port_node = self.pending.port_node;
        self.port_weight = self.pending.port_weight;
        if self.refreshes_left > 0 {
            self.refreshes_left -= 1;
            if self.refreshes_left == 0 {
                self.oral_c.snap(n);
                self.oral_y.snap(n + 1);
                self.oral_r_opening.snap(n + 1);
                self.oral_k_opening.snap(n + 1);
                self.lip_area.snap();
                self.port_area.snap();
                self.constriction_area.snap();
            } else {
                self.oral_c.advance(n);
                self.oral_y.advance(n + 1);
                self.oral_r_opening.advance(n + 1);
                self.oral_k_opening.advance(n + 1);
                self.lip_area.advance();
                self.port_area.advance();
                self.constriction_area.advance();
            }
            self.read_losses();
        }
        let sc = self.d.sc;
        let o = ORAL_START;
        let dt = sc.dt_tube;
        {
            let c = &mut self.net.c[o..o + n];
            for (c, &cpl) in c.iter_mut().zip(&self.oral_c.cur[..n]) {
                *c = dt / cpl;
            }
        }
        {
            // The kinetic (Bernoulli) exit losses of the jets, after Maeda (1982): resistances
            // proportional to the DC flow, `R_j = K_j |U_dc|`, where `U_dc` solves the
            // low-frequency model of the tract, `P_lung = (K_g + ΣK_j) U_dc² + R U_dc` (the
            // glottis at its mean area in series with the exit losses `K_j` of the constrictions
            // and the viscous resistances). Steady flow then obeys Bernoulli (the drop is
            // `K_j U_dc²`), a closure stops it at once, and the resistances stay passive
            // whatever the flow does: a nasal path that carries part of the flow cannot turn
            // them into pumps.
            let k_tract: f32 = self.oral_k[1..=n].iter().sum();
            let r_tract: f32 = self.oral_r[1..=n].iter().sum();
            let flow = &self.d.flow;
            // Mean glottal area: the abduction plus the vibrating part averaged over a cycle
            // (the pulse averages to about half its open quotient).
            let a_mean = (self.abduction.cur + self.vibration_area * 0.5 * self.oq.cur)
                .max(crate::glottis::CLOSED_AREA_CM2);
            let k_glottis = flow.kinetic / (a_mean * a_mean);
            let r_total =
                flow.viscous / (a_mean * a_mean * a_mean) + r_tract + self.params.lung_resistance;
            let p = self.lung.cur.max(0.0);
            let kk = k_glottis + k_tract;
            let udc = if p <= 0.0 {
                0.0
            } else {
                2.0 * p / (r_total + libm::sqrtf(r_total * r_total + 4.0 * kk * p))
            };
            self.dc_flow = udc;
            // The flow source is the linear acoustics the frequency-domain reference assumes:
            // no flow-dependent losses in the tract.
            let udc = match self.params.source {
                SourceMode::Aerodynamic => udc,
                SourceMode::Flow => 0.0,
            };

            let total = &mut self.junction_r[o + 1..=o + n];
            let r = &self.oral_r[1..=n];
            let k = &self.oral_k[1..=n];
            for ((t, &r), &k) in total.iter_mut().zip(r).zip(k) {
                *t = r + k * udc;
            }
            let alpha = &mut self.net.alpha[o + 1..=o + n];
            let beta = &mut self.net.beta[o + 1..=o + n];
            let y = &self.oral_y.cur[1..=n];
            let total = &self.junction_r[o + 1..=o + n];
            for (((a, b), &y), &t) in alpha.iter_mut().zip(beta.iter_mut()).zip(y).zip(total) {
                let ydt = y * dt;
                let na = 1.0 / (sc.loss + t * ydt);
                *a = na;
                *b = ydt * na;
            }
            // The uniform viscous/thermal loss grows as sqrt(f) and vanishes for steady flow:
            // the DC flow is spared it (in shifted variables; see the tube's module doc).
            self.net.set_dc_flow(udc, &self.junction_r);

            // A closing constriction's coefficients go from these to the next refresh's step
            // by step, not at once: the flow through it, inertial until the last moment,
            // would otherwise stop within one internal step at the refresh that closes it,
            // and the radiated pressure (the flow's derivative) would click. Only while the
            // junction narrows (β falls), so the compliances held to the stability bound for
            // this refresh's β stay within it.
            self.closing_dalpha = 0.0;
            self.closing_dbeta = 0.0;
            let jc = self.constriction_junction;
            if self.refreshes_left > 0 && (1..=n).contains(&jc) {
                let next = |r: &Ramp<{ MAX_ORAL + 1 }>| r.cur[jc] + r.inc[jc];
                let (ro, ko) = (next(&self.oral_r_opening), next(&self.oral_k_opening));
                let (na, nb) = tube::junction_coefficients(
                    next(&self.oral_y).max(0.0),
                    1.0 / (ro * ro) + udc / (ko * ko),
                    &sc,
                );
                let j = o + jc;
                if nb < self.net.beta[j] {
                    self.closing_r = self.junction_r[j];
                    let per_step = 1.0 / (self.d.refresh_every * self.d.oversample) as f32;
                    self.closing_dalpha = (na - self.net.alpha[j]) * per_step;
                    self.closing_dbeta = (nb - self.net.beta[j]) * per_step;
                }
            }
        }
        self.glottis_adjoining = self.d.trachea_half_inertance + 1.0 / self.oral_y.cur[0];
        let lip = self.d.load.coefficients(self.lip_area.cur, sc.dt);
        self.lip_load = lip;
        self.lip_gain = 1.0 / (1.0 + self.net.beta[self.d.layout.lips()] * lip.r_eq);

        // The velopharyngeal port: a short tube of the coupling area.
        let ns = self.d.layout.nasal_start();
        let ap = self.port_area.cur;
        if ap <= CLOSED_AREA_CM2 {
            self.net.alpha[ns] = 0.0;
            self.net.beta[ns] = 0.0;
            self.net.u[ns] = 0.0;
            if self.nasal_awake {
                // Put the nasal branch to sleep once its sound has died away.
                let m = self.d.layout.nodes();
                let loudest = self.net.p[ns..m]
                    .iter()
                    .fold(0.0f32, |acc, &p| acc.max(p.abs()));
                if loudest < NASAL_SLEEP_DYN_CM2 {
                    self.net.p[ns..m].fill(0.0);
                    self.net.u[ns..=m].fill(0.0);
                    self.net.wall_w[ns..m].fill(0.0);
                    self.net.wall_s[ns..m].fill(0.0);
                    self.nostril_inertance_flow = 0.0;
                    self.nasal_awake = false;
                }
            }
        } else {
            self.nasal_awake = true;
            let l = self.d.rho * PORT_LENGTH_CM / ap + self.d.port_half_inertance;
            let r = self.d.mu8pi * PORT_LENGTH_CM / (ap * ap)
                + 0.5 * self.d.rho * self.net.u[ns].abs() / (ap * ap);
            // The port opens onto whatever oral section lies at the velum; where that section is
            // (nearly) closed its compliance is tiny, and the port may pass no more than the
            // node can hold within a step: `y Δt² / C ≤ 1` keeps the leapfrog stable there.
            let mut c_port_node = sc.dt_tube / self.net.c[o + self.port_node];
            if self.port_weight > 0.0 {
                c_port_node = c_port_node.min(sc.dt_tube / self.net.c[o + self.port_node + 1]);
            }
            let y = (1.0 / l).min(c_port_node / (sc.dt_tube * sc.dt_tube));
            self.net.set_junction(ns, y, r, &sc);
        }
        self.enforce_courant();
        self.active_nodes = if self.nasal_awake {
            tube::padded(self.d.layout.nodes())
        } else {
            tube::padded(self.d.layout.lips() + 1)
        };

        // The folds follow the mean pressure drop across them.
        let gp = &self.params.glottis;
        let drop = match self.params.source {
            SourceMode::Aerodynamic => self.net.pressure(o - 1) - self.net.pressure(o),
            SourceMode::Flow => self.lung.cur,
        };
        self.glottis.mean_drop_dyn_cm2 +=
            self.d.drop_smoothing * (drop - self.glottis.mean_drop_dyn_cm2);
        // The flow source's jet velocity follows the same smoothed pressure as the vibration.
        self.bernoulli_velocity = libm::sqrtf(
            2.0 * self.glottis.mean_drop_dyn_cm2.max(0.0) / (gp.kinetic_coefficient * self.d.rho),
        );
        let vibration = self.voicing.cur * vibration_factor(gp, self.glottis.mean_drop_dyn_cm2);
        self.vibration_area = vibration * gp.max_vibration_area_cm2;
        let oq = self.oq.cur;
        self.pulse = PulseShape::new(oq, gp.opening_fraction, gp.return_phase_s * self.f0.cur);

        // Turbulence source strengths from the current flows (none at an imposed flow: there is
        // no jet to speak of). No jet is faster than the lung pressure can drive.
        let jet_max = libm::sqrtf(2.0 * self.lung.cur.max(0.0) / self.d.rho);
        self.amp_aspiration = if self.flow_source.is_some() {
            0.0
        } else {
            source_amplitude(
                &gp.aspiration,
                self.net.flow(o),
                self.glottal_area,
                self.d.rho_over_c,
                self.d.nu,
                jet_max,
            )
        };
        let jc = o + self.constriction_junction;
        self.amp_frication = source_amplitude(
            &self.params.frication,
            self.net.flow(jc),
            self.constriction_area.cur,
            self.d.rho_over_c,
            self.d.nu,
            jet_max,
        );
    }

    /// Keeps every oral node within the leapfrog's stability bound, `c_k (β_k + β_{k+1}) ≤ 2`
    /// (Gershgorin on the update `P'' = −C⁻¹ B P`; the port and the glottis count where they
    /// attach). A shape within the Courant limit always meets it; an interpolated shape between
    /// two very different ones may not, for a few steps, and is then held to it by letting the
    /// node's compliance be at least what the bound needs.
    fn enforce_courant(&mut self) {
        let o = ORAL_START;
        let n = self.d.layout.oral;
        let ns = self.d.layout.nasal_start();
        let pn = o + self.port_node;
        let w = self.port_weight;
        let glottis = self.d.sc.dt_tube / self.glottis_adjoining;
        let port = self.net.beta[ns];
        let net = &mut self.net;
        // The nodes between the first one and the port's, and after the port's: a junction on
        // either side and nothing else (a loop without branches, which vectorises).
        hold_to_courant(&mut net.c[o + 1..pn.max(o + 1)], &net.beta[o + 1..]);
        hold_to_courant(&mut net.c[pn + 1..o + n], &net.beta[pn + 1..]);
        // The first node, whose upstream side is the glottis, and the port's node.
        let special = |net: &mut Network, k: usize| {
            let mut b = net.beta[k] + net.beta[k + 1];
            if k == o {
                b += glottis - net.beta[k];
            }
            if k == pn {
                b += port * (1.0 - w);
            }
            hold_node(&mut net.c[k], b);
        };
        special(net, o);
        if pn != o {
            special(net, pn);
        }
        // The port's share on the next node (a node of the range above, held once more).
        if w > 0.0 {
            hold_node(
                &mut net.c[pn + 1],
                net.beta[pn + 1] + net.beta[pn + 2] + port * w,
            );
        }
    }

    /// One internal step of the whole network. The network keeps its state in shifted
    /// variables (see the [`tube`] module doc): flows on the series path are `U − U_dc`, and
    /// the special junctions below convert.
    #[inline(always)]
    fn substep<const AVX2: bool>(&mut self) {
        let d = &self.d;
        let o = ORAL_START;
        let lips = d.layout.lips();
        let active = self.active_nodes;
        let udc = self.net.dc_flow;

        let ug_old = self.net.u[o] + udc;
        let un_old = self.net.u[d.layout.nodes()];
        // A closing constriction's coefficients move step by step; the shifted update is then
        // off by `U_dc (α loss + β R − 1)`, which is put back after the sweep.
        let mut closing = None;
        if self.closing_dbeta != 0.0 {
            let j = o + self.constriction_junction;
            let (a, b) = (&mut self.net.alpha[j], &mut self.net.beta[j]);
            *a += self.closing_dalpha;
            *b = (*b + self.closing_dbeta).max(0.0);
            closing = Some((j, udc * (*a * d.sc.loss + *b * self.closing_r - 1.0)));
        }
        #[allow(unsafe_code)]
        // SAFETY: the AVX2 instantiation runs only where the CPU has AVX2 (`Voice::tick`).
        unsafe {
            self.net.step_flows_in::<AVX2>(active)
        };
        let net = &mut self.net;
        if let Some((j, error)) = closing {
            net.u[j] += error;
        }
        // Glottis (or an imposed flow); the drop is the same in the shifted pressures.
        let ug = match (self.flow_source, self.params.source) {
            (Some(flow), _) => flow,
            (None, SourceMode::Aerodynamic) => self
                .glottal_flow
                .step(ug_old, net.p[o - 1] - net.p[o] + self.p_aspiration),
            (None, SourceMode::Flow) => self.glottal_area * self.bernoulli_velocity,
        };
        net.u[o] = ug - udc;
        // Frication source downstream of the narrowest constriction.
        if self.p_frication != 0.0 {
            let jf = o + self.frication_junction;
            net.u[jf] += net.beta[jf] * self.p_frication;
        }
        // Lips into the radiation load (the pad node beyond has zero pressure).
        let hist = self.lip_load.history(self.lip_inertance_flow) + self.dither;
        let ul = (net.u[lips] + udc + net.beta[lips] * hist) * self.lip_gain;
        net.u[lips] = ul - udc;
        self.lip_inertance_flow = self.lip_load.update(self.lip_inertance_flow, ul);
        self.lip_flow_sum += ul;
        if self.nasal_awake {
            let ns = d.layout.nasal_start();
            let m = d.layout.nodes();
            // The port draws on the oral node at the velum (the sweep used the pad's shifted
            // pressure, which is its offset: the physical one is zero).
            let (pn, w) = (o + self.port_node, self.port_weight);
            let at_port =
                (1.0 - w) * (net.p[pn] - net.offset[pn]) + w * (net.p[pn + 1] - net.offset[pn + 1]);
            net.u[ns] += net.beta[ns] * (at_port - net.offset[lips]);
            // Nostrils into their radiation load.
            let v = net.alpha[m] * un_old + net.beta[m] * net.p[m - 1];
            let un =
                (v + net.beta[m] * d.nostril.history(self.nostril_inertance_flow)) * d.nostril_gain;
            net.u[m] = un;
            self.nostril_inertance_flow = d.nostril.update(self.nostril_inertance_flow, un);
            self.nostril_flow_sum += un;
            #[allow(unsafe_code)]
            // SAFETY: as for the flows.
            unsafe {
                net.step_pressures_in::<AVX2>(active)
            };
            net.p[pn] -= net.c[pn] * (1.0 - w) * net.u[ns];
            if w > 0.0 {
                net.p[pn + 1] -= net.c[pn + 1] * w * net.u[ns];
            }
        } else {
            #[allow(unsafe_code)]
            // SAFETY: as for the flows.
            unsafe {
                net.step_pressures_in::<AVX2>(active)
            };
        }
    }

    /// Renders one sample of radiated pressure, Pa.
    #[inline]
    pub fn tick(&mut self) -> f32 {
        #[cfg(all(feature = "std", target_arch = "x86_64"))]
        if self.avx2 {
            #[allow(unsafe_code)]
            // SAFETY: `avx2` is set only where `avx2_detected` found the CPU to have AVX2.
            return unsafe { self.tick_avx2() };
        }
        self.sample::<false>()
    }

    /// Renders `out.len()` samples of radiated pressure, Pa; the same as calling
    /// [`Voice::tick`] for each.
    pub fn process(&mut self, out: &mut [f32]) {
        #[cfg(all(feature = "std", target_arch = "x86_64"))]
        if self.avx2 {
            #[allow(unsafe_code)]
            // SAFETY: as in `tick`.
            unsafe {
                self.process_avx2(out)
            };
            return;
        }
        for y in out.iter_mut() {
            *y = self.sample::<false>();
        }
    }

    /// Whether the sample loop runs compiled for AVX2 (eight lanes to SSE2's four in the
    /// leapfrog sweeps; x86-64 only, detected at run time with the `std` feature, on by default
    /// where the CPU has it). The two are the same arithmetic in the same order, so they give
    /// the same samples to the bit; [`Voice::set_avx2`] chooses.
    pub fn avx2(&self) -> bool {
        self.avx2
    }

    /// Runs the sample loop compiled for AVX2 if `enable` and the CPU has it, and the portable
    /// build otherwise; returns what is now in use.
    pub fn set_avx2(&mut self, enable: bool) -> bool {
        self.avx2 = enable && avx2_detected();
        self.avx2
    }

    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    #[target_feature(enable = "avx2")]
    fn tick_avx2(&mut self) -> f32 {
        self.sample::<true>()
    }

    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    #[target_feature(enable = "avx2")]
    fn process_avx2(&mut self, out: &mut [f32]) {
        for y in out.iter_mut() {
            *y = self.sample::<true>();
        }
    }

    /// One sample of radiated pressure, Pa: the body of [`Voice::tick`], inlined into each
    /// instantiation of the sample loop.
    #[inline(always)]
    fn sample<const AVX2: bool>(&mut self) -> f32 {
        if self.ramp_left > 0 {
            self.ramp_left -= 1;
            if self.ramp_left == 0 {
                self.f0.snap();
                self.lung.snap();
                self.abduction.snap();
                self.voicing.snap();
                self.oq.snap();
            } else {
                self.f0.advance();
                self.lung.advance();
                self.abduction.advance();
                self.voicing.advance();
                self.oq.advance();
            }
        }
        if self.refresh_countdown == 0 {
            self.refresh();
            self.refresh_countdown = self.d.refresh_every;
        }
        self.refresh_countdown -= 1;

        // Glottal area at this instant: the pulse of the module doc.
        let mut phase = self.glottis.phase + self.f0.cur * self.d.inv_fs;
        if phase >= 1.0 {
            phase -= 1.0;
        }
        self.glottis.phase = phase;
        let shape = self.pulse.at(phase);
        let a_g = self.abduction.cur + self.vibration_area * shape;
        self.glottal_area = a_g;
        self.glottal_flow = self
            .d
            .flow
            .at_area(a_g, self.glottis_adjoining, self.d.sc.dt);

        // The lungs, a pressure source (with a tiny dither against subnormal numbers).
        self.dither = -self.dither;
        self.net.p[0] = self.lung.cur + self.dither;

        // Turbulence noise, held over the internal steps of this sample.
        // (Generated only while a source is on; the generators then resume where they were.)
        self.p_aspiration = if self.amp_aspiration > 0.0 {
            self.amp_aspiration
                * self
                    .shape_aspiration
                    .process(self.noise_aspiration.uniform() * SQRT_3)
        } else {
            0.0
        };
        self.p_frication = if self.amp_frication > 0.0 {
            self.amp_frication
                * self
                    .shape_frication
                    .process(self.noise_frication.uniform() * SQRT_3)
        } else {
            0.0
        };

        for _ in 0..self.d.oversample {
            self.substep::<AVX2>();
        }
        if self.wall_countdown == 0 {
            #[allow(unsafe_code)]
            // SAFETY: the AVX2 instantiation runs only where the CPU has AVX2 (`Voice::tick`).
            unsafe {
                self.net
                    .step_walls_in::<AVX2>(&self.d.sc, self.active_nodes)
            };
            self.wall_countdown = self.d.wall_every;
        }
        self.wall_countdown -= 1;

        // The flows averaged over the internal steps of this sample (a boxcar, which keeps the
        // tube's content near multiples of the audio rate from aliasing into the output).
        let inv_k = self.d.inv_oversample;
        self.lip_flow = self.lip_flow_sum * inv_k;
        self.nostril_flow = self.nostril_flow_sum * inv_k;
        self.lip_flow_sum = 0.0;
        self.nostril_flow_sum = 0.0;
        let flow = self.lip_flow + self.nostril_flow;
        let out = self.d.far_field * (flow - self.prev_out_flow) * self.d.fs;
        self.prev_out_flow = flow;
        if !(out.is_finite() && out.abs() < RUNAWAY_PA) {
            // Silence and a flag; the shape and phonation targets are kept, so the voice
            // resumes from rest at the next sample.
            self.reset_dynamics();
            self.fault = Some(Fault::NonFinite);
            return 0.0;
        }
        out
    }
}
