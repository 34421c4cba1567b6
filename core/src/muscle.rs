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
