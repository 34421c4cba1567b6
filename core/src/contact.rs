//! Contact between soft and rigid contours: detection and the Marhefka–Orin penalty.
//!
//! Detection (Perrier et al. 2003, after the seed's §2.2): the tongue outline and the walls are
//! both polylines, so contact reduces to the signed distance of a tongue node to the nearest
//! wall segment. A wall is oriented so that the free (air) side is on its left; a negative
//! distance is a penetration.
//!
//! Force: the non-linear damping model of Marhefka & Orin (1996, Proc. IEEE ICRA 2:1662–1668) as
//! used by Perrier et al. and the seed:
//!
//! ```text
//! F = (α + μ ẋ) (S x)^n      along the wall normal, for a penetration x > 0
//! ```
//!
//! with x the penetration (mm), ẋ its rate (mm/s), S the length of the tongue outline inside the
//! wall around the node (mm), α = 60 N/mm^1.6, μ = 0.5 N·s/mm^2.6, n = 0.8. The force never pulls
//! (F ≥ 0). Sliding along the wall is free by default; an optional Coulomb friction opposes it.
//!
//! The plant integrates this force implicitly node by node along the normal (a local,
//! linearised backward-Euler solve, [`ContactParams::resolve`]), so the stiff penalty needs no
//! small step, and caps the penetration a single step may leave at 0.5 mm; see
//! [`crate::plant`].

use crate::articulators::Rigid;
use crate::speaker::{MAX_CONTOUR, NODES, OUTLINE, Speaker};
use crate::tongue::{ImplicitStep, is_held};

/// Parameters of the Marhefka–Orin penalty and of the optional friction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactParams {
    /// Stiffness coefficient α, N/mm^(2n). Default 60.
    pub alpha: f32,
    /// Damping coefficient μ, N·s/mm^(2n+1). Default 0.5.
    pub mu: f32,
    /// Exponent n. Default 0.8.
    pub n: f32,
    /// Coulomb friction coefficient along the wall; 0 = free sliding (default).
    pub friction: f32,
}

impl Default for ContactParams {
    fn default() -> Self {
        ContactParams {
            alpha: 60.0,
            mu: 0.5,
            n: 0.8,
            friction: 0.0,
        }
    }
}

impl ContactParams {
    /// Penalty force (N, ≥ 0) for penetration `x_mm` (> 0 inside), its rate `xdot_mm_s`
    /// (positive = going deeper), and contact chord `s_mm`.
    pub fn force(&self, x_mm: f32, xdot_mm_s: f32, s_mm: f32) -> f32 {
        if x_mm <= 0.0 {
            return 0.0;
        }
        let base = crate::approx::pow(s_mm.max(0.0) * x_mm, self.n);
        ((self.alpha + self.mu * xdot_mm_s) * base).max(0.0)
    }
}

impl ContactParams {
    /// Backward-Euler resolution of one contact along its normal.
    ///
    /// A body of mass `mass` (N·s²/mm) whose rate away from the wall would be `v_pred` (mm/s)
    /// without contact, and whose penetration at the end of the step would then be
    /// `pen_pred` (mm, > 0), with contact chord `s_mm`, gets the rate `v` that satisfies the
    /// linearised implicit balance
    ///
    /// ```text
    /// m (v − v_pred) = dt [ α B + K (pen(v) − pen_pred) − μ v B ],   B = (S pen_pred)^n,
    /// K = n α B / pen_pred,   pen(v) = pen_pred − dt (v − v_pred)
    /// ```
    ///
    /// which is unconditionally stable for the stiff penalty. Returns `(v, force_n)`; the force
    /// never pulls, so `v ≥ v_pred`.
    #[inline]
    pub fn resolve(
        &self,
        mass: f32,
        v_pred: f32,
        pen_pred: f32,
        s_mm: f32,
        dt_s: f32,
    ) -> (f32, f32) {
        let pen = pen_pred.max(1e-4);
        let b = crate::approx::pow(s_mm.max(1e-3) * pen, self.n);
        let k = self.n * self.alpha * b / pen;
        let m_eff = mass + dt_s * dt_s * k;
        let v = (m_eff * v_pred + dt_s * self.alpha * b) / (m_eff + dt_s * self.mu * b);
        let v = v.max(v_pred);
        (v, mass * (v - v_pred) / dt_s)
    }
}

/// The nearest point of a wall to a query point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nearest {
    /// Signed distance, mm: positive on the free side, negative inside the wall.
    pub distance_mm: f32,
    /// Unit normal pointing to the free side at the nearest point.
    pub normal: [f32; 2],
    /// Index of the nearest segment.
    pub segment: usize,
}

#[inline]
fn seg_query(a: [f32; 2], b: [f32; 2], p: [f32; 2]) -> (f32, f32) {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l2 = d[0] * d[0] + d[1] * d[1];
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let q = [a[0] + t * d[0] - p[0], a[1] + t * d[1] - p[1]];
    (q[0] * q[0] + q[1] * q[1], t)
}

/// Largest number of segments one query examines: the search window around the hint plus the
/// walk; bounds the work per query.
pub const MAX_SEGMENTS_PER_QUERY: usize = 12;

/// Nearest point of `wall` (at least 2 points) to `p`, searching around segment `hint`.
///
/// The search examines the segments `hint − 2 ..= hint + 2` and walks on in the direction of
/// decreasing distance, at most [`MAX_SEGMENTS_PER_QUERY`] segments in all. Points whose nearest
/// point is an end of the wall (beyond its open ends) give `None`: they cannot be in contact. A
/// wall whose last point repeats its first is closed (a solid, its inside on the right): it has
/// no ends, and its first point is a vertex like any other (the local search does not wrap
/// around it; [`nearest_robust`] falls back to the full search).
pub fn nearest(wall: &[[f32; 2]], p: [f32; 2], hint: usize) -> Option<Nearest> {
    let nseg = wall.len() - 1;
    let closed = wall[0] == wall[nseg];
    let hint = hint.min(nseg - 1);
    let lo = hint.saturating_sub(2);
    let hi = (hint + 2).min(nseg - 1);
    let mut best = (f32::MAX, 0.0, hint);
    let mut examined = 0;
    let eval = |k: usize, best: &mut (f32, f32, usize)| {
        let (d2, t) = seg_query(wall[k], wall[k + 1], p);
        if d2 < best.0 {
            *best = (d2, t, k);
        }
    };
    for k in lo..=hi {
        eval(k, &mut best);
        examined += 1;
    }
    // Walk on while the best is at the window's edge.
    let (mut l, mut h) = (lo, hi);
    while examined < MAX_SEGMENTS_PER_QUERY {
        if best.2 == l && l > 0 {
            l -= 1;
            eval(l, &mut best);
        } else if best.2 == h && h + 1 < nseg {
            h += 1;
            eval(h, &mut best);
        } else {
            break;
        }
        examined += 1;
    }
    let (d2, t, k) = best;
    if !closed && ((k == 0 && t <= 0.0) || (k == nseg - 1 && t >= 1.0)) {
        return None;
    }
    let (a, b) = (wall[k], wall[k + 1]);
    let dir = [b[0] - a[0], b[1] - a[1]];
    let len = libm::sqrtf(dir[0] * dir[0] + dir[1] * dir[1]).max(1e-9);
    let seg_normal = [-dir[1] / len, dir[0] / len];
    let dist = libm::sqrtf(d2);
    // At a vertex, the normal points from the vertex to the query point; its sign (free side
    // or not) comes from the vertex pseudo-normal (mean of the two segment normals).
    let (normal, sign) = if t > 0.0 && t < 1.0 || dist < 1e-6 {
        let side = seg_normal[0] * (p[0] - a[0]) + seg_normal[1] * (p[1] - a[1]);
        (seg_normal, if side >= 0.0 { 1.0 } else { -1.0 })
    } else {
        let v = if t <= 0.0 { k } else { k + 1 };
        let other = match (t <= 0.0, closed) {
            (true, false) => k.checked_sub(1),
            (true, true) => Some(k.checked_sub(1).unwrap_or(nseg - 1)),
            (false, false) => (k + 1 < nseg).then_some(k + 1),
            (false, true) => Some((k + 1) % nseg),
        };
        let mut pn = seg_normal;
        if let Some(o) = other {
            let (c, d) = (wall[o], wall[o + 1]);
            let od = [d[0] - c[0], d[1] - c[1]];
            let ol = libm::sqrtf(od[0] * od[0] + od[1] * od[1]).max(1e-9);
            pn = [pn[0] - od[1] / ol, pn[1] + od[0] / ol];
        }
        let q = wall[v];
        let to_p = [p[0] - q[0], p[1] - q[1]];
        let sign = if pn[0] * to_p[0] + pn[1] * to_p[1] >= 0.0 {
            1.0
        } else {
            -1.0
        };
        let n = [sign * to_p[0] / dist, sign * to_p[1] / dist];
        (n, sign)
    };
    Some(Nearest {
        distance_mm: sign * dist,
        normal,
        segment: k,
    })
}

/// [`nearest`] from `hint`, falling back to a full search when the local search ends at an open
/// end of the wall or finds the wall farther than `near_mm` on either side: bounded work, and
/// never a penetration missed, nor one invented, for want of a good hint.
///
/// The local search follows the distance downhill from the hint, so on a wall that folds back
/// it can stop at a local minimum far from the part of the wall the point is at. A point lying
/// against the pharyngeal wall, with its hint left among the arytenoids (the wall runs down the
/// pharynx into the valley before them and up again), finds them 19 mm away and would be let
/// off the contact search; a point in front of the lower incisor's labial face, with its hint
/// on the lingual face, finds itself 20 mm behind that face, "inside" the tooth. A result
/// within `near_mm` of the wall is a wall the point is actually at and is kept; a farther one
/// is confirmed by the full search.
pub fn nearest_robust(
    wall: &[[f32; 2]],
    p: [f32; 2],
    hint: usize,
    near_mm: f32,
) -> Option<Nearest> {
    match nearest(wall, p, hint) {
        Some(q) if q.distance_mm.abs() <= near_mm => Some(q),
        _ => nearest(wall, p, nearest_segment(wall, p)),
    }
}

/// Full search for the nearest segment (used to seed the hints).
pub fn nearest_segment(wall: &[[f32; 2]], p: [f32; 2]) -> usize {
    let mut best = (f32::MAX, 0);
    for k in 0..wall.len() - 1 {
        let (d2, _) = seg_query(wall[k], wall[k + 1], p);
        if d2 < best.0 {
            best = (d2, k);
        }
    }
    best.1
}

/// Number of nodes in the tongue outline ([`OUTLINE`]).
pub const OUTLINE_LEN: usize = OUTLINE.len();

/// Deepest a node may end a step inside a wall, mm: deeper, the step's end puts it back.
const MAX_PENETRATION_MM: f32 = 0.5;

/// Distance from a wall within which the incompressibility projection is kept from pushing a
/// node into it, mm: larger than any single projection step.
const CONTACT_BAND_MM: f32 = 2.0;

/// The walls the tongue meets, fixed at construction, each with the air on its left.
///
/// The lower incisor: the whole tooth reversed (lingual face up to the edge, then the labial
/// face down), so the tongue meets its edge from any side, and closed across its root into a
/// solid: a tongue node below the root is outside it, and the tooth moving with the jaw meets it
/// continuously rather than swallowing it from an open end. The outer wall: the upper incisor's
/// labial face down to the edge, then the outer wall proper (lingual face, palate, velum,
/// pharynx, arytenoids).
#[derive(Clone, Debug)]
pub struct Walls {
    /// The lower incisor at the rest jaw, reversed and closed across its root.
    incisor: [[f32; 2]; MAX_CONTOUR + 1],
    incisor_len: usize,
    /// The upper incisor's labial face, then [`Speaker::outer_wall`].
    outer: [[f32; 2]; 2 * MAX_CONTOUR],
    outer_len: usize,
}

impl Walls {
    /// The walls of `speaker` (valid).
    pub fn new(speaker: &Speaker) -> Walls {
        let li = speaker.lower_incisor.points();
        let mut incisor = [[0.0; 2]; MAX_CONTOUR + 1];
        for (i, p) in li.iter().rev().enumerate() {
            incisor[i] = *p;
        }
        incisor[li.len()] = incisor[0];
        let labial = speaker.upper_incisor_labial.points();
        let mut outer = [[0.0; 2]; 2 * MAX_CONTOUR];
        let mut outer_len = 0;
        for p in labial[..labial.len() - 1]
            .iter()
            .chain(speaker.outer_wall.points())
        {
            outer[outer_len] = *p;
            outer_len += 1;
        }
        Walls {
            incisor,
            incisor_len: li.len() + 1,
            outer,
            outer_len,
        }
    }

    /// The outer wall, mm.
    pub fn outer(&self) -> &[[f32; 2]] {
        &self.outer[..self.outer_len]
    }

    /// The lower incisor at the rest jaw, mm.
    pub fn incisor(&self) -> &[[f32; 2]] {
        &self.incisor[..self.incisor_len]
    }
}

/// The tongue's contact with the walls: what the step found, and what its broad phase keeps
/// from step to step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TongueContact {
    /// Contact force on each outline node, N.
    pub force_n: [f32; OUTLINE_LEN],
    /// Whether each outline node touches the outer wall (palate, velum, pharynx, upper incisor).
    pub wall: [bool; OUTLINE_LEN],
    /// Whether each outline node touches the lower incisor.
    pub incisor: [bool; OUTLINE_LEN],
    /// Deepest penetration in the last mechanics steps of a plant step, mm.
    pub max_penetration_mm: f32,
    /// Lower bound of each outline node's distance beyond the contact band to the outer wall
    /// and to the lower incisor, mm, as of its last query (≤ 0: query it this step).
    slack_mm: [[f32; 2]; OUTLINE_LEN],
    /// Where each outline node's contact was last judged (its predicted position), mm.
    judged_mm: [[f32; 2]; OUTLINE_LEN],
    /// The jaw's motion at the last mechanics step: how far the incisor has moved since.
    last_jaw: Rigid,
    /// Search hints: nearest outer-wall and lower-incisor segment per outline node.
    hints: [[u8; 2]; OUTLINE_LEN],
}

impl TongueContact {
    /// No contact, for the tongue nodes `x` against `walls` with the jaw at `jaw`: every node
    /// is queried on the first step.
    pub fn new(walls: &Walls, x: &[[f32; 2]; NODES], jaw: Rigid) -> TongueContact {
        let mut hints = [[0u8; 2]; OUTLINE_LEN];
        for (i, &n) in OUTLINE.iter().enumerate() {
            hints[i] = [
                nearest_segment(walls.outer(), x[n]) as u8,
                nearest_segment(walls.incisor(), x[n]) as u8,
            ];
        }
        TongueContact {
            force_n: [0.0; OUTLINE_LEN],
            wall: [false; OUTLINE_LEN],
            incisor: [false; OUTLINE_LEN],
            max_penetration_mm: 0.0,
            slack_mm: [[0.0; 2]; OUTLINE_LEN],
            judged_mm: OUTLINE.map(|n| x[n]),
            last_jaw: jaw,
            hints,
        }
    }
}

/// What the contact stage hands the rest of the step (rewritten every step).
#[derive(Clone, Copy, Debug)]
pub struct ContactStep {
    /// For each node near a wall, that wall's normal (zero elsewhere).
    pub wall_normal: [[f32; 2]; NODES],
    /// How far each node may move along `wall_normal` before it enters the wall, mm
    /// (`f32::MAX` away from walls).
    pub gap_mm: [f32; NODES],
    /// Each outline node's predicted position, where its contact was judged, mm.
    predicted_mm: [[f32; 2]; OUTLINE_LEN],
    /// The lower incisor moved with the jaw, mm.
    incisor_mm: [[f32; 2]; MAX_CONTOUR + 1],
}

impl ContactStep {
    /// Nothing found yet.
    pub const EMPTY: ContactStep = ContactStep {
        wall_normal: [[0.0; 2]; NODES],
        gap_mm: [f32::MAX; NODES],
        predicted_mm: [[0.0; 2]; OUTLINE_LEN],
        incisor_mm: [[0.0; 2]; MAX_CONTOUR + 1],
    };
}

impl Walls {
    /// Stage 5 of the plant's step: contact of the tongue outline with the outer wall and the
    /// lower incisor (moved by `jaw`), node by node along the wall normal at the node's
    /// predicted position `x + dt v`, by the linearised backward-Euler Marhefka–Orin penalty
    /// `params` ([`ContactParams::resolve`], with the velocity update's diagonal in `step`)
    /// and the optional friction; the velocities `v` (mm/s) take the contact impulses.
    ///
    /// A broad phase skips nodes that cannot have reached a wall since a full search last
    /// found them far from it (by how far the node's judged position and the incisor have moved
    /// since, not by the node's velocity, which misses what the incompressibility projection
    /// and the jaw's held nodes do to it).
    #[allow(clippy::too_many_arguments)]
    pub fn resolve(
        &self,
        params: &ContactParams,
        jaw: &Rigid,
        step: &ImplicitStep,
        x: &[[f32; 2]; NODES],
        v: &mut [[f32; 2]; NODES],
        st: &mut TongueContact,
        out: &mut ContactStep,
    ) {
        let dt = step.dt_s;
        let dia = &step.diagonal;
        let cp = params;
        let wall = self.outer();
        out.wall_normal = [[0.0; 2]; NODES];
        out.gap_mm = [f32::MAX; NODES];
        let inc = &mut out.incisor_mm;
        // How far the incisor has moved since the last step (its farthest point, L1).
        let mut inc_travel = 0.0f32;
        for i in 0..self.incisor_len {
            inc[i] = jaw.apply(self.incisor[i]);
            let was = st.last_jaw.apply(self.incisor[i]);
            inc_travel = inc_travel.max((inc[i][0] - was[0]).abs() + (inc[i][1] - was[1]).abs());
        }
        st.last_jaw = *jaw;
        let incl = &inc[..self.incisor_len];
        // Signed distances at the predicted positions.
        let mut near = [[None; 2]; OUTLINE_LEN];
        let pred = &mut out.predicted_mm;
        for (i, &n) in OUTLINE.iter().enumerate() {
            pred[i] = [x[n][0] + dt * v[n][0], x[n][1] + dt * v[n][1]];
            // Broad phase: a node known to be farther from a wall than the contact band, by
            // more than it (and the incisor with the jaw) has moved since, is not queried. Only
            // a full search's answer lets a node be skipped: the local search from the hint can
            // stop at a fold of the wall far from the part the node is at.
            let travel =
                (pred[i][0] - st.judged_mm[i][0]).abs() + (pred[i][1] - st.judged_mm[i][1]).abs();
            st.judged_mm[i] = pred[i];
            for (w, (contour, moved)) in [(wall, travel), (incl, travel + inc_travel)]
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
                near[i][w] = nearest_robust(contour, pred[i], h, CONTACT_BAND_MM);
                if let Some(q) = near[i][w] {
                    st.hints[i][w] = q.segment as u8;
                    st.slack_mm[i][w] = q.distance_mm - CONTACT_BAND_MM;
                }
            }
        }
        let (wall_normal, gap) = (&mut out.wall_normal, &mut out.gap_mm);
        let dist = |i: usize, w: usize| near[i][w].map_or(f32::MAX, |q: Nearest| q.distance_mm);
        for (i, &n) in OUTLINE.iter().enumerate() {
            st.force_n[i] = 0.0;
            st.wall[i] = false;
            st.incisor[i] = false;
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
                    st.wall[i] = true;
                } else {
                    st.incisor[i] = true;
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
                let vn = v[n][0] * nrm[0] + v[n][1] * nrm[1];
                let (vn_new, force) = cp.resolve(dia[n], vn, pen, chord, dt);
                let dv = vn_new - vn;
                wall_normal[n] = nrm;
                gap[n] = (dt * dv - pen).max(0.0);
                // Penetration left after the step (the projection cannot deepen it).
                st.max_penetration_mm = st.max_penetration_mm.max(pen - dt * dv);
                v[n][0] += dv * nrm[0];
                v[n][1] += dv * nrm[1];
                if cp.friction > 0.0 {
                    let t = [-nrm[1], nrm[0]];
                    let vt = v[n][0] * t[0] + v[n][1] * t[1];
                    let stop = (cp.friction * force * dt / dia[n]).min(vt.abs());
                    let dvt = -stop * vt.signum();
                    v[n][0] += dvt * t[0];
                    v[n][1] += dvt * t[1];
                }
                st.force_n[i] += force;
            }
        }
    }

    /// Stage 7 of the plant's step: caps the penetration. Should one step have carried an
    /// outline node more than 0.5 mm into a wall (an abrupt command, the projection after a jaw
    /// jump), it is put back to that depth; the penalty does the rest over the next steps.
    #[inline]
    pub fn cap_penetration(
        &self,
        found: &ContactStep,
        st: &TongueContact,
        x: &mut [[f32; 2]; NODES],
    ) {
        let wall = self.outer();
        let inc = &found.incisor_mm[..self.incisor_len];
        let pred = &found.predicted_mm;
        for (i, &n) in OUTLINE.iter().enumerate() {
            if is_held(n) {
                continue;
            }
            for (w, contour) in [wall, inc].into_iter().enumerate() {
                // How far the node ended from where its contact was judged; a node that was
                // farther from the wall than that (beyond the band) cannot be in it.
                let moved = (x[n][0] - pred[i][0]).abs() + (x[n][1] - pred[i][1]).abs();
                if st.slack_mm[i][w] + CONTACT_BAND_MM + MAX_PENETRATION_MM > moved {
                    continue;
                }
                let h = st.hints[i][w] as usize;
                let q = nearest_robust(contour, x[n], h, CONTACT_BAND_MM);
                if let Some(q) = q
                    && q.distance_mm < -MAX_PENETRATION_MM
                {
                    let push = -MAX_PENETRATION_MM - q.distance_mm;
                    x[n][0] += push * q.normal[0];
                    x[n][1] += push * q.normal[1];
                }
            }
        }
    }
}

#[inline]
fn sub(a: [f32; 2], b: [f32; 2]) -> [f32; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

#[inline]
fn norm(a: [f32; 2]) -> f32 {
    libm::sqrtf(a[0] * a[0] + a[1] * a[1])
}

#[cfg(test)]
mod tests {
    use super::*;

    // A wall along y = 0 going −x, free side (left) below: like the palate.
    const PALATE: [[f32; 2]; 4] = [[30.0, 0.0], [10.0, 0.0], [-10.0, 0.0], [-30.0, 0.0]];

    #[test]
    fn signed_distance_and_normal() {
        let n = nearest(&PALATE, [0.0, -3.0], 0).unwrap();
        assert!((n.distance_mm - 3.0).abs() < 1e-6);
        assert!((n.normal[1] + 1.0).abs() < 1e-6);
        let n = nearest(&PALATE, [5.0, 0.5], 2).unwrap();
        assert!((n.distance_mm + 0.5).abs() < 1e-6);
        assert!(
            (n.normal[1] + 1.0).abs() < 1e-6,
            "normal pushes back to the free side"
        );
    }

    #[test]
    fn beyond_the_open_ends_is_no_contact() {
        assert!(nearest(&PALATE, [40.0, 1.0], 0).is_none());
    }

    #[test]
    fn concave_corner_sign() {
        // An L-shaped wall: down the −x axis, then down the y axis; free side inside the corner.
        let w = [[20.0, 0.0], [0.0, 0.0], [0.0, -20.0]];
        let n = nearest(&w, [1.0, -1.0], 0).unwrap();
        assert!(n.distance_mm > 0.0);
        let n = nearest(&w, [-1.0, 1.0], 0).unwrap();
        assert!(n.distance_mm < 0.0);
    }

    #[test]
    fn penalty_follows_marhefka_orin() {
        let c = ContactParams::default();
        assert_eq!(c.force(-0.1, 0.0, 5.0), 0.0);
        let f = c.force(0.2, 0.0, 5.0);
        assert!((f - 60.0 * crate::approx::pow(1.0, 0.8)).abs() < 1e-4);
        let f = c.force(0.2, 10.0, 5.0);
        assert!((f - 65.0).abs() < 1e-3);
        // Fast separation never pulls.
        assert_eq!(c.force(0.2, -1000.0, 5.0), 0.0);
    }

    #[test]
    fn walk_from_the_hint_reaches_the_nearest_segment() {
        let w: [[f32; 2]; 20] = core::array::from_fn(|i| [60.0 - 5.0 * i as f32, 0.0]);
        let n = nearest(&w, [-20.0, -1.0], 8).unwrap();
        assert!((n.distance_mm - 1.0).abs() < 1e-5, "{n:?}");
    }

    #[test]
    fn a_stale_hint_on_a_folded_wall_still_finds_the_penetration() {
        // A wall down a long straight face, into a valley and up a short one, free side (left)
        // towards +x: like the pharynx running down to the arytenoids. A point just inside the
        // long face, with its hint on the short face, is a local minimum of the short face's
        // distance far from the truth.
        let w = [
            [0.0, 60.0],
            [0.0, 40.0],
            [0.0, 20.0],
            [0.0, 0.0],
            [6.0, 5.0],
            [10.0, 12.0],
            [12.0, 16.0],
            [14.0, 14.0],
            [16.0, 10.0],
        ];
        let p = [-0.6, 30.0];
        let local = nearest(&w, p, 6).unwrap();
        assert!(local.distance_mm > 10.0, "{local:?}");
        let q = nearest_robust(&w, p, 6, 2.0).unwrap();
        assert!((q.distance_mm + 0.6).abs() < 1e-5, "{q:?}");
        assert_eq!(q.segment, 1);
        // Near the wall, the local answer stands (no full search needed).
        let q = nearest_robust(&w, [11.0, 15.0], 6, 2.0).unwrap();
        assert_eq!(q.segment, nearest_segment(&w, [11.0, 15.0]));
    }

    #[test]
    fn a_closed_wall_has_no_ends() {
        // A square, its inside on the right (clockwise in y-up axes), the first point repeated.
        let w = [
            [0.0, 0.0],
            [0.0, 10.0],
            [10.0, 10.0],
            [10.0, 0.0],
            [0.0, 0.0],
        ];
        // Beyond the first point, outside: an open wall would say "no contact" here.
        let q = nearest(&w, [-1.0, -1.0], 0).unwrap();
        assert!((q.distance_mm - 2f32.sqrt()).abs() < 1e-5, "{q:?}");
        // Just inside, near the first point: a penetration, seen from either side of it (the
        // local search does not wrap, so from the last segment it is that segment's depth).
        let q = nearest(&w, [0.5, 0.6], 0).unwrap();
        assert!((q.distance_mm + 0.5).abs() < 1e-5, "{q:?}");
        let q = nearest(&w, [0.5, 0.6], 3).unwrap();
        assert!((q.distance_mm + 0.6).abs() < 1e-5, "{q:?}");
        // Below the closing segment's middle, outside.
        let q = nearest_robust(&w, [5.0, -3.0], 1, 2.0).unwrap();
        assert!(
            (q.distance_mm - 3.0).abs() < 1e-5 && q.segment == 3,
            "{q:?}"
        );
    }

    #[test]
    fn a_stale_hint_on_a_thin_tooth_does_not_invent_a_penetration() {
        // A tooth 6 mm thick, its air on the left: up the lingual face (x = 0), across the
        // edge, down the labial face (x = 6). A point 8 mm in front of the labial face, with its
        // hint at the lingual face's foot, is behind the lingual face: 14 mm "inside" the tooth.
        let w = [
            [0.0, 0.0],
            [0.0, 20.0],
            [0.0, 40.0],
            [3.0, 43.0],
            [6.0, 40.0],
            [6.0, 20.0],
            [6.0, 0.0],
        ];
        let p = [14.0, 10.0];
        let local = nearest(&w, p, 0).unwrap();
        assert!(local.distance_mm < -10.0, "{local:?}");
        let q = nearest_robust(&w, p, 0, 2.0).unwrap();
        assert!((q.distance_mm - 8.0).abs() < 1e-5, "{q:?}");
    }
}
