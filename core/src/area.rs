//! The area function: the vocal tract as a chain of tube sections.
//!
//! This is the type that crosses from the plant (via `geometry`) to the acoustics. Sections run
//! from the glottis (index 0) to the lips (last index). Each has a cross-sectional area in cm²
//! (0 is a full closure) and a length in cm (strictly positive). The velopharyngeal coupling area
//! (cm², 0 = velum raised, port closed) opens the nasal branch.
//!
//! The representation follows the classic tube models of Fant (1960) and Maeda (1982): the tract is
//! piecewise uniform, and its transfer function and time-domain behaviour depend only on this
//! chain of (area, length) pairs plus the nasal coupling.

use core::fmt;

/// Capacity of an [`AreaFunction`]: at most this many oral sections.
pub const MAX_SECTIONS: usize = 64;

/// Largest area accepted for one section, cm². Human vocal tracts stay below about 10 cm²; the
/// bound is there to reject absurd input, not to constrain anatomy.
pub const MAX_AREA_CM2: f32 = 50.0;

/// Largest length accepted for one section, cm.
pub const MAX_SECTION_LENGTH_CM: f32 = 10.0;

/// Why an area function was refused. Indices are 0-based section indices from the glottis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AreaError {
    /// No sections at all.
    Empty,
    /// More than [`MAX_SECTIONS`] sections.
    TooManySections {
        /// How many were offered.
        count: usize,
    },
    /// A length that is zero, negative or above [`MAX_SECTION_LENGTH_CM`].
    BadLength {
        /// Section index.
        index: usize,
        /// The offending value, cm.
        length_cm: f32,
    },
    /// An area that is negative or above [`MAX_AREA_CM2`].
    BadArea {
        /// Section index.
        index: usize,
        /// The offending value, cm².
        area_cm2: f32,
    },
    /// A NaN or infinite area or length.
    NonFinite {
        /// Section index.
        index: usize,
    },
    /// The velopharyngeal coupling area is negative, non-finite or above [`MAX_AREA_CM2`].
    BadCoupling {
        /// The offending value, cm².
        area_cm2: f32,
    },
    /// Area and length slices of different lengths.
    LengthMismatch,
}

impl fmt::Display for AreaError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            AreaError::Empty => write!(f, "the area function has no sections"),
            AreaError::TooManySections { count } => write!(
                f,
                "the area function has {count} sections; at most {MAX_SECTIONS} are supported"
            ),
            AreaError::BadLength { index, length_cm } => write!(
                f,
                "section {index}: length {length_cm} cm must be > 0 and <= {MAX_SECTION_LENGTH_CM} cm"
            ),
            AreaError::BadArea { index, area_cm2 } => write!(
                f,
                "section {index}: area {area_cm2} cm² must be >= 0 and <= {MAX_AREA_CM2} cm²"
            ),
            AreaError::NonFinite { index } => {
                write!(f, "section {index}: area and length must be finite numbers")
            }
            AreaError::BadCoupling { area_cm2 } => write!(
                f,
                "nasal coupling area {area_cm2} cm² must be finite, >= 0 and <= {MAX_AREA_CM2} cm²"
            ),
            AreaError::LengthMismatch => {
                write!(f, "areas and lengths must have the same number of entries")
            }
        }
    }
}

impl core::error::Error for AreaError {}

/// A vocal-tract area function: sections from glottis to lips plus the nasal coupling.
///
/// Invariants (checked by every constructor and setter): `1 <= len <= MAX_SECTIONS`; every area is
/// finite and in `[0, MAX_AREA_CM2]`; every length is finite and in `(0, MAX_SECTION_LENGTH_CM]`;
/// the coupling area is finite and in `[0, MAX_AREA_CM2]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AreaFunction {
    len: usize,
    area_cm2: [f32; MAX_SECTIONS],
    length_cm: [f32; MAX_SECTIONS],
    nasal_coupling_cm2: f32,
    /// How many sections at the lip end are the lip tube, in front of the upper incisors
    /// (0: not known).
    lip_sections: usize,
}

fn check_section(index: usize, area_cm2: f32, length_cm: f32) -> Result<(), AreaError> {
    if !area_cm2.is_finite() || !length_cm.is_finite() {
        return Err(AreaError::NonFinite { index });
    }
    if !(length_cm > 0.0 && length_cm <= MAX_SECTION_LENGTH_CM) {
        return Err(AreaError::BadLength { index, length_cm });
    }
    if !(0.0..=MAX_AREA_CM2).contains(&area_cm2) {
        return Err(AreaError::BadArea { index, area_cm2 });
    }
    Ok(())
}

fn check_coupling(area_cm2: f32) -> Result<(), AreaError> {
    if area_cm2.is_finite() && (0.0..=MAX_AREA_CM2).contains(&area_cm2) {
        Ok(())
    } else {
        Err(AreaError::BadCoupling { area_cm2 })
    }
}

impl AreaFunction {
    /// An area function from per-section areas (cm²) and lengths (cm), glottis first.
    pub fn from_sections(
        areas_cm2: &[f32],
        lengths_cm: &[f32],
        nasal_coupling_cm2: f32,
    ) -> Result<Self, AreaError> {
        if areas_cm2.len() != lengths_cm.len() {
            return Err(AreaError::LengthMismatch);
        }
        if areas_cm2.is_empty() {
            return Err(AreaError::Empty);
        }
        if areas_cm2.len() > MAX_SECTIONS {
            return Err(AreaError::TooManySections {
                count: areas_cm2.len(),
            });
        }
        check_coupling(nasal_coupling_cm2)?;
        let mut af = AreaFunction {
            len: areas_cm2.len(),
            area_cm2: [0.0; MAX_SECTIONS],
            length_cm: [0.0; MAX_SECTIONS],
            nasal_coupling_cm2,
            lip_sections: 0,
        };
        for (i, (&a, &l)) in areas_cm2.iter().zip(lengths_cm).enumerate() {
            check_section(i, a, l)?;
            af.area_cm2[i] = a;
            af.length_cm[i] = l;
        }
        Ok(af)
    }

    /// An area function of `n` sections of equal length `section_length_cm`, glottis first.
    pub fn uniform_sections(
        areas_cm2: &[f32],
        section_length_cm: f32,
        nasal_coupling_cm2: f32,
    ) -> Result<Self, AreaError> {
        let n = areas_cm2.len().min(MAX_SECTIONS);
        let lengths = [section_length_cm; MAX_SECTIONS];
        if areas_cm2.len() > MAX_SECTIONS {
            return Err(AreaError::TooManySections {
                count: areas_cm2.len(),
            });
        }
        Self::from_sections(areas_cm2, &lengths[..n], nasal_coupling_cm2)
    }

    /// A uniform tube: `n` sections of equal area and total length `length_cm`.
    pub fn uniform_tube(n: usize, area_cm2: f32, length_cm: f32) -> Result<Self, AreaError> {
        if n == 0 {
            return Err(AreaError::Empty);
        }
        if n > MAX_SECTIONS {
            return Err(AreaError::TooManySections { count: n });
        }
        let areas = [area_cm2; MAX_SECTIONS];
        Self::uniform_sections(&areas[..n], length_cm / n as f32, 0.0)
    }

    /// The neutral tube: 35 sections of 0.5 cm and 3 cm² (17.5 cm, a schwa-like tract whose
    /// lossless formants are 500, 1500, 2500 … Hz), with the port closed.
    pub fn neutral() -> Self {
        let mut af = AreaFunction {
            len: 35,
            area_cm2: [0.0; MAX_SECTIONS],
            length_cm: [0.0; MAX_SECTIONS],
            nasal_coupling_cm2: 0.0,
            lip_sections: 0,
        };
        af.area_cm2[..35].fill(3.0);
        af.length_cm[..35].fill(0.5);
        af
    }

    /// Number of sections.
    #[inline]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Always false: an area function has at least one section.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Section areas, cm², glottis first.
    #[inline]
    pub fn areas_cm2(&self) -> &[f32] {
        &self.area_cm2[..self.len]
    }

    /// Section lengths, cm, glottis first.
    #[inline]
    pub fn lengths_cm(&self) -> &[f32] {
        &self.length_cm[..self.len]
    }

    /// Velopharyngeal port area, cm² (0 = closed).
    #[inline]
    pub fn nasal_coupling_cm2(&self) -> f32 {
        self.nasal_coupling_cm2
    }

    /// Sets the velopharyngeal port area, cm².
    pub fn set_nasal_coupling_cm2(&mut self, area_cm2: f32) -> Result<(), AreaError> {
        check_coupling(area_cm2)?;
        self.nasal_coupling_cm2 = area_cm2;
        Ok(())
    }

    /// Sets section `index` to `area_cm2` and `length_cm`.
    pub fn set_section(
        &mut self,
        index: usize,
        area_cm2: f32,
        length_cm: f32,
    ) -> Result<(), AreaError> {
        if index >= self.len {
            return Err(AreaError::TooManySections { count: index + 1 });
        }
        check_section(index, area_cm2, length_cm)?;
        self.area_cm2[index] = area_cm2;
        self.length_cm[index] = length_cm;
        Ok(())
    }

    /// Marks the last `count` sections as the lip tube, the sections in front of the upper
    /// incisor edge (0: not known, the default of every constructor). Returns `false`, and
    /// changes nothing, if `count` is more than the sections there are.
    pub fn set_lip_sections(&mut self, count: usize) -> bool {
        if count > self.len {
            return false;
        }
        self.lip_sections = count;
        true
    }

    /// How many sections at the lip end are the lip tube (0: not known).
    #[inline]
    pub fn lip_sections(&self) -> usize {
        self.lip_sections
    }

    /// Distance from the glottis to the upper incisor edge (the start of the lip tube), cm, if
    /// the lip tube is known ([`AreaFunction::set_lip_sections`]).
    pub fn incisors_cm(&self) -> Option<f32> {
        (self.lip_sections > 0).then(|| {
            self.lengths_cm()[..self.len - self.lip_sections]
                .iter()
                .sum()
        })
    }

    /// Total tract length from glottis to lips, cm.
    pub fn total_length_cm(&self) -> f32 {
        self.lengths_cm().iter().sum()
    }

    /// Index and area (cm²) of the narrowest section. Ties go to the section nearest the glottis.
    pub fn narrowest(&self) -> (usize, f32) {
        let mut best = (0, self.area_cm2[0]);
        for (i, &a) in self.areas_cm2().iter().enumerate().skip(1) {
            if a < best.1 {
                best = (i, a);
            }
        }
        best
    }

    /// Distance from the glottis to the centre of section `index`, cm.
    pub fn center_cm(&self, index: usize) -> f32 {
        let l = self.lengths_cm();
        let before: f32 = l[..index.min(self.len)].iter().sum();
        before + 0.5 * l[index.min(self.len - 1)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_tube_has_requested_length() {
        let af = AreaFunction::uniform_tube(35, 3.0, 17.5).unwrap();
        assert_eq!(af.len(), 35);
        assert!((af.total_length_cm() - 17.5).abs() < 1e-4);
        assert!(af.areas_cm2().iter().all(|&a| a == 3.0));
    }

    #[test]
    fn rejects_bad_sections_with_their_index() {
        assert_eq!(
            AreaFunction::from_sections(&[1.0, -0.5], &[0.5, 0.5], 0.0),
            Err(AreaError::BadArea {
                index: 1,
                area_cm2: -0.5
            })
        );
        assert_eq!(
            AreaFunction::from_sections(&[1.0, 1.0], &[0.5, 0.0], 0.0),
            Err(AreaError::BadLength {
                index: 1,
                length_cm: 0.0
            })
        );
        assert_eq!(
            AreaFunction::from_sections(&[f32::NAN], &[0.5], 0.0),
            Err(AreaError::NonFinite { index: 0 })
        );
        assert_eq!(
            AreaFunction::from_sections(&[], &[], 0.0),
            Err(AreaError::Empty)
        );
        assert!(matches!(
            AreaFunction::from_sections(&[1.0], &[0.5], -1.0),
            Err(AreaError::BadCoupling { .. })
        ));
        let many = [1.0; MAX_SECTIONS + 1];
        assert_eq!(
            AreaFunction::from_sections(&many, &many, 0.0),
            Err(AreaError::TooManySections {
                count: MAX_SECTIONS + 1
            })
        );
    }

    #[test]
    fn the_incisors_are_where_the_lip_tube_starts() {
        let mut af = AreaFunction::from_sections(
            &[1.0, 2.0, 0.1, 3.0, 3.0],
            &[4.0, 6.0, 5.0, 0.5, 0.5],
            0.0,
        )
        .unwrap();
        assert_eq!(af.incisors_cm(), None);
        assert!(!af.set_lip_sections(6));
        assert_eq!(af.lip_sections(), 0);
        assert!(af.set_lip_sections(2));
        assert_eq!(af.incisors_cm(), Some(15.0));
    }

    #[test]
    fn neutral_is_the_uniform_tube() {
        assert_eq!(
            AreaFunction::neutral(),
            AreaFunction::uniform_tube(35, 3.0, 17.5).unwrap()
        );
    }

    #[test]
    fn narrowest_finds_the_constriction() {
        let af = AreaFunction::from_sections(&[2.0, 0.3, 0.1, 0.1, 4.0], &[1.0; 5], 0.0).unwrap();
        assert_eq!(af.narrowest(), (2, 0.1));
        assert!((af.center_cm(2) - 2.5).abs() < 1e-6);
    }
}
