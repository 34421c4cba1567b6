//! Radiation from the lips and nostrils.
//!
//! **Load.** An opening of area `A` radiates like a piston in an infinite baffle, approximated by
//! a resistance and an inertance in parallel (Flanagan 1972, "Speech analysis, synthesis and
//! perception", §3.4; the default of VocalTractLab and LeTalker):
//! `R = 128 ρc / (9π² A)`, `L = 8ρ / (3π sqrt(πA))`. The flow `U` through the opening splits into
//! the resistor (`P_r / R`) and the inertance (`I`, with `L dI/dt = P_r`), where `P_r` is the
//! acoustic pressure at the opening. Backward Euler on the inertance gives
//! `I⁺ = a₁ I⁻ + a₂ U⁺` with `a₁ = (L/Δt)/(L/Δt + R)`, `a₂ = R/(L/Δt + R)`, so the load seen by
//! the last tube section is a resistance `R_eq = R a₁` in series with a history source
//! `R a₁ I⁻`: `P_r = R_eq U⁺ − R a₁ I⁻`.
//!
//! **Far field.** The sound pressure at distance `r` from a small source of volume velocity `U`
//! is `p(t) = ρ/(4π r) · dU/dt` (a simple source on a baffle, Flanagan 1972 §3.4; Stevens 1998
//! "Acoustic Phonetics" §3.5). The mouth and nostril flows add.
//!
//! **Outflow.** An [`Outflow`] keeps an opening's load state (the inertance flow) and its flow
//! averaged over the internal steps of each audio sample (a boxcar before the far-field
//! derivative).
//!
//! Units: cgs (cm, g, s; dyn/cm² for pressure, cm³/s for flow).

use crate::constants::{Air, radiation_inertance, radiation_resistance};

/// Smallest radiating area used for the load, cm²: a closed opening is handled by the tube
/// section in front of it, whose inertance grows without bound; the load itself stays finite.
pub const MIN_RADIATING_AREA_CM2: f32 = 1e-3;

/// Coefficients of the parallel R–L load for one area and time step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadCoefficients {
    /// `a₁`: share of the previous inertance flow kept.
    pub a1: f32,
    /// `a₂`: share of the new flow taken up by the inertance.
    pub a2: f32,
    /// Equivalent series resistance `R a₁`, g/(s·cm⁴).
    pub r_eq: f32,
}

impl LoadCoefficients {
    /// Coefficients for an opening of `area_cm2` at time step `dt_s` in `air`.
    pub fn new(air: &Air, area_cm2: f32, dt_s: f32) -> Self {
        let a = area_cm2.max(MIN_RADIATING_AREA_CM2) as f64;
        let r = radiation_resistance(air, a);
        let l_dt = radiation_inertance(air, a) / dt_s as f64;
        let den = l_dt + r;
        let a1 = l_dt / den;
        LoadCoefficients {
            a1: a1 as f32,
            a2: (r / den) as f32,
            r_eq: (r * a1) as f32,
        }
    }

    /// The history pressure `R a₁ I⁻` for the current inertance flow, dyn/cm².
    #[inline]
    pub fn history(&self, inertance_flow: f32) -> f32 {
        // R a1 = r_eq, so the history source is r_eq times the old inertance flow.
        self.r_eq * inertance_flow
    }

    /// Advances the inertance flow once the new opening flow `flow` is known.
    #[inline]
    pub fn update(&self, inertance_flow: f32, flow: f32) -> f32 {
        self.a1 * inertance_flow + self.a2 * flow
    }
}

/// The piston-load constants of [`LoadCoefficients`] in `f32`, for refreshing the load of a
/// moving opening cheaply: `R = k_r / A`, `L = k_l / sqrt(A)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadConstants {
    /// `128 ρc / (9π²)`, g/(s·cm²).
    pub k_r: f32,
    /// `8ρ / (3π sqrt(π))`, g/cm³.
    pub k_l: f32,
}

impl LoadConstants {
    /// Constants for `air`.
    pub fn new(air: &Air) -> Self {
        LoadConstants {
            k_r: radiation_resistance(air, 1.0) as f32,
            k_l: radiation_inertance(air, 1.0) as f32,
        }
    }

    /// The load coefficients of an opening of `area_cm2` at step `dt_s`.
    #[inline]
    pub fn coefficients(&self, area_cm2: f32, dt_s: f32) -> LoadCoefficients {
        let a = area_cm2.max(MIN_RADIATING_AREA_CM2);
        let r = self.k_r / a;
        let l_dt = self.k_l / (libm::sqrtf(a) * dt_s);
        let inv = 1.0 / (l_dt + r);
        let a1 = l_dt * inv;
        LoadCoefficients {
            a1,
            a2: r * inv,
            r_eq: r * a1,
        }
    }
}

/// The flow out of one radiating opening (lips or nostrils): the load's inertance flow, and the
/// opening's flow summed over the internal steps of an audio sample and averaged, cm³/s.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outflow {
    inertance_flow_cm3_s: f32,
    sum_cm3_s: f32,
    mean_cm3_s: f32,
}

impl Outflow {
    /// The load's history pressure `R a₁ I⁻` ([`LoadCoefficients::history`]), dyn/cm².
    #[inline(always)]
    pub fn history(&self, load: &LoadCoefficients) -> f32 {
        load.history(self.inertance_flow_cm3_s)
    }

    /// Takes the opening's new flow `flow_cm3_s` through `load`: advances the inertance flow and
    /// adds the flow to this sample's sum.
    #[inline(always)]
    pub fn pass(&mut self, load: &LoadCoefficients, flow_cm3_s: f32) {
        self.inertance_flow_cm3_s = load.update(self.inertance_flow_cm3_s, flow_cm3_s);
        self.sum_cm3_s += flow_cm3_s;
    }

    /// Ends an audio sample: the mean of the flows passed, `inv_steps` times their sum, kept
    /// ([`Outflow::mean_cm3_s`]) and returned; the sum starts again.
    #[inline(always)]
    pub fn average(&mut self, inv_steps: f32) -> f32 {
        self.mean_cm3_s = self.sum_cm3_s * inv_steps;
        self.sum_cm3_s = 0.0;
        self.mean_cm3_s
    }

    /// The flow of the last sample, averaged over its internal steps, cm³/s.
    #[inline]
    pub fn mean_cm3_s(&self) -> f32 {
        self.mean_cm3_s
    }

    /// Forgets the load's inertance flow (the opening's branch was silenced).
    #[inline]
    pub fn still(&mut self) {
        self.inertance_flow_cm3_s = 0.0;
    }
}

/// Far-field gain: sound pressure in Pa at `distance_cm` per unit rate of change of volume
/// velocity (cm³/s²), i.e. `ρ/(4π r)` converted from dyn/cm² to Pa.
pub fn far_field_gain(air: &Air, distance_cm: f64) -> f64 {
    air.density_g_cm3 / (4.0 * core::f64::consts::PI * distance_cm)
        * crate::constants::PA_PER_DYN_CM2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn load_is_resistive_for_fast_changes_and_passes_steady_flow() {
        let air = Air::default();
        let dt = 1.0 / 88_200.0;
        let c = LoadCoefficients::new(&air, 3.0, dt);
        // A steady flow ends up entirely in the inertance, and the pressure vanishes.
        let mut i = 0.0;
        for _ in 0..50_000 {
            i = c.update(i, 100.0);
        }
        assert!((i - 100.0).abs() < 1e-2);
        let p = c.r_eq * 100.0 - c.history(i);
        assert!(p.abs() < 1e-2, "steady pressure {p}");
        // A step from rest sees the full resistance at first (the inertance opposes change):
        // r_eq ≈ R for L/dt >> R; here L/dt = 27.8 and R = 19.2, so a1 = 0.59.
        assert!((c.a1 - 0.5914).abs() < 1e-3, "a1 {}", c.a1);
        assert!((c.a1 + c.a2 - 1.0).abs() < 1e-6);
    }

    #[test]
    fn fast_coefficients_match_the_reference() {
        let air = Air::default();
        let dt = 1.0 / 88_200.0;
        let k = LoadConstants::new(&air);
        for &a in &[0.01f32, 0.3, 3.0, 8.0] {
            let exact = LoadCoefficients::new(&air, a, dt);
            let fast = k.coefficients(a, dt);
            assert!((exact.a1 - fast.a1).abs() < 1e-5);
            assert!((exact.r_eq - fast.r_eq).abs() / exact.r_eq < 1e-5);
        }
    }

    #[test]
    fn an_outflow_averages_the_flows_of_a_sample_and_starts_again() {
        let load = LoadCoefficients::new(&Air::default(), 3.0, 1.0 / 88_200.0);
        let mut out = Outflow::default();
        out.pass(&load, 100.0);
        out.pass(&load, 200.0);
        assert_eq!(out.average(0.5), 150.0);
        assert_eq!(out.mean_cm3_s(), 150.0);
        out.pass(&load, 40.0);
        assert_eq!(out.average(1.0), 40.0);
        // The load's inertance flow carries over from sample to sample, charged by the flow.
        let charged = load.update(load.update(load.update(0.0, 100.0), 200.0), 40.0);
        assert_eq!(out.history(&load), load.history(charged));
        assert!(out.history(&load) > 0.0);
        out.still();
        assert_eq!(out.history(&load), 0.0);
    }

    #[test]
    fn far_field_gain_at_one_metre() {
        // 1.14e-3 / (4 pi 100) dyn/cm² per cm³/s² = 9.07e-7, i.e. 9.07e-8 Pa.
        let g = far_field_gain(&Air::default(), 100.0);
        assert!((g - 9.072e-8).abs() < 1e-10, "{g}");
    }
}
