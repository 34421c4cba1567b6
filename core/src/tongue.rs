//! The tongue as a reduced-order 2D finite-element body.
//!
//! After Payan & Perrier (1997, Speech Communication 22:185–205): a plane-strain slab of soft
//! tissue meshed by 4-node bilinear quadrilaterals, attached to the mandible along its insertion
//! column and to the hyoid at the root, loaded by muscle fibres, gravity and contact.
//!
//! - Mesh: the 17 fibre rows of the reference mesh, 3 of its 13 columns (see
//!   [`crate::speaker`]): 51 nodes, 32 elements. Each element's stiffness is enriched by the
//!   incompatible bubble modes of Taylor's QM6 element (condensed at construction), so the
//!   coarse mesh bends without shear locking.
//! - Material: isotropic, E = 15 kPa at rest, ν = 0.49 (Payan & Perrier), Lamé coefficients
//!   scaled up in each muscle's region as that muscle's mean fibre force F̄ grows, by
//!   `gain · min(F̄ / k, 1)` ([`Muscle::stiffening`]), capped at E = 250 kPa. The regions are the
//!   reference model's (its element ranges, a band along each fibre for HYO, STY, SL and VER,
//!   whole fibre rows for GGP and GGA), mapped onto the coarse mesh as area fractions
//!   ([`Speaker::muscle_region`]): a coarse element that is one third stiffened region gets
//!   one third of the gain (the area average of the fine elements under a common strain).
//! - Mass 150 g per 35 mm of width, lumped to the nodes by element area; gravity 9.81 m/s²;
//!   viscous damping, the reference model's total shared equally by the nodes.
//! - Kinematics: small strain in a co-rotated frame per element (the element's rotation from the
//!   polar decomposition of its deformation gradient at the centroid), so the jaw's rotation and
//!   large movements of the tongue body produce no spurious stress.
//! - Incompressibility: instead of the stiff volumetric term of ν = 0.49 (whose bulk wave would
//!   need a step of about 0.15 ms), the deviatoric part `2μ ε` is integrated and every element
//!   keeps its rest area by a position projection after each step (the Q1/P0 pairing: one area
//!   constraint per element, which does not lock). The projection's multipliers, divided by
//!   dt², are the element pressures; applied as forces at the start of the next step (warm
//!   start) they let the muscles feel the tissue's resistance to compression, so one
//!   Gauss–Seidel sweep per step keeps every element within a fraction of a percent of its area.
//!   As an option (`exact_incompressibility = false`) the constraint is made compliant with the
//!   bulk modulus of ν (extended position-based dynamics, Macklin, Müller & Chentanez 2016). The
//!   integrator is described in [`crate::plant`].
//!
//! Units: mm, N, s; masses in N·s²/mm (kg × 10⁻³), stiffnesses in N/mm.

use crate::articulators::Rigid;
use crate::muscle::{MUSCLES, Muscle};
use crate::plant::{PlantError, check};
use crate::speaker::{
    COLS, ELEMENTS, HYOID_NODE, NODES, ROWS, SURFACE, Speaker, element_nodes, node, polygon_area,
};

/// Material and load parameters of the tongue tissue.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TissueParams {
    /// Young's modulus at rest, kPa. Default 15 (Payan & Perrier).
    pub youngs_rest_kpa: f32,
    /// Young's modulus at full activation, kPa: the cap of activation stiffening. Default 250.
    pub youngs_max_kpa: f32,
    /// Poisson's ratio used for the shear modulus μ = E / (2 (1 + ν)). Default 0.49.
    pub poisson: f32,
    /// Total viscous damping of the tongue, N·s/mm, shared equally by the nodes as in the
    /// reference model's diagonal damping matrix. Default 0.1575 (Payan & Perrier's
    /// 0.005/3.5079/2 N·s/mm per node over their 221 nodes).
    pub damping_n_s_per_mm: f32,
    /// Gravity, m/s² (acts along −y). Default 9.81.
    pub gravity_m_s2: f32,
    /// Total stiffness of the floor of the mouth holding the bottom row of the tongue to its
    /// rest place between jaw and hyoid, N/mm. Default 22 (the reference model's 2 N/mm on each
    /// of its 11 bottom-row nodes).
    pub floor_stiffness_n_per_mm: f32,
    /// Sweeps of the area projection per step. Default 1: the pressure is warm-started from
    /// the previous step, so one sweep keeps every element's area within a fraction of a
    /// percent.
    pub area_sweeps: u32,
    /// How far each element's warm-start pressure is pulled toward its neighbours' mean per
    /// step, in [0, 1]. Default 0: a smoothed pressure is no longer the one that holds the
    /// loaded tongue in equilibrium, so the projection must undo the smoothing on every step;
    /// the fibres, whose tension is solved before the projection, then see a shortening (or
    /// lengthening) that never happens, and their force–velocity and reflex terms at that
    /// fictitious rate (±150 mm/s at a 2 ms step) cost a held agonist up to half its static
    /// force (the styloglossus at full activation pulled 4 N instead of 8). Without it the
    /// pressure field stays bounded in every posture held for 10 s, and the tongue at rest
    /// settles to below 10 µm/s.
    pub pressure_smoothing: f32,
    /// Keep every element's area exactly (true, default), or let it change under the bulk
    /// modulus of [`TissueParams::poisson`] (false), scaled by activation like the shear.
    pub exact_incompressibility: bool,
}

impl TissueParams {
    /// Checks every parameter's range.
    pub fn validate(&self) -> Result<(), PlantError> {
        check("youngs_rest_kpa", self.youngs_rest_kpa, 0.0, 1e4)?;
        check(
            "youngs_max_kpa",
            self.youngs_max_kpa,
            self.youngs_rest_kpa * 0.999,
            1e4,
        )?;
        check("poisson", self.poisson, -0.99, 0.4999)?;
        check("damping_n_s_per_mm", self.damping_n_s_per_mm, 0.0, 100.0)?;
        check("gravity_m_s2", self.gravity_m_s2 + 1.0, 0.0, 101.0)?;
        check(
            "floor_stiffness_n_per_mm",
            self.floor_stiffness_n_per_mm + 1.0,
            0.0,
            1e3,
        )?;
        check("area_sweeps", self.area_sweeps as f32 + 1.0, 0.5, 17.0)?;
        check(
            "pressure_smoothing",
            self.pressure_smoothing + 1.0,
            0.0,
            2.0,
        )
    }
}

impl Default for TissueParams {
    fn default() -> Self {
        TissueParams {
            youngs_rest_kpa: 15.0,
            youngs_max_kpa: 250.0,
            poisson: 0.49,
            damping_n_s_per_mm: 0.005 / 3.5079 / 2.0 * 221.0,
            gravity_m_s2: 9.81,
            floor_stiffness_n_per_mm: 22.0,
            area_sweeps: 1,
            pressure_smoothing: 0.0,
            exact_incompressibility: true,
        }
    }
}

/// Nodes of the bottom row held by the floor-of-mouth spring (all but the two held ends).
pub const FLOOR_NODES: [usize; COLS - 2] = floor_nodes();

const fn floor_nodes() -> [usize; COLS - 2] {
    let mut f = [0; COLS - 2];
    let mut c = 1;
    while c < COLS - 1 {
        f[c - 1] = node(0, c);
        c += 1;
    }
    f
}

/// Corner nodes of every element (see [`element_nodes`]), precomputed.
pub const ELEMENT_NODES: [[usize; 4]; ELEMENTS] = element_table();

const fn element_table() -> [[usize; 4]; ELEMENTS] {
    let mut t = [[0; 4]; ELEMENTS];
    let mut e = 0;
    while e < ELEMENTS {
        t[e] = element_nodes(e);
        e += 1;
    }
    t
}

/// Whether node `n` is held kinematically (jaw insertion column or the hyoid node).
#[inline]
pub const fn is_held(n: usize) -> bool {
    // A table rather than `n % COLS`: the test sits in every inner loop of a step.
    n < NODES && HELD[n]
}

/// [`is_held`] for every node.
const HELD: [bool; NODES] = held_table();

const fn held_table() -> [bool; NODES] {
    let mut t = [false; NODES];
    let mut n = 0;
    while n < NODES {
        t[n] = n.is_multiple_of(COLS) || n == HYOID_NODE;
        n += 1;
    }
    t
}

/// Constant, precomputed part of the finite-element tongue.
#[derive(Clone, Debug, PartialEq)]
pub struct TongueModel {
    /// Element stiffness at the rest modulus, deviatoric part, N/mm; row-major 8×8 over
    /// (x0, y0, x1, y1, ..).
    pub k: [[f32; 64]; ELEMENTS],
    /// Shape-function gradients at the element centre in the rest configuration, 1/mm.
    pub grad: [[[f32; 2]; 4]; ELEMENTS],
    /// Rest corner positions relative to the rest centroid, mm.
    pub rest_local: [[[f32; 2]; 4]; ELEMENTS],
    /// Rest element areas, mm².
    pub rest_area_mm2: [f32; ELEMENTS],
    /// Rotation-invariant bound of each corner's diagonal stiffness block, N/mm.
    pub kappa: [[f32; 4]; ELEMENTS],
    /// Muscles whose stiffening region covers part of each element (bit `Muscle::index`).
    pub muscle_mask: [u8; ELEMENTS],
    /// Fraction of each element's area in each muscle's stiffening region
    /// ([`Speaker::muscle_region`]).
    pub region_fraction: [[f32; MUSCLES]; ELEMENTS],
    /// Nodal mass, N·s²/mm.
    pub mass: [f32; NODES],
    /// Inverse nodal mass for the projection, 0 for held nodes.
    pub inv_mass: [f32; NODES],
    /// Nodal damping, N·s/mm (equal for every node).
    pub damping: [f32; NODES],
    /// Floor-of-mouth spring per floor node, N/mm.
    pub floor_k: f32,
    /// Gravity force per node along y, N (negative).
    pub gravity_n: [f32; NODES],
    /// E_max / E_rest: the cap of the stiffening factor.
    pub max_stiffening: f32,
    /// Area projection sweeps per step.
    pub area_sweeps: u32,
    /// Bulk stiffness of each element at rest, N/mm³ (infinite for exact incompressibility).
    pub bulk_k: [f32; ELEMENTS],
}

/// J⁻ᵀ at the centre of the element with corners `xe` (maps ξ-gradients to x-gradients).
fn jacobian_inv_t(xe: &[[f32; 2]; 4]) -> [[f32; 2]; 2] {
    // At ξ = η = 0: ∂x/∂ξ = (−x0 + x1 + x2 − x3)/4, ∂x/∂η = (−x0 − x1 + x2 + x3)/4.
    let mut j = [[0.0f32; 2]; 2];
    for r in 0..2 {
        j[r][0] = 0.25 * (-xe[0][r] + xe[1][r] + xe[2][r] - xe[3][r]);
        j[r][1] = 0.25 * (-xe[0][r] - xe[1][r] + xe[2][r] + xe[3][r]);
    }
    let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    // J⁻ᵀ = (1/det) [[j11, −j10], [−j01, j00]]
    [
        [j[1][1] / det, -j[1][0] / det],
        [-j[0][1] / det, j[0][0] / det],
    ]
}

/// Inverse of a symmetric positive-definite 4×4 matrix (row-major), by Gauss–Jordan elimination
/// in f64 (construction only).
fn invert4(a: &[f32; 16]) -> [f32; 16] {
    let mut m = [[0.0f64; 8]; 4];
    for i in 0..4 {
        for j in 0..4 {
            m[i][j] = f64::from(a[i * 4 + j]);
        }
        m[i][4 + i] = 1.0;
    }
    for c in 0..4 {
        let mut p = c;
        for r in c + 1..4 {
            if m[r][c].abs() > m[p][c].abs() {
                p = r;
            }
        }
        m.swap(c, p);
        let piv = m[c][c];
        for j in 0..8 {
            m[c][j] /= piv;
        }
        for r in 0..4 {
            if r != c {
                let f = m[r][c];
                for j in 0..8 {
                    m[r][j] -= f * m[c][j];
                }
            }
        }
    }
    let mut out = [0.0f32; 16];
    for i in 0..4 {
        for j in 0..4 {
            out[i * 4 + j] = m[i][4 + j] as f32;
        }
    }
    out
}

impl TongueModel {
    /// Precomputes the element matrices, masses and muscle regions of `speaker`'s tongue.
    /// The speaker must be valid ([`Speaker::validate`]).
    pub fn new(speaker: &Speaker, p: &TissueParams) -> TongueModel {
        let x0 = &speaker.rest_nodes_mm;
        let mu = p.youngs_rest_kpa * 1e-3 / (2.0 * (1.0 + p.poisson)); // N/mm²
        let w = speaker.tongue_width_mm;
        let g = 1.0 / libm::sqrtf(3.0);
        let mut m = TongueModel {
            k: [[0.0; 64]; ELEMENTS],
            grad: [[[0.0; 2]; 4]; ELEMENTS],
            rest_local: [[[0.0; 2]; 4]; ELEMENTS],
            rest_area_mm2: [0.0; ELEMENTS],
            kappa: [[0.0; 4]; ELEMENTS],
            muscle_mask: [0; ELEMENTS],
            region_fraction: [[0.0; MUSCLES]; ELEMENTS],
            mass: [0.0; NODES],
            inv_mass: [0.0; NODES],
            damping: [0.0; NODES],
            floor_k: p.floor_stiffness_n_per_mm / FLOOR_NODES.len() as f32,
            gravity_n: [0.0; NODES],
            max_stiffening: p.youngs_max_kpa / p.youngs_rest_kpa,
            area_sweeps: p.area_sweeps,
            bulk_k: [f32::INFINITY; ELEMENTS],
        };
        // Natural coordinates of the corners, counter-clockwise.
        const XI: [[f32; 2]; 4] = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];
        let dn = |xi: f32, eta: f32| -> [[f32; 2]; 4] {
            let mut d = [[0.0; 2]; 4];
            for (a, c) in XI.iter().enumerate() {
                d[a] = [
                    0.25 * c[0] * (1.0 + c[1] * eta),
                    0.25 * c[1] * (1.0 + c[0] * xi),
                ];
            }
            d
        };
        // Gradients in x from gradients in ξ: J = Σ x_a ⊗ dN_a, dN/dx = J⁻ᵀ dN/dξ.
        let phys = |xe: &[[f32; 2]; 4], d: &[[f32; 2]; 4]| -> ([[f32; 2]; 4], f32) {
            let mut j = [[0.0f32; 2]; 2];
            for a in 0..4 {
                for r in 0..2 {
                    for c in 0..2 {
                        j[r][c] += xe[a][r] * d[a][c];
                    }
                }
            }
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            let mut out = [[0.0; 2]; 4];
            for a in 0..4 {
                // [dN/dx, dN/dy] = J^-T [dN/dξ, dN/dη]
                out[a][0] = (j[1][1] * d[a][0] - j[1][0] * d[a][1]) / det;
                out[a][1] = (-j[0][1] * d[a][0] + j[0][0] * d[a][1]) / det;
            }
            (out, det)
        };
        let mut total_area = 0.0;
        for e in 0..ELEMENTS {
            let ids = element_nodes(e);
            let xe = ids.map(|n| x0[n]);
            let area = polygon_area(&xe);
            total_area += area;
            m.rest_area_mm2[e] = area;
            if !p.exact_incompressibility {
                // Plane strain: ½ (λ + μ) W (ΔA)² / A₀ per element.
                let e_n = p.youngs_rest_kpa * 1e-3;
                let nu = p.poisson;
                let kappa = e_n * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)) + e_n / (2.0 * (1.0 + nu));
                m.bulk_k[e] = kappa * w / area;
            }
            let cx = [
                0.25 * (xe[0][0] + xe[1][0] + xe[2][0] + xe[3][0]),
                0.25 * (xe[0][1] + xe[1][1] + xe[2][1] + xe[3][1]),
            ];
            for a in 0..4 {
                m.rest_local[e][a] = [xe[a][0] - cx[0], xe[a][1] - cx[1]];
            }
            m.grad[e] = phys(&xe, &dn(0.0, 0.0)).0;
            // Plane strain, deviatoric part: σ = 2μ ε (Voigt: diag(2μ, 2μ, μ)). The bilinear
            // field is enriched by Taylor's incompatible bubble modes (QM6: 1 − ξ², 1 − η² per
            // component, gradients through the centre Jacobian scaled by det J₀ / det J so the
            // patch test passes), condensed out here, so that the coarse mesh bends without
            // the parasitic shear (shear locking) of plain 4-node elements.
            let d = [2.0 * mu, 2.0 * mu, mu];
            let (b0, det0) = {
                let (_, det0) = phys(&xe, &dn(0.0, 0.0));
                (jacobian_inv_t(&xe), det0)
            };
            let mut kuu = [0.0f32; 64];
            let mut kua = [0.0f32; 32];
            let mut kaa = [0.0f32; 16];
            for (xi, eta) in [(-g, -g), (g, -g), (g, g), (-g, g)] {
                let (b, det) = phys(&xe, &dn(xi, eta));
                // 6 "nodes": 4 corners, 2 bubbles; gradients in x, y.
                let mut gr = [[0.0f32; 2]; 6];
                gr[..4].copy_from_slice(&b);
                let scale = det0 / det;
                for (k, dxi) in [[-2.0 * xi, 0.0], [0.0, -2.0 * eta]].iter().enumerate() {
                    gr[4 + k] = [
                        scale * (b0[0][0] * dxi[0] + b0[0][1] * dxi[1]),
                        scale * (b0[1][0] * dxi[0] + b0[1][1] * dxi[1]),
                    ];
                }
                let s = w * det;
                let mut kfull = [[0.0f32; 12]; 12];
                for a in 0..6 {
                    for c in 0..6 {
                        let (bxa, bya) = (gr[a][0], gr[a][1]);
                        let (bxc, byc) = (gr[c][0], gr[c][1]);
                        // B_a^T D B_c, with B_a = [[bx,0],[0,by],[by,bx]]
                        kfull[2 * a][2 * c] = s * (d[0] * bxa * bxc + d[2] * bya * byc);
                        kfull[2 * a][2 * c + 1] = s * (d[2] * bya * bxc);
                        kfull[2 * a + 1][2 * c] = s * (d[2] * bxa * byc);
                        kfull[2 * a + 1][2 * c + 1] = s * (d[1] * bya * byc + d[2] * bxa * bxc);
                    }
                }
                for i in 0..8 {
                    for j in 0..8 {
                        kuu[i * 8 + j] += kfull[i][j];
                    }
                    for j in 0..4 {
                        kua[i * 4 + j] += kfull[i][8 + j];
                    }
                }
                for i in 0..4 {
                    for j in 0..4 {
                        kaa[i * 4 + j] += kfull[8 + i][8 + j];
                    }
                }
            }
            let kaa_inv = invert4(&kaa);
            let ke = &mut m.k[e];
            for i in 0..8 {
                for j in 0..8 {
                    let mut corr = 0.0;
                    for p in 0..4 {
                        for q in 0..4 {
                            corr += kua[i * 4 + p] * kaa_inv[p * 4 + q] * kua[j * 4 + q];
                        }
                    }
                    ke[i * 8 + j] = kuu[i * 8 + j] - corr;
                }
            }
            for a in 0..4 {
                let (p00, p01) = (ke[(2 * a) * 8 + 2 * a], ke[(2 * a) * 8 + 2 * a + 1]);
                let p11 = ke[(2 * a + 1) * 8 + 2 * a + 1];
                let half = 0.5 * (p00 + p11);
                let rad = libm::sqrtf(0.25 * (p00 - p11) * (p00 - p11) + p01 * p01);
                m.kappa[e][a] = half + rad;
            }
            for n in ids {
                m.mass[n] += 0.25 * area;
            }
        }
        // Lumped mass: the speaker's tongue mass spread over the mesh by area.
        let mass_ns2_per_mm = speaker.tongue_mass_kg * 1e-3;
        let total_mass_area = total_area;
        let c_node = p.damping_n_s_per_mm / NODES as f32;
        for n in 0..NODES {
            m.mass[n] *= mass_ns2_per_mm / total_mass_area;
            m.damping[n] = c_node;
            // mass in N·s²/mm × g in mm/s²
            m.gravity_n[n] = -m.mass[n] * p.gravity_m_s2 * 1e3;
            m.inv_mass[n] = if is_held(n) { 0.0 } else { 1.0 / m.mass[n] };
        }
        // Muscle regions: the share of each element's area that the reference model stiffens
        // with each muscle's activation.
        for e in 0..ELEMENTS {
            for mi in 0..MUSCLES {
                let phi = speaker.muscle_region[e][mi];
                m.region_fraction[e][mi] = phi;
                if phi > 0.0 {
                    m.muscle_mask[e] |= 1 << mi;
                }
            }
        }
        m
    }

    /// Stiffening factor of each element (see [`TongueModel::stiffening`]) under the muscles'
    /// mean fibre tensions `mean_force_n`, N.
    #[inline]
    pub fn stiffness(&self, mean_force_n: &[f32; MUSCLES]) -> [f32; ELEMENTS] {
        let mut stiff = [1.0f32; ELEMENTS];
        self.stiffening(mean_force_n, &mut stiff);
        stiff
    }

    /// Stage 2 of the plant's step, the tissue's part: gravity, the co-rotated elasticity of
    /// positions `x` with element stiffening `stiff`, the warm-start pressure `pressure` (N/mm)
    /// and the floor-of-mouth spring, whose anchors lie between the jaw's insertion (`jaw`)
    /// and the hyoid's (`lar`) as the floor nodes lie between them at rest (`rest`).
    #[inline]
    pub fn tissue_loads(
        &self,
        x: &[[f32; 2]; NODES],
        stiff: &[f32; ELEMENTS],
        pressure: &[f32; ELEMENTS],
        rest: &[[f32; 2]; NODES],
        jaw: &Rigid,
        lar: &Rigid,
    ) -> Loads {
        let mut l = Loads {
            force_n: [[0.0; 2]; NODES],
            stiffness_n_per_mm: [0.0; NODES],
        };
        let (f, kd) = (&mut l.force_n, &mut l.stiffness_n_per_mm);
        for n in 0..NODES {
            f[n][1] = self.gravity_n[n];
        }
        self.add_elastic(x, stiff, f, kd);
        self.add_pressure(x, pressure, f);
        for (i, &n) in FLOOR_NODES.iter().enumerate() {
            let w = (i + 1) as f32 / (COLS - 1) as f32;
            let a = jaw.apply(rest[n]);
            let b = lar.apply(rest[n]);
            let anchor = [a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1])];
            f[n][0] += self.floor_k * (anchor[0] - x[n][0]);
            f[n][1] += self.floor_k * (anchor[1] - x[n][1]);
            kd[n] += self.floor_k;
        }
        l
    }

    /// Stage 3 of the plant's step: the semi-implicit velocity update of the free nodes
    /// (diagonal backward Euler), `(m + dt c + dt² k) v⁺ = m v + dt f + dt² k v` with the
    /// loads' force `f` and diagonal stiffness bound `k`. Returns the update's diagonal.
    #[inline]
    pub fn update_velocities(
        &self,
        dt_s: f32,
        loads: &Loads,
        v: &mut [[f32; 2]; NODES],
    ) -> ImplicitStep {
        let dt = dt_s;
        let (f, kd) = (&loads.force_n, &loads.stiffness_n_per_mm);
        let mut out = ImplicitStep {
            dt_s,
            diagonal: [0.0; NODES],
        };
        let dia = &mut out.diagonal;
        for n in 0..NODES {
            if is_held(n) {
                continue;
            }
            let m = self.mass[n];
            let k2 = dt * dt * kd[n];
            let d = m + dt * self.damping[n] + k2;
            dia[n] = d;
            v[n][0] = ((m + k2) * v[n][0] + dt * f[n][0]) / d;
            v[n][1] = ((m + k2) * v[n][1] + dt * f[n][1]) / d;
        }
        out
    }

    /// Stage 6 of the plant's step, second half: projects the positions `x` back onto the
    /// elements' rest areas (incompressibility, compliant by the bulk stiffness times the
    /// stiffening `stiff`), keeping a node within `gap_mm[n]` of a wall along `wall_normal[n]`
    /// from being pushed into it, warm-started from and writing back the element pressures
    /// `pressure` (N/mm).
    #[inline]
    pub fn keep_areas(
        &self,
        dt_s: f32,
        stiff: &[f32; ELEMENTS],
        wall_normal: &[[f32; 2]; NODES],
        gap_mm: &mut [f32; NODES],
        x: &mut [[f32; 2]; NODES],
        pressure: &mut [f32; ELEMENTS],
    ) {
        let dt = dt_s;
        let mut impulse = [0.0f32; ELEMENTS];
        let mut compliance = [0.0f32; ELEMENTS];
        for e in 0..ELEMENTS {
            impulse[e] = pressure[e] * dt * dt;
            compliance[e] = 1.0 / (stiff[e] * self.bulk_k[e] * dt * dt);
        }
        self.project_areas(x, wall_normal, gap_mm, &compliance, &mut impulse);
        for (p, i) in pressure.iter_mut().zip(&impulse) {
            *p = i / (dt * dt);
        }
    }

    /// Stiffening factor of each element (≥ 1) from the mean fibre force of each muscle, N:
    /// `1 + Σ_m φ_m g_m min(F̄_m / k_m, 1)` over the muscles whose region covers the share `φ_m`
    /// of the element (the area average of the reference model's stiffened and unstiffened
    /// elements), capped at E_max / E_rest.
    pub fn stiffening(&self, mean_force_n: &[f32; MUSCLES], out: &mut [f32; ELEMENTS]) {
        let mut gain = [0.0f32; MUSCLES];
        for m in Muscle::ALL {
            let (k, g) = m.stiffening();
            gain[m.index()] = g * (mean_force_n[m.index()] / k).min(1.0);
        }
        for e in 0..ELEMENTS {
            let mut s = 1.0;
            if self.muscle_mask[e] != 0 {
                for (gi, phi) in gain.iter().zip(&self.region_fraction[e]) {
                    s += gi * phi;
                }
            }
            out[e] = s.min(self.max_stiffening);
        }
    }

    /// Adds the co-rotated elastic forces (N) on every node to `f` and each node's diagonal
    /// stiffness bound (N/mm) to `kdiag`, for positions `x` (mm) and element stiffening `s`.
    pub fn add_elastic(
        &self,
        x: &[[f32; 2]; NODES],
        s: &[f32; ELEMENTS],
        f: &mut [[f32; 2]; NODES],
        kdiag: &mut [f32; NODES],
    ) {
        for e in 0..ELEMENTS {
            let ids = ELEMENT_NODES[e];
            let xe = [x[ids[0]], x[ids[1]], x[ids[2]], x[ids[3]]];
            let cx = 0.25 * (xe[0][0] + xe[1][0] + xe[2][0] + xe[3][0]);
            let cy = 0.25 * (xe[0][1] + xe[1][1] + xe[2][1] + xe[3][1]);
            // Deformation gradient at the centre; its rotation by the 2D polar decomposition.
            let gr = &self.grad[e];
            let mut f00 = 0.0;
            let mut f01 = 0.0;
            let mut f10 = 0.0;
            let mut f11 = 0.0;
            for a in 0..4 {
                f00 += xe[a][0] * gr[a][0];
                f01 += xe[a][0] * gr[a][1];
                f10 += xe[a][1] * gr[a][0];
                f11 += xe[a][1] * gr[a][1];
            }
            let (rc, rs) = (f00 + f11, f10 - f01);
            let n2 = rc * rc + rs * rs;
            let (c, sn) = if n2 > 1e-24 {
                let inv = 1.0 / libm::sqrtf(n2);
                (rc * inv, rs * inv)
            } else {
                (1.0, 0.0)
            };
            // Displacement in the element's rotated frame: Rᵀ (x − x_c) − (X − X_c).
            let mut u = [0.0f32; 8];
            let rl = &self.rest_local[e];
            for a in 0..4 {
                let dx = xe[a][0] - cx;
                let dy = xe[a][1] - cy;
                u[2 * a] = c * dx + sn * dy - rl[a][0];
                u[2 * a + 1] = -sn * dx + c * dy - rl[a][1];
            }
            let k = &self.k[e];
            let se = s[e];
            // K is symmetric: accumulate column by column (element-wise, vectorisable).
            let mut fl = [0.0f32; 8];
            for (col, uj) in k.chunks_exact(8).zip(&u) {
                for (o, kij) in fl.iter_mut().zip(col) {
                    *o += kij * uj;
                }
            }
            let kap = &self.kappa[e];
            for a in 0..4 {
                let (fx, fy) = (fl[2 * a], fl[2 * a + 1]);
                let n = ids[a];
                // f = −s R K u
                f[n][0] -= se * (c * fx - sn * fy);
                f[n][1] -= se * (sn * fx + c * fy);
                kdiag[n] += se * kap[a];
            }
        }
    }

    /// Projects positions `x` so that every element keeps its rest area (Gauss–Seidel sweeps
    /// over the elements, mass-weighted). A node near a wall has the wall's unit normal in
    /// `wall_normal` (zero elsewhere) and its distance to the wall in `gap_mm`: the projection
    /// never moves it more than that distance toward the wall, so the projection cannot push
    /// the tongue into the palate or the teeth (only contact forces press it there). Returns
    /// the largest relative area error met in the last sweep.
    ///
    /// The multiplier of every element's correction is added to `impulse` (N·s²/mm): divided by
    /// dt² it is the element's pressure force coefficient (see [`TongueModel::add_pressure`]).
    ///
    /// `compliance` (per element, 1/(k_e dt²) in mm³/(N·s²), with `k_e` the element's bulk
    /// stiffness [`TongueModel::bulk_k`] times its stiffening; 0 for exact incompressibility) makes the
    /// constraint the compliant one of extended position-based dynamics (Macklin et al. 2016),
    /// whose multiplier converges to the backward-Euler bulk force; `impulse` enters holding
    /// the multiplier already applied this step (the warm start) and leaves holding the total.
    pub fn project_areas(
        &self,
        x: &mut [[f32; 2]; NODES],
        wall_normal: &[[f32; 2]; NODES],
        gap_mm: &mut [f32; NODES],
        compliance: &[f32; ELEMENTS],
        impulse: &mut [f32; ELEMENTS],
    ) -> f32 {
        let mut worst = 0.0f32;
        for sweep in 0..self.area_sweeps {
            let last = sweep + 1 == self.area_sweeps;
            for e in 0..ELEMENTS {
                let ids = ELEMENT_NODES[e];
                let p = [x[ids[0]], x[ids[1]], x[ids[2]], x[ids[3]]];
                // Shoelace area and its gradient ∂A/∂x_a = ½ perp(x_{a+1} − x_{a−1}).
                let d02 = [p[2][0] - p[0][0], p[2][1] - p[0][1]];
                let d13 = [p[3][0] - p[1][0], p[3][1] - p[1][1]];
                let area = 0.5 * (d02[0] * d13[1] - d02[1] * d13[0]);
                let c = area - self.rest_area_mm2[e];
                let grad = [
                    [-0.5 * d13[1], 0.5 * d13[0]],
                    [0.5 * d02[1], -0.5 * d02[0]],
                    [0.5 * d13[1], -0.5 * d13[0]],
                    [-0.5 * d02[1], 0.5 * d02[0]],
                ];
                let g13 = 0.25 * (d13[0] * d13[0] + d13[1] * d13[1]);
                let g02 = 0.25 * (d02[0] * d02[0] + d02[1] * d02[1]);
                let w = [
                    self.inv_mass[ids[0]],
                    self.inv_mass[ids[1]],
                    self.inv_mass[ids[2]],
                    self.inv_mass[ids[3]],
                ];
                let denom = (w[0] + w[2]) * g13 + (w[1] + w[3]) * g02;
                if denom > 0.0 {
                    let a = compliance[e];
                    let lam = (-c - a * impulse[e]) / (denom + a);
                    impulse[e] += lam;
                    for k in 0..4 {
                        let n = ids[k];
                        let wl = w[k] * lam;
                        let mut d = [wl * grad[k][0], wl * grad[k][1]];
                        let nw = wall_normal[n];
                        if nw[0] != 0.0 || nw[1] != 0.0 {
                            let toward = -(d[0] * nw[0] + d[1] * nw[1]);
                            if toward > gap_mm[n] {
                                let cut = toward - gap_mm[n].max(0.0);
                                d[0] += cut * nw[0];
                                d[1] += cut * nw[1];
                            }
                            gap_mm[n] += d[0] * nw[0] + d[1] * nw[1];
                        }
                        x[n][0] += d[0];
                        x[n][1] += d[1];
                    }
                }
                if last {
                    worst = worst.max((c / self.rest_area_mm2[e]).abs());
                }
            }
        }
        worst
    }

    /// Adds the pressure forces `p_e ∂A_e/∂x` (N) of the elements' incompressibility to `f`, with
    /// `p_e` (N/mm: pressure times width) from the previous step's projection. Applying them
    /// before the other forces are integrated lets the muscles feel the tissue's resistance to
    /// compression, so the projection only corrects what changed within the step.
    pub fn add_pressure(
        &self,
        x: &[[f32; 2]; NODES],
        p: &[f32; ELEMENTS],
        f: &mut [[f32; 2]; NODES],
    ) {
        for e in 0..ELEMENTS {
            let pe = p[e];
            if pe == 0.0 {
                continue;
            }
            let ids = element_nodes(e);
            for a in 0..4 {
                let next = x[ids[(a + 1) % 4]];
                let prev = x[ids[(a + 3) % 4]];
                f[ids[a]][0] += pe * 0.5 * (next[1] - prev[1]);
                f[ids[a]][1] += pe * 0.5 * (prev[0] - next[0]);
            }
        }
    }

    /// Total area of the tongue at positions `x`, mm².
    pub fn area_mm2(x: &[[f32; 2]; NODES]) -> f32 {
        (0..ELEMENTS)
            .map(|e| polygon_area(&element_nodes(e).map(|n| x[n])))
            .sum()
    }
}

/// Forces on the tongue's nodes for one mechanics step and the rotation-invariant bound of
/// each node's diagonal stiffness (elastic blocks, the floor spring, the fibres' transverse
/// stiffness), gathered by stage 2 of the plant's step.
#[derive(Clone, Copy, Debug)]
pub struct Loads {
    /// Force on each node, N.
    pub force_n: [[f32; 2]; NODES],
    /// Diagonal stiffness bound of each node, N/mm.
    pub stiffness_n_per_mm: [f32; NODES],
}

/// The semi-implicit velocity update of one mechanics step, as the later stages see it: the
/// step and each free node's diagonal `d = m + dt c + dt² k` (N·s²/mm; 0 for held nodes).
#[derive(Clone, Copy, Debug)]
pub struct ImplicitStep {
    /// The mechanics step, s.
    pub dt_s: f32,
    /// Diagonal of each node's update, N·s²/mm.
    pub diagonal: [f32; NODES],
}

/// Stage 1 of the plant's step: the nodes the articulators hold follow them, the insertion
/// column with the jaw's motion `jaw` and the root node with the hyoid's `lar`, from their rest
/// positions `rest`; their velocities `v` (mm/s) are the move over `dt_s`.
#[inline]
pub fn hold_nodes(
    rest: &[[f32; 2]; NODES],
    jaw: &Rigid,
    lar: &Rigid,
    dt_s: f32,
    x: &mut [[f32; 2]; NODES],
    v: &mut [[f32; 2]; NODES],
) {
    let dt = dt_s;
    for r in 0..ROWS {
        let n = r * COLS;
        let p = jaw.apply(rest[n]);
        v[n] = [(p[0] - x[n][0]) / dt, (p[1] - x[n][1]) / dt];
        x[n] = p;
    }
    let p = lar.apply(rest[HYOID_NODE]);
    v[HYOID_NODE] = [
        (p[0] - x[HYOID_NODE][0]) / dt,
        (p[1] - x[HYOID_NODE][1]) / dt,
    ];
    x[HYOID_NODE] = p;
}

/// The air's load on the tongue surface: the pressure `pressure_pa` (Pa, above atmospheric) of
/// the cavity behind the tract's narrowest constriction pushes the surface that faces that
/// cavity into the tongue, along the surface's normal. The plant is a midsagittal slab, so the
/// surface it loads is each segment's length times `width_mm`, the breadth of the tongue the
/// air presses on (see [`crate::plant::Plant::set_air_pressure`]); each segment's force,
/// `p · length · width`, is shared equally by its two end nodes, so a node carries half of each
/// neighbouring segment (its share of surface).
///
/// The cavity is the one behind the closure: the surface from the rearmost surface node that
/// touches the outer wall (`wall_contact`, indexed by [`crate::speaker::OUTLINE`]) to the root;
/// without contact (the tract closed or narrowed at the lips or by the tip off the wall), the
/// whole surface from tip to root. Adds to `force_n` (N); `pressure_pa` 0 adds nothing.
///
/// Sign: the surface runs from the tip to the root, so the vector `(d_y, −d_x)` of a segment
/// `d` points out of the tongue into the air; the air's force is opposite to it.
#[inline]
pub fn air_loads(
    x: &[[f32; 2]; NODES],
    wall_contact: &[bool],
    pressure_pa: f32,
    width_mm: f32,
    force_n: &mut [[f32; 2]; NODES],
) {
    if pressure_pa == 0.0 {
        return;
    }
    // Surface node i is outline entry i + COLS − 1 (the outline's anterior row comes first).
    let first = (0..ROWS)
        .rev()
        .find(|&i| wall_contact.get(i + COLS - 1).copied().unwrap_or(false))
        .unwrap_or(0);
    // N per mm² of segment vector: Pa is 1e-6 N/mm², half to each end node.
    let q = 0.5 * pressure_pa * 1e-6 * width_mm;
    for i in first..ROWS - 1 {
        let (a, b) = (SURFACE[i], SURFACE[i + 1]);
        let d = [x[b][0] - x[a][0], x[b][1] - x[a][1]];
        let f = [-q * d[1], q * d[0]];
        for n in [a, b] {
            force_n[n][0] += f[0];
            force_n[n][1] += f[1];
        }
    }
}

/// Pulls each element's warm-start pressure toward the mean of its edge neighbours by `beta`:
/// damps the checkerboard pressure mode of one-pressure-per-quad incompressibility (Q1/P0),
/// which no displacement sees but which the warm start would otherwise carry from step to step.
pub fn smooth_pressure(p: &mut [f32; ELEMENTS], beta: f32) {
    if beta <= 0.0 {
        return;
    }
    const EC: usize = COLS - 1;
    let old = *p;
    for e in 0..ELEMENTS {
        let (r, c) = (e / EC, e % EC);
        let mut sum = 0.0;
        let mut n = 0.0;
        if r > 0 {
            sum += old[e - EC];
            n += 1.0;
        }
        if r + 1 < ROWS - 1 {
            sum += old[e + EC];
            n += 1.0;
        }
        if c > 0 {
            sum += old[e - 1];
            n += 1.0;
        }
        if c + 1 < EC {
            sum += old[e + 1];
            n += 1.0;
        }
        p[e] = old[e] + beta * (sum / n - old[e]);
    }
}

/// Stage 6 of the plant's step, first half: every free node moves by `dt_s v`.
#[inline]
pub fn advance_positions(dt_s: f32, x: &mut [[f32; 2]; NODES], v: &[[f32; 2]; NODES]) {
    for n in 0..NODES {
        if !is_held(n) {
            x[n][0] += dt_s * v[n][0];
            x[n][1] += dt_s * v[n][1];
        }
    }
}

/// The end of the plant's step: each free node's velocity takes up what the projections did
/// to its position since it was `moved` ([`advance_positions`]), over `dt_s`.
#[inline]
pub fn correct_velocities(
    moved: &[[f32; 2]; NODES],
    x: &[[f32; 2]; NODES],
    dt_s: f32,
    v: &mut [[f32; 2]; NODES],
) {
    for n in 0..NODES {
        if !is_held(n) {
            v[n][0] += (x[n][0] - moved[n][0]) / dt_s;
            v[n][1] += (x[n][1] - moved[n][1]) / dt_s;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::speaker::ROWS;

    /// The air's force on the surface is the pressure times the surface it loads (its chord
    /// times the width, for the straight parts), into the tongue; nothing without pressure.
    #[test]
    fn the_air_pushes_the_surface_behind_the_closure_into_the_tongue() {
        let s = Speaker::generic_male();
        let x = s.rest_nodes_mm;
        let outline = crate::speaker::OUTLINE.len();
        let mut none = [[0.0f32; 2]; NODES];
        air_loads(&x, &[false; 64][..outline], 0.0, 35.0, &mut none);
        assert!(none.iter().all(|f| *f == [0.0, 0.0]));

        // Contact at surface node 6: only it and the nodes behind it are loaded.
        let mut wall = [false; 64];
        wall[6 + COLS - 1] = true;
        let mut f = [[0.0f32; 2]; NODES];
        air_loads(&x, &wall[..outline], 800.0, 35.0, &mut f);
        for (i, &n) in SURFACE.iter().enumerate() {
            let loaded = f[n] != [0.0, 0.0];
            assert_eq!(loaded, i >= 6, "surface node {i}");
        }
        // The sum is p · w · (the chord from node 6 to the root, turned into the tongue).
        let (a, b) = (x[SURFACE[6]], x[SURFACE[ROWS - 1]]);
        let q = 800.0e-6 * 35.0;
        let want = [-q * (b[1] - a[1]), q * (b[0] - a[0])];
        let sum = f
            .iter()
            .fold([0.0f32; 2], |s, v| [s[0] + v[0], s[1] + v[1]]);
        for k in 0..2 {
            assert!((sum[k] - want[k]).abs() < 1e-5, "{sum:?} vs {want:?}");
        }
        // The dorsum is pushed down (into the tongue), the root forward.
        let dorsum = f[SURFACE[7]];
        let root = f[SURFACE[ROWS - 2]];
        assert!(dorsum[1] < 0.0, "dorsum {dorsum:?}");
        assert!(root[0] > 0.0, "root {root:?}");
    }

    fn model() -> (Speaker, TongueModel) {
        let s = Speaker::generic_male();
        let m = TongueModel::new(&s, &TissueParams::default());
        (s, m)
    }

    #[test]
    fn mass_totals_the_speaker_mass() {
        let (s, m) = model();
        let total: f32 = m.mass.iter().sum();
        assert!((total - s.tongue_mass_kg * 1e-3).abs() < 1e-8);
    }

    #[test]
    fn rigid_motion_gives_no_force() {
        let (s, m) = model();
        let (c, sn) = (libm::cosf(0.3), libm::sinf(0.3));
        let mut x = s.rest_nodes_mm;
        for p in x.iter_mut() {
            *p = [c * p[0] - sn * p[1] + 7.0, sn * p[0] + c * p[1] - 3.0];
        }
        let mut f = [[0.0; 2]; NODES];
        let mut kd = [0.0; NODES];
        m.add_elastic(&x, &[1.0; ELEMENTS], &mut f, &mut kd);
        let worst = f.iter().flatten().fold(0.0f32, |a, v| a.max(v.abs()));
        assert!(worst < 1e-4, "{worst}");
    }

    #[test]
    fn stretch_is_resisted() {
        let (s, m) = model();
        let mut x = s.rest_nodes_mm;
        for p in x.iter_mut() {
            p[0] *= 1.05;
        }
        let mut f = [[0.0; 2]; NODES];
        let mut kd = [0.0; NODES];
        m.add_elastic(&x, &[1.0; ELEMENTS], &mut f, &mut kd);
        // The work of the elastic forces on the stretch is negative (restoring).
        let work: f32 = (0..NODES)
            .map(|n| f[n][0] * (x[n][0] - s.rest_nodes_mm[n][0]))
            .sum();
        assert!(work < 0.0);
    }

    #[test]
    fn projection_restores_element_areas() {
        let (s, m) = model();
        let mut x = s.rest_nodes_mm;
        for (n, p) in x.iter_mut().enumerate() {
            if !is_held(n) {
                p[0] += 0.01 * (p[0] - 60.0);
                p[1] += 0.01 * (p[1] - 80.0);
            }
        }
        let a0 = TongueModel::area_mm2(&s.rest_nodes_mm);
        let mut worst = [0.0; 6];
        for w in worst.iter_mut() {
            *w = m.project_areas(
                &mut x,
                &[[0.0; 2]; NODES],
                &mut [0.0; NODES],
                &[0.0; ELEMENTS],
                &mut [0.0; ELEMENTS],
            );
        }
        let total = (TongueModel::area_mm2(&x) - a0).abs() / a0;
        // Gauss–Seidel converges: the worst element error shrinks, the total area is kept.
        assert!(worst[5] < 0.25 * worst[0], "{worst:?}");
        assert!(total < 5e-3, "{total}");
    }

    #[test]
    fn muscle_regions_follow_the_reference_model() {
        let (_, m) = model();
        let area = |mu: Muscle, e: usize| m.region_fraction[e][mu.index()];
        // Every stiffening muscle has a region; IL, which stiffens nothing in the reference
        // model, has none.
        for mu in Muscle::ALL {
            let total: f32 = (0..ELEMENTS).map(|e| area(mu, e)).sum();
            if mu.stiffening().1 > 0.0 {
                assert!(total > 0.5, "{mu} has no region ({total})");
            } else {
                assert_eq!(total, 0.0, "{mu}");
            }
        }
        // GGP fills element rows 2 to 7 across the whole thickness, GGA rows 8 to 13.
        for r in 0..ROWS - 1 {
            for c in 0..COLS - 1 {
                let e = r * (COLS - 1) + c;
                let ggp = if (2..=7).contains(&r) { 1.0 } else { 0.0 };
                let gga = if (8..=13).contains(&r) { 1.0 } else { 0.0 };
                assert!((area(Muscle::Ggp, e) - ggp).abs() < 1e-3, "GGP element {e}");
                assert!((area(Muscle::Gga, e) - gga).abs() < 1e-3, "GGA element {e}");
                // The bands of HYO, STY, SL and VER lie in the outer half (reference columns 7
                // to 12), none in the inner half, and cover only part of an element there
                // except for VER's five of six columns.
                for mu in [Muscle::Hyo, Muscle::Sty, Muscle::Sl] {
                    let a = area(mu, e);
                    assert!(
                        if c == 0 { a == 0.0 } else { a < 0.7 },
                        "{mu} element {e}: {a}"
                    );
                }
            }
        }
    }
}
