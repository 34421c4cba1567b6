//! Tongue–palate contact by the Marhefka–Orin penalty: with the posterior genioglossus and the
//! styloglossus driven to full activation (targets far beyond the palate, the antagonists
//! released as in a reciprocal command, the jaw closed), the tongue presses against the palate,
//! penetrates it by at most 1 mm at any time, and the tract is closed where it touches.
//!
//! `cargo test --release --test plant_contact -- --nocapture` prints the penetration and force.

mod plant_support;
use plant_support::*;
use tractus::core::{Muscle, speaker::OUTLINE};

#[test]
fn ggp_and_sty_past_the_palate_close_the_tract_with_little_penetration() {
    let (_, mut plant, rest) = settled(0.5);
    let mut cmd = rest;
    for m in Muscle::ALL {
        cmd.delta_lambda_mm[m.index()] = m.lambda_range_mm();
    }
    cmd.delta_lambda_mm[Muscle::Ggp.index()] = -20.0;
    cmd.delta_lambda_mm[Muscle::Sty.index()] = -20.0;
    cmd.jaw_rotation_deg = -3.0;
    let frames = (1.0 / plant.params().frame_s) as usize;
    let mut worst = 0.0f32;
    let mut touched = 0;
    for _ in 0..frames {
        plant.step(&cmd);
        worst = worst.max(plant.max_penetration_mm());
        if plant.tongue_wall_contact() {
            touched += 1;
        }
    }
    let t = plant.tract();
    let closed: Vec<usize> = (0..t.lines).filter(|&k| t.closed[k]).collect();
    eprintln!(
        "GGP -20 + STY -20, jaw -3: penetration at most {worst:.3} mm, contact in {touched} of \
         {frames} frames, force {:.2} N, closed grid lines {closed:?}",
        plant.contact_force_n()
    );
    assert!(worst <= 1.0, "penetration {worst} mm");
    assert!(plant.tongue_wall_contact());
    assert!(!closed.is_empty(), "no closure");
    assert!(plant.area_function().areas_cm2().contains(&0.0));
    // The closure is where the tongue touches: every closed line crosses an outline segment one
    // of whose ends is in contact, so it ends within that segment's length of a touching node.
    let outline = plant.outline_mm();
    let touching: Vec<[f32; 2]> = (0..OUTLINE.len())
        .filter(|&i| plant.state().contact.wall[i])
        .map(|i| outline[i])
        .collect();
    let seg = |i: usize, j: usize| {
        let (a, b) = (outline[i], outline[j]);
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
    };
    let longest = (0..OUTLINE.len() - 1)
        .filter(|&i| plant.state().contact.wall[i] || plant.state().contact.wall[i + 1])
        .map(|i| seg(i, i + 1))
        .fold(0.0f32, f32::max);
    for &k in &closed {
        let p = t.outer_mm[k];
        let near = touching
            .iter()
            .map(|q| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt())
            .fold(f32::MAX, f32::min);
        assert!(
            near <= longest + 1.0,
            "closed line {k} is {near} mm from any contact (segments up to {longest} mm)"
        );
    }
}
