//! The control hierarchy (docs/hierarchy.md): the tract variables of task dynamics measured from
//! the plant's geometry.

use tractus::core::{LIBRARY, Tier};
use tractus::synth::engine::{self, EngineSettings, Trace};
use tractus::synth::phonemes;

fn settings() -> EngineSettings {
    EngineSettings {
        sample_rate_hz: 16_000,
        ..EngineSettings::default()
    }
}

/// The trace of phoneme string `text` and the hold of its first gesture on `tier` (the second
/// half of the gesture, when the constriction has formed, s), if it has one.
fn trace_of(text: &str, tier: Tier) -> (Trace, Option<(f32, f32)>) {
    let score = phonemes::score(text, &LIBRARY).unwrap();
    let hold = score
        .gestures(tier)
        .first()
        .map(|g| (0.5 * (g.start_s + g.end_s), g.end_s));
    let trace = engine::render(&*score, &settings(), true, &mut |_| {})
        .unwrap()
        .trace
        .unwrap();
    (trace, hold)
}

/// The values of column `name` over the frames of `trace` in `t0..t1` s.
fn during(trace: &Trace, name: &str, (t0, t1): (f32, f32)) -> Vec<f32> {
    let t = trace.series("t_s").unwrap();
    let v = trace
        .series(name)
        .unwrap_or_else(|| panic!("no column {name}"));
    let out: Vec<f32> = t
        .iter()
        .zip(v)
        .filter(|(t, _)| (t0..t1).contains(*t))
        .map(|(_, v)| v)
        .collect();
    assert!(!out.is_empty(), "no frame in {t0}..{t1} s");
    out
}

fn min(v: &[f32]) -> f32 {
    v.iter().copied().fold(f32::INFINITY, f32::min)
}

fn max(v: &[f32]) -> f32 {
    v.iter().copied().fold(f32::NEG_INFINITY, f32::max)
}

/// The last 100 ms of a sustained vowel's score (its steady state).
fn steady(trace: &Trace) -> (f32, f32) {
    let end = max(&trace.series("t_s").unwrap()) - engine::TAIL_S;
    (end - 0.1, end)
}

#[test]
fn every_tract_variable_is_in_the_trace_and_finite() {
    let (tr, _) = trace_of("apa", Tier::Lips);
    for name in [
        "la_mm", "lp_mm", "ttcl_cm", "ttcd_mm", "tbcl_cm", "tbcd_mm", "vel_cm2", "glo_cm2",
    ] {
        let v = tr
            .series(name)
            .unwrap_or_else(|| panic!("no column {name}"));
        assert!(v.iter().all(|x| x.is_finite()), "{name}: {v:?}");
    }
}

#[test]
fn p_closes_the_lips_and_leaves_the_tongue_open() {
    let (tr, hold) = trace_of("apa", Tier::Lips);
    let hold = hold.expect("[apa] has a lip gesture");
    let la = during(&tr, "la_mm", hold);
    assert!(max(&la) < 0.5, "lip aperture during [p]'s hold: {la:?}");
    assert!(min(&during(&tr, "ttcd_mm", hold)) > 5.0);
    assert!(min(&during(&tr, "tbcd_mm", hold)) > 3.0);
    // A voiceless stop: the glottis opens during the hold.
    assert!(max(&during(&tr, "glo_cm2", hold)) > 0.1);
    // In the vowel after it the lips are wide open again.
    let end = max(&tr.series("t_s").unwrap());
    assert!(min(&during(&tr, "la_mm", (end - 0.1, end))) > 15.0);
}

#[test]
fn t_closes_the_tongue_tip_at_the_alveolar_ridge() {
    let (tr, hold) = trace_of("ata", Tier::TongueTip);
    let hold = hold.expect("[ata] has a tongue-tip gesture");
    let ttcd = during(&tr, "ttcd_mm", hold);
    assert!(ttcd.contains(&0.0), "[t] never closes: {ttcd:?}");
    let ttcl = during(&tr, "ttcl_cm", hold);
    assert!(
        max(&ttcl) < 1.5,
        "[t] closes {ttcl:?} cm behind the incisors"
    );
    assert!(min(&during(&tr, "la_mm", hold)) > 15.0);
}

#[test]
fn k_closes_the_tongue_body_behind_where_t_closes_the_tip() {
    let (k, k_hold) = trace_of("aka", Tier::TongueBody);
    let k_hold = k_hold.expect("[aka] has a tongue-body gesture");
    let tbcd = during(&k, "tbcd_mm", k_hold);
    assert!(tbcd.contains(&0.0), "[k] never closes: {tbcd:?}");
    let (t, t_hold) = trace_of("ata", Tier::TongueTip);
    let t_loc = max(&during(&t, "ttcl_cm", t_hold.unwrap()));
    let k_loc = min(&during(&k, "tbcl_cm", k_hold));
    // The velar closure is centred more than 3 cm behind the alveolar one.
    assert!(k_loc > t_loc + 3.0, "[k] at {k_loc} cm, [t] at {t_loc} cm");
}

#[test]
fn i_is_palatal_a_pharyngeal_u_rounded() {
    let (i, _) = trace_of("i", Tier::Vowel);
    let (a, _) = trace_of("a", Tier::Vowel);
    let (u, _) = trace_of("u", Tier::Vowel);
    let (si, sa, su) = (steady(&i), steady(&a), steady(&u));
    // [i]: a narrow (1–3.5 mm) but open tongue-body constriction under the palate, 4–6 cm
    // behind the incisors; [a]: a pharyngeal one more than 9 cm back.
    let i_cd = during(&i, "tbcd_mm", si);
    assert!(min(&i_cd) > 1.0 && max(&i_cd) < 3.5, "[i] TBCD {i_cd:?}");
    let i_cl = during(&i, "tbcl_cm", si);
    assert!(min(&i_cl) > 4.0 && max(&i_cl) < 6.0, "[i] TBCL {i_cl:?}");
    let a_cl = during(&a, "tbcl_cm", sa);
    assert!(min(&a_cl) > 9.0, "[a] TBCL {a_cl:?}");
    assert!(min(&during(&a, "tbcd_mm", sa)) > max(&i_cd));
    // [u]: lips protruded and narrowed; [a] and [i]: spread and open.
    assert!(min(&during(&u, "lp_mm", su)) > 8.0);
    assert!(max(&during(&u, "la_mm", su)) < 6.0);
    assert!(min(&during(&a, "la_mm", sa)) > 15.0);
    assert!(max(&during(&a, "lp_mm", sa)) < 0.0);
    // Oral vowels with modal voice: velic and glottal apertures closed.
    for (tr, s) in [(&i, si), (&a, sa), (&u, su)] {
        assert_eq!(max(&during(tr, "vel_cm2", s)), 0.0);
        assert_eq!(max(&during(tr, "glo_cm2", s)), 0.0);
    }
}

#[test]
fn n_opens_the_velum_during_its_tip_closure() {
    let (tr, hold) = trace_of("ana", Tier::TongueTip);
    let hold = hold.expect("[ana] has a tongue-tip gesture");
    assert!(during(&tr, "ttcd_mm", hold).contains(&0.0));
    assert!(min(&during(&tr, "vel_cm2", hold)) > 0.5);
    assert_eq!(max(&during(&tr, "glo_cm2", hold)), 0.0);
}
