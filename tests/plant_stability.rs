//! The plant is stable over its whole command range: random λ shifts (every muscle anywhere in
//! its range), jaw, lips, velum and larynx, changed abruptly every 50–300 ms for seconds, never
//! produce a non-finite value or a fault, and no tongue node escapes the outer wall (upper
//! incisor, palate, velum, pharynx) by more than 1 mm.

use proptest::prelude::*;
use tractus::core::contact::{nearest, nearest_segment};
use tractus::core::{MotorCommand, Muscle, Plant, PlantParams, Speaker};

fn command() -> impl Strategy<Value = ([f32; 7], [f32; 6], u32)> {
    (
        prop::array::uniform7(-1.0f32..=1.0),
        (
            -3.0f32..=12.0,
            0.0f32..=10.0,
            -10.0f32..=30.0,
            -5.0f32..=15.0,
            0.0f32..=3.0,
            -10.0f32..=15.0,
        ),
        50u32..=300,
    )
        .prop_map(|(l, (j, t, a, p, v, h), ms)| (l, [j, t, a, p, v, h], ms))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn random_command_jumps_stay_finite_and_inside(seq in prop::collection::vec(command(), 6..14)) {
        let speaker = Speaker::generic_male();
        let mut plant = Plant::new(&speaker, PlantParams::default()).unwrap();
        let mut worst = 0.0f32;
        for (lambda, art, ms) in seq {
            let mut c = MotorCommand::rest(&speaker);
            for m in Muscle::ALL {
                c.delta_lambda_mm[m.index()] = lambda[m.index()] * m.lambda_range_mm();
            }
            c.jaw_rotation_deg = art[0];
            c.jaw_translation_mm = art[1];
            c.lip_aperture_mm = art[2];
            c.lip_protrusion_mm = art[3];
            c.velum_cm2 = art[4];
            c.larynx_height_mm = art[5];
            for _ in 0..ms {
                plant.step(&c);
                prop_assert!(plant.fault().is_none(), "fault {:?}", plant.fault());
                prop_assert!(plant.nodes_mm().iter().flatten().all(|v| v.is_finite()));
                prop_assert!(plant.area_function().areas_cm2().iter().all(|a| a.is_finite()));
                let wall = plant.outer_contact_wall();
                for p in plant.outline_mm() {
                    if let Some(q) = nearest(wall, p, nearest_segment(wall, p)) {
                        worst = worst.max(-q.distance_mm);
                    }
                }
            }
        }
        prop_assert!(worst <= 1.0, "a node {} mm beyond the outer wall", worst);
    }
}
