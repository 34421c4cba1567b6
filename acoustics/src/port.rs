//! The velopharyngeal port: where the nasal branch joins the oral tract, and its junction.
//!
//! **Junction.** The port is a short tube of the coupling area `A_p` (the area function's nasal
//! coupling) and length [`PORT_LENGTH_CM`], in series with the upstream half of the first nasal
//! section: inertance `L = ρ l / A_p + L_half` (g/cm⁴), Poiseuille resistance `8πμ l / A_p²` and
//! the kinetic loss of its jet, `ρ|U| / (2A_p²)` at the port's flow `U` (Flanagan 1972, ch. 3;
//! Maeda 1982), in g/(s·cm⁴). Where the oral node it opens onto is (nearly) closed, its
//! compliance `C` is tiny, and the port may pass no more than the node can hold within a step:
//! its admittance is held to `1/L ≤ C/Δt²`, which keeps the leapfrog stable there. A closed port
//! (`A_p` at most [`CLOSED_AREA_CM2`]) passes nothing, and once the nasal branch's sound has
//! died away (every pressure below [`NASAL_SLEEP_DYN_CM2`]) the branch sleeps: the sweeps skip it.
//!
//! **Place.** The port opens at the velum, `port_from_glottis_cm` along the oral tract, counted
//! on the internal grid in node centres: it is shared by the two oral nodes around the velum in
//! proportion to its place between them ([`PortPlace`]), so that it moves smoothly as the
//! tract's length changes (on a single node it stepped from node to node, and clicked). Where the
//! tongue closes the tract at the velum (a dorsal closure on the velum), the port opens into the
//! first open node behind the closure, the pharynx: a node inside the closure has almost no
//! volume, and flow from the nasal branch into it would have nowhere to go. Once moved behind a
//! closure it moves back only over nodes open wide ([`PORT_NODE_RETURN_AREA_CM2`], a
//! hysteresis): a dorsum grazing the velum closes the tract one frame and not the next, and the
//! port would otherwise jump between the nodes on either side of it, each jump a step in the
//! pressure that drives the nasal branch.
//!
//! Units: cgs, as in [`tube`](crate::tube).

use crate::nasal::PORT_LENGTH_CM;
use crate::tube::{CLOSED_AREA_CM2, Network, StepConstants};

/// Smallest mean area of the oral node the velopharyngeal port opens into, cm²: where the
/// tract is closed at the velum, the port opens behind the closure instead.
pub const PORT_NODE_MIN_AREA_CM2: f32 = 0.05;

/// Mean area the nodes between a port moved behind a closure and its place at the velum must
/// have for it to move back, cm² (four times [`PORT_NODE_MIN_AREA_CM2`]: a hysteresis).
pub const PORT_NODE_RETURN_AREA_CM2: f32 = 0.2;

/// Nasal pressure below which a closed-off nasal branch is put to sleep, dyn/cm² (154 dB below
/// 1 Pa: far below anything audible).
pub const NASAL_SLEEP_DYN_CM2: f32 = 1e-3;

/// Where the port joins the oral tract on the internal grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PortPlace {
    /// The oral node the port opens onto, counted from the glottis (0 is the first oral node).
    pub node: usize,
    /// The share of the port on the node after `node`, in `[0, 1)`; the rest is on `node`.
    pub weight: f32,
}

impl PortPlace {
    /// The place before any shape is given: the first oral node.
    pub const START: PortPlace = PortPlace {
        node: 0,
        weight: 0.0,
    };

    /// The port's place (the module doc) for a tract on a grid of `n` nodes of `dx_cm`, whose
    /// mean areas (cm²) `area_cm2` gives by node, the velum `from_glottis_cm` from the glottis.
    /// `previous` is the node of the last shape's place (none for a first shape, which is taken
    /// as it is).
    pub fn find(
        from_glottis_cm: f32,
        dx_cm: f32,
        n: usize,
        area_cm2: impl Fn(usize) -> f32,
        previous: Option<usize>,
    ) -> PortPlace {
        // The velum's place counted in node centres.
        let at = from_glottis_cm / dx_cm - 0.5;
        let velum = (at.max(0.0) as usize).min(n - 1);
        let mut port = velum;
        // Behind a closure at the velum: the first open node upstream.
        if let Some(k) = (0..=port)
            .rev()
            .find(|&k| area_cm2(k) >= PORT_NODE_MIN_AREA_CM2)
        {
            port = k;
        }
        // Back toward the velum only over nodes open wide.
        let wide = |k: usize| area_cm2(k) >= PORT_NODE_RETURN_AREA_CM2;
        if let Some(current) = previous
            && port > current
            && !(current + 1..=port).all(wide)
        {
            port = current;
        }
        // Shared only where the port is at the velum, and with the next node only as far as
        // that node is open (in full from the return area up), so that the share grows and
        // shrinks with it rather than switching.
        let weight = if port == velum && port + 1 < n {
            let opened = (area_cm2(port + 1) / PORT_NODE_RETURN_AREA_CM2).clamp(0.0, 1.0);
            (at - velum as f32).clamp(0.0, 1.0) * opened
        } else {
            0.0
        };
        PortPlace { node: port, weight }
    }
}

/// The port's junction (the module doc): its constants, fixed with the voice's air and nasal
/// tract.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Port {
    /// Air density `ρ`, g/cm³.
    rho: f32,
    /// `8πμ`, g/(cm·s).
    mu8pi: f32,
    /// Inertance of the upstream half of the first nasal section, g/cm⁴.
    half_inertance: f32,
}

impl Port {
    /// The port in air of density `rho` (g/cm³) and `8πμ` = `mu8pi` (g/(cm·s)), onto a first
    /// nasal section whose upstream half has inertance `half_inertance` (g/cm⁴).
    pub fn new(rho: f32, mu8pi: f32, half_inertance: f32) -> Port {
        Port {
            rho,
            mu8pi,
            half_inertance,
        }
    }

    /// Sets the port's junction in `net` for the coupling area `area_cm2` at `place`, or closes
    /// it and puts the nasal branch to sleep once it is quiet; an open port wakes the branch.
    /// Returns whether the branch fell asleep now (the nostrils' load then forgets its flow).
    pub fn refresh(
        &self,
        net: &mut Network,
        area_cm2: f32,
        place: &PortPlace,
        sc: &StepConstants,
    ) -> bool {
        let ap = area_cm2;
        if ap <= CLOSED_AREA_CM2 {
            net.close_port();
            return net.sleep_nasal_if_quiet(NASAL_SLEEP_DYN_CM2);
        }
        net.wake_nasal();
        let l = self.rho * PORT_LENGTH_CM / ap + self.half_inertance;
        let r = self.mu8pi * PORT_LENGTH_CM / (ap * ap)
            + 0.5 * self.rho * net.port_flow().abs() / (ap * ap);
        // `y Δt² / C ≤ 1` on the nodes the port opens onto.
        let mut c_port_node = net.oral_compliance(place.node, sc);
        if place.weight > 0.0 {
            c_port_node = c_port_node.min(net.oral_compliance(place.node + 1, sc));
        }
        let y = (1.0 / l).min(c_port_node / (sc.dt_tube * sc.dt_tube));
        net.set_port(y, r, sc);
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Mean areas of a 20-node tract with the given nodes closed.
    fn tract(closed: &[usize]) -> impl Fn(usize) -> f32 {
        let closed = closed.to_vec();
        move |k| if closed.contains(&k) { 0.0 } else { 2.0 }
    }

    #[test]
    fn an_open_tract_shares_the_port_between_the_nodes_around_the_velum() {
        // The velum 9 cm up a grid of 0.5 cm: node centres at 0.25 + 0.5 k, so 17.5 centres in.
        let p = PortPlace::find(9.0, 0.5, 20, tract(&[]), None);
        assert_eq!(p.node, 17);
        assert!((p.weight - 0.5).abs() < 1e-6, "{p:?}");
    }

    #[test]
    fn a_closure_at_the_velum_moves_the_port_behind_it_and_back_only_over_wide_nodes() {
        let behind = PortPlace::find(9.0, 0.5, 20, tract(&[16, 17]), None);
        assert_eq!(
            behind,
            PortPlace {
                node: 15,
                weight: 0.0
            }
        );
        // The closure opens to a narrow slit: the port stays behind it.
        let slit = |k: usize| if k == 16 { 0.1 } else { 2.0 };
        let stays = PortPlace::find(9.0, 0.5, 20, slit, Some(behind.node));
        assert_eq!(stays.node, 15);
        // Wide open again: back at the velum, shared.
        let back = PortPlace::find(9.0, 0.5, 20, tract(&[]), Some(behind.node));
        assert_eq!(back.node, 17);
        assert!(back.weight > 0.0);
    }
}
