//! Tongue muscles as macro-fibres, and Feldman's λ model of their force.
//!
//! The seven muscles of the Payan & Perrier (1997) midsagittal tongue model (Speech Communication
//! 22:185–205; used for the velar loops of Perrier, Payan, Zandipour & Perkell 2003, JASA
//! 114:1582–1599): posterior and anterior genioglossus, hyoglossus, styloglossus, verticalis,
//! superior and inferior longitudinalis. Each is a set of fibres; a fibre is a chain of mesh nodes,
//! possibly starting at an external insertion (hyoid, styloid process). Its length `l` (mm) is the
//! length of that polyline, its rate `l̇` (mm/s) the rate of change.
//!
//! Force of one fibre, after Feldman's equilibrium-point (λ) model (Feldman 1986, J. Motor
//! Behavior 18:17–54) as implemented by Payan & Perrier:
//!
//! ```text
//! A = c (l − λ + μ l̇)
//! M = ρ (exp(A) − 1)        for A > 0, else 0
//! M ← M · (f1 + f2 atan(f3 + f4 l̇/l_rest) + f5 l̇/l_rest)     (force–velocity factor, ≥ 0)
//! M ← min(M, saturation)
//! ```
//!
//! with c = 0.112 /mm, μ = 0.01 s, f1..f5 = 0.80, 0.5, 0.43, 0.8/1.5, 0.023/0.7 and a saturation
//! of 20 N per fibre. ρ (N) is the fibre cross-section times 0.22 N/mm² (van Lunteren et al.
//! 1990). The force is a tension: it pulls the fibre's nodes toward each other along the chain.
//!
//! Commands are λ shifts from rest, in mm, within ±20 (VER ±10), the λ range Payan & Perrier
//! expect: a negative shift is activation (the fibre pulls until it is about λ long). As in
//! their model, the commanded shift applies to the muscle's longest fibre and each other fibre
//! gets the shift scaled by its rest length over the longest; the reference's rest λ is the
//! fibre's rest length, so that full activation (−20) sets the longest fibre's λ 20 mm below its
//! rest length. The plant keeps that range but puts the rest command a small margin above the
//! rest length (`PlantParams::rest_lambda_margin_mm`), fading to nothing at either end of the
//! range, so that the rest posture, sagging a little under gravity, stays silent.

use core::fmt;

use crate::approx;
use crate::articulators::Articulators;
use crate::speaker::{Anchor, MAX_CHAIN, MAX_FIBRES, NODES, Speaker, SpeakerError};
use crate::tongue::{ImplicitStep, is_held};

/// Number of muscles.
pub const MUSCLES: usize = 7;

/// A tongue muscle of the Payan & Perrier model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Muscle {
    /// Genioglossus posterior: from the genial tubercle fanning to the tongue root and dorsum;
    /// pulls the root forward, bunching the dorsum up and forward (toward /i/).
    Ggp,
    /// Genioglossus anterior: from the genial tubercle to the front-middle of the dorsum; pulls
    /// it down toward the mandible.
    Gga,
    /// Hyoglossus: from the hyoid up into the back of the tongue; pulls it down and back (/a/).
    Hyo,
    /// Styloglossus: from the styloid process into the side of the tongue; pulls it up and back
    /// (/u/).
    Sty,
    /// Verticalis: vertical fibres in the blade; flattens it.
    Ver,
    /// Superior longitudinalis: along the upper surface to the tip; raises and retracts the tip.
    Sl,
    /// Inferior longitudinalis: from the hyoid along the underside to the tip; lowers the tip.
    Il,
}

impl Muscle {
    /// All muscles, in command order.
    pub const ALL: [Muscle; MUSCLES] = [
        Muscle::Ggp,
        Muscle::Gga,
        Muscle::Hyo,
        Muscle::Sty,
        Muscle::Ver,
        Muscle::Sl,
        Muscle::Il,
    ];

    /// Index in [`Muscle::ALL`] and in every per-muscle array.
    #[inline]
    pub fn index(self) -> usize {
        self as usize
    }

    /// Short name used on the command line: `GGP GGA HYO STY VER SL IL`.
    pub fn name(self) -> &'static str {
        match self {
            Muscle::Ggp => "GGP",
            Muscle::Gga => "GGA",
            Muscle::Hyo => "HYO",
            Muscle::Sty => "STY",
            Muscle::Ver => "VER",
            Muscle::Sl => "SL",
            Muscle::Il => "IL",
        }
    }

    /// Anatomical name.
    pub fn long_name(self) -> &'static str {
        match self {
            Muscle::Ggp => "genioglossus posterior",
            Muscle::Gga => "genioglossus anterior",
            Muscle::Hyo => "hyoglossus",
            Muscle::Sty => "styloglossus",
            Muscle::Ver => "verticalis",
            Muscle::Sl => "superior longitudinalis",
            Muscle::Il => "inferior longitudinalis",
        }
    }

    /// The muscle with this short name (case-insensitive), if any.
    pub fn from_name(name: &str) -> Option<Muscle> {
        Muscle::ALL
            .into_iter()
            .find(|m| m.name().eq_ignore_ascii_case(name))
    }

    /// Largest accepted |λ shift| from rest, mm: 20 (VER 10), half the λ variation the
    /// Payan & Perrier model expects for each muscle.
    pub fn lambda_range_mm(self) -> f32 {
        match self {
            Muscle::Ver => 10.0,
            _ => 20.0,
        }
    }

    /// Payan & Perrier's activation stiffening of the elements of a muscle's region:
    /// `(k_n, gain)`: the Lamé coefficients grow by `gain · min(mean fibre force / k_n, 1)`.
    /// The reference code grows them by `gain · F̄ / k_n` with its bound at 16 times the rest
    /// values commented out, while its documentation states that stiffness rises from 15 kPa
    /// at rest to 250 kPa at maximal contraction, "up to 16 times": the hyoglossus's pair
    /// (7 N, 15) reaches exactly that factor at F̄ = k_n, so k_n is read as the force at which
    /// each muscle's stiffening is complete. Unbounded, the weak verticalis (k_n = 0.25 N)
    /// would stiffen its region eighty-fold at saturation. IL has none in the reference model.
    pub fn stiffening(self) -> (f32, f32) {
        match self {
            Muscle::Gga => (2.5, 4.0),
            Muscle::Ggp => (3.0, 4.0),
            Muscle::Hyo => (7.0, 15.0),
            Muscle::Sty => (8.0, 4.0),
            Muscle::Sl => (1.5, 4.0),
            Muscle::Ver => (0.25, 1.0),
            Muscle::Il => (1.0, 0.0),
        }
    }
}

impl fmt::Display for Muscle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Constants of the λ model shared by all fibres (Payan & Perrier's values are the defaults).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LambdaModel {
    /// Exponential gain c, 1/mm. Default 0.112.
    pub c_per_mm: f32,
    /// Velocity gain μ, s. Default 0.01.
    pub mu_s: f32,
    /// Force–velocity factor f1..f5 (f4, f5 multiply l̇/l_rest in 1/s). Defaults 0.80, 0.5,
    /// 0.43, 0.8/1.5, 0.023/0.7.
    pub f: [f32; 5],
    /// Force saturation per fibre, N. Default 20.
    pub saturation_n: f32,
}

impl Default for LambdaModel {
    fn default() -> Self {
        LambdaModel {
            c_per_mm: 0.112,
            mu_s: 0.01,
            f: [0.80, 0.5, 0.43, 0.8 / 1.5, 0.023 / 0.7],
            saturation_n: 20.0,
        }
    }
}

/// Force of one fibre and its derivatives, for the semi-implicit integrator.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FibreForce {
    /// Tension, N (≥ 0).
    pub force_n: f32,
    /// ∂force/∂l, N/mm (≥ 0).
    pub stiffness_n_per_mm: f32,
    /// ∂force/∂l̇, N·s/mm (≥ 0).
    pub damping_n_s_per_mm: f32,
}

impl LambdaModel {
    /// Tension of a fibre of strength `rho_n` (N), length `l_mm`, rate `ldot_mm_s`, rest length
    /// `l_rest_mm`, under threshold `lambda_mm`.
    pub fn force(
        &self,
        rho_n: f32,
        l_mm: f32,
        ldot_mm_s: f32,
        l_rest_mm: f32,
        lambda_mm: f32,
    ) -> FibreForce {
        let arg = self.c_per_mm * (l_mm - lambda_mm + self.mu_s * ldot_mm_s);
        if arg <= 0.0 || rho_n <= 0.0 {
            return FibreForce::default();
        }
        // exp(8) already gives thousands of N before saturation: bound the argument so that no
        // state, however wild, overflows.
        let e = approx::exp(arg.min(8.0));
        let m = rho_n * (e - 1.0);
        let [f1, f2, f3, f4, f5] = self.f;
        let rate = ldot_mm_s / l_rest_mm;
        let z = f3 + f4 * rate;
        let fv_raw = f1 + f2 * approx::atan(z) + f5 * rate;
        let (fv, dfv) = if fv_raw > 0.0 {
            (fv_raw, (f2 * f4 / (1.0 + z * z) + f5) / l_rest_mm)
        } else {
            (0.0, 0.0)
        };
        let force = m * fv;
        if force >= self.saturation_n {
            return FibreForce {
                force_n: self.saturation_n,
                stiffness_n_per_mm: 0.0,
                damping_n_s_per_mm: 0.0,
            };
        }
        let dm = rho_n * e * self.c_per_mm;
        FibreForce {
            force_n: force,
            stiffness_n_per_mm: dm * fv,
            damping_n_s_per_mm: (dm * self.mu_s * fv + m * dfv).max(0.0),
        }
    }
}

impl LambdaModel {
    /// Rate of length over rest length (1/s, negative) at which the force–velocity factor
    /// reaches zero: the fastest the fibre can shorten under any activation.
    pub fn max_shortening_rate(&self) -> f32 {
        let [f1, f2, f3, f4, f5] = self.f;
        let fv = |r: f32| f1 + f2 * libm::atanf(f3 + f4 * r) + f5 * r;
        let (mut lo, mut hi) = (-1000.0f32, 0.0f32);
        if fv(hi) <= 0.0 {
            return 0.0;
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if fv(mid) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        hi
    }

    /// Backward-Euler tension of a fibre pulling on free nodes.
    ///
    /// The fibre has length `l_mm` now; with every other force applied its rate over the step
    /// would be `s0_mm_s`; its own tension `F` changes that rate by `−compliance · F`
    /// (`compliance` = dt Σ |∂l/∂x_i|² / m_i, mm/s per N). The tension at the end of the step
    /// solves
    ///
    /// ```text
    /// h(s) = s − s0 + compliance · force(l + dt s, s) = 0,      F = (s0 − s) / compliance
    /// ```
    ///
    /// `h` is continuous and increasing (the force never decreases with length or rate), so it
    /// has one root, between the rate where the force vanishes (threshold, or the force–velocity
    /// limit `min_rate` = [`LambdaModel::max_shortening_rate`] × `l_rest`) and `s0`. Newton's
    /// method from `guess` (last step's rate), kept inside that bracket by bisection, finds it:
    /// `steps` force evaluations bound the work. Returns `(F, s)`.
    #[allow(clippy::too_many_arguments)]
    pub fn implicit_force(
        &self,
        rho_n: f32,
        l_mm: f32,
        s0_mm_s: f32,
        l_rest_mm: f32,
        lambda_mm: f32,
        dt_s: f32,
        compliance: f32,
        min_rate: f32,
        guess: f32,
        steps: usize,
    ) -> (f32, f32) {
        let c = self.c_per_mm;
        let beta = c * (dt_s + self.mu_s);
        let a0 = c * (l_mm - lambda_mm);
        // Below this rate the fibre is silent: its threshold, or its force–velocity limit.
        let s_silent = (-a0 / beta).max(min_rate);
        if s0_mm_s <= s_silent || rho_n <= 0.0 || compliance <= 0.0 {
            return (0.0, s0_mm_s);
        }
        let sat = self.saturation_n;
        // Bracket: h(lo) ≤ 0 ≤ h(hi).
        let mut lo = s_silent.max(s0_mm_s - compliance * sat);
        let mut hi = s0_mm_s;
        // max/min rather than clamp: a non-finite state must not panic (the guard catches it).
        let mut s = guess.max(lo).min(hi);
        for _ in 0..steps {
            let f = self.force(rho_n, l_mm + dt_s * s, s, l_rest_mm, lambda_mm);
            let h = s - s0_mm_s + compliance * f.force_n;
            if h > 0.0 {
                hi = s;
            } else {
                lo = s;
            }
            let dh = 1.0 + compliance * (dt_s * f.stiffness_n_per_mm + f.damping_n_s_per_mm);
            let next = s - h / dh;
            s = if next >= lo && next <= hi {
                next
            } else {
                0.5 * (lo + hi)
            };
        }
        (((s0_mm_s - s) / compliance).clamp(0.0, sat), s)
    }
}

/// Newton steps of [`LambdaModel::implicit_force`] per fibre and sub-step in the plant.
pub const FIBRE_SOLVER_STEPS: usize = 3;

/// Muscle commands and states, one entry per muscle in [`Muscle::ALL`] order.
pub type PerMuscle<T> = [T; MUSCLES];

/// Most mesh nodes one fibre acts on (its points' nodes, each counted once).
const MAX_FIBRE_NODES: usize = 2 * MAX_CHAIN;

/// Capacity of the pool of fibre nodes, all fibres together.
const FIBRE_NODE_POOL: usize = 128;

/// Capacity of the pool of fibre points, all fibres together.
const FIBRE_POINT_POOL: usize = 128;

/// One fibre point as the plant walks it: its two mesh nodes, their slots among its fibre's
/// nodes, and the second node's weight.
#[derive(Clone, Copy, Debug)]
struct PointSlots {
    a: u8,
    b: u8,
    slot: [u8; 2],
    w: f32,
}

impl PointSlots {
    const EMPTY: PointSlots = PointSlots {
        a: 0,
        b: 0,
        slot: [0, 0],
        w: 0.0,
    };
}

/// Geometry of one fibre during a mechanics step.
#[derive(Clone, Copy, Debug)]
struct FibreGeom {
    /// Length, mm.
    len: f32,
    /// Rate of length from held nodes and anchors, mm/s.
    kin: f32,
    /// λ under the current command, mm.
    lambda: f32,
}

impl FibreGeom {
    const EMPTY: FibreGeom = FibreGeom {
        len: 0.0,
        kin: 0.0,
        lambda: 0.0,
    };
}

/// The tension of every fibre: the state the fibre stages carry from step to step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FibreState {
    /// Tension of each fibre, N.
    pub force_n: [f32; MAX_FIBRES],
    /// Rate of length of each fibre at the end of the last mechanics step, mm/s (the warm
    /// start of its implicit tension).
    pub rate_mm_s: [f32; MAX_FIBRES],
}

impl FibreState {
    /// Every fibre slack and still.
    pub const REST: FibreState = FibreState {
        force_n: [0.0; MAX_FIBRES],
        rate_mm_s: [0.0; MAX_FIBRES],
    };
}

/// What [`Fibres::measure`] finds for [`Fibres::tension`] within one mechanics step: each
/// fibre's length, kinematic rate and λ, and its gradient `∂l/∂x` at its nodes. Rewritten every
/// step.
#[derive(Clone, Copy, Debug)]
pub struct FibreScratch {
    geom: [FibreGeom; MAX_FIBRES],
    /// ∂l/∂x of each fibre at each of its nodes, laid out as [`Fibres`]' node pool.
    grad: [[f32; 2]; FIBRE_NODE_POOL],
}

impl FibreScratch {
    /// Empty scratch.
    pub const EMPTY: FibreScratch = FibreScratch {
        geom: [FibreGeom::EMPTY; MAX_FIBRES],
        grad: [[0.0; 2]; FIBRE_NODE_POOL],
    };
}

/// The fibres of a speaker's muscles as the plant walks them, fixed at construction: each
/// fibre's points and the mesh nodes they lie between (in shared pools rather than in
/// per-fibre arrays of the longest chain's size), rest length, λ scaling, strength and
/// insertion.
#[derive(Clone, Debug)]
pub struct Fibres {
    /// Number of fibres, at most [`MAX_FIBRES`]; the loops over them run to
    /// `count.min(MAX_FIBRES)`, which tells the compiler so and drops the index checks.
    count: usize,
    muscle: [Muscle; MAX_FIBRES],
    anchor: [Anchor; MAX_FIBRES],
    /// Each fibre's insertion at rest, mm (where it has one).
    anchor_mm: [[f32; 2]; MAX_FIBRES],
    /// Rest length of each fibre, mm.
    rest_mm: [f32; MAX_FIBRES],
    /// Fibre rest length over its muscle's longest fibre.
    ratio: [f32; MAX_FIBRES],
    /// The mesh nodes the fibres act on, fibre after fibre, each fibre's own once.
    nodes: [u8; FIBRE_NODE_POOL],
    /// Each fibre's nodes in `nodes`: `[first, count]`.
    node_span: [[u8; 2]; MAX_FIBRES],
    /// The fibres' points, fibre after fibre in chain order.
    points: [PointSlots; FIBRE_POINT_POOL],
    /// Each fibre's points in `points`: `[first, count]`.
    point_span: [[u8; 2]; MAX_FIBRES],
    /// ρ of each fibre (muscle ρ × fibre strength), N.
    rho_n: [f32; MAX_FIBRES],
    /// Number of fibres per muscle.
    per_muscle: PerMuscle<f32>,
    /// [`LambdaModel::max_shortening_rate`], 1/s.
    shortening_limit: f32,
    /// The rest λ margin above each fibre's rest length, mm (`PlantParams::rest_lambda_margin_mm`).
    margin_mm: f32,
    model: LambdaModel,
}

#[inline]
fn sub(a: [f32; 2], b: [f32; 2]) -> [f32; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

#[inline]
fn norm(a: [f32; 2]) -> f32 {
    libm::sqrtf(a[0] * a[0] + a[1] * a[1])
}

impl Fibres {
    /// The fibres of `speaker` (valid), whose rest λ lies `margin_mm` above the rest length,
    /// with force law `model`. Fails if the fibres overflow the pools or one is shorter than
    /// 1 mm.
    pub fn new(
        speaker: &Speaker,
        margin_mm: f32,
        model: &LambdaModel,
    ) -> Result<Fibres, SpeakerError> {
        let x0 = speaker.rest_nodes_mm;
        let mut f = Fibres {
            count: speaker.fibres().len(),
            muscle: [Muscle::Ggp; MAX_FIBRES],
            anchor: [Anchor::None; MAX_FIBRES],
            anchor_mm: [[0.0; 2]; MAX_FIBRES],
            rest_mm: [0.0; MAX_FIBRES],
            ratio: [0.0; MAX_FIBRES],
            nodes: [0u8; FIBRE_NODE_POOL],
            node_span: [[0u8; 2]; MAX_FIBRES],
            points: [PointSlots::EMPTY; FIBRE_POINT_POOL],
            point_span: [[0u8; 2]; MAX_FIBRES],
            rho_n: [0.0; MAX_FIBRES],
            per_muscle: [0.0; MUSCLES],
            shortening_limit: model.max_shortening_rate(),
            margin_mm,
            model: *model,
        };
        let mut longest = [0.0f32; MUSCLES];
        let (mut node_end, mut point_end) = (0usize, 0usize);
        for (k, fb) in speaker.fibres().iter().enumerate() {
            let pts = fb.points();
            let mut len = 0.0;
            if let Some(p) = speaker.anchor_mm(fb.anchor) {
                len += norm(sub(pts[0].at(&x0), p));
            }
            for w in pts.windows(2) {
                len += norm(sub(w[1].at(&x0), w[0].at(&x0)));
            }
            // The nodes the fibre acts on, each once, and its points' slots among them.
            if point_end + pts.len() > FIBRE_POINT_POOL {
                return Err(SpeakerError::TooManyFibres);
            }
            let first = node_end;
            for (i, p) in pts.iter().enumerate() {
                let mut slot = [0u8; 2];
                for (j, n) in [p.a, p.b].into_iter().enumerate() {
                    let s = match f.nodes[first..node_end].iter().position(|&q| q == n) {
                        Some(s) => s,
                        None if node_end < FIBRE_NODE_POOL => {
                            f.nodes[node_end] = n;
                            node_end += 1;
                            node_end - 1 - first
                        }
                        None => return Err(SpeakerError::TooManyFibres),
                    };
                    slot[j] = s as u8;
                }
                f.points[point_end + i] = PointSlots {
                    a: p.a,
                    b: p.b,
                    slot,
                    w: p.w(),
                };
            }
            f.node_span[k] = [first as u8, (node_end - first) as u8];
            f.point_span[k] = [point_end as u8, pts.len() as u8];
            point_end += pts.len();
            if len.is_nan() || len <= 1.0 {
                return Err(SpeakerError::BadFibre { fibre: k });
            }
            f.rest_mm[k] = len;
            let m = fb.muscle.index();
            longest[m] = longest[m].max(len);
            f.per_muscle[m] += 1.0;
            f.rho_n[k] = speaker.fibre_rho_n[m] * fb.strength;
            f.muscle[k] = fb.muscle;
            f.anchor[k] = fb.anchor;
            f.anchor_mm[k] = match fb.anchor {
                Anchor::Styloid => speaker.styloid_mm,
                a => speaker.anchor_mm(a).unwrap_or(speaker.styloid_mm),
            };
        }
        for k in 0..f.count {
            f.ratio[k] = f.rest_mm[k] / longest[f.muscle[k].index()];
        }
        Ok(f)
    }

    /// λ of fibre `k` under its muscle's shift `delta_mm` (see [`fibre_lambda`]).
    #[inline]
    fn lambda_mm(&self, k: usize, delta_mm: f32) -> f32 {
        fibre_lambda(
            self.rest_mm[k],
            self.ratio[k],
            self.margin_mm,
            delta_mm,
            self.muscle[k].lambda_range_mm(),
        )
    }

    /// λ of each muscle's longest fibre under the shifts `delta_mm`, mm.
    pub fn longest_lambda_mm(&self, delta_mm: &PerMuscle<f32>) -> PerMuscle<f32> {
        let mut out = [0.0; MUSCLES];
        for k in 0..self.count.min(MAX_FIBRES) {
            let m = self.muscle[k].index();
            if self.ratio[k] >= 1.0 - 1e-6 {
                out[m] = self.lambda_mm(k, delta_mm[m]);
            }
        }
        out
    }

    /// Total tension of each muscle (sum over its fibres), N.
    #[inline]
    pub fn muscle_force_n(&self, st: &FibreState) -> PerMuscle<f32> {
        let mut out = [0.0; MUSCLES];
        for (m, f) in self.muscle[..self.count].iter().zip(&st.force_n) {
            out[m.index()] += f;
        }
        out
    }

    /// Mean tension of each muscle's fibres, N (what stiffens its region of the tongue).
    #[inline]
    pub fn mean_force_n(&self, st: &FibreState) -> PerMuscle<f32> {
        let mut mean = self.muscle_force_n(st);
        for m in 0..MUSCLES {
            mean[m] /= self.per_muscle[m].max(1.0);
        }
        mean
    }

    /// Stage 2 of the plant's step, the fibres' part: each fibre's length, the kinematic part
    /// of its rate (from the held nodes `x`, `v` and the hyoid's motion in `art`), its λ under
    /// `delta_lambda_mm` and its gradient `∂l/∂x`, into `scratch`; and the transverse
    /// (geometric) stiffness of each tensed fibre, T/l per adjacent segment with the tension
    /// bound by last step's (or the saturation beyond threshold), added to the free nodes'
    /// diagonal stiffness `kd` (N/mm). The tension itself is found by [`Fibres::tension`].
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn measure(
        &self,
        x: &[[f32; 2]; NODES],
        v: &[[f32; 2]; NODES],
        art: &Articulators,
        delta_lambda_mm: &PerMuscle<f32>,
        st: &FibreState,
        scratch: &mut FibreScratch,
        kd: &mut [f32; NODES],
    ) {
        let lar = art.larynx_motion();
        for k in 0..self.count.min(MAX_FIBRES) {
            let [p0, np] = self.point_span[k].map(usize::from);
            let pts = &self.points[p0..p0 + np];
            let [n0, nn] = self.node_span[k].map(usize::from);
            let fg = &mut scratch.geom[k];
            fg.len = 0.0;
            fg.kin = 0.0;
            // Walk the chain once: each point's ∂l/∂p is the unit vector of the segment before
            // it (from the insertion, if any) less that of the segment after it; it passes to
            // the point's two nodes by their weights, with the Σ 1/l of its two segments (the
            // transverse stiffness per unit tension).
            let g = &mut scratch.grad[n0..n0 + nn];
            for gi in g.iter_mut() {
                *gi = [0.0, 0.0];
            }
            let mut il = [0.0f32; MAX_FIBRE_NODES];
            let at = |pt: &PointSlots| {
                let xa = x[pt.a as usize];
                if pt.w == 0.0 {
                    xa
                } else {
                    let xb = x[pt.b as usize];
                    [
                        xa[0] + pt.w * (xb[0] - xa[0]),
                        xa[1] + pt.w * (xb[1] - xa[1]),
                    ]
                }
            };
            let mut here = at(&pts[0]);
            let (mut u_prev, mut il_prev) = ([0.0f32; 2], 0.0f32);
            let anchor = self.anchor[k];
            if anchor != Anchor::None {
                // The styloid is fixed to the skull; the hyoid insertions move with the larynx.
                let a = if anchor == Anchor::Styloid {
                    self.anchor_mm[k]
                } else {
                    lar.apply(self.anchor_mm[k])
                };
                let d = sub(here, a);
                let l = norm(d).max(1e-6);
                fg.len += l;
                u_prev = [d[0] / l, d[1] / l];
                il_prev = 1.0 / l;
                // The hyoid's own motion lengthens or shortens the fibre too.
                let va = if anchor == Anchor::Styloid {
                    0.0
                } else {
                    art.larynx.qdot
                };
                fg.kin -= u_prev[1] * va;
            }
            for (i, pt) in pts.iter().enumerate() {
                let (mut u, mut il_next) = ([0.0f32; 2], 0.0f32);
                let mut next = here;
                if i + 1 < np {
                    next = at(&pts[i + 1]);
                    let d = sub(next, here);
                    let l = norm(d).max(1e-6);
                    fg.len += l;
                    u = [d[0] / l, d[1] / l];
                    il_next = 1.0 / l;
                }
                let gp = [u_prev[0] - u[0], u_prev[1] - u[1]];
                let ilp = il_prev + il_next;
                let [sa, sb] = pt.slot.map(usize::from);
                let wa = 1.0 - pt.w;
                g[sa][0] += wa * gp[0];
                g[sa][1] += wa * gp[1];
                il[sa] += wa * ilp;
                if pt.w > 0.0 {
                    g[sb][0] += pt.w * gp[0];
                    g[sb][1] += pt.w * gp[1];
                    il[sb] += pt.w * ilp;
                }
                here = next;
                u_prev = u;
                il_prev = il_next;
            }
            // The tension after this step is not known yet: bound it by the saturation when
            // the fibre is beyond its threshold, by last step's tension otherwise.
            let lambda = self.lambda_mm(k, delta_lambda_mm[self.muscle[k].index()]);
            fg.lambda = lambda;
            let t = if fg.len > lambda {
                self.model.saturation_n
            } else {
                st.force_n[k]
            };
            for (i, &n) in self.nodes[n0..n0 + nn].iter().enumerate() {
                let n = n as usize;
                if is_held(n) {
                    let v = v[n];
                    fg.kin += g[i][0] * v[0] + g[i][1] * v[1];
                } else {
                    kd[n] += t * il[i];
                }
            }
        }
    }

    /// Stage 4 of the plant's step: each fibre's tension by backward Euler along its own
    /// length, fibre after fibre, applied to the free nodes' velocities `v` (mm/s). With the
    /// other forces applied (`v` after the velocity update of `step`), the fibre's rate would
    /// be s₀; its tension F acts through g = ∂l/∂x on the free nodes, so its rate at the end of
    /// the step is s = s₀ − w dt F(l + dt s, s) with w = Σ |g_i|² / d_i (`d` the update's
    /// diagonal). F is non-decreasing in length and rate (saturation included), so this scalar
    /// equation has one root ([`LambdaModel::implicit_force`]).
    #[inline]
    pub fn tension(
        &self,
        step: &ImplicitStep,
        scratch: &FibreScratch,
        v: &mut [[f32; 2]; NODES],
        st: &mut FibreState,
    ) {
        let dt = step.dt_s;
        let dia = &step.diagonal;
        for k in 0..self.count.min(MAX_FIBRES) {
            let [n0, nn] = self.node_span[k].map(usize::from);
            let ch = &self.nodes[n0..n0 + nn];
            let fg = &scratch.geom[k];
            let g = &scratch.grad[n0..n0 + nn];
            let mut s0 = fg.kin;
            let mut w = 0.0;
            for (i, &n) in ch.iter().enumerate() {
                let n = n as usize;
                if is_held(n) {
                    continue;
                }
                s0 += g[i][0] * v[n][0] + g[i][1] * v[n][1];
                w += (g[i][0] * g[i][0] + g[i][1] * g[i][1]) / dia[n];
            }
            let rest = self.rest_mm[k];
            let vmin = self.shortening_limit * rest;
            let (t, rate) = self.model.implicit_force(
                self.rho_n[k],
                fg.len,
                s0,
                rest,
                fg.lambda,
                dt,
                w * dt,
                vmin,
                st.rate_mm_s[k],
                FIBRE_SOLVER_STEPS,
            );
            st.rate_mm_s[k] = rate;
            st.force_n[k] = t;
            if t > 0.0 {
                let dtt = dt * t;
                for (i, &n) in ch.iter().enumerate() {
                    let n = n as usize;
                    if is_held(n) {
                        continue;
                    }
                    let q = dtt / dia[n];
                    v[n][0] -= g[i][0] * q;
                    v[n][1] -= g[i][1] * q;
                }
            }
        }
    }
}

/// λ of a fibre, mm: its rest length `rest_mm`, plus its muscle's shift `delta_mm` scaled by
/// `ratio` (the fibre's rest length over its muscle's longest, as in Payan & Perrier), plus the
/// rest margin `margin_mm`, which fades linearly to nothing at either end of the muscle's range
/// ±`range_mm`. So the rest command (0) puts every fibre `margin_mm` above its rest length, and
/// the full range spans exactly the reference model's λ range, `rest_mm ± ratio · range_mm`
/// (full activation pulls the longest fibre toward its rest length less 20 mm, not less 17).
#[inline]
fn fibre_lambda(rest_mm: f32, ratio: f32, margin_mm: f32, delta_mm: f32, range_mm: f32) -> f32 {
    rest_mm + ratio * delta_mm + margin_mm * (1.0 - (delta_mm.abs() / range_mm).min(1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for m in Muscle::ALL {
            assert_eq!(Muscle::from_name(m.name()), Some(m));
            assert_eq!(Muscle::from_name(&m.name().to_lowercase()), Some(m));
            assert_eq!(Muscle::ALL[m.index()], m);
        }
        assert_eq!(Muscle::from_name("GG"), None);
    }

    #[test]
    fn silent_below_threshold_and_exponential_above() {
        let lm = LambdaModel::default();
        let f = lm.force(5.21, 40.0, 0.0, 40.0, 40.0);
        assert_eq!(f.force_n, 0.0);
        let f = lm.force(5.21, 40.0, 0.0, 40.0, 30.0);
        // ρ (exp(1.12) − 1) · fv(0), fv(0) = 0.8 + 0.5 atan(0.43)
        let fv0 = 0.8 + 0.5 * libm::atanf(0.43);
        let expect = 5.21 * (libm::expf(1.12) - 1.0) * fv0;
        assert!((f.force_n - expect).abs() < 1e-4, "{}", f.force_n);
        assert!(f.stiffness_n_per_mm > 0.0 && f.damping_n_s_per_mm > 0.0);
    }

    #[test]
    fn saturates_at_twenty_newtons() {
        let lm = LambdaModel::default();
        let f = lm.force(21.7, 60.0, 0.0, 60.0, 30.0);
        assert_eq!(f.force_n, 20.0);
        assert_eq!(f.stiffness_n_per_mm, 0.0);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let lm = LambdaModel::default();
        let (l, ld, lr, lam) = (42.0, 3.0, 45.0, 35.0);
        let f = lm.force(5.21, l, ld, lr, lam);
        let h = 1e-2;
        let dl = (lm.force(5.21, l + h, ld, lr, lam).force_n
            - lm.force(5.21, l - h, ld, lr, lam).force_n)
            / (2.0 * h);
        let dv = (lm.force(5.21, l, ld + h, lr, lam).force_n
            - lm.force(5.21, l, ld - h, lr, lam).force_n)
            / (2.0 * h);
        assert!((dl - f.stiffness_n_per_mm).abs() < 1e-2 * dl.abs());
        assert!((dv - f.damping_n_s_per_mm).abs() < 2e-2 * dv.abs());
    }

    #[test]
    fn implicit_force_solves_the_backward_euler_balance() {
        let lm = LambdaModel::default();
        let (dt, l, lr, lam) = (1e-3, 45.0, 45.0, 30.0);
        let vmin = lm.max_shortening_rate() * lr;
        for compliance in [1e-2f32, 1.0, 1e2, 1e4] {
            for s0 in [-500.0f32, 0.0, 300.0] {
                // A cold start converges within a dozen steps; a warm start from the root
                // stays there in the plant's few.
                let (f, s) = lm.implicit_force(5.21, l, s0, lr, lam, dt, compliance, vmin, s0, 12);
                let (f2, _) = lm.implicit_force(
                    5.21,
                    l,
                    s0,
                    lr,
                    lam,
                    dt,
                    compliance,
                    vmin,
                    s,
                    FIBRE_SOLVER_STEPS,
                );
                assert!(
                    (f2 - f).abs() < 1e-3 * (1.0 + f),
                    "warm start moved: {f} {f2}"
                );
                let back = lm.force(5.21, l + dt * s, s, lr, lam).force_n;
                assert!(
                    (back - f).abs() < 1e-3 * (1.0 + f) || (f == 20.0 && back >= 20.0 - 1e-3),
                    "compliance {compliance} s0 {s0}: {f} vs {back}"
                );
            }
        }
        assert_eq!(
            lm.implicit_force(5.21, 30.0, 0.0, 45.0, 35.0, dt, 1.0, vmin, 0.0, 3)
                .0,
            0.0
        );
    }

    #[test]
    fn shortening_fast_weakens_the_fibre() {
        let lm = LambdaModel::default();
        let still = lm.force(5.21, 40.0, 0.0, 40.0, 30.0).force_n;
        let shortening = lm.force(5.21, 40.0, -100.0, 40.0, 30.0).force_n;
        assert!(shortening < still);
    }
}
