//! The plant is stable over its whole command range: random λ shifts (every muscle anywhere in
//! its range), jaw, lips, velum and larynx, changed abruptly every 50–300 ms for seconds, never
//! produce a non-finite value or a fault, and no tongue node escapes the outer wall (upper
//! incisor, palate, velum, pharynx) or enters the lower incisor by more than 1 mm.
//!
//! `PROPTEST_CASES=20000 cargo test --release --test plant_stability` searches deeper than the
//! default 64 cases (`tests/support/props.rs`).

#[path = "support/props.rs"]
mod props;

use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use tractus::core::contact::{nearest, nearest_segment};
use tractus::core::{MotorCommand, Muscle, Plant, PlantParams, Speaker};

/// One command, held for a number of 1 ms frames: λ shifts as fractions of each muscle's range;
/// jaw rotation (deg) and translation (mm), lip aperture and protrusion (mm), velopharyngeal
/// port (cm²), larynx height (mm).
type Held = ([f32; 7], [f32; 6], u32);

fn command() -> impl Strategy<Value = Held> {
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

/// Signed distance of `p` to `wall` (negative inside), by a full search.
fn depth(wall: &[[f32; 2]], p: [f32; 2]) -> f32 {
    nearest(wall, p, nearest_segment(wall, p)).map_or(0.0, |q| -q.distance_mm)
}

/// Runs the commands and checks every frame; returns the deepest penetration of the outer wall
/// and of the lower incisor, mm.
fn run(seq: &[Held]) -> Result<(f32, f32), TestCaseError> {
    let speaker = Speaker::generic_male();
    let mut plant = Plant::new(&speaker, PlantParams::default()).unwrap();
    // The lower incisor as the plant meets it: a solid closed across its root, its air on the
    // left.
    let mut rest_incisor: Vec<[f32; 2]> = speaker.lower_incisor.points().to_vec();
    rest_incisor.reverse();
    rest_incisor.push(rest_incisor[0]);
    let (mut wall_worst, mut incisor_worst) = (0.0f32, 0.0f32);
    for &(lambda, art, ms) in seq {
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
            prop_assert!(
                plant
                    .area_function()
                    .areas_cm2()
                    .iter()
                    .all(|a| a.is_finite())
            );
            let wall = plant.outer_contact_wall();
            let jaw = plant.jaw_motion();
            let incisor: Vec<[f32; 2]> = rest_incisor.iter().map(|&p| jaw.apply(p)).collect();
            for p in plant.outline_mm() {
                wall_worst = wall_worst.max(depth(wall, p));
                incisor_worst = incisor_worst.max(depth(&incisor, p));
            }
        }
    }
    Ok((wall_worst, incisor_worst))
}

fn check(seq: &[Held]) -> Result<(), TestCaseError> {
    let (wall, incisor) = run(seq)?;
    prop_assert!(wall <= 1.0, "a node {} mm beyond the outer wall", wall);
    prop_assert!(
        incisor <= 1.0,
        "a node {} mm inside the lower incisor",
        incisor
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: props::cases(64), ..ProptestConfig::default() })]

    #[test]
    fn random_command_jumps_stay_finite_and_inside(seq in prop::collection::vec(command(), 6..14)) {
        check(&seq)?;
    }
}

/// Command sequences the random search once found failing, kept as they were shrunk.
#[test]
fn sequences_that_once_failed_stay_finite_and_inside() {
    let z = [0.0; 7];
    let cases: [&[Held]; 2] = [
        // A node against the pharyngeal wall, its search hint left among the arytenoids: the
        // local search found them 19 mm away and let it sink 1.4 mm into the wall unopposed.
        &[
            (
                [-0.8583819, 0.0, -0.89480746, 0.0, 0.0, 0.0, 0.0],
                [6.7306147, 5.7521544, 0.0, 0.0, 0.0, 4.179303],
                188,
            ),
            (z, [0.0; 6], 99),
            (
                [-0.26007262, 0.0, -0.9041361, 0.0, 0.0, 0.0, 0.0],
                [0.0; 6],
                50,
            ),
            (
                [-0.6477152, 0.0, -0.7622263, 0.0, 0.0, 0.0, 0.0],
                [6.3508663, 0.0, 0.0, 0.0, 0.0, -9.430918],
                95,
            ),
            (
                [0.61414397, -0.6690043, -0.42945123, 0.0, 0.0, 0.0, 0.0],
                [7.384923, 0.0, 0.0, 0.0, 0.0, 0.0],
                50,
            ),
            (z, [0.0; 6], 50),
        ],
        // A jaw jump carrying the lower incisor into the front of the tongue floor while the
        // area projection moves the node with the jaw's held nodes: a contact search that
        // judged the node clear by its velocity let it sink 2.2 mm into the tooth.
        &[
            (z, [0.0; 6], 50),
            (
                [0.0, 0.0, 0.0, 0.0, 0.0, -0.47887588, -0.8273903],
                [0.0; 6],
                50,
            ),
            (z, [0.0; 6], 50),
            (
                [0.0, 0.0, -0.4734987, 0.0, 0.0, -0.9696433, 0.0],
                [2.6993809, 0.0, 0.0, 0.0, 0.0, 0.0],
                50,
            ),
            (
                [
                    0.0, 0.94480723, 0.0, -0.7120851, 0.0, 0.45828182, -0.8736625,
                ],
                [-0.7817634, 0.0, 0.0, 0.0, 0.0, -6.077213],
                218,
            ),
            (
                [
                    0.8466509,
                    -0.866888,
                    0.0,
                    -0.38245112,
                    0.0,
                    -0.26815364,
                    0.9232373,
                ],
                [0.56858164, 1.242468, 0.0, 0.0, 0.0, 4.722885],
                204,
            ),
            (
                [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.100401804],
                [-1.2363826, 5.8632517, 0.0, 0.0, 0.0, 0.0],
                50,
            ),
        ],
    ];
    for (k, seq) in cases.iter().enumerate() {
        if let Err(e) = check(seq) {
            panic!("sequence {k}: {e}");
        }
    }
}
