//! The voice's approach to a new target: each control frame, the tract's per-section quantities
//! ramp linearly toward the new shape over the frame's refreshes, and the phonation toward the
//! new command over the frame's samples, so that no movement clicks.
//!
//! Units as in [`tube`](crate::tube): compliances cm⁵/dyn, inverse inertances cm⁴/g, viscous
//! losses g/(s·cm⁴), kinetic losses g/cm⁷, areas cm²; phonation as in [`Phonation`], with the
//! lung pressure in dyn/cm².

use crate::constants::PA_PER_DYN_CM2;
use crate::tube::{MAX_ORAL, OralGeometry};
use tractus_core::Phonation;

/// Ramps of the per-section quantities between control frames.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Ramp<const N: usize> {
    pub(super) cur: [f32; N],
    pub(super) inc: [f32; N],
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

    /// The value at entry `k` one step on.
    #[inline]
    pub(super) fn next(&self, k: usize) -> f32 {
        self.cur[k] + self.inc[k]
    }
}

/// A scalar ramp.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Scalar {
    pub(super) cur: f32,
    inc: f32,
    to: f32,
}

impl Scalar {
    const ZERO: Scalar = Scalar {
        cur: 0.0,
        inc: 0.0,
        to: 0.0,
    };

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
    /// The value one step on.
    #[inline]
    pub(super) fn next(&self) -> f32 {
        self.cur + self.inc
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

/// The loss coefficient of an opening: the inverse of [`opening`].
#[inline]
pub(super) fn loss(opening: f32) -> f32 {
    1.0 / (opening * opening)
}

/// The oral tract on its way to the target shape: the target on the internal grid, and its
/// per-section quantities and areas ramping toward it over a frame's refreshes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct TractRamps {
    /// The target shape on the internal grid.
    pub(super) geo: OralGeometry,
    /// Node compliances, cm⁵/dyn.
    pub(super) compliance: Ramp<MAX_ORAL>,
    /// Junction inverse inertances, cm⁴/g.
    pub(super) admittance: Ramp<{ MAX_ORAL + 1 }>,
    /// The junctions' viscous and kinetic loss coefficients ramp as openings ([`opening`]),
    /// which go linearly with the area, and are read back at each refresh.
    pub(super) viscous_opening: Ramp<{ MAX_ORAL + 1 }>,
    pub(super) kinetic_opening: Ramp<{ MAX_ORAL + 1 }>,
    /// Junction viscous resistances read back from their openings, g/(s·cm⁴).
    pub(super) viscous: [f32; MAX_ORAL + 1],
    /// Junction kinetic-loss coefficients read back from their openings, g/cm⁷.
    pub(super) kinetic: [f32; MAX_ORAL + 1],
    /// Area of the lip opening, cm².
    pub(super) lip_area: Scalar,
    /// Area of the velopharyngeal port, cm².
    pub(super) port_area: Scalar,
    /// Area of the narrowest supraglottal constriction, cm².
    pub(super) constriction_area: Scalar,
    /// Refreshes until the target is reached.
    pub(super) refreshes_left: usize,
}

impl TractRamps {
    pub(super) const fn new() -> Self {
        TractRamps {
            geo: OralGeometry {
                compliance: [0.0; MAX_ORAL],
                admittance: [0.0; MAX_ORAL + 1],
                poiseuille: [0.0; MAX_ORAL + 1],
                kinetic: [0.0; MAX_ORAL + 1],
            },
            compliance: Ramp::new(),
            admittance: Ramp::new(),
            viscous_opening: Ramp::new(),
            kinetic_opening: Ramp::new(),
            viscous: [0.0; MAX_ORAL + 1],
            kinetic: [0.0; MAX_ORAL + 1],
            lip_area: Scalar::ZERO,
            port_area: Scalar::ZERO,
            constriction_area: Scalar::ZERO,
            refreshes_left: 0,
        }
    }

    /// Aims the ramps of `n` nodes at [`TractRamps::geo`] and the given areas (cm²), to be
    /// reached in `steps` refreshes.
    pub(super) fn aim(
        &mut self,
        n: usize,
        lip_area_cm2: f32,
        port_area_cm2: f32,
        constriction_area_cm2: f32,
        steps: usize,
    ) {
        self.compliance.aim(&self.geo.compliance, n, steps);
        self.admittance.aim(&self.geo.admittance, n + 1, steps);
        let mut to = [0.0; MAX_ORAL + 1];
        for (o, &r) in to[..=n].iter_mut().zip(&self.geo.poiseuille[..=n]) {
            *o = opening(r);
        }
        self.viscous_opening.aim(&to, n + 1, steps);
        for (o, &k) in to[..=n].iter_mut().zip(&self.geo.kinetic[..=n]) {
            *o = opening(k);
        }
        self.kinetic_opening.aim(&to, n + 1, steps);
        self.lip_area.aim(lip_area_cm2, steps);
        self.port_area.aim(port_area_cm2, steps);
        self.constriction_area.aim(constriction_area_cm2, steps);
        self.refreshes_left = steps;
    }

    /// Takes the target at once.
    pub(super) fn snap(&mut self, n: usize) {
        self.compliance.snap(n);
        self.admittance.snap(n + 1);
        self.viscous_opening.snap(n + 1);
        self.kinetic_opening.snap(n + 1);
        self.read_losses(n);
        self.lip_area.snap();
        self.port_area.snap();
        self.constriction_area.snap();
        self.refreshes_left = 0;
    }

    /// One refresh on toward the target (the last one lands on it exactly).
    pub(super) fn step(&mut self, n: usize) {
        if self.refreshes_left > 0 {
            self.refreshes_left -= 1;
            if self.refreshes_left == 0 {
                self.compliance.snap(n);
                self.admittance.snap(n + 1);
                self.viscous_opening.snap(n + 1);
                self.kinetic_opening.snap(n + 1);
                self.lip_area.snap();
                self.port_area.snap();
                self.constriction_area.snap();
            } else {
                self.compliance.advance(n);
                self.admittance.advance(n + 1);
                self.viscous_opening.advance(n + 1);
                self.kinetic_opening.advance(n + 1);
                self.lip_area.advance();
                self.port_area.advance();
                self.constriction_area.advance();
            }
            self.read_losses(n);
        }
    }

    /// The loss coefficients from their ramped openings.
    fn read_losses(&mut self, n: usize) {
        for (r, &o) in self.viscous[..=n]
            .iter_mut()
            .zip(&self.viscous_opening.cur[..=n])
        {
            *r = loss(o);
        }
        for (k, &o) in self.kinetic[..=n]
            .iter_mut()
            .zip(&self.kinetic_opening.cur[..=n])
        {
            *k = loss(o);
        }
    }
}

/// The phonation on its way to the commanded one, sample by sample.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct PhonationRamps {
    /// f0, Hz.
    pub(super) f0: Scalar,
    /// Lung pressure, dyn/cm².
    pub(super) lung: Scalar,
    /// Glottal abduction, cm².
    pub(super) abduction: Scalar,
    /// Voicing, `[0, 1]`.
    pub(super) voicing: Scalar,
    /// Open quotient.
    pub(super) oq: Scalar,
    /// Samples until the command is reached.
    pub(super) left: usize,
}

impl PhonationRamps {
    /// Aims at `phon` (clamped), to be reached in `samples` samples.
    pub(super) fn aim(&mut self, phon: &Phonation, samples: usize) {
        self.f0.aim(phon.f0_hz, samples);
        self.lung
            .aim(phon.lung_pressure_pa / PA_PER_DYN_CM2 as f32, samples);
        self.abduction.aim(phon.abduction_cm2, samples);
        self.voicing.aim(phon.voicing, samples);
        self.oq.aim(phon.open_quotient, samples);
        self.left = samples;
    }

    /// Takes the command at once.
    pub(super) fn snap(&mut self) {
        self.f0.snap();
        self.lung.snap();
        self.abduction.snap();
        self.voicing.snap();
        self.oq.snap();
        self.left = 0;
    }

    /// One sample on toward the command (the last one lands on it exactly).
    #[inline(always)]
    pub(super) fn step(&mut self) {
        if self.left > 0 {
            self.left -= 1;
            if self.left == 0 {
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
    }
}
