//! The plant: tongue, muscles, contact and the commanded articulators, stepped together, and the
//! geometry that turns their shape into an area function.
//!
//! One [`Plant::step`] advances one control frame (a duration fixed at construction, about 1 ms)
//! under one [`MotorCommand`]. The articulators ([`crate::articulators`]) follow every frame;
//! the tongue mechanics and the grid measurement run at their own fixed step
//! [`PlantParams::mechanics_step_s`] (2 ms by default: on every second 1 ms frame; on the frame
//! between, only the lips and the velopharyngeal port of the area function follow; a frame
//! longer than the step is split into sub-steps). Each mechanics step:
//!
//! 1. moves the held tongue nodes with the articulators (the insertion column with the jaw, the
//!    root node with the hyoid);
//! 2. gathers the forces on the free nodes: co-rotated elasticity with activation stiffening
//!    ([`crate::tongue`]), gravity, the floor-of-mouth spring, and the incompressibility
//!    pressure of the previous step (warm start);
//! 3. updates velocities semi-implicitly:
//!    `(m + dt c + dt² k_i) v⁺ = m v + dt f + dt² k_i v`, with `c` the tissue damping and `k_i` a
//!    rotation-invariant bound of the node's diagonal stiffness (elastic blocks, the floor
//!    spring, and each tensed fibre's transverse stiffness T/l): a diagonal (Jacobi)
//!    backward-Euler term that leaves every equilibrium unchanged and keeps the explicit
//!    couplings stable at the 2 ms step for every stiffness up to 250 kPa;
//! 4. finds each fibre's tension by backward Euler along its own length: with the other forces
//!    applied the fibre would lengthen at `s₀`; its tension `F` acts on the free nodes through
//!    `g = ∂l/∂x` (a fibre point between two nodes passes its share to each), so the end-of-step
//!    rate solves the scalar equation
//!    `s = s₀ − dt Σ|g_i|²/m_i · F(l + dt s, s)` ([`LambdaModel::implicit_force`], a bracketed
//!    Newton iteration warm-started from the last step), fibre after fibre;
//! 5. resolves contact of the tongue outline with the outer wall (upper incisor, palate, velum,
//!    pharynx) and the lower incisor (a solid, closed across its root) node by node along the
//!    wall normal, with a linearised backward-Euler Marhefka–Orin penalty ([`crate::contact`])
//!    and optional friction; a broad phase skips nodes that cannot have reached a wall since a
//!    full search last found them far from it (by how far the node's judged position and the
//!    incisor have moved since, not by the node's velocity, which misses what the
//!    incompressibility projection and the jaw's held nodes do to it);
//! 6. advances positions, projects them back onto the per-element rest areas
//!    (incompressibility; a node near a wall is never pushed into it), corrects the velocities
//!    by the projection over `dt`, and keeps the projection's multipliers as the next step's
//!    pressure;
//! 7. caps the penetration: a node that ends the step more than 0.5 mm inside a wall (after an
//!    abrupt command) is put back to that depth.
//!
//! After the frame the state is checked: a non-finite value rolls the plant back to the last
//! good frame, freezes it there, raises [`Fault::NonFinite`] and asks for silence
//! ([`Plant::silenced`]). The geometry ([`crate::geometry`]) measures the tract after every
//! mechanics step. Nothing in `step` allocates, panics or returns an error: all checks happen
//! in [`Plant::new`].
//!
//! Cost, measured by `scripts/callgrind-budget.sh plant 800` (a gate in CI): about 33.5 M
//! instructions per simulated second (760 per audio sample at 44.1 kHz) for plant and geometry
//! together. The plant is 28 KB (its state, [`PlantState`], 1.8 KB): the fibres' points and
//! nodes sit in shared pools rather than in per-fibre arrays of the longest chain's size.
//!
//! Units: mm, s, N; λ in mm, angles in degrees, port area in cm².

use core::fmt;

use crate::area::AreaFunction;
use crate::articulators::{Articulator, ArticulatorParams, Articulators, Rigid};
use crate::command::MotorCommand;
use crate::contact::{self, ContactParams};
use crate::geometry::{Geometry, GridError, GridParams, Tract};
use crate::muscle::{FIBRE_SOLVER_STEPS, LambdaModel, MUSCLES, Muscle, PerMuscle};
use crate::speaker::{
    Anchor, COLS, ELEMENTS, HYOID_NODE, MAX_CHAIN, MAX_CONTOUR, MAX_FIBRES, NODES, OUTLINE, ROWS,
    SURFACE, Speaker, SpeakerError,
};
use crate::tongue::{FLOOR_NODES, TissueParams, TongueModel, is_held};

/// Number of nodes in the tongue outline ([`OUTLINE`]).
pub const OUTLINE_LEN: usize = OUTLINE.len();

/// Parameters of the plant, fixed at construction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantParams {
    /// Duration of one control frame, s. Default 0.001. Must be in (0, 0.02].
    pub frame_s: f32,
    /// Step of the tongue mechanics, s, in (0, 0.002]. Default 0.002. A frame longer than
    /// this is divided into equal sub-steps no longer than it; a frame shorter than it (the
    /// step must then be a whole number of frames) runs the mechanics and measures the grid on
    /// every n-th frame; the articulators, the lip tube and the velopharyngeal port follow
    /// every frame.
    pub mechanics_step_s: f32,
    /// Rest λ of every fibre above its rest length, mm: how far a quiet muscle can be stretched
    /// by the others (or by gravity) before its stretch reflex resists. Default 3: the rest
    /// posture, sagging about 1.2 mm under gravity, is then truly silent, and an agonist is
    /// not held back by antagonists that its first few millimetres of movement stretch. The
    /// margin fades linearly to 0 toward either end of a muscle's λ range, so that the range
    /// itself stays the reference model's: full activation (−20 mm) sets the longest fibre's λ
    /// 20 mm below its rest length.
    pub rest_lambda_margin_mm: f32,
    /// Tongue tissue.
    pub tissue: TissueParams,
    /// λ model of the muscles.
    pub lambda: LambdaModel,
    /// Contact penalty and friction.
    pub contact: ContactParams,
    /// Ranges and dynamics of jaw, lips, velum and larynx.
    pub articulators: ArticulatorParams,
    /// Semi-polar grid.
    pub grid: GridParams,
}

impl Default for PlantParams {
    fn default() -> Self {
        PlantParams {
            frame_s: 0.001,
            mechanics_step_s: 0.002,
            rest_lambda_margin_mm: 3.0,
            tissue: TissueParams::default(),
            lambda: LambdaModel::default(),
            contact: ContactParams::default(),
            articulators: ArticulatorParams::default(),
            grid: GridParams::default(),
        }
    }
}

/// What the plant's guard saw.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fault {
    /// A command field was NaN or infinite; the previous value was kept.
    NonFiniteCommand,
    /// The state became non-finite; the plant rolled back to the last good frame.
    NonFinite,
}

/// Why a plant could not be built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlantError {
    /// The speaker is inconsistent.
    Speaker(SpeakerError),
    /// The grid does not fit the speaker.
    Grid(GridError),
    /// A parameter is out of range.
    Param {
        /// Which parameter.
        name: &'static str,
        /// Its value.
        value: f32,
    },
}

impl fmt::Display for PlantError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlantError::Speaker(e) => write!(f, "{e}"),
            PlantError::Grid(e) => write!(f, "{e}"),
            PlantError::Param { name, value } => {
                write!(f, "plant parameter {name} = {value} is out of range")
            }
        }
    }
}

impl core::error::Error for PlantError {}

/// Everything that changes from step to step. Plain data: copying it is a snapshot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantState {
    /// Tongue node positions, mm.
    pub x: [[f32; 2]; NODES],
    /// Tongue node velocities, mm/s.
    pub v: [[f32; 2]; NODES],
    /// Jaw, lips, velum, larynx.
    pub art: Articulators,
    /// Tension of each fibre, N.
    pub fibre_force_n: [f32; MAX_FIBRES],
    /// Rate of length of each fibre at the end of the last sub-step, mm/s (the warm start of
    /// its implicit tension).
    pub fibre_rate_mm_s: [f32; MAX_FIBRES],
    /// Contact force on each outline node, N.
    pub contact_force_n: [f32; OUTLINE_LEN],
    /// Whether each outline node touches the outer wall (palate, velum, pharynx, upper incisor).
    pub contact_wall: [bool; OUTLINE_LEN],
    /// Whether each outline node touches the lower incisor.
    pub contact_incisor: [bool; OUTLINE_LEN],
    /// Incompressibility pressure of each element (pressure × width), N/mm.
    pub pressure_n_per_mm: [f32; ELEMENTS],
    /// Deepest penetration in the last frame, mm.
    pub max_penetration_mm: f32,
    /// Frames since the last mechanics step.
    phase: u32,
    /// Lower bound of each outline node's distance beyond the contact band to the outer wall
    /// and to the lower incisor, mm, as of its last query (≤ 0: query it this sub-step).
    slack_mm: [[f32; 2]; OUTLINE_LEN],
    /// Where each outline node's contact was last judged (its predicted position), mm.
    judged_mm: [[f32; 2]; OUTLINE_LEN],
    /// The jaw's motion at the last mechanics step: how far the incisor has moved since.
    last_jaw: Rigid,
    /// Search hints: nearest outer-wall and lower-incisor segment per outline node.
    hints: [[u8; 2]; OUTLINE_LEN],
    /// The last command, clamped.
    cmd: MotorCommand,
    /// Simulated time, s.
    pub time_s: f64,
}

/// The biomechanical plant and its geometry. See the module documentation.
#[derive(Clone, Debug)]
pub struct Plant {
    speaker: Speaker,
    params: PlantParams,
    model: TongueModel,
    geometry: Geometry,
    substeps: u32,
    /// Frames per mechanics step (1 when the frame holds one or more sub-steps).
    every: u32,
    dt_s: f32,

    /// Rest length of each fibre, mm.
    fibre_rest_mm: [f32; MAX_FIBRES],
    /// Fibre rest length over its muscle's longest fibre.
    fibre_ratio: [f32; MAX_FIBRES],
    /// The mesh nodes the fibres act on, fibre after fibre, each fibre's own once.
    fibre_nodes: [u8; FIBRE_NODE_POOL],
    /// Each fibre's nodes in `fibre_nodes`: `[first, count]`.
    fibre_node_span: [[u8; 2]; MAX_FIBRES],
    /// The fibres' points, fibre after fibre in chain order.
    fibre_points: [PointSlots; FIBRE_POINT_POOL],
    /// Each fibre's points in `fibre_points`: `[first, count]`.
    fibre_point_span: [[u8; 2]; MAX_FIBRES],
    /// ρ of each fibre (muscle ρ × fibre strength), N.
    fibre_rho_n: [f32; MAX_FIBRES],
    /// Number of fibres per muscle.
    fibres_per_muscle: PerMuscle<f32>,
    /// [`LambdaModel::max_shortening_rate`], 1/s.
    shortening_limit: f32,
    /// The lower incisor at the rest jaw, reversed and closed across its root (air on the left).
    incisor_wall: [[f32; 2]; MAX_CONTOUR + 1],
    /// Outer wall for contact: the upper incisor's labial face, then [`Speaker::outer_wall`].
    outer_contact: [[f32; 2]; 2 * MAX_CONTOUR],
    outer_len: usize,
    incisor_len: usize,
    state: PlantState,
    good: PlantState,
    /// Per-fibre geometry of the current sub-step (scratch, rewritten every sub-step).
    scratch: [FibreGeom; MAX_FIBRES],
    /// ∂l/∂x of each fibre at each of its nodes, laid out as `fibre_nodes` (scratch).
    fibre_grad: [[f32; 2]; FIBRE_NODE_POOL],
    tract: Tract,
    area: AreaFunction,
    /// The tongue moved since the grid was last measured ([`Plant::step_unmeasured`]).
    grid_stale: bool,
    fault: Option<Fault>,
    silenced: bool,
}

#[inline]
fn sub(a: [f32; 2], b: [f32; 2]) -> [f32; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

#[inline]
fn norm(a: [f32; 2]) -> f32 {
    libm::sqrtf(a[0] * a[0] + a[1] * a[1])
}

fn clamp_or(v: f32, range: [f32; 2], prev: f32, bad: &mut bool) -> f32 {
    if v.is_finite() {
        v.clamp(range[0], range[1])
    } else {
        *bad = true;
        prev
    }
}

impl Plant {
    /// A plant for `speaker` at rest. Validates the speaker and every parameter.
    pub fn new(speaker: &Speaker, params: PlantParams) -> Result<Plant, PlantError> {
        speaker.validate().map_err(PlantError::Speaker)?;
        let check = |name: &'static str, value: f32, lo: f32, hi: f32| {
            if value.is_finite() && value > lo && value <= hi {
                Ok(())
            } else {
                Err(PlantError::Param { name, value })
            }
        };
        check("frame_s", params.frame_s, 0.0, 0.02)?;
        check("mechanics_step_s", params.mechanics_step_s, 0.0, 0.002)?;
        check(
            "rest_lambda_margin_mm",
            params.rest_lambda_margin_mm + 1.0,
            0.0,
            21.0,
        )?;
        let t = &params.tissue;
        check("youngs_rest_kpa", t.youngs_rest_kpa, 0.0, 1e4)?;
        check(
            "youngs_max_kpa",
            t.youngs_max_kpa,
            t.youngs_rest_kpa * 0.999,
            1e4,
        )?;
        check("poisson", t.poisson, -0.99, 0.4999)?;
        check("damping_n_s_per_mm", t.damping_n_s_per_mm, 0.0, 100.0)?;
        check("gravity_m_s2", t.gravity_m_s2 + 1.0, 0.0, 101.0)?;
        check(
            "floor_stiffness_n_per_mm",
            t.floor_stiffness_n_per_mm + 1.0,
            0.0,
            1e3,
        )?;
        check("area_sweeps", t.area_sweeps as f32 + 1.0, 0.5, 17.0)?;
        check("pressure_smoothing", t.pressure_smoothing + 1.0, 0.0, 2.0)?;
        let l = &params.lambda;
        check("lambda c_per_mm", l.c_per_mm, 0.0, 10.0)?;
        check("lambda mu_s", l.mu_s + 1.0, 0.0, 2.0)?;
        check("lambda saturation_n", l.saturation_n, 0.0, 1e3)?;
        let c = &params.contact;
        check("contact alpha", c.alpha, 0.0, 1e5)?;
        check("contact mu", c.mu + 1.0, 0.0, 1e4)?;
        check("contact n", c.n, 0.0, 2.0)?;
        check("contact friction", c.friction + 1.0, 0.0, 11.0)?;
        let a = &params.articulators;
        for art in Articulator::ALL {
            let r = a.range(art);
            if !(r[0].is_finite() && r[1].is_finite() && r[0] <= r[1]) {
                return Err(PlantError::Param {
                    name: art.name(),
                    value: r[0],
                });
            }
        }
        for tau in a.tau_s {
            check("articulator tau_s", tau, 1e-4, 10.0)?;
        }
        check("lip_mass_kg", a.lip_mass_kg, 0.0, 1.0)?;
        check("lip_contact_mm", a.lip_contact_mm, 0.0, 100.0)?;
        if a.velum_cm2[0] < 0.0 {
            return Err(PlantError::Param {
                name: "velum_cm2",
                value: a.velum_cm2[0],
            });
        }
        let geometry = Geometry::new(speaker, params.grid).map_err(PlantError::Grid)?;
        let (substeps, every) = if params.frame_s >= params.mechanics_step_s * 0.9999 {
            let n = libm::ceilf(params.frame_s / params.mechanics_step_s - 1e-4).max(1.0);
            (n as u32, 1u32)
        } else {
            let every = libm::roundf(params.mechanics_step_s / params.frame_s);
            if (every * params.frame_s - params.mechanics_step_s).abs()
                > 1e-4 * params.mechanics_step_s
            {
                return Err(PlantError::Param {
                    name: "mechanics_step_s (not a whole number of frames)",
                    value: params.mechanics_step_s,
                });
            }
            (1, every as u32)
        };
        let dt_s = params.frame_s * every as f32 / substeps as f32;
        let model = TongueModel::new(speaker, &params.tissue);

        let x0 = speaker.rest_nodes_mm;
        let mut fibre_rest_mm = [0.0; MAX_FIBRES];
        let mut longest = [0.0f32; MUSCLES];
        let mut fibres_per_muscle = [0.0; MUSCLES];
        let mut fibre_rho_n = [0.0; MAX_FIBRES];
        let mut fibre_nodes = [0u8; FIBRE_NODE_POOL];
        let mut fibre_node_span = [[0u8; 2]; MAX_FIBRES];
        let mut fibre_points = [PointSlots::EMPTY; FIBRE_POINT_POOL];
        let mut fibre_point_span = [[0u8; 2]; MAX_FIBRES];
        let (mut node_end, mut point_end) = (0usize, 0usize);
        for (k, f) in speaker.fibres().iter().enumerate() {
            let pts = f.points();
            let mut len = 0.0;
            if let Some(p) = speaker.anchor_mm(f.anchor) {
                len += norm(sub(pts[0].at(&x0), p));
            }
            for w in pts.windows(2) {
                len += norm(sub(w[1].at(&x0), w[0].at(&x0)));
            }
            // The nodes the fibre acts on, each once, and its points' slots among them.
            let too_many = PlantError::Speaker(SpeakerError::TooManyFibres);
            if point_end + pts.len() > FIBRE_POINT_POOL {
                return Err(too_many);
            }
            let first = node_end;
            for (i, p) in pts.iter().enumerate() {
                let mut slot = [0u8; 2];
                for (j, n) in [p.a, p.b].into_iter().enumerate() {
                    let s = match fibre_nodes[first..node_end].iter().position(|&q| q == n) {
                        Some(s) => s,
                        None if node_end < FIBRE_NODE_POOL => {
                            fibre_nodes[node_end] = n;
                            node_end += 1;
                            node_end - 1 - first
                        }
                        None => return Err(too_many),
                    };
                    slot[j] = s as u8;
                }
                fibre_points[point_end + i] = PointSlots {
                    a: p.a,
                    b: p.b,
                    slot,
                    w: p.w(),
                };
            }
            fibre_node_span[k] = [first as u8, (node_end - first) as u8];
            fibre_point_span[k] = [point_end as u8, pts.len() as u8];
            point_end += pts.len();
            if len.is_nan() || len <= 1.0 {
                return Err(PlantError::Speaker(SpeakerError::BadFibre { fibre: k }));
            }
            fibre_rest_mm[k] = len;
            let m = f.muscle.index();
            longest[m] = longest[m].max(len);
            fibres_per_muscle[m] += 1.0;
            fibre_rho_n[k] = speaker.fibre_rho_n[m] * f.strength;
        }
        let mut fibre_ratio = [0.0; MAX_FIBRES];
        for (k, f) in speaker.fibres().iter().enumerate() {
            fibre_ratio[k] = fibre_rest_mm[k] / longest[f.muscle.index()];
        }
        // Contact walls, each with the air on its left. The lower incisor: the whole tooth
        // reversed (lingual face up to the edge, then the labial face down), so the tongue meets
        // its edge from any side, and closed across its root into a solid: a tongue node below
        // the root is outside it, and the tooth moving with the jaw meets it continuously
        // rather than swallowing it from an open end. The outer wall: the upper incisor's
        // labial face down to the edge, then the outer wall proper (lingual face, palate,
        // velum, pharynx).
        let li = speaker.lower_incisor.points();
        let mut incisor_wall = [[0.0; 2]; MAX_CONTOUR + 1];
        for (i, p) in li.iter().rev().enumerate() {
            incisor_wall[i] = *p;
        }
        incisor_wall[li.len()] = incisor_wall[0];
        let incisor_len = li.len() + 1;
        let labial = speaker.upper_incisor_labial.points();
        let outer = speaker.outer_wall.points();
        let mut outer_contact = [[0.0; 2]; 2 * MAX_CONTOUR];
        let mut outer_len = 0;
        for p in labial[..labial.len() - 1].iter().chain(outer) {
            outer_contact[outer_len] = *p;
            outer_len += 1;
        }
        let mut hints = [[0u8; 2]; OUTLINE_LEN];
        for (i, &n) in OUTLINE.iter().enumerate() {
            hints[i] = [
                contact::nearest_segment(&outer_contact[..outer_len], x0[n]) as u8,
                contact::nearest_segment(&incisor_wall[..incisor_len], x0[n]) as u8,
            ];
        }
        let cmd = MotorCommand::rest(speaker);
        let state = PlantState {
            x: x0,
            v: [[0.0; 2]; NODES],
            art: Articulators::rest(cmd.lip_aperture_mm),
            fibre_force_n: [0.0; MAX_FIBRES],
            fibre_rate_mm_s: [0.0; MAX_FIBRES],
            contact_force_n: [0.0; OUTLINE_LEN],
            contact_wall: [false; OUTLINE_LEN],
            contact_incisor: [false; OUTLINE_LEN],
            pressure_n_per_mm: [0.0; ELEMENTS],
            max_penetration_mm: 0.0,
            phase: 0,
            slack_mm: [[0.0; 2]; OUTLINE_LEN],
            judged_mm: OUTLINE.map(|n| x0[n]),
            last_jaw: Articulators::rest(cmd.lip_aperture_mm).jaw_motion(speaker.condyle_mm),
            hints,
            cmd,
            time_s: 0.0,
        };
        let mut plant = Plant {
            speaker: speaker.clone(),
            params,
            model,
            geometry,
            substeps,
            every,
            dt_s,

            fibre_rest_mm,
            fibre_ratio,
            fibre_nodes,
            fibre_node_span,
            fibre_points,
            fibre_point_span,
            fibre_rho_n,
            fibres_per_muscle,
            shortening_limit: params.lambda.max_shortening_rate(),
            incisor_wall,
            outer_contact,
            outer_len,
            incisor_len,
            state,
            good: state,
            scratch: [FibreGeom::EMPTY; MAX_FIBRES],
            fibre_grad: [[0.0; 2]; FIBRE_NODE_POOL],
            tract: Tract::default(),
            area: AreaFunction::uniform_tube(1, 1.0, 1.0).expect("a valid placeholder"),
            grid_stale: false,
            fault: None,
            silenced: false,
        };
        plant.measure();
        Ok(plant)
    }

    /// Back to the rest state; clears the fault.
    pub fn reset(&mut self) {
        let x0 = self.speaker.rest_nodes_mm;
        let s = &mut self.state;
        s.x = x0;
        s.v = [[0.0; 2]; NODES];
        s.cmd = MotorCommand::rest(&self.speaker);
        s.art = Articulators::rest(s.cmd.lip_aperture_mm);
        s.fibre_force_n = [0.0; MAX_FIBRES];
        s.fibre_rate_mm_s = [0.0; MAX_FIBRES];
        s.contact_force_n = [0.0; OUTLINE_LEN];
        s.contact_wall = [false; OUTLINE_LEN];
        s.contact_incisor = [false; OUTLINE_LEN];
        s.max_penetration_mm = 0.0;
        s.pressure_n_per_mm = [0.0; ELEMENTS];
        s.slack_mm = [[0.0; 2]; OUTLINE_LEN];
        s.judged_mm = OUTLINE.map(|n| x0[n]);
        s.last_jaw = s.art.jaw_motion(self.speaker.condyle_mm);
        s.phase = 0;
        s.time_s = 0.0;
        for (i, &n) in OUTLINE.iter().enumerate() {
            s.hints[i] = [
                contact::nearest_segment(&self.outer_contact[..self.outer_len], x0[n]) as u8,
                contact::nearest_segment(&self.incisor_wall[..self.incisor_len], x0[n]) as u8,
            ];
        }
        self.good = self.state;
        self.fault = None;
        self.silenced = false;
        self.grid_stale = false;
        self.measure();
    }

    /// Advances one control frame under `cmd`. Never fails: out-of-range commands are clamped,
    /// non-finite ones ignored (and flagged), a non-finite state is rolled back.
    pub fn step(&mut self, cmd: &MotorCommand) {
        self.advance(cmd, true);
    }

    /// [`Plant::step`] without measuring the tract afterwards: the area function stays that of
    /// the last measured frame (for a caller that needs it only every few frames; the
    /// mechanics, contact and articulators are the same).
    pub fn step_unmeasured(&mut self, cmd: &MotorCommand) {
        self.advance(cmd, false);
    }

    fn advance(&mut self, cmd: &MotorCommand, measure: bool) {
        let clamped = self.clamp_command(cmd);
        self.state.cmd = clamped;
        let frame = self.params.frame_s;
        if self.every > 1 {
            // The articulators follow every frame; the tongue every `every` frames.
            self.step_articulators(frame);
            self.state.phase += 1;
            if self.state.phase >= self.every {
                self.state.phase = 0;
                self.state.max_penetration_mm = 0.0;
                self.substep(false);
            }
        } else {
            self.state.max_penetration_mm = 0.0;
            for _ in 0..self.substeps {
                self.substep(true);
            }
        }
        self.state.time_s += f64::from(frame);
        if self.state_is_finite() {
            self.good = self.state;
            let moved = self.state.phase == 0 || self.grid_stale;
            if !measure {
                self.grid_stale = moved;
            } else if moved {
                self.grid_stale = false;
                self.measure();
            } else {
                // Between mechanics steps the tongue, and so the grid, has not moved: only the
                // lips and the velopharyngeal port follow the frame.
                self.geometry.measure_lips(&self.state.art, &mut self.area);
            }
        } else {
            self.state = self.good;
            self.state.v = [[0.0; 2]; NODES];
            self.fault = Some(Fault::NonFinite);
            self.silenced = true;
        }
    }

    fn step_articulators(&mut self, dt: f32) {
        self.state.art.step(
            &self.state.cmd.articulators(),
            &self.params.articulators,
            &self.params.contact,
            dt,
        );
    }

    fn clamp_command(&mut self, c: &MotorCommand) -> MotorCommand {
        let prev = self.state.cmd;
        let a = &self.params.articulators;
        let mut bad = false;
        let mut dl = [0.0; MUSCLES];
        for m in Muscle::ALL {
            let r = m.lambda_range_mm();
            dl[m.index()] = clamp_or(
                c.delta_lambda_mm[m.index()],
                [-r, r],
                prev.delta_lambda_mm[m.index()],
                &mut bad,
            );
        }
        let mut out = MotorCommand {
            delta_lambda_mm: dl,
            ..prev
        };
        for art in Articulator::ALL {
            out[art] = clamp_or(c[art], a.range(art), prev[art], &mut bad);
        }
        if bad && self.fault.is_none() {
            self.fault = Some(Fault::NonFiniteCommand);
        }
        out
    }

    fn state_is_finite(&self) -> bool {
        let s = &self.state;
        s.x.iter()
            .chain(s.v.iter())
            .flatten()
            .all(|v| v.is_finite())
            && s.art.is_finite()
            && s.fibre_force_n.iter().all(|v| v.is_finite())
    }

    fn measure(&mut self) {
        let s = &self.state;
        // A grid line is closed where the tongue touches the outer wall it measures against;
        // touching the lower incisor (an inner contour, like the tongue) closes nothing.
        self.geometry.measure(
            &self.speaker,
            &s.x,
            &s.contact_wall,
            &s.art,
            &mut self.tract,
            &mut self.area,
        );
    }

    fn substep(&mut self, articulators: bool) {
        if articulators {
            self.step_articulators(self.dt_s);
        }
        let dt = self.dt_s;
        let sp = &self.speaker;
        let model = &self.model;
        let st = &mut self.state;
        let cmd = st.cmd;
        let margin = self.params.rest_lambda_margin_mm;

        // 1. The nodes the articulators hold.
        let jaw = st.art.jaw_motion(sp.condyle_mm);
        let lar = st.art.larynx_motion();
        let x0 = &sp.rest_nodes_mm;
        for r in 0..ROWS {
            let n = r * COLS;
            let p = jaw.apply(x0[n]);
            st.v[n] = [(p[0] - st.x[n][0]) / dt, (p[1] - st.x[n][1]) / dt];
            st.x[n] = p;
        }
        let p = lar.apply(x0[HYOID_NODE]);
        st.v[HYOID_NODE] = [
            (p[0] - st.x[HYOID_NODE][0]) / dt,
            (p[1] - st.x[HYOID_NODE][1]) / dt,
        ];
        st.x[HYOID_NODE] = p;

        // 2. Forces.
        let mut f = [[0.0f32; 2]; NODES];
        let mut kd = [0.0f32; NODES];
        for n in 0..NODES {
            f[n][1] = model.gravity_n[n];
        }
        let mut mean = [0.0f32; MUSCLES];
        for (k, fb) in sp.fibres().iter().enumerate() {
            mean[fb.muscle.index()] += st.fibre_force_n[k];
        }
        for m in 0..MUSCLES {
            mean[m] /= self.fibres_per_muscle[m].max(1.0);
        }
        let mut stiff = [1.0f32; ELEMENTS];
        model.stiffening(&mean, &mut stiff);
        model.add_elastic(&st.x, &stiff, &mut f, &mut kd);
        smooth_pressure(
            &mut st.pressure_n_per_mm,
            self.params.tissue.pressure_smoothing,
        );
        model.add_pressure(&st.x, &st.pressure_n_per_mm, &mut f);
        for (i, &n) in FLOOR_NODES.iter().enumerate() {
            let w = (i + 1) as f32 / (COLS - 1) as f32;
            let a = jaw.apply(x0[n]);
            let b = lar.apply(x0[n]);
            let anchor = [a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1])];
            f[n][0] += model.floor_k * (anchor[0] - st.x[n][0]);
            f[n][1] += model.floor_k * (anchor[1] - st.x[n][1]);
            kd[n] += model.floor_k;
        }
        // Fibres: length, the kinematic part of the rate, the gradient ∂l/∂x; the tension
        // itself is found implicitly in pass 4. The transverse (geometric) stiffness of each
        // tensed fibre, T/l per adjacent segment with last step's tension, joins the diagonal.
        let fib = &mut self.scratch;
        let grad = &mut self.fibre_grad;
        for (k, fb) in sp.fibres().iter().enumerate() {
            let [p0, np] = self.fibre_point_span[k].map(usize::from);
            let pts = &self.fibre_points[p0..p0 + np];
            let [n0, nn] = self.fibre_node_span[k].map(usize::from);
            let fg = &mut fib[k];
            fg.len = 0.0;
            fg.kin = 0.0;
            // Walk the chain once: each point's ∂l/∂p is the unit vector of the segment before
            // it (from the insertion, if any) less that of the segment after it; it passes to
            // the point's two nodes by their weights, with the Σ 1/l of its two segments (the
            // transverse stiffness per unit tension).
            let g = &mut grad[n0..n0 + nn];
            for gi in g.iter_mut() {
                *gi = [0.0, 0.0];
            }
            let mut il = [0.0f32; MAX_FIBRE_NODES];
            let at = |pt: &PointSlots| {
                let xa = st.x[pt.a as usize];
                if pt.w == 0.0 {
                    xa
                } else {
                    let xb = st.x[pt.b as usize];
                    [
                        xa[0] + pt.w * (xb[0] - xa[0]),
                        xa[1] + pt.w * (xb[1] - xa[1]),
                    ]
                }
            };
            let mut here = at(&pts[0]);
            let (mut u_prev, mut il_prev) = ([0.0f32; 2], 0.0f32);
            if fb.anchor != Anchor::None {
                let a = anchor_now(sp, fb.anchor, &lar);
                let d = sub(here, a);
                let l = norm(d).max(1e-6);
                fg.len += l;
                u_prev = [d[0] / l, d[1] / l];
                il_prev = 1.0 / l;
                // The hyoid's own motion lengthens or shortens the fibre too.
                let va = if fb.anchor == Anchor::Styloid {
                    0.0
                } else {
                    st.art.larynx.qdot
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
            let lambda = fibre_lambda(
                self.fibre_rest_mm[k],
                self.fibre_ratio[k],
                margin,
                cmd.delta_lambda_mm[fb.muscle.index()],
                fb.muscle.lambda_range_mm(),
            );
            fg.lambda = lambda;
            let t = if fg.len > lambda {
                self.params.lambda.saturation_n
            } else {
                st.fibre_force_n[k]
            };
            for (i, &n) in self.fibre_nodes[n0..n0 + nn].iter().enumerate() {
                let n = n as usize;
                if is_held(n) {
                    let v = st.v[n];
                    fg.kin += g[i][0] * v[0] + g[i][1] * v[1];
                } else {
                    kd[n] += t * il[i];
                }
            }
        }

        // 3. Semi-implicit velocity update (diagonal backward Euler).
        let mut dia = [0.0f32; NODES];
        for n in 0..NODES {
            if is_held(n) {
                continue;
            }
            let m = model.mass[n];
            let k2 = dt * dt * kd[n];
            let d = m + dt * model.damping[n] + k2;
            dia[n] = d;
            st.v[n][0] = ((m + k2) * st.v[n][0] + dt * f[n][0]) / d;
            st.v[n][1] = ((m + k2) * st.v[n][1] + dt * f[n][1]) / d;
        }

        // 4. Fibres, backward Euler along their own length, fibre after fibre. With the other
        //    forces applied, the fibre's rate would be s₀; its tension F acts through g on the
        //    free nodes, so its rate at the end of the step is s = s₀ − w dt F(l + dt s, s) with
        //    w = Σ |g_i|² / m_i. F is non-decreasing in length and rate (saturation included), so
        //    this scalar equation has one root ([`LambdaModel::implicit_force`]).
        let lm = &self.params.lambda;
        for k in 0..sp.fibres().len() {
            let [n0, nn] = self.fibre_node_span[k].map(usize::from);
            let ch = &self.fibre_nodes[n0..n0 + nn];
            let fg = &fib[k];
            let g = &grad[n0..n0 + nn];
            let mut s0 = fg.kin;
            let mut w = 0.0;
            for (i, &n) in ch.iter().enumerate() {
                let n = n as usize;
                if is_held(n) {
                    continue;
                }
                s0 += g[i][0] * st.v[n][0] + g[i][1] * st.v[n][1];
                w += (g[i][0] * g[i][0] + g[i][1] * g[i][1]) / dia[n];
            }
            let rest = self.fibre_rest_mm[k];
            let lambda = fg.lambda;
            let rho = self.fibre_rho_n[k];
            let vmin = self.shortening_limit * rest;
            let (t, rate) = lm.implicit_force(
                rho,
                fg.len,
                s0,
                rest,
                lambda,
                dt,
                w * dt,
                vmin,
                st.fibre_rate_mm_s[k],
                FIBRE_SOLVER_STEPS,
            );
            st.fibre_rate_mm_s[k] = rate;
            st.fibre_force_n[k] = t;
            if t > 0.0 {
                let dtt = dt * t;
                for (i, &n) in ch.iter().enumerate() {
                    let n = n as usize;
                    if is_held(n) {
                        continue;
                    }
                    let q = dtt / dia[n];
                    st.v[n][0] -= g[i][0] * q;
                    st.v[n][1] -= g[i][1] * q;
                }
            }
        }

        // 5. Contact, node by node along the wall normal.
        let cp = &self.params.contact;
        let wall = &self.outer_contact[..self.outer_len];
        let mut inc = [[0.0f32; 2]; MAX_CONTOUR + 1];
        // How far the incisor has moved since the last step (its farthest point, L1).
        let mut inc_travel = 0.0f32;
        for i in 0..self.incisor_len {
            inc[i] = jaw.apply(self.incisor_wall[i]);
            let was = st.last_jaw.apply(self.incisor_wall[i]);
            inc_travel = inc_travel.max((inc[i][0] - was[0]).abs() + (inc[i][1] - was[1]).abs());
        }
        st.last_jaw = jaw;
        let inc = &inc[..self.incisor_len];
        // Signed distances at the predicted positions.
        let mut near = [[None; 2]; OUTLINE_LEN];
        let mut pred = [[0.0f32; 2]; OUTLINE_LEN];
        for (i, &n) in OUTLINE.iter().enumerate() {
            pred[i] = [st.x[n][0] + dt * st.v[n][0], st.x[n][1] + dt * st.v[n][1]];
            // Broad phase: a node known to be farther from a wall than the contact band, by
            // more than it (and the incisor with the jaw) has moved since, is not queried. Only
            // a full search's answer lets a node be skipped: the local search from the hint can
            // stop at a fold of the wall far from the part the node is at.
            let travel =
                (pred[i][0] - st.judged_mm[i][0]).abs() + (pred[i][1] - st.judged_mm[i][1]).abs();
            st.judged_mm[i] = pred[i];
            for (w, (contour, moved)) in [(wall, travel), (inc, travel + inc_travel)]
                .into_iter()
                .enumerate()
            {
                st.slack_mm[i][w] -= moved;
                // The held nodes move with the jaw and the hyoid; only their touching the
                // incisor is flagged.
                if st.slack_mm[i][w] > 0.0 || w == 0 && is_held(n) {
                    continue;
                }
                let h = st.hints[i][w] as usize;
                near[i][w] = contact::nearest_robust(contour, pred[i], h, CONTACT_BAND_MM);
                if let Some(q) = near[i][w] {
                    st.hints[i][w] = q.segment as u8;
                    st.slack_mm[i][w] = q.distance_mm - CONTACT_BAND_MM;
                }
            }
        }
        let mut wall_normal = [[0.0f32; 2]; NODES];
        let mut gap = [f32::MAX; NODES];
        let dist =
            |i: usize, w: usize| near[i][w].map_or(f32::MAX, |q: contact::Nearest| q.distance_mm);
        for (i, &n) in OUTLINE.iter().enumerate() {
            st.contact_force_n[i] = 0.0;
            st.contact_wall[i] = false;
            st.contact_incisor[i] = false;
            for w in 0..2 {
                let Some(q) = near[i][w] else { continue };
                let pen = -q.distance_mm;
                if pen <= 0.0 {
                    // Near a wall, the incompressibility projection must not push the node in.
                    if pen > -CONTACT_BAND_MM && !is_held(n) && -pen < gap[n] {
                        wall_normal[n] = q.normal;
                        gap[n] = -pen;
                    }
                    continue;
                }
                if w == 0 {
                    st.contact_wall[i] = true;
                } else {
                    st.contact_incisor[i] = true;
                }
                if is_held(n) {
                    continue;
                }
                // Contact chord: the outline inside the wall on either side of the node.
                let mut chord = 0.0;
                for j in [i.wrapping_sub(1), i + 1] {
                    if j >= OUTLINE_LEN {
                        continue;
                    }
                    let seg = norm(sub(pred[j], pred[i]));
                    let dj = dist(j, w);
                    let inside = if dj < 0.0 { 1.0 } else { pen / (pen + dj) };
                    chord += 0.5 * seg * inside;
                }
                let nrm = q.normal;
                let vn = st.v[n][0] * nrm[0] + st.v[n][1] * nrm[1];
                let (vn_new, force) = cp.resolve(dia[n], vn, pen, chord, dt);
                let dv = vn_new - vn;
                wall_normal[n] = nrm;
                gap[n] = (dt * dv - pen).max(0.0);
                // Penetration left after the step (the projection cannot deepen it).
                st.max_penetration_mm = st.max_penetration_mm.max(pen - dt * dv);
                st.v[n][0] += dv * nrm[0];
                st.v[n][1] += dv * nrm[1];
                if cp.friction > 0.0 {
                    let t = [-nrm[1], nrm[0]];
                    let vt = st.v[n][0] * t[0] + st.v[n][1] * t[1];
                    let stop = (cp.friction * force * dt / dia[n]).min(vt.abs());
                    let dvt = -stop * vt.signum();
                    st.v[n][0] += dvt * t[0];
                    st.v[n][1] += dvt * t[1];
                }
                st.contact_force_n[i] += force;
            }
        }

        // 6. Positions, then the incompressibility projection.
        let mut before = st.x;
        for n in 0..NODES {
            if !is_held(n) {
                st.x[n][0] += dt * st.v[n][0];
                st.x[n][1] += dt * st.v[n][1];
            }
        }
        before.copy_from_slice(&st.x);
        let mut impulse = [0.0f32; ELEMENTS];
        let mut compliance = [0.0f32; ELEMENTS];
        for e in 0..ELEMENTS {
            impulse[e] = st.pressure_n_per_mm[e] * dt * dt;
            compliance[e] = 1.0 / (stiff[e] * model.bulk_k[e] * dt * dt);
        }
        model.project_areas(&mut st.x, &wall_normal, &mut gap, &compliance, &mut impulse);
        for (p, i) in st.pressure_n_per_mm.iter_mut().zip(&impulse) {
            *p = i / (dt * dt);
        }
        // 7. Penetration cap: should one step have carried an outline node more than
        //    MAX_PENETRATION_MM into a wall (an abrupt command, the projection after a jaw jump),
        //    put it back to that depth; the penalty does the rest over the next steps.
        for (i, &n) in OUTLINE.iter().enumerate() {
            if is_held(n) {
                continue;
            }
            for (w, contour) in [wall, inc].into_iter().enumerate() {
                // How far the node ended from where its contact was judged; a node that was
                // farther from the wall than that (beyond the band) cannot be in it.
                let moved = (st.x[n][0] - pred[i][0]).abs() + (st.x[n][1] - pred[i][1]).abs();
                if st.slack_mm[i][w] + CONTACT_BAND_MM + MAX_PENETRATION_MM > moved {
                    continue;
                }
                let h = st.hints[i][w] as usize;
                let q = contact::nearest_robust(contour, st.x[n], h, CONTACT_BAND_MM);
                if let Some(q) = q
                    && q.distance_mm < -MAX_PENETRATION_MM
                {
                    let push = -MAX_PENETRATION_MM - q.distance_mm;
                    st.x[n][0] += push * q.normal[0];
                    st.x[n][1] += push * q.normal[1];
                }
            }
        }
        for n in 0..NODES {
            if !is_held(n) {
                st.v[n][0] += (st.x[n][0] - before[n][0]) / dt;
                st.v[n][1] += (st.x[n][1] - before[n][1]) / dt;
            }
        }
    }

    /// λ of fibre `k` under the muscle's shift `delta_mm` (see [`fibre_lambda`]).
    #[inline]
    fn fibre_lambda_mm(&self, k: usize, delta_mm: f32) -> f32 {
        let m = self.speaker.fibres()[k].muscle;
        fibre_lambda(
            self.fibre_rest_mm[k],
            self.fibre_ratio[k],
            self.params.rest_lambda_margin_mm,
            delta_mm,
            m.lambda_range_mm(),
        )
    }

    /// The outer wall the tongue's contact is computed against, mm: the upper incisor's labial
    /// face down to its edge, then the speaker's outer wall (lingual face, palate, velum,
    /// pharynx, arytenoids); the air is on its left.
    pub fn outer_contact_wall(&self) -> &[[f32; 2]] {
        &self.outer_contact[..self.outer_len]
    }

    /// The speaker this plant was built for.
    pub fn speaker(&self) -> &Speaker {
        &self.speaker
    }

    /// The parameters.
    pub fn params(&self) -> &PlantParams {
        &self.params
    }

    /// Mechanics sub-steps per frame, frames per mechanics step, and the step, s.
    pub fn mechanics(&self) -> (u32, u32, f32) {
        (self.substeps, self.every, self.dt_s)
    }

    /// The whole state (a copy is a snapshot).
    pub fn state(&self) -> &PlantState {
        &self.state
    }

    /// Tongue mesh nodes, mm (node `r * COLS + c`).
    pub fn nodes_mm(&self) -> &[[f32; 2]; NODES] {
        &self.state.x
    }

    /// Tongue surface nodes from the tip (index 0) to the root, mm.
    pub fn surface_mm(&self) -> [[f32; 2]; ROWS] {
        SURFACE.map(|n| self.state.x[n])
    }

    /// The tongue outline (see [`OUTLINE`]), mm.
    pub fn outline_mm(&self) -> [[f32; 2]; OUTLINE_LEN] {
        OUTLINE.map(|n| self.state.x[n])
    }

    /// Whether the tongue touches the palate, velum, pharyngeal wall or upper incisor.
    pub fn tongue_wall_contact(&self) -> bool {
        self.state.contact_wall.iter().any(|&c| c)
    }

    /// Total contact force on the tongue, N.
    pub fn contact_force_n(&self) -> f32 {
        self.state.contact_force_n.iter().sum()
    }

    /// Deepest penetration of a tongue node into a wall during the last frame, mm.
    pub fn max_penetration_mm(&self) -> f32 {
        self.state.max_penetration_mm
    }

    /// The last command as applied (clamped).
    pub fn command(&self) -> &MotorCommand {
        &self.state.cmd
    }

    /// λ of each muscle's longest fibre under the current command, mm.
    pub fn lambda_mm(&self) -> PerMuscle<f32> {
        let mut out = [0.0; MUSCLES];
        for (k, f) in self.speaker.fibres().iter().enumerate() {
            let m = f.muscle.index();
            if self.fibre_ratio[k] >= 1.0 - 1e-6 {
                out[m] = self.fibre_lambda_mm(k, self.state.cmd.delta_lambda_mm[m]);
            }
        }
        out
    }

    /// Total force of each muscle (sum over its fibres), N.
    pub fn muscle_force_n(&self) -> PerMuscle<f32> {
        let mut out = [0.0; MUSCLES];
        for (k, f) in self.speaker.fibres().iter().enumerate() {
            out[f.muscle.index()] += self.state.fibre_force_n[k];
        }
        out
    }

    /// Jaw, lips, velum, larynx.
    pub fn articulators(&self) -> &Articulators {
        &self.state.art
    }

    /// The jaw's current rigid motion from rest.
    pub fn jaw_motion(&self) -> Rigid {
        self.state.art.jaw_motion(self.speaker.condyle_mm)
    }

    /// The area function of the last good frame.
    pub fn area_function(&self) -> &AreaFunction {
        &self.area
    }

    /// The measured grid lines of the last good frame.
    pub fn tract(&self) -> &Tract {
        &self.tract
    }

    /// The semi-polar grid.
    pub fn geometry(&self) -> &Geometry {
        &self.geometry
    }

    /// Total tongue area, mm².
    pub fn tongue_area_mm2(&self) -> f32 {
        TongueModel::area_mm2(&self.state.x)
    }

    /// Simulated time since construction or reset, s.
    pub fn time_s(&self) -> f64 {
        self.state.time_s
    }

    /// Whether the guard asks the acoustics to fall silent.
    pub fn silenced(&self) -> bool {
        self.silenced
    }

    /// The last fault the guard saw, if any.
    pub fn fault(&self) -> Option<Fault> {
        self.fault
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

/// Deepest a node may end a step inside a wall, mm: deeper, the step's end puts it back.
const MAX_PENETRATION_MM: f32 = 0.5;

/// Distance from a wall within which the incompressibility projection is kept from pushing a
/// node into it, mm: larger than any single projection step.
const CONTACT_BAND_MM: f32 = 2.0;

/// Geometry of one fibre during a sub-step.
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

/// Pulls each element's warm-start pressure toward the mean of its edge neighbours by `beta`:
/// damps the checkerboard pressure mode of one-pressure-per-quad incompressibility (Q1/P0),
/// which no displacement sees but which the warm start would otherwise carry from step to step.
fn smooth_pressure(p: &mut [f32; ELEMENTS], beta: f32) {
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

fn anchor_now(sp: &Speaker, a: Anchor, lar: &Rigid) -> [f32; 2] {
    match a {
        Anchor::Styloid => sp.styloid_mm,
        _ => lar.apply(sp.anchor_mm(a).unwrap_or(sp.styloid_mm)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plant() -> Plant {
        Plant::new(&Speaker::generic_male(), PlantParams::default()).unwrap()
    }

    #[test]
    fn a_non_finite_state_rolls_back_silences_and_flags() {
        let mut p = plant();
        let rest = MotorCommand::rest(p.speaker());
        for _ in 0..20 {
            p.step(&rest);
        }
        let good = *p.nodes_mm();
        let area = *p.area_function();
        // Corrupt the state as a numerical blow-up would.
        p.state.v[31] = [f32::NAN, 0.0];
        p.state.phase = p.every - 1;
        p.step(&rest);
        assert_eq!(p.fault(), Some(Fault::NonFinite));
        assert!(p.silenced());
        assert_eq!(p.nodes_mm(), &good);
        assert_eq!(p.area_function(), &area);
        assert!(p.state().v.iter().flatten().all(|v| v.is_finite()));
        // It keeps running from the last good state.
        p.step(&rest);
        assert!(p.nodes_mm().iter().flatten().all(|v| v.is_finite()));
        p.reset();
        assert_eq!(p.fault(), None);
        assert!(!p.silenced());
    }

    #[test]
    fn a_non_finite_command_is_ignored_and_flagged() {
        let mut p = plant();
        let mut c = MotorCommand::rest(p.speaker());
        c.delta_lambda_mm[Muscle::Ggp.index()] = -10.0;
        p.step(&c);
        c.delta_lambda_mm[Muscle::Ggp.index()] = f32::NAN;
        c.jaw_rotation_deg = f32::INFINITY;
        p.step(&c);
        assert_eq!(p.fault(), Some(Fault::NonFiniteCommand));
        assert_eq!(p.command().delta_lambda_mm[Muscle::Ggp.index()], -10.0);
        assert_eq!(p.command().jaw_rotation_deg, 0.0);
        assert!(!p.silenced());
    }

    #[test]
    fn commands_are_clamped_to_their_ranges() {
        let mut p = plant();
        let mut c = MotorCommand::rest(p.speaker());
        c.delta_lambda_mm = [-99.0; MUSCLES];
        c.jaw_rotation_deg = 90.0;
        c.velum_cm2 = -1.0;
        p.step(&c);
        assert_eq!(p.command().delta_lambda_mm[Muscle::Ver.index()], -10.0);
        assert_eq!(p.command().delta_lambda_mm[Muscle::Ggp.index()], -20.0);
        assert_eq!(p.command().jaw_rotation_deg, 12.0);
        assert_eq!(p.command().velum_cm2, 0.0);
    }

    #[test]
    fn frames_and_mechanics_steps_combine() {
        let s = Speaker::generic_male();
        let p = Plant::new(&s, PlantParams::default()).unwrap();
        assert_eq!(p.mechanics(), (1, 2, 0.002));
        let q = Plant::new(
            &s,
            PlantParams {
                frame_s: 0.005,
                ..PlantParams::default()
            },
        )
        .unwrap();
        assert_eq!(q.mechanics().0, 3);
        assert!((q.mechanics().2 - 0.005 / 3.0).abs() < 1e-7);
        let bad = Plant::new(
            &s,
            PlantParams {
                frame_s: 0.0007,
                ..PlantParams::default()
            },
        );
        assert!(matches!(bad, Err(PlantError::Param { .. })));
    }

    #[test]
    fn an_unmeasured_frame_changes_only_when_the_tract_is_measured() {
        // Two plants under the same commands, one measuring every frame, one every other
        // frame: the same mechanics, and the same tract whenever the second one measures.
        let params = PlantParams {
            frame_s: 0.002,
            mechanics_step_s: 0.002,
            ..PlantParams::default()
        };
        let sp = Speaker::generic_male();
        let (mut every, mut other) = (
            Plant::new(&sp, params).unwrap(),
            Plant::new(&sp, params).unwrap(),
        );
        let mut cmd = MotorCommand::rest(&sp);
        cmd.delta_lambda_mm[Muscle::Ggp.index()] = -15.0;
        cmd.jaw_rotation_deg = 6.0;
        let before = *other.area_function();
        let mut last = before;
        for k in 0..100 {
            every.step(&cmd);
            if k % 2 == 0 {
                other.step_unmeasured(&cmd);
                assert_eq!(*other.area_function(), last, "frame {k}: measured");
            } else {
                other.step(&cmd);
                assert_eq!(other.area_function(), every.area_function(), "frame {k}");
                last = *other.area_function();
            }
        }
        assert_ne!(last, before, "the tongue moved");
    }

    #[test]
    fn bad_parameters_are_named() {
        let s = Speaker::generic_male();
        let mut pp = PlantParams::default();
        pp.tissue.poisson = 0.6;
        match Plant::new(&s, pp) {
            Err(PlantError::Param { name, .. }) => assert_eq!(name, "poisson"),
            other => panic!("{other:?}"),
        }
        let pp = PlantParams {
            frame_s: f32::NAN,
            ..PlantParams::default()
        };
        assert!(Plant::new(&s, pp).is_err());
    }

    #[test]
    fn the_lips_close_the_tract_on_every_frame() {
        let mut p = plant();
        let mut c = MotorCommand::rest(p.speaker());
        c.lip_aperture_mm = -5.0;
        for _ in 0..200 {
            p.step(&c);
        }
        assert_eq!(*p.area_function().areas_cm2().last().unwrap(), 0.0);
        assert!(p.articulators().lip_force_n > 0.0);
        assert!(p.articulators().lip_aperture.q > -0.1);
    }
}
