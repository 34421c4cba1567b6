//! The controller's level 2: tract variables measured from the plant's geometry.
//!
//! The tract variables of task dynamics (Saltzman & Munhall 1989, "A dynamical approach to
//! gestural patterning in speech production", Ecological Psychology 1:333–382, Table 1): the
//! constriction tasks that gestures are defined on, each a function of the articulators' state.
//! Saltzman & Munhall measure constriction location as an angle about a centre in the palate and
//! degree as the distance to the wall; the semi-polar grid here ([`crate::geometry`]) has both
//! polar and horizontal (pharyngeal) lines, so location is measured along the tract's midline
//! instead, which works for palatal and pharyngeal constrictions alike:
//!
//! | variable | name | unit | measured as |
//! |---|---|---|---|
//! | LA   | `la_mm`   | mm  | the lips' vertical aperture (negative: pressed together) |
//! | LP   | `lp_mm`   | mm  | lip protrusion from rest, positive forward |
//! | TTCL | `ttcl_cm` | cm  | location of the tongue tip/blade's narrowest gap behind the upper incisor edge, along the midline |
//! | TTCD | `ttcd_mm` | mm  | the tip/blade's narrowest gap to the outer wall (0 = closed) |
//! | TBCL | `tbcl_cm` | cm  | location of the tongue body's (dorsum and root) narrowest gap, behind the incisor edge |
//! | TBCD | `tbcd_mm` | mm  | the body's narrowest gap (0 = closed) |
//! | VEL  | `vel_cm2` | cm² | the velopharyngeal port |
//! | GLO  | `glo_cm2` | cm² | glottal abduction (the phonation command) |
//!
//! **Which part of the tongue forms a gap.** Each grid line of the tract ([`Tract`](crate::geometry::Tract)) ends on the
//! inner contour; the line belongs to the tongue tip and blade when the tongue surface node
//! nearest its inner point is one of the first [`BLADE_NODES`] surface nodes from the tip (the
//! front 25–35 mm of the generic male's tongue surface, depending on how the anterior rows are
//! compressed), to the tongue body when it is a later one, and
//! to neither when no surface node is within [`ON_TONGUE_MM`] (the line ends on the lower incisor
//! or the laryngeal front wall). When no line belongs to the blade (the tip curled down behind
//! the incisors), TTCD is the distance from the tip node to the nearest outer point of a grid
//! line and TTCL that line's location.
//!
//! **Location.** A line's location is the distance behind the upper incisor edge of its
//! section's middle, along the area function's section lengths (cm). A constriction's location
//! is the mean of its lines' locations weighted by `exp(−(d − d_min) / δ)`, δ =
//! [`LOCATION_SOFTNESS_MM`], so that it moves continuously as the narrowest point passes from one
//! grid line to the next instead of jumping by a line spacing.
//!
//! The nodes are material points, so the split follows the tissue, not a fixed place in the
//! mouth. The plant's stops close over a long stretch of the palate: the \[t\] of `t`
//! touches from the incisors back to about 2.5 cm with nodes of both parts, and the \[k\] of
//! `k_back` from 1.7 to 5.2 cm (its back edge on the velum), so both TTCD and TBCD are 0 in
//! either stop, while TBCL tells them apart (about 1.0 cm for the tip of \[t\], 4.8 cm for the body
//! of \[k\]).
//!
//! The measurement reads the plant after a step; it is bounded (grid lines × surface nodes) and
//! allocates nothing, so the controller may use it every control frame.

use crate::articulators::Articulator;
use crate::geometry::MAX_LINES;
use crate::plant::Plant;
use crate::speaker::ROWS;

/// Number of tract variables.
pub const TRACT_VARIABLES: usize = 8;

/// Surface nodes from the tip that make up the tongue tip and blade.
pub const BLADE_NODES: usize = 6;
const _: () = assert!(BLADE_NODES < ROWS);

/// A grid line whose inner point is farther than this from every tongue surface node does not
/// end on the tongue, mm.
pub const ON_TONGUE_MM: f32 = 6.0;

/// Width of the weighting that makes constriction location continuous, mm.
pub const LOCATION_SOFTNESS_MM: f32 = 1.0;

/// One tract variable; the index of a [`TractVariables`] value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum TractVariable {
    /// Lip aperture, mm.
    LipAperture,
    /// Lip protrusion, mm.
    LipProtrusion,
    /// Tongue-tip constriction location, cm behind the upper incisor edge.
    TipLocation,
    /// Tongue-tip constriction degree, mm.
    TipDegree,
    /// Tongue-body constriction location, cm behind the upper incisor edge.
    BodyLocation,
    /// Tongue-body constriction degree, mm.
    BodyDegree,
    /// Velic aperture, cm².
    Velic,
    /// Glottal aperture, cm².
    Glottal,
}

impl TractVariable {
    /// Every tract variable, in index order.
    pub const ALL: [TractVariable; TRACT_VARIABLES] = [
        TractVariable::LipAperture,
        TractVariable::LipProtrusion,
        TractVariable::TipLocation,
        TractVariable::TipDegree,
        TractVariable::BodyLocation,
        TractVariable::BodyDegree,
        TractVariable::Velic,
        TractVariable::Glottal,
    ];

    /// Position in [`TractVariable::ALL`].
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The name in traces and score files, with its unit: `la_mm`, `lp_mm`, `ttcl_cm`,
    /// `ttcd_mm`, `tbcl_cm`, `tbcd_mm`, `vel_cm2`, `glo_cm2`.
    pub const fn name(self) -> &'static str {
        match self {
            TractVariable::LipAperture => "la_mm",
            TractVariable::LipProtrusion => "lp_mm",
            TractVariable::TipLocation => "ttcl_cm",
            TractVariable::TipDegree => "ttcd_mm",
            TractVariable::BodyLocation => "tbcl_cm",
            TractVariable::BodyDegree => "tbcd_mm",
            TractVariable::Velic => "vel_cm2",
            TractVariable::Glottal => "glo_cm2",
        }
    }

    /// The variable of a name (see [`TractVariable::name`]).
    pub fn from_name(name: &str) -> Option<TractVariable> {
        Self::ALL.iter().copied().find(|v| v.name() == name)
    }
}

/// One value per tract variable, in [`TractVariable::ALL`] order.
pub type TractVariables = [f32; TRACT_VARIABLES];

/// A constriction found on a set of grid lines.
#[derive(Clone, Copy, Debug)]
struct Gap {
    degree_mm: f32,
    location_cm: f32,
}

/// The tract variables of `plant`'s present state, with the glottal aperture `glottal_cm2` (the
/// phonation command, which the plant does not hold). See the module doc.
pub fn measure(plant: &Plant, glottal_cm2: f32) -> TractVariables {
    let art = plant.articulators();
    let tract = plant.tract();
    let lengths = plant.area_function().lengths_cm();
    let surface = plant.surface_mm();
    let lines = tract.lines.min(MAX_LINES).min(lengths.len());

    // Location of each line's section middle behind the incisor edge, cm.
    let mut location = [0.0f32; MAX_LINES];
    let mut behind = 0.0;
    for k in (0..lines).rev() {
        location[k] = behind + 0.5 * lengths[k];
        behind += lengths[k];
    }

    // Which part of the tongue each line ends on: 0 = none, 1 = blade, 2 = body.
    let mut part = [0u8; MAX_LINES];
    for k in 0..lines {
        let p = tract.inner_mm[k];
        let mut best = (f32::INFINITY, 0usize);
        for (j, s) in surface.iter().enumerate() {
            let d2 = (s[0] - p[0]) * (s[0] - p[0]) + (s[1] - p[1]) * (s[1] - p[1]);
            if d2 < best.0 {
                best = (d2, j);
            }
        }
        part[k] = if best.0 > ON_TONGUE_MM * ON_TONGUE_MM {
            0
        } else if best.1 < BLADE_NODES {
            1
        } else {
            2
        };
    }
    let gap = |which: u8| -> Option<Gap> {
        let mut dmin = f32::INFINITY;
        for k in 0..lines {
            if part[k] == which {
                dmin = dmin.min(tract.distance_mm[k]);
            }
        }
        if !dmin.is_finite() {
            return None;
        }
        let (mut sw, mut sl) = (0.0f32, 0.0f32);
        for k in 0..lines {
            if part[k] == which {
                let w = libm::expf(-(tract.distance_mm[k] - dmin) / LOCATION_SOFTNESS_MM);
                sw += w;
                sl += w * location[k];
            }
        }
        Some(Gap {
            degree_mm: dmin,
            location_cm: sl / sw,
        })
    };
    let tip = gap(1).unwrap_or_else(|| {
        // The blade faces no grid line: the tip node's distance to the nearest outer point.
        let t = surface[0];
        let mut best = (f32::INFINITY, 0usize);
        for k in 0..lines {
            let o = tract.outer_mm[k];
            let d2 = (o[0] - t[0]) * (o[0] - t[0]) + (o[1] - t[1]) * (o[1] - t[1]);
            if d2 < best.0 {
                best = (d2, k);
            }
        }
        Gap {
            degree_mm: if best.0.is_finite() {
                libm::sqrtf(best.0)
            } else {
                0.0
            },
            location_cm: location[best.1],
        }
    });
    let body = gap(2).unwrap_or(Gap {
        degree_mm: 0.0,
        location_cm: 0.0,
    });
    [
        art[Articulator::LipAperture].q,
        art[Articulator::LipProtrusion].q,
        tip.location_cm,
        tip.degree_mm,
        body.location_cm,
        body.degree_mm,
        art[Articulator::Velum].q.max(0.0),
        glottal_cm2.max(0.0),
    ]
}
