//! `area.svg`: the area function over time, and the velopharyngeal port.
//!
//! Top panel, `"area"`: a heat map over time (s, x) and distance from the glottis (cm, y). The
//! control frames are grouped into at most [`MAX_COLUMNS`] columns; in a column the area
//! function's sections are placed by the section lengths of the column's middle frame (so the
//! tract's length changes show), each coloured by the **smallest** area the section had in the
//! column's frames, so a brief closure is never averaged away. Colour is `log10` of the area on
//! the viridis map from [`MIN_AREA_CM2`] (dark) to [`MAX_AREA_CM2`] (light), clamped, in
//! [`LEVELS`] steps; a closed section (area 0) is black. Neighbouring sections of one column
//! at the same level are drawn as one cell. A colour bar on the right gives the scale.
//!
//! Bottom panel, `"velum"`: the velopharyngeal port's area (cm²) over the same time axis.

use super::{Figure, Panel, drawing, viridis};
use crate::engine::Trace;
use crate::error::{Error, Result};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Most time columns of the heat map.
pub const MAX_COLUMNS: usize = 240;
/// Area at the dark end of the colour map, cm².
pub const MIN_AREA_CM2: f64 = 0.01;
/// Area at the light end of the colour map, cm².
pub const MAX_AREA_CM2: f64 = 10.0;
/// Colour steps of the open areas.
pub const LEVELS: usize = 64;
/// The colour of a closed section.
pub const CLOSED: RGBColor = RGBColor(0, 0, 0);

/// The colour level of area `a_cm2`: `None` for a closed section, else 0 (at or below
/// [`MIN_AREA_CM2`]) to `LEVELS - 1` (at or above [`MAX_AREA_CM2`]).
pub fn area_level(a_cm2: f64) -> Option<usize> {
    if a_cm2 <= 0.0 || a_cm2.is_nan() {
        return None;
    }
    let (lo, hi) = (MIN_AREA_CM2.log10(), MAX_AREA_CM2.log10());
    let u = ((a_cm2.log10() - lo) / (hi - lo)).clamp(0.0, 1.0);
    Some((u * (LEVELS - 1) as f64).round() as usize)
}

/// The colour of area `a_cm2`.
pub fn area_colour(a_cm2: f64) -> RGBColor {
    match area_level(a_cm2) {
        None => CLOSED,
        Some(k) => viridis(k as f64 / (LEVELS - 1) as f64),
    }
}

/// One cell of the heat map: one or more neighbouring sections of a column at one level.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    /// Time span, s.
    pub t_s: [f64; 2],
    /// Distance from the glottis, cm.
    pub d_cm: [f64; 2],
    /// The smallest area of its sections over the column's frames, cm².
    pub area_cm2: f64,
}

/// The heat map's cells, column by column, glottis to lips in each column.
pub fn cells(trace: &Trace) -> Result<Vec<Cell>> {
    let t = trace
        .column("t_s")
        .ok_or_else(|| Error::Internal("the trace has no time column".into()))?;
    let mut sections = 0;
    while trace.column(&format!("area{sections}_cm2")).is_some() {
        sections += 1;
    }
    let area: Vec<usize> = (0..sections)
        .filter_map(|j| trace.column(&format!("area{j}_cm2")))
        .collect();
    let length: Vec<usize> = (0..sections)
        .filter_map(|j| trace.column(&format!("length{j}_cm")))
        .collect();
    if sections == 0 || length.len() != sections {
        return Err(Error::Internal(
            "the trace has no area function columns".into(),
        ));
    }
    let n = trace.rows.len();
    let cols = n.min(MAX_COLUMNS);
    let mut out: Vec<Cell> = Vec::with_capacity(cols * sections);
    // A frame covers (t - dt, t]; dt from the first two frames.
    let dt = match trace.rows.get(1) {
        Some(r) => f64::from(r[t] - trace.rows[0][t]),
        None => trace.rows.first().map_or(0.0, |r| f64::from(r[t])),
    };
    for c in 0..cols {
        let (a, b) = (c * n / cols, (c + 1) * n / cols);
        let frames = &trace.rows[a..b];
        let mid = &trace.rows[(a + b) / 2];
        let t0 = f64::from(frames[0][t]) - dt;
        let t1 = f64::from(frames[frames.len() - 1][t]);
        let mut d = 0.0f64;
        for j in 0..sections {
            let len = f64::from(mid[length[j]]);
            if !(len.is_finite() && len > 0.0) {
                continue;
            }
            let a_min = frames
                .iter()
                .map(|r| f64::from(r[area[j]]))
                .filter(|v| v.is_finite())
                .fold(f64::INFINITY, f64::min);
            match out.last_mut() {
                Some(last)
                    if j > 0
                        && last.t_s == [t0, t1]
                        && last.d_cm[1] == d
                        && area_level(last.area_cm2) == area_level(a_min) =>
                {
                    last.d_cm[1] = d + len;
                    last.area_cm2 = last.area_cm2.min(a_min);
                }
                _ => out.push(Cell {
                    t_s: [t0, t1],
                    d_cm: [d, d + len],
                    area_cm2: a_min,
                }),
            }
            d += len;
        }
    }
    Ok(out)
}

/// The figure: see the module doc. Panels `"area"` (s, cm from the glottis), `"velum"` (s, cm²)
/// and `"colour_bar"` (x unused, log10 of the area in cm²).
pub fn figure(trace: &Trace) -> Result<Figure> {
    let cells = cells(trace)?;
    let t = trace.series("t_s").unwrap_or_default();
    let velum = trace
        .series("velum_cm2")
        .ok_or_else(|| Error::Internal("the trace has no velum column".into()))?;
    let t_end = cells.iter().map(|c| c.t_s[1]).fold(0.0, f64::max).max(1e-3);
    let t_start = cells.iter().map(|c| c.t_s[0]).fold(t_end, f64::min);
    let d_max = cells.iter().map(|c| c.d_cm[1]).fold(1.0, f64::max);
    let v_max = velum
        .iter()
        .map(|&v| f64::from(v))
        .fold(0.5, f64::max)
        .min(10.0);

    let (w, h) = (1100u32, 720u32);
    let mut svg = String::new();
    let mut panels = Vec::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(drawing("the area function"))?;
        let (top, bottom) = root.split_vertically(540);
        let (heat, bar) = top.split_horizontally(w - 110);

        let mut chart = ChartBuilder::on(&heat)
            .caption(
                "Area function (log area; black = closed)",
                ("sans-serif", 18),
            )
            .margin(8)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(t_start..t_end, 0.0..d_max)
            .map_err(drawing("the area function"))?;
        chart
            .configure_mesh()
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 14))
            .disable_mesh()
            .x_desc("time (s)")
            .y_desc("distance from the glottis (cm)")
            .draw()
            .map_err(drawing("the area function's axes"))?;
        chart
            .draw_series(cells.iter().map(|c| {
                Rectangle::new(
                    [(c.t_s[0], c.d_cm[0]), (c.t_s[1], c.d_cm[1])],
                    area_colour(c.area_cm2).filled(),
                )
            }))
            .map_err(drawing("the area cells"))?;
        panels.push(Panel::of("area", &chart, (t_start, t_end), (0.0, d_max)));

        // Colour bar: log10 area from MIN to MAX, and the closed colour under it.
        let (lo, hi) = (MIN_AREA_CM2.log10(), MAX_AREA_CM2.log10());
        let mut cb = ChartBuilder::on(&bar)
            .caption("area (cm²)", ("sans-serif", 14))
            .margin_top(8)
            .margin_bottom(48)
            .margin_left(12)
            .margin_right(8)
            .right_y_label_area_size(48)
            .build_cartesian_2d(0.0..1.0, (lo - 0.3)..hi)
            .map_err(drawing("the colour bar"))?;
        cb.configure_mesh()
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 14))
            .disable_mesh()
            .disable_x_axis()
            .y_labels(5)
            .y_label_formatter(&|v| {
                if *v < lo - 1e-9 {
                    String::new()
                } else {
                    format!("{}", 10f64.powf(*v))
                }
            })
            .draw()
            .map_err(drawing("the colour bar's axis"))?;
        cb.draw_series((0..LEVELS).map(|k| {
            let a = lo + (hi - lo) * k as f64 / LEVELS as f64;
            let b = lo + (hi - lo) * (k + 1) as f64 / LEVELS as f64;
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                area_colour(10f64.powf(0.5 * (a + b))).filled(),
            )
        }))
        .map_err(drawing("the colour bar"))?;
        cb.draw_series(std::iter::once(Rectangle::new(
            [(0.0, lo - 0.3), (1.0, lo - 0.1)],
            CLOSED.filled(),
        )))
        .map_err(drawing("the colour bar"))?;
        let (px, py) = cb.backend_coord(&(1.0, lo - 0.2));
        root.draw(&Text::new(
            "closed",
            (px + 6, py),
            TextStyle::from(("sans-serif", 13).into_font()).pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(drawing("the colour bar"))?;
        panels.push(Panel::of("colour_bar", &cb, (0.0, 1.0), (lo - 0.3, hi)));

        let (vel_area, _) = bottom.split_horizontally(w - 110);
        let mut vc = ChartBuilder::on(&vel_area)
            .caption("Velopharyngeal port", ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(35)
            .y_label_area_size(60)
            .build_cartesian_2d(t_start..t_end, 0.0..v_max)
            .map_err(drawing("the velum"))?;
        vc.configure_mesh()
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 14))
            .light_line_style(WHITE)
            .x_desc("time (s)")
            .y_desc("port (cm²)")
            .y_labels(4)
            .draw()
            .map_err(drawing("the velum's axes"))?;
        vc.draw_series(std::iter::once(PathElement::new(
            t.iter()
                .zip(&velum)
                .map(|(&t, &v)| (f64::from(t), f64::from(v)))
                .collect::<Vec<_>>(),
            RGBColor(31, 119, 180).stroke_width(2),
        )))
        .map_err(drawing("the velum"))?;
        panels.push(Panel::of("velum", &vc, (t_start, t_end), (0.0, v_max)));
        root.present().map_err(drawing("the area function"))?;
    }
    Ok(Figure { svg, panels })
}
