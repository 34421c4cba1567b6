//! The motor command: what the controller ([`crate::control`]) sends the plant
//! ([`crate::plant`]) for each step, λ per muscle (Feldman's equilibrium-point model) and a
//! target per commanded articulator coordinate.
//!
//! Units and signs: λ shifts in mm from each fibre's rest λ, negative is activation; jaw
//! rotation in degrees, positive opens; condyle translation in mm forward-down along its path;
//! lip aperture and protrusion in mm (aperture below 0: pressed together; protrusion positive
//! forward); velopharyngeal port in cm²; larynx height in mm, positive up.

use core::ops::{Index, IndexMut};

use crate::articulators::{ARTICULATORS, Articulator, PerArticulator};
use crate::muscle::{MUSCLES, PerMuscle};
use crate::speaker::Speaker;

/// Motor commands for one step of the plant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotorCommand {
    /// λ shift from rest per muscle ([`Muscle::ALL`](crate::Muscle::ALL) order), mm; negative
    /// is activation. Clamped to ±[`Muscle::lambda_range_mm`](crate::Muscle::lambda_range_mm).
    pub delta_lambda_mm: PerMuscle<f32>,
    /// Jaw rotation, degrees, positive opens. Default 0.
    pub jaw_rotation_deg: f32,
    /// Condyle translation forward-down along its path, mm. Default 0.
    pub jaw_translation_mm: f32,
    /// Lip aperture, mm (below 0: pressed together). Default: the speaker's rest aperture.
    pub lip_aperture_mm: f32,
    /// Lip protrusion, mm. Default 0.
    pub lip_protrusion_mm: f32,
    /// Velopharyngeal port, cm². Default 0 (closed).
    pub velum_cm2: f32,
    /// Larynx height, mm, positive up. Default 0.
    pub larynx_height_mm: f32,
}

impl MotorCommand {
    /// The rest command of `speaker`: no λ shift, jaw and larynx at rest, lips at their rest
    /// aperture, velum closed.
    pub fn rest(speaker: &Speaker) -> Self {
        MotorCommand {
            delta_lambda_mm: [0.0; MUSCLES],
            jaw_rotation_deg: 0.0,
            jaw_translation_mm: 0.0,
            lip_aperture_mm: speaker.rest_lip_aperture_mm(),
            lip_protrusion_mm: 0.0,
            velum_cm2: 0.0,
            larynx_height_mm: 0.0,
        }
    }

    /// The command of λ shifts `delta_lambda_mm` and articulator targets `articulators`
    /// ([`Articulator::ALL`] order).
    pub fn new(delta_lambda_mm: PerMuscle<f32>, articulators: PerArticulator<f32>) -> Self {
        let [
            jaw_rotation_deg,
            jaw_translation_mm,
            lip_aperture_mm,
            lip_protrusion_mm,
            velum_cm2,
            larynx_height_mm,
        ] = articulators;
        MotorCommand {
            delta_lambda_mm,
            jaw_rotation_deg,
            jaw_translation_mm,
            lip_aperture_mm,
            lip_protrusion_mm,
            velum_cm2,
            larynx_height_mm,
        }
    }

    /// The articulator targets, in [`Articulator::ALL`] order.
    #[inline]
    pub fn articulators(&self) -> PerArticulator<f32> {
        let mut out = [0.0; ARTICULATORS];
        for a in Articulator::ALL {
            out[a.index()] = self[a];
        }
        out
    }
}

impl Index<Articulator> for MotorCommand {
    type Output = f32;
    #[inline]
    fn index(&self, a: Articulator) -> &f32 {
        match a {
            Articulator::JawRotation => &self.jaw_rotation_deg,
            Articulator::JawTranslation => &self.jaw_translation_mm,
            Articulator::LipAperture => &self.lip_aperture_mm,
            Articulator::LipProtrusion => &self.lip_protrusion_mm,
            Articulator::Velum => &self.velum_cm2,
            Articulator::Larynx => &self.larynx_height_mm,
        }
    }
}

impl IndexMut<Articulator> for MotorCommand {
    #[inline]
    fn index_mut(&mut self, a: Articulator) -> &mut f32 {
        match a {
            Articulator::JawRotation => &mut self.jaw_rotation_deg,
            Articulator::JawTranslation => &mut self.jaw_translation_mm,
            Articulator::LipAperture => &mut self.lip_aperture_mm,
            Articulator::LipProtrusion => &mut self.lip_protrusion_mm,
            Articulator::Velum => &mut self.velum_cm2,
            Articulator::Larynx => &mut self.larynx_height_mm,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indexing_by_articulator_reaches_the_named_fields() {
        let mut c = MotorCommand::rest(&Speaker::generic_male());
        for (k, a) in Articulator::ALL.into_iter().enumerate() {
            c[a] = k as f32 + 0.5;
        }
        assert_eq!(c.jaw_rotation_deg, 0.5);
        assert_eq!(c.jaw_translation_mm, 1.5);
        assert_eq!(c.lip_aperture_mm, 2.5);
        assert_eq!(c.lip_protrusion_mm, 3.5);
        assert_eq!(c.velum_cm2, 4.5);
        assert_eq!(c.larynx_height_mm, 5.5);
        assert_eq!(c.articulators(), [0.5, 1.5, 2.5, 3.5, 4.5, 5.5]);
    }
}
