//! `trajectories.svg`: the path of every tongue surface node over a render, under the palate
//! and velum.
//!
//! One polyline per surface node (tip, node 0, to root), in the trace's frame order, coloured
//! from the tip (dark) to the root (light) along the viridis map; a dot marks where each path
//! starts. Over them, in black, the outer wall from the upper incisor over the hard palate and
//! the velum down the pharynx (the speaker's fixed contour; the laryngeal part, which moves with
//! the larynx, is left out). Tractus frame, mm, one scale on both axes: x grows toward the lips
//! (to the right), y up.

use super::{Figure, Panel, drawing, viridis};
use crate::engine::{Trace, surface_nodes};
use crate::error::{Error, Result};
use plotters::prelude::*;
use tractus_core::Speaker;

/// Pixels per millimetre.
pub const PX_PER_MM: f64 = 8.0;
/// Margin around the data, mm.
const PAD_MM: f64 = 4.0;
/// Stroke width of a node's path, px.
pub const NODE_STROKE_PX: u32 = 2;
/// Stroke width of the wall, px.
pub const WALL_STROKE_PX: u32 = 3;

/// The colour of surface node `i` of `n`.
pub fn node_colour(i: usize, n: usize) -> RGBColor {
    viridis(0.85 * i as f64 / (n.max(2) - 1) as f64)
}

/// The path of surface node `i` over the trace, mm, Tractus frame.
pub fn node_path(trace: &Trace, i: usize) -> Result<Vec<(f64, f64)>> {
    let cx = trace.column(&format!("surf{i}_x_mm"));
    let cy = trace.column(&format!("surf{i}_y_mm"));
    let (Some(cx), Some(cy)) = (cx, cy) else {
        return Err(Error::Internal(format!(
            "the trace has no column for surface node {i}"
        )));
    };
    Ok(trace
        .rows
        .iter()
        .map(|r| (f64::from(r[cx]), f64::from(r[cy])))
        .collect())
}

/// The outer wall drawn with the trajectories: from the upper incisor edge to the first vertex
/// carried by the larynx.
pub fn wall(speaker: &Speaker) -> Vec<(f64, f64)> {
    speaker.outer_wall.points()[..speaker.outer_wall_larynx]
        .iter()
        .map(|p| (f64::from(p[0]), f64::from(p[1])))
        .collect()
}

/// The figure: see the module doc. Its one panel is `"trajectories"`, in mm.
pub fn figure(trace: &Trace, speaker: &Speaker) -> Result<Figure> {
    let n = surface_nodes();
    let paths: Vec<Vec<(f64, f64)>> = (0..n).map(|i| node_path(trace, i)).collect::<Result<_>>()?;
    let wall = wall(speaker);
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in paths.iter().flatten().chain(&wall) {
        if x.is_finite() && y.is_finite() {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    let (x0, x1, y0, y1) = (x0 - PAD_MM, x1 + PAD_MM, y0 - PAD_MM, y1 + PAD_MM);
    let (left, bottom, top, right) = (60u32, 50u32, 40u32, 20u32);
    let w = ((x1 - x0) * PX_PER_MM).round() as u32 + left + right;
    let h = ((y1 - y0) * PX_PER_MM).round() as u32 + top + bottom;
    let mut svg = String::new();
    let panel;
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        let err = drawing("the trajectories");
        root.fill(&WHITE).map_err(err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "Tongue surface node trajectories (tip dark, root light)",
                ("sans-serif", 18),
            )
            .margin_top(4)
            .margin_right(right)
            .x_label_area_size(bottom - 10)
            .y_label_area_size(left)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(drawing("the trajectories"))?;
        chart
            .configure_mesh()
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 14))
            .x_desc("x (mm, toward the lips)")
            .y_desc("y (mm, up)")
            .light_line_style(WHITE)
            .bold_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(drawing("the trajectories' axes"))?;
        chart
            .draw_series(std::iter::once(PathElement::new(
                wall.clone(),
                BLACK.stroke_width(WALL_STROKE_PX),
            )))
            .map_err(drawing("the wall"))?;
        for (i, p) in paths.iter().enumerate() {
            let c = node_colour(i, n);
            chart
                .draw_series(std::iter::once(PathElement::new(
                    p.clone(),
                    c.stroke_width(NODE_STROKE_PX),
                )))
                .map_err(drawing("a node's path"))?;
        }
        for (i, p) in paths.iter().enumerate() {
            if let Some(&start) = p.first() {
                chart
                    .draw_series(std::iter::once(Circle::new(
                        start,
                        3,
                        node_colour(i, n).filled(),
                    )))
                    .map_err(drawing("a start mark"))?;
            }
        }
        panel = Panel::of("trajectories", &chart, (x0, x1), (y0, y1));
        root.present().map_err(drawing("the trajectories"))?;
    }
    Ok(Figure {
        svg,
        panels: vec![panel],
    })
}
