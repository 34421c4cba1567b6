//! SVG drawing of the plant's midsagittal shape: the outer wall (upper incisor, palate, velum,
//! pharynx, larynx), the jaw (lower incisor and mandible body to the condyle), the lips, the
//! tongue's finite-element mesh with its outline, the muscle fibres (one colour per muscle), the
//! semi-polar grid lines as measured, and the outline nodes in contact.
//!
//! Drawn with plotters' SVG backend on a millimetre grid (Tractus frame: x toward the lips, y
//! up; 1 mm = `PX_PER_MM` px). The only text is an optional title ([`svg_titled`]), written as
//! an SVG `<text>` element, so no font file is needed.

use crate::error::{Error, Result};
use plotters::prelude::*;
use tractus_core::Plant;
use tractus_core::muscle::Muscle;
use tractus_core::speaker::{COLS, ELEMENTS, OUTLINE, element_nodes};

/// Pixels per millimetre.
pub const PX_PER_MM: f64 = 6.0;
/// The drawn region, mm: x from, x to, y from, y to.
const VIEW: (f64, f64, f64, f64) = (0.0, 135.0, 10.0, 140.0);

fn muscle_colour(m: Muscle) -> RGBColor {
    match m {
        Muscle::Ggp => RGBColor(214, 39, 40),
        Muscle::Gga => RGBColor(255, 127, 14),
        Muscle::Hyo => RGBColor(44, 160, 44),
        Muscle::Sty => RGBColor(31, 119, 180),
        Muscle::Ver => RGBColor(148, 103, 189),
        Muscle::Sl => RGBColor(140, 86, 75),
        Muscle::Il => RGBColor(227, 119, 194),
    }
}

fn pts(p: &[[f32; 2]]) -> Vec<(f64, f64)> {
    p.iter()
        .map(|q| (f64::from(q[0]), f64::from(q[1])))
        .collect()
}

/// The upper and lower lip contours at the plant's current lip aperture and protrusion: the lower
/// lip rides on the jaw; the lips' own opening beyond what the jaw gives is shared equally by
/// both lips; protrusion moves both forward.
pub fn lip_contours(plant: &Plant) -> (Vec<[f32; 2]>, Vec<[f32; 2]>) {
    let sp = plant.speaker();
    let art = plant.articulators();
    let jaw = plant.jaw_motion();
    let upper = sp.upper_lip.points();
    let lower: Vec<[f32; 2]> = sp
        .lower_lip
        .points()
        .iter()
        .map(|p| jaw.apply(*p))
        .collect();
    let low = upper.iter().fold(f32::MAX, |m, p| m.min(p[1]));
    let high = lower.iter().fold(f32::MIN, |m, p| m.max(p[1]));
    let extra = art.lip_aperture.q.max(0.0) - (low - high);
    let prot = art.lip_protrusion.q;
    let up = upper
        .iter()
        .map(|p| [p[0] + prot, p[1] + 0.5 * extra])
        .collect();
    let lo = lower
        .iter()
        .map(|p| [p[0] + prot, p[1] - 0.5 * extra])
        .collect();
    (up, lo)
}

/// The SVG text of the plant's current midsagittal shape.
pub fn svg(plant: &Plant) -> Result<String> {
    let (x0, x1, y0, y1) = VIEW;
    let w = ((x1 - x0) * PX_PER_MM) as u32;
    let h = ((y1 - y0) * PX_PER_MM) as u32;
    let mut buf = String::new();
    draw(plant, &mut buf, (w, h), None)
        .map_err(|e| Error::Internal(format!("drawing the SVG: {e}")))?;
    Ok(buf)
}

/// As [`svg`], with `title` written in the top left corner.
pub fn svg_titled(plant: &Plant, title: &str) -> Result<String> {
    let (x0, x1, y0, y1) = VIEW;
    let w = ((x1 - x0) * PX_PER_MM) as u32;
    let h = ((y1 - y0) * PX_PER_MM) as u32;
    let mut buf = String::new();
    draw(plant, &mut buf, (w, h), Some(title))
        .map_err(|e| Error::Internal(format!("drawing the SVG: {e}")))?;
    Ok(buf)
}

fn draw(
    plant: &Plant,
    buf: &mut String,
    size: (u32, u32),
    title: Option<&str>,
) -> std::result::Result<(), Box<dyn std::error::Error>> {
    let (x0, x1, y0, y1) = VIEW;
    let root = SVGBackend::with_string(buf, size).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root).build_cartesian_2d(x0..x1, y0..y1)?;
    let sp = plant.speaker();
    let jaw = plant.jaw_motion();
    let lar = plant.articulators().larynx_motion();
    let wall = BLACK.stroke_width(3);
    let thin = RGBColor(120, 120, 120).stroke_width(1);

    // Grid lines of the last measurement, under everything else.
    let t = plant.tract();
    for k in 0..t.lines {
        let colour = if t.closed[k] {
            RGBColor(220, 0, 0)
        } else {
            RGBColor(150, 190, 230)
        };
        chart.draw_series(std::iter::once(PathElement::new(
            pts(&[t.inner_mm[k], t.outer_mm[k]]),
            colour.stroke_width(1),
        )))?;
    }

    // Outer wall; its laryngeal part moves with the larynx.
    let outer: Vec<[f32; 2]> = sp
        .outer_wall
        .points()
        .iter()
        .enumerate()
        .map(|(i, p)| {
            if i >= sp.outer_wall_larynx {
                lar.apply(*p)
            } else {
                *p
            }
        })
        .collect();
    chart.draw_series(std::iter::once(PathElement::new(pts(&outer), wall)))?;
    chart.draw_series(std::iter::once(PathElement::new(
        pts(sp.upper_incisor_labial.points()),
        wall,
    )))?;
    let larynx: Vec<[f32; 2]> = sp
        .larynx_front
        .points()
        .iter()
        .map(|p| lar.apply(*p))
        .collect();
    chart.draw_series(std::iter::once(PathElement::new(pts(&larynx), wall)))?;

    // Jaw: the lower incisor and a schematic mandible body from its root to the condyle.
    let incisor: Vec<[f32; 2]> = sp
        .lower_incisor
        .points()
        .iter()
        .map(|p| jaw.apply(*p))
        .collect();
    let jaw_style = RGBColor(90, 90, 90).stroke_width(3);
    chart.draw_series(std::iter::once(PathElement::new(pts(&incisor), jaw_style)))?;
    let root_pt = incisor[0];
    let condyle = jaw.apply(sp.condyle_mm);
    let angle = jaw.apply([sp.condyle_mm[0] + 5.0, root_pt[1] - 18.0]);
    chart.draw_series(std::iter::once(PathElement::new(
        pts(&[
            root_pt,
            [root_pt[0] - 30.0 * jaw.cos, root_pt[1] - 12.0],
            angle,
            condyle,
        ]),
        RGBColor(170, 170, 170).stroke_width(2),
    )))?;
    chart.draw_series(std::iter::once(Circle::new(
        (f64::from(condyle[0]), f64::from(condyle[1])),
        4,
        RGBColor(90, 90, 90).filled(),
    )))?;

    // Lips.
    let (upper, lower) = lip_contours(plant);
    let lip = RGBColor(200, 80, 110).stroke_width(3);
    chart.draw_series(std::iter::once(PathElement::new(pts(&upper), lip)))?;
    chart.draw_series(std::iter::once(PathElement::new(pts(&lower), lip)))?;

    // Tongue mesh, outline and fibres.
    let x = plant.nodes_mm();
    for e in 0..ELEMENTS {
        let q = element_nodes(e);
        let mut ring: Vec<[f32; 2]> = q.iter().map(|&n| x[n]).collect();
        ring.push(x[q[0]]);
        chart.draw_series(std::iter::once(PathElement::new(pts(&ring), thin)))?;
    }
    let outline: Vec<[f32; 2]> = OUTLINE.iter().map(|&n| x[n]).collect();
    chart.draw_series(std::iter::once(PathElement::new(
        pts(&outline),
        RGBColor(160, 20, 20).stroke_width(3),
    )))?;
    for (k, f) in sp.fibres().iter().enumerate() {
        let mut chain: Vec<[f32; 2]> = Vec::new();
        if let Some(a) = sp.anchor_mm(f.anchor) {
            chain.push(match f.anchor {
                tractus_core::speaker::Anchor::Styloid => a,
                _ => lar.apply(a),
            });
        }
        chain.extend(f.points().iter().map(|p| p.at(x)));
        // Line width grows with the fibre's tension (1 px at rest, 4 px at saturation).
        let tension = plant.state().fibres.force_n[k];
        let width = 1 + (3.0 * (tension / 20.0).clamp(0.0, 1.0)).round() as u32;
        chart.draw_series(std::iter::once(PathElement::new(
            pts(&chain),
            muscle_colour(f.muscle).stroke_width(width),
        )))?;
    }
    // Insertion column (held by the jaw) and the contact nodes.
    for r in 0..tractus_core::speaker::ROWS {
        let p = x[r * COLS];
        chart.draw_series(std::iter::once(Circle::new(
            (f64::from(p[0]), f64::from(p[1])),
            2,
            RGBColor(90, 90, 90).filled(),
        )))?;
    }
    let st = plant.state();
    for (i, &n) in OUTLINE.iter().enumerate() {
        if st.contact.wall[i] || st.contact.incisor[i] {
            let p = x[n];
            chart.draw_series(std::iter::once(Circle::new(
                (f64::from(p[0]), f64::from(p[1])),
                4,
                RGBColor(220, 0, 0).filled(),
            )))?;
        }
    }
    if let Some(title) = title {
        root.draw(&Text::new(
            title.to_string(),
            (12, 12),
            ("sans-serif", 22).into_font().color(&BLACK),
        ))?;
    }
    root.present()?;
    Ok(())
}
