//! Posture probe: holds many postures of the plant, one per input line, and reports each as JSON,
//! for scripts that search the command space (`tools/posture_search.py`).
//!
//! Each input line is a JSON object with any of the keys `GGP GGA HYO STY VER SL IL` (λ shifts,
//! mm), `jaw` (deg), `condyle` (mm), `lip_aperture` (mm, default: the rest aperture),
//! `lip_protrusion` (mm), `velum` (cm²), `larynx` (mm) and `settle` (s, default 1). The plant
//! starts from rest for every line, exactly as `tractus posture` does. Each output line is a
//! JSON object: `formants_hz` (F1..F4 of the frequency-domain reference, empty when the tract is
//! closed), `areas_cm2` and `lengths_cm` (glottis to lips), `distance_mm` and `closed` (per grid
//! line), `outer_mm` (the wall end of each grid line), `outline_mm`, `contact_wall` (per outline
//! node), `contact_force_n`, `max_penetration_mm` (over the whole hold), `max_speed_mm_s` (of
//! any node at the end: near 0 when settled) and `fault`.
//!
//! `cargo run --release --example posture_probe < postures.jsonl`

use std::io::{BufRead, Write};
use tractus::acoustics::transfer::{Config, Search, resonances};
use tractus::core::{MotorCommand, Muscle, Plant, PlantParams, Speaker};

fn main() {
    let speaker = Speaker::generic_male();
    let params = PlantParams::default();
    let rest_plant = Plant::new(&speaker, params).expect("the generic plant");
    let stdin = std::io::stdin();
    let mut out = std::io::stdout().lock();
    for line in stdin.lock().lines() {
        let line = line.expect("stdin");
        if line.trim().is_empty() {
            continue;
        }
        let v: serde_json::Value = match serde_json::from_str(&line) {
            Ok(v) => v,
            Err(e) => {
                writeln!(out, "{}", serde_json::json!({ "error": e.to_string() })).unwrap();
                continue;
            }
        };
        let num = |k: &str| {
            v.get(k)
                .and_then(serde_json::Value::as_f64)
                .map(|x| x as f32)
        };
        let mut cmd = MotorCommand::rest(&speaker);
        for m in Muscle::ALL {
            if let Some(d) = num(m.name()) {
                cmd.delta_lambda_mm[m.index()] = d;
            }
        }
        cmd.jaw_rotation_deg = num("jaw").unwrap_or(0.0);
        cmd.jaw_translation_mm = num("condyle").unwrap_or(0.0);
        cmd.lip_aperture_mm = num("lip_aperture").unwrap_or(cmd.lip_aperture_mm);
        cmd.lip_protrusion_mm = num("lip_protrusion").unwrap_or(0.0);
        cmd.velum_cm2 = num("velum").unwrap_or(0.0);
        cmd.larynx_height_mm = num("larynx").unwrap_or(0.0);
        let settle = num("settle").unwrap_or(1.0).clamp(0.001, 10.0);

        let mut p = rest_plant.clone();
        let mut pen = 0.0f32;
        for _ in 0..(settle / params.frame_s).round() as usize {
            p.step(&cmd);
            pen = pen.max(p.max_penetration_mm());
        }
        let af = p.area_function();
        let formants: Vec<f64> = if af.areas_cm2().contains(&0.0) {
            Vec::new()
        } else {
            resonances(af, &Config::lossy(), &Search::default())
                .map(|r| r.formants().iter().take(4).map(|f| f.f_hz).collect())
                .unwrap_or_default()
        };
        let t = p.tract();
        let st = p.state();
        let speed =
            st.v.iter()
                .map(|v| (v[0] * v[0] + v[1] * v[1]).sqrt())
                .fold(0.0f32, f32::max);
        let report = serde_json::json!({
            "formants_hz": formants,
            "areas_cm2": af.areas_cm2(),
            "lengths_cm": af.lengths_cm(),
            "distance_mm": &t.distance_mm[..t.lines],
            "closed": &t.closed[..t.lines],
            "outer_mm": &t.outer_mm[..t.lines],
            "outline_mm": p.outline_mm().to_vec(),
            "contact_wall": st.contact.wall.to_vec(),
            "contact_force_n": p.contact_force_n(),
            "max_penetration_mm": pen,
            "max_speed_mm_s": speed,
            "fault": p.fault().is_some(),
        });
        writeln!(out, "{report}").unwrap();
    }
}
