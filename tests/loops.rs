//! The loops experiment with the fitted postures, against the seed's findings (*On loops and
//! articulatory biomechanics*, §3.2–3.3): forward loops with sliding along the palate in [ɑkɑ]
//! and [uku], less sliding in [iki], backward sliding in [ikɑ], loops that begin before the
//! closure, and friction that shrinks the loops without removing them. Also: the figures are
//! mirrored (anterior to the left) and show the nodes' paths, and `tractus loops` refuses bad
//! input.

#[path = "support/cli.rs"]
mod cli;
#[path = "../synth/tests/support/svg.rs"]
mod svg;

use std::sync::OnceLock;
use tractus_core::LIBRARY;
use tractus_synth::loops::{self, DEFAULT_FRICTION, Experiment, MIN_LOOP_AREA_MM2, Measure, NODES};

fn free() -> &'static Experiment {
    static E: OnceLock<Experiment> = OnceLock::new();
    E.get_or_init(|| loops::experiment(0.0, &LIBRARY).unwrap())
}

fn held() -> &'static Experiment {
    static E: OnceLock<Experiment> = OnceLock::new();
    E.get_or_init(|| loops::experiment(DEFAULT_FRICTION, &LIBRARY).unwrap())
}

fn get<'a>(e: &'a Experiment, name: &str) -> &'a Measure {
    e.measures.iter().find(|m| m.sequence.name == name).unwrap()
}

fn table(e: &Experiment) -> String {
    format!(
        "{}{}",
        loops::table(&e.measures),
        loops::node_table(&e.measures)
    )
}

/// Each sequence closes the tract at the velum or palate for a good part of the [k] hold.
#[test]
fn every_k_makes_a_closure() {
    for m in &free().measures {
        assert!(
            m.contact_ms >= 60.0 && m.closure_ms >= 60.0,
            "[{}]: contact {:.0} ms, closure {:.0} ms; no velar closure\n{}",
            m.sequence.text,
            m.contact_ms,
            m.closure_ms,
            table(free())
        );
    }
}

#[test]
fn aka_and_uku_loop_forward_and_slide_forward() {
    for name in ["aka", "uku"] {
        let m = get(free(), name);
        assert!(
            m.forward >= 3 && m.forward > m.backward,
            "[{name}]: {} of {NODES} forward loops\n{}",
            m.forward,
            table(free())
        );
        assert!(
            m.sliding_mm >= 1.5,
            "[{name}]: slides {:+.2} mm\n{}",
            m.sliding_mm,
            table(free())
        );
    }
}

#[test]
fn iki_slides_less_than_aka() {
    let (aka, iki) = (get(free(), "aka"), get(free(), "iki"));
    assert!(
        iki.contact_ms > 0.0 && iki.sliding_mm.abs() < aka.sliding_mm,
        "[iki] slides {:+.2} mm, [aka] {:+.2} mm\n{}",
        iki.sliding_mm,
        aka.sliding_mm,
        table(free())
    );
}

#[test]
fn ika_slides_backward() {
    let m = get(free(), "ika");
    assert!(
        m.contact_ms > 0.0 && m.sliding_mm < 0.0,
        "[ika] slides {:+.2} mm\n{}",
        m.sliding_mm,
        table(free())
    );
}

/// The path curves forward on the way up, before the node touches the palate.
#[test]
fn the_loops_begin_before_the_closure() {
    for name in ["aka", "uku"] {
        let m = get(free(), name);
        let a = m.approach_mm2.unwrap_or(0.0);
        assert!(
            a < -MIN_LOOP_AREA_MM2,
            "[{name}]: approach area {a:+.2} mm²\n{}",
            table(free())
        );
    }
}

#[test]
fn friction_shrinks_the_loops_but_does_not_remove_them() {
    for name in ["aka", "uku"] {
        let (f, h) = (get(free(), name), get(held(), name));
        let msg = format!(
            "[{name}] friction {DEFAULT_FRICTION}: sliding {:+.2} -> {:+.2} mm, width {:+.2} -> \
             {:+.2} mm, forward loops {} -> {}\n{}",
            f.sliding_mm,
            h.sliding_mm,
            f.width_mm,
            h.width_mm,
            f.forward,
            h.forward,
            table(held())
        );
        // Friction holds the dorsum where it touches: the sliding in contact shrinks. The
        // loop stays: it is still forward, still slides, and keeps most of its width (the
        // approach, before contact, is friction's to change only through the closure).
        assert!(h.sliding_mm < f.sliding_mm, "{msg}");
        assert!(h.sliding_mm > 0.0 && h.forward >= 1, "{msg}");
        assert!(h.width_mm > 0.5 * f.width_mm, "{msg}");
    }
}

#[test]
fn the_figures_are_mirrored_and_show_the_paths() {
    let e = free();
    let figs = e.figures().unwrap();
    assert_eq!(
        figs.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>(),
        ["aka.svg", "iki.svg", "uku.svg", "ika.svg"]
    );
    for (run, (_, fig)) in e.runs.iter().zip(&figs) {
        let panel = fig.panel("loops").unwrap();
        let els = svg::parse(&fig.svg);
        let width = loops::PATH_STROKE_PX.to_string();
        for k in 0..NODES {
            let c = loops::node_colour(k);
            let line = svg::all(&els, "polyline")
                .into_iter()
                .find(|l| {
                    l.attr("stroke") == svg::hex(c.0, c.1, c.2) && l.attr("stroke-width") == width
                })
                .unwrap();
            let path = loops::node_path(run, e.nodes[k]);
            let pts = line.points();
            assert_eq!(pts.len(), path.len());
            let tol = 1.5 / panel.px_per_x();
            for (&(px, py), &(x, y)) in pts.iter().zip(&path) {
                let (mx, my) = panel.to_data(px, py);
                // The panel's x is the mirrored Tractus x.
                assert!((-mx - x).abs() <= tol && (my - y).abs() <= tol);
            }
        }
        // Anterior (larger Tractus x) is drawn further left.
        assert!(panel.px_per_x() > 0.0);
        let (a, _) = panel.to_px(-80.0, 0.0);
        let (b, _) = panel.to_px(-60.0, 0.0);
        assert!(a < b);
    }
}

#[test]
fn bad_loops_arguments_are_refused() {
    let dir = cli::scratch_dir("loops-bad");
    let file = cli::write(&dir, "file", "x");
    let below = file.join("figs");
    for args in [
        vec!["loops", "--out", file.to_str().unwrap()],
        vec!["loops", "--out", below.to_str().unwrap()],
        vec!["loops", "--friction", "-1"],
        vec!["loops", "--friction", "abc"],
        vec!["loops", "--friction", "20"],
    ] {
        let out = cli::tractus(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(out.stdout.is_empty(), "{args:?}");
    }
    assert_eq!(std::fs::read(&file).unwrap(), b"x");
    let out = cli::tractus(&[
        "loops",
        "--friction",
        "--out",
        dir.join("figs").to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    for name in ["aka", "iki", "uku", "ika"] {
        assert!(dir.join("figs").join(format!("{name}.svg")).is_file());
        assert!(
            dir.join("figs")
                .join(format!("{name}_friction.svg"))
                .is_file()
        );
        assert!(
            text.lines().filter(|l| l.starts_with(name)).count() >= 3,
            "{text}"
        );
    }
    assert!(text.contains("with friction 0.3"), "{text}");
}
