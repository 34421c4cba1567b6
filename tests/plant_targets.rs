//! What the plant can articulate, held from rest for 1 s with the frequency-domain formants of
//! `tractus posture`: the velar closures of Perrier, Payan, Zandipour & Perkell (2003) made by
//! the posterior genioglossus and the styloglossus alone (the back [k] against the soft palate,
//! the front [k] further forward), an alveolar closure with the tongue tip, the narrow alveolar
//! channel of [s], and the vowels /i/, /ɑ/ and /u/ inside the spread of Hillenbrand et al.
//! (1995, JASA 97:3099–3111) for men (mean ± 1.5 SD, `vowels_hillenbrand_1995.csv`).
//!
//! Each command was found by searching the command space (`tools/posture_search.py`) and is
//! written here rounded; every one also holds when any of its values moves by a unit, so the
//! assertions test the plant, not a knife edge.
//!
//! `cargo test --release --test plant_targets -- --nocapture` prints what each posture reached.

mod plant_support;
use plant_support::*;
use tractus::core::speaker::{COLS, OUTLINE};
use tractus::core::{MotorCommand, Muscle, Plant};

/// `(muscle, λ shift mm)` pairs, jaw rotation (deg), condyle translation (mm), larynx (mm).
fn command(
    rest: &MotorCommand,
    shifts: &[(Muscle, f32)],
    jaw: f32,
    condyle: f32,
    larynx: f32,
) -> MotorCommand {
    let mut c = *rest;
    for &(m, d) in shifts {
        c.delta_lambda_mm[m.index()] = d;
    }
    c.jaw_rotation_deg = jaw;
    c.jaw_translation_mm = condyle;
    c.larynx_height_mm = larynx;
    c
}

/// Holds `cmd` from rest for 1 s; returns the plant and the deepest penetration met on the way.
fn hold(cmd: &MotorCommand) -> (Plant, f32) {
    let (_, mut plant, _) = settled(0.0);
    let mut worst = 0.0f32;
    for _ in 0..(1.0 / plant.params().frame_s) as usize {
        plant.step(cmd);
        worst = worst.max(plant.max_penetration_mm());
    }
    assert!(plant.fault().is_none());
    (plant, worst)
}

/// Index of the speaker's outer-wall segment nearest to `p`.
fn wall_segment(plant: &Plant, p: [f32; 2]) -> usize {
    let w = plant.speaker().outer_wall.points();
    (0..w.len() - 1)
        .min_by(|&a, &b| seg_dist(w[a], w[a + 1], p).total_cmp(&seg_dist(w[b], w[b + 1], p)))
        .unwrap()
}

fn seg_dist(a: [f32; 2], b: [f32; 2], p: [f32; 2]) -> f32 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let t = (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / (d[0] * d[0] + d[1] * d[1]))
        .clamp(0.0, 1.0);
    ((a[0] + t * d[0] - p[0]).powi(2) + (a[1] + t * d[1] - p[1]).powi(2)).sqrt()
}

/// The closed grid lines and, for each, the outer-wall segment it ends on.
fn closures(plant: &Plant) -> Vec<(usize, usize)> {
    let t = plant.tract();
    (0..t.lines)
        .filter(|&k| t.closed[k])
        .map(|k| (k, wall_segment(plant, t.outer_mm[k])))
        .collect()
}

/// Every closed line crosses an outline segment with an end in contact with the outer wall, so it
/// ends within that segment's length (plus the 1 mm closing distance) of a touching node: the
/// tract is closed where the tongue touches.
fn closed_where_it_touches(plant: &Plant) {
    let outline = plant.outline_mm();
    let st = plant.state();
    let dist = |a: [f32; 2], b: [f32; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    let touching: Vec<[f32; 2]> = (0..OUTLINE.len())
        .filter(|&i| st.contact.wall[i])
        .map(|i| outline[i])
        .collect();
    assert!(!touching.is_empty(), "no contact");
    let longest = (0..OUTLINE.len() - 1)
        .filter(|&i| st.contact.wall[i] || st.contact.wall[i + 1])
        .map(|i| dist(outline[i], outline[i + 1]))
        .fold(0.0f32, f32::max);
    let t = plant.tract();
    for (k, _) in closures(plant) {
        let p = t.outer_mm[k];
        let near = touching
            .iter()
            .map(|&q| dist(p, q))
            .fold(f32::MAX, f32::min);
        assert!(
            near <= longest + 1.0,
            "closed line {k} is {near} mm from any contact (segments up to {longest} mm)"
        );
    }
}

fn back_k(rest: &MotorCommand) -> MotorCommand {
    // GGP and STY recruited; the other muscles relaxed (thresholds above rest); the jaw closed a
    // little; the hyoid raised (the tongue root hangs from it).
    use Muscle::*;
    command(
        rest,
        &[
            (Ggp, -3.0),
            (Sty, -20.0),
            (Gga, 10.0),
            (Hyo, 10.0),
            (Sl, 10.0),
            (Il, 10.0),
            (Ver, 5.0),
        ],
        -2.0,
        0.0,
        14.0,
    )
}

#[test]
fn back_k_closes_the_tract_against_the_soft_palate_with_ggp_and_sty() {
    let (_, _, rest) = settled(0.0);
    let (plant, pen) = hold(&back_k(&rest));
    let sp = plant.speaker();
    let cl = closures(&plant);
    eprintln!(
        "back [k]: closed lines (line, wall segment) {cl:?}, velum segments {}..{}, penetration at \
         most {pen:.3} mm, contact force {:.2} N",
        sp.outer_wall_pns,
        sp.outer_wall_uvula,
        plant.contact_force_n()
    );
    assert!(
        plant.area_function().areas_cm2().contains(&0.0),
        "not closed"
    );
    assert!(pen <= 1.0, "penetration {pen} mm");
    assert!(
        cl.iter()
            .any(|&(_, s)| s >= sp.outer_wall_pns && s < sp.outer_wall_uvula),
        "no closure on the velum: {cl:?}"
    );
    closed_where_it_touches(&plant);
}

#[test]
fn front_k_closes_further_forward_on_the_hard_palate() {
    let (_, _, rest) = settled(0.0);
    use Muscle::*;
    let front = command(&rest, &[(Ggp, -11.0), (Sty, -10.0)], -2.0, 1.0, 11.0);
    let (plant, pen) = hold(&front);
    let (back, _) = hold(&back_k(&rest));
    let sp = plant.speaker();
    let cl = closures(&plant);
    let cl_back = closures(&back);
    eprintln!("front [k]: closed lines {cl:?}, penetration at most {pen:.3} mm");
    assert!(
        plant.area_function().areas_cm2().contains(&0.0),
        "not closed"
    );
    assert!(pen <= 1.0, "penetration {pen} mm");
    // On the hard palate only, and its rearmost closed line ahead of the back [k]'s.
    assert!(cl.iter().all(|&(_, s)| s < sp.outer_wall_pns), "{cl:?}");
    let rear = |c: &[(usize, usize)]| c.iter().map(|&(k, _)| k).min().unwrap();
    assert!(
        rear(&cl) >= rear(&cl_back) + 3,
        "front {cl:?} back {cl_back:?}"
    );
    closed_where_it_touches(&plant);
}

#[test]
fn the_tongue_tip_closes_the_tract_at_the_alveolar_ridge() {
    let (_, _, rest) = settled(0.0);
    use Muscle::*;
    let t = command(
        &rest,
        &[
            (Sl, -20.0),
            (Ver, -3.0),
            (Gga, 20.0),
            (Sty, 15.0),
            (Il, 15.0),
        ],
        -3.0,
        0.0,
        8.0,
    );
    let (plant, pen) = hold(&t);
    let sp = plant.speaker();
    let edge = sp.outer_wall.points()[0];
    let tract = plant.tract();
    let cl = closures(&plant);
    eprintln!("[t]: closed lines {cl:?}, penetration at most {pen:.3} mm");
    assert!(pen <= 1.0, "penetration {pen} mm");
    assert!(!cl.is_empty(), "not closed");
    // Closed within 15 mm of the upper incisor edge (the alveolar ridge), nowhere behind it,
    // by the tip: the outline nodes of the tip row and the first surface node touch.
    for &(k, _) in &cl {
        let p = tract.outer_mm[k];
        let d = ((p[0] - edge[0]).powi(2) + (p[1] - edge[1]).powi(2)).sqrt();
        assert!(
            d < 15.0,
            "closed line {k} is {d} mm behind the incisor edge"
        );
    }
    let st = plant.state();
    assert!(
        (0..COLS + 1).any(|i| st.contact.wall[i]),
        "the tip does not touch"
    );
    assert!(
        (COLS + 3..OUTLINE.len()).all(|i| !st.contact.wall[i]),
        "the dorsum touches too"
    );
    closed_where_it_touches(&plant);
}

#[test]
fn s_has_a_narrow_alveolar_channel() {
    let (_, _, rest) = settled(0.0);
    use Muscle::*;
    // A stable channel at the alveolar ridge: the blade raised by SL and GGP, its middle held
    // down by GGA and VER, the jaw nearly closed and a little forward.
    let s = command(
        &rest,
        &[
            (Ggp, -15.2),
            (Gga, -14.6),
            (Hyo, 14.9),
            (Sty, 10.8),
            (Ver, -6.4),
            (Sl, -14.9),
            (Il, 14.6),
        ],
        -2.1,
        4.5,
        6.9,
    );
    let (plant, _) = hold(&s);
    let af = plant.area_function();
    let (i, a) = af.narrowest();
    let behind_lips = af.total_length_cm() - af.center_cm(i);
    let next = af
        .areas_cm2()
        .iter()
        .enumerate()
        .filter(|&(k, _)| k != i)
        .map(|(_, &x)| x)
        .fold(f32::MAX, f32::min);
    eprintln!(
        "[s]: narrowest {a:.3} cm² at {behind_lips:.2} cm behind the lips; next narrowest {next:.3} cm²"
    );
    assert!((0.05..=0.15).contains(&a), "{a} cm²");
    assert!(
        (1.5..=2.5).contains(&behind_lips),
        "{behind_lips} cm behind the lips"
    );
    assert!(next > 1.3 * a, "a second constriction of {next} cm²");
}

/// F1, F2 of a vowel posture inside Hillenbrand's men's mean ± 1.5 SD.
fn assert_vowel(name: &str, cmd: &MotorCommand, f1: [f64; 2], f2: [f64; 2]) {
    let (plant, _) = hold(cmd);
    let [a, b, c] = formants(&plant);
    eprintln!("/{name}/: F1 {a:.0} F2 {b:.0} F3 {c:.0} Hz (F1 {f1:?}, F2 {f2:?})");
    assert!((f1[0]..=f1[1]).contains(&a), "/{name}/ F1 {a}");
    assert!((f2[0]..=f2[1]).contains(&b), "/{name}/ F2 {b}");
}

#[test]
fn i_reaches_its_f2_above_2119_hz() {
    let (_, _, rest) = settled(0.0);
    use Muscle::*;
    let mut i = command(
        &rest,
        &[
            (Ggp, -2.0),
            (Gga, 18.0),
            (Hyo, 10.0),
            (Sty, -19.0),
            (Ver, 6.0),
            (Sl, -5.0),
            (Il, -6.0),
        ],
        -2.0,
        2.0,
        10.0,
    );
    i.lip_aperture_mm = 12.0;
    i.lip_protrusion_mm = -4.0;
    // Hillenbrand /i/, men: F1 342.7 ± 28.2, F2 2322.8 ± 136.3 Hz.
    assert_vowel("i", &i, [300.4, 385.0], [2118.3, 2527.3]);
}

#[test]
fn the_vowel_corners_a_and_u_are_reached() {
    let (_, _, rest) = settled(0.0);
    use Muscle::*;
    // /ɑ/: the hyoglossus and the anterior genioglossus pull the tongue down and back, the jaw
    // opens and moves forward, the larynx lowers, the lips open.
    let mut a = command(
        &rest,
        &[(Gga, -3.0), (Hyo, -12.0), (Ver, -2.0), (Sl, -1.5)],
        2.5,
        5.0,
        -9.5,
    );
    a.lip_aperture_mm = 18.0;
    a.lip_protrusion_mm = -2.0;
    // Hillenbrand /ɑ/, men: F1 756.5 ± 62.3, F2 1308.9 ± 111.0 Hz.
    assert_vowel("ɑ", &a, [663.1, 849.9], [1142.4, 1475.5]);
    // /u/: the styloglossus draws the dorsum up and back, the lips round (3.7 mm, 3 mm forward).
    let mut u = command(
        &rest,
        &[
            (Ggp, -1.0),
            (Gga, 1.5),
            (Hyo, 3.5),
            (Sty, -7.0),
            (Ver, -1.0),
            (Sl, -1.0),
            (Il, -2.5),
        ],
        7.5,
        1.0,
        1.3,
    );
    u.lip_aperture_mm = 3.7;
    u.lip_protrusion_mm = 3.0;
    // Hillenbrand /u/, men: F1 379.7 ± 33.3, F2 992.2 ± 113.3 Hz.
    assert_vowel("u", &u, [329.8, 429.6], [822.3, 1162.2]);
}
