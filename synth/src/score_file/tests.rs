use super::*;
use tractus_core::PostureId;

/// The posture inventory of the phoneme front end, plus the glottal settings.
const NAMES: &[&str] = &crate::phonemes::POSTURE_NAMES;

fn id(name: &str) -> Target {
    Target::Posture(PostureId(
        NAMES.iter().position(|n| *n == name).unwrap() as u16
    ))
}

const AKA_JSON: &str = r#"{ "tiers": {
    "vowel":       [ {"start_s": 0.0, "end_s": 0.35, "target": "a", "transition_s": 0.075},
                     {"start_s": 0.35, "end_s": 0.7, "target": "a", "transition_s": 0.075} ],
    "tongue_body": [ {"start_s": 0.2, "end_s": 0.425, "target": "k_back", "transition_s": 0.075} ],
    "velum":       [ {"start_s": 0.0, "end_s": 0.7, "target": 0, "transition_s": 0.05} ],
    "glottis":     [ {"start_s": 0.0, "end_s": 0.7, "target": "modal", "transition_s": 0.02} ] },
  "f0_hz":            [ {"t_s": 0.0, "value": 120}, {"t_s": 0.7, "value": 100} ],
  "lung_pressure_pa": [ {"t_s": 0.0, "value": 0}, {"t_s": 0.05, "value": 800},
                        {"t_s": 0.64, "value": 800}, {"t_s": 0.7, "value": 0} ] }
"#;

const AKA_TOML: &str = r#"
f0_hz = [{ t_s = 0.0, value = 120 }, { t_s = 0.7, value = 100 }]
lung_pressure_pa = [
  { t_s = 0.0, value = 0 }, { t_s = 0.05, value = 800 },
  { t_s = 0.64, value = 800 }, { t_s = 0.7, value = 0 },
]

[[tiers.vowel]]
start_s = 0.0
end_s = 0.35
target = "a"
transition_s = 0.075

[[tiers.vowel]]
start_s = 0.35
end_s = 0.7
target = "a"
transition_s = 0.075

[tiers]
tongue_body = [{ start_s = 0.2, end_s = 0.425, target = "k_back", transition_s = 0.075 }]
velum = [{ start_s = 0.0, end_s = 0.7, target = 0.0, transition_s = 0.05 }]
glottis = [{ start_s = 0.0, end_s = 0.7, target = "modal", transition_s = 0.02 }]
"#;

fn json(text: &str) -> Result<Box<HostScore>> {
    parse_json(text, Path::new("t.json"), NAMES)
}

fn toml_(text: &str) -> Result<Box<HostScore>> {
    parse_toml(text, Path::new("t.toml"), NAMES)
}

/// The line, column and message of a refusal.
fn refusal(result: Result<Box<HostScore>>) -> (usize, usize, String) {
    match result {
        Err(Error::Score {
            line,
            column,
            message,
            ..
        }) => (line, column, message),
        Err(e) => panic!("not a score error: {e}"),
        Ok(_) => panic!("accepted"),
    }
}

#[track_caller]
fn assert_refusal(result: Result<Box<HostScore>>, line: usize, needles: &[&str]) -> usize {
    let (l, column, message) = refusal(result);
    assert_eq!(l, line, "{message}");
    for n in needles {
        assert!(message.contains(n), "{n:?} not in {message:?}");
    }
    column
}

#[test]
fn reads_the_documented_example() {
    let s = json(AKA_JSON).unwrap();
    let vowel = s.gestures(Tier::Vowel);
    assert_eq!(vowel.len(), 2);
    assert_eq!(vowel[1].start_s, 0.35);
    assert_eq!(vowel[1].target, id("a"));
    let tb = s.gestures(Tier::TongueBody);
    assert_eq!(
        tb,
        &[Gesture {
            start_s: 0.2,
            end_s: 0.425,
            target: id("k_back"),
            transition_s: 0.075
        }]
    );
    assert_eq!(s.gestures(Tier::Velum)[0].target, Target::Value(0.0));
    assert_eq!(s.gestures(Tier::Glottis)[0].target, id("modal"));
    assert!(s.gestures(Tier::Lips).is_empty());
    assert_eq!(s.contour_at(Contour::F0, 0.35), Some(110.0));
    assert_eq!(s.breakpoints(Contour::LungPressure).len(), 4);
    assert_eq!(s.duration_s(), 0.7);
}

#[test]
fn toml_and_json_read_the_same_score() {
    assert_eq!(json(AKA_JSON).unwrap(), toml_(AKA_TOML).unwrap());
}

#[test]
fn written_scores_read_back_equal_in_both_formats() {
    let s = json(AKA_JSON).unwrap();
    let j = to_json(&*s, NAMES).unwrap();
    let t = to_toml(&*s, NAMES).unwrap();
    assert_eq!(json(&j).unwrap(), s, "{j}");
    assert_eq!(toml_(&t).unwrap(), s, "{t}");
    // Text → score → text is stable too.
    assert_eq!(to_json(&*json(&j).unwrap(), NAMES).unwrap(), j);
    assert_eq!(to_toml(&*toml_(&t).unwrap(), NAMES).unwrap(), t);
}

#[test]
fn an_id_outside_the_library_is_an_internal_error_when_writing() {
    let mut s = new_host_score();
    s.push_gesture(
        Tier::Vowel,
        Gesture {
            start_s: 0.0,
            end_s: 1.0,
            target: Target::Posture(PostureId(99)),
            transition_s: 0.05,
        },
    )
    .unwrap();
    assert!(matches!(to_json(&*s, NAMES), Err(Error::Internal(_))));
    assert!(matches!(to_toml(&*s, NAMES), Err(Error::Internal(_))));
}

/// A JSON score with the given vowel gestures on lines 3, 4, ... and nothing else.
fn vowels_json(gestures: &[&str]) -> String {
    format!(
        "{{\n  \"tiers\": {{\n    \"vowel\": [\n{}\n    ]\n  }}\n}}\n",
        gestures
            .iter()
            .map(|g| format!("      {g}"))
            .collect::<Vec<_>>()
            .join(",\n")
    )
}

const G1: &str = r#"{"start_s": 0.0, "end_s": 0.3, "target": "a", "transition_s": 0.05}"#;

#[test]
fn syntax_errors_give_line_and_column() {
    // A missing comma between two gestures on lines 4 and 5.
    let text = vowels_json(&[G1, G1]).replacen("},\n", "}\n", 1);
    let column = assert_refusal(json(&text), 5, &["expected `,` or `]`"]);
    assert_eq!(column, 7);
    let (line, _, message) = refusal(json("{\"tiers\": {\"vowel\": ["));
    assert_eq!(line, 1, "{message}");
    assert!(message.contains("EOF"), "{message}");
    assert_refusal(
        toml_("f0_hz = [\n  { t_s = 0, value = }\n]\n"),
        2,
        &["expected"],
    );
    assert_refusal(json(""), 1, &["EOF"]);
}

#[test]
fn unknown_fields_are_refused_where_they_are() {
    let bad = G1.replace("start_s", "strat_s");
    let text = vowels_json(&[G1, &bad]);
    assert_refusal(
        json(&text),
        5,
        &[
            "tier `vowel`, gesture 2",
            "unknown field `strat_s`",
            "`start_s`",
        ],
    );
    assert_refusal(
        json("{\n\"tiers\": {},\n\"f0\": []\n}"),
        3,
        &["unknown field `f0`", "`f0_hz`"],
    );
    assert_refusal(
        json("{\"f0_hz\": [{\"t_s\": 0, \"value\": 100, \"slope\": 1}]}"),
        1,
        &["`f0_hz`, breakpoint 1", "unknown field `slope`"],
    );
    assert_refusal(
        toml_(
            "[[tiers.lips]]\nstart_s = 0\nend_s = 1\ntarget = \"p\"\ntransition_s = 0.1\ntau = 1\n",
        ),
        6,
        &["tier `lips`, gesture 1", "unknown field `tau`"],
    );
}

#[test]
fn unknown_and_repeated_tiers_are_refused() {
    let column = assert_refusal(
        json("{\"tiers\": {\n  \"tonguebody\": []\n}}"),
        2,
        &[
            "unknown tier `tonguebody` — did you mean `tongue_body`?",
            "`glottis`",
        ],
    );
    assert!(column >= 3, "{column}");
    assert_refusal(
        json("{\"tiers\": {\"lips\": [],\n \"lips\": []}}"),
        2,
        &["tier `lips` appears twice"],
    );
    assert_refusal(toml_("[tiers]\nx = []\n"), 2, &["unknown tier `x`"]);
}

#[test]
fn unknown_postures_get_the_nearest_name() {
    let bad = G1.replace("\"a\"", "\"kback\"");
    let text = vowels_json(&[G1, &bad]);
    let column = assert_refusal(
        json(&text),
        5,
        &[
            "tier `vowel`, gesture 2",
            "unknown posture `kback` — did you mean `k_back`?",
        ],
    );
    // The column of the target's value.
    let line5 = text.lines().nth(4).unwrap();
    assert_eq!(column, 1 + line5.find("\"kback\"").unwrap());
    // Nothing close: the list of postures.
    let far = G1.replace("\"a\"", "\"zzzzzz\"");
    assert_refusal(
        json(&vowels_json(&[&far])),
        4,
        &["unknown posture `zzzzzz`; the postures are `i`, `e`"],
    );
    // Case slips are close.
    let upper = G1.replace("\"a\"", "\"MODAL\"");
    assert_refusal(json(&vowels_json(&[&upper])), 4, &["did you mean `modal`?"]);
    assert_refusal(
        toml_(
            "[tiers]\nglottis = [\n  { start_s = 0, end_s = 1, target = \"voicless\", transition_s = 0.02 },\n]\n",
        ),
        3,
        &["tier `glottis`, gesture 1", "did you mean `voiceless`?"],
    );
}

#[test]
fn overlapping_and_unordered_gestures_are_refused() {
    let second = r#"{"start_s": 0.25, "end_s": 0.5, "target": "i", "transition_s": 0.05}"#;
    let text = vowels_json(&[G1, second]);
    let column = assert_refusal(
        json(&text),
        5,
        &[
            "tier `vowel`, gesture 2",
            "`start_s` = 0.25 s is before the end of gesture 1 at 0.3 s",
        ],
    );
    assert_eq!(
        column,
        1 + text.lines().nth(4).unwrap().find("0.25").unwrap()
    );
    // Out of order is an overlap too.
    let earlier = r#"{"start_s": 0.0, "end_s": 0.1, "target": "i", "transition_s": 0.05}"#;
    let later = r#"{"start_s": 0.5, "end_s": 0.6, "target": "i", "transition_s": 0.05}"#;
    assert_refusal(json(&vowels_json(&[later, earlier])), 5, &["gesture 2"]);
    // Touching gestures are fine.
    let touching = r#"{"start_s": 0.3, "end_s": 0.6, "target": "i", "transition_s": 0.05}"#;
    assert!(json(&vowels_json(&[G1, touching])).is_ok());
}

#[test]
fn bad_times_are_refused() {
    let neg = G1.replace("\"start_s\": 0.0", "\"start_s\": -0.1");
    assert_refusal(
        json(&vowels_json(&[&neg])),
        4,
        &[
            "tier `vowel`, gesture 1",
            "`start_s` = -0.1 s must not be negative",
        ],
    );
    let backwards = G1.replace("\"end_s\": 0.3", "\"end_s\": 0.0");
    assert_refusal(
        json(&vowels_json(&[&backwards])),
        4,
        &["`end_s` = 0 s is not after `start_s` = 0 s"],
    );
    let neg_tr = G1.replace("0.05}", "-0.05}");
    assert_refusal(
        json(&vowels_json(&[&neg_tr])),
        4,
        &["`transition_s` = -0.05 s"],
    );
    let long_tr = G1.replace("0.05}", "7}");
    assert_refusal(
        json(&vowels_json(&[&long_tr])),
        4,
        &["longer than the longest transition"],
    );
    let huge = G1.replace("\"end_s\": 0.3", "\"end_s\": 1e300");
    assert_refusal(
        json(&vowels_json(&[&huge])),
        4,
        &["`end_s` = 1e300 is too large"],
    );
    assert_refusal(
        json(&vowels_json(&[&G1.replace("0.3", "1e400")])),
        4,
        &["number out of range"],
    );
    assert_refusal(
        toml_("[[tiers.vowel]]\nstart_s = 0\nend_s = nan\ntarget = \"a\"\ntransition_s = 0\n"),
        3,
        &[
            "tier `vowel`, gesture 1",
            "`end_s` is NaN; it must be a finite number",
        ],
    );
    assert_refusal(
        toml_("f0_hz = [\n  {t_s = 0, value = 100},\n  {t_s = inf, value = 100},\n]\n"),
        3,
        &["`f0_hz`, breakpoint 2", "`t_s` is inf"],
    );
}

#[test]
fn utterances_over_ten_minutes_are_refused() {
    let long = G1.replace("\"end_s\": 0.3", "\"end_s\": 700");
    assert_refusal(
        json(&vowels_json(&[&long])),
        4,
        &["`end_s` = 700 s is beyond the longest score, 600 s (10 minutes)"],
    );
    assert_refusal(
        json(
            "{\"lung_pressure_pa\": [\n{\"t_s\": 0, \"value\": 0},\n{\"t_s\": 601, \"value\": 0}]}",
        ),
        3,
        &[
            "`lung_pressure_pa`, breakpoint 2",
            "601 s is beyond the longest score",
        ],
    );
}

#[test]
fn number_targets_only_on_velum_and_glottis() {
    let text = "{\"tiers\": {\n\"lips\": [{\"start_s\": 0, \"end_s\": 1, \"target\": 0.5, \"transition_s\": 0.05}]}}";
    let column = assert_refusal(
        json(text),
        2,
        &[
            "tier `lips`, gesture 1",
            "`target` must be a posture name on this tier",
        ],
    );
    assert_eq!(
        column,
        1 + text.lines().nth(1).unwrap().find("0.5").unwrap()
    );
    let ok = text.replace("lips", "velum");
    assert_eq!(
        json(&ok).unwrap().gestures(Tier::Velum)[0].target,
        Target::Value(0.5)
    );
    let too_big = text.replace("lips", "velum").replace("0.5", "9");
    assert_refusal(
        json(&too_big),
        2,
        &["target 9 cm² is outside 0..5 cm²", "`velum`"],
    );
    let negative = text.replace("lips", "glottis").replace("0.5", "-1");
    assert_refusal(json(&negative), 2, &["target -1 cm² is outside 0..2 cm²"]);
    assert_refusal(
        json(&text.replace("0.5", "true")),
        2,
        &["tier `lips`, gesture 1", "a posture name (a string)"],
    );
}

#[test]
fn contours_out_of_range_or_order_are_refused() {
    assert_refusal(
        json("{\"f0_hz\": [\n  {\"t_s\": 0, \"value\": 120},\n  {\"t_s\": 0.5, \"value\": 20}\n]}"),
        3,
        &[
            "`f0_hz`, breakpoint 2",
            "value 20 Hz is outside 30..1000 Hz",
        ],
    );
    assert_refusal(
        json("{\"f0_hz\": [{\"t_s\": 0, \"value\": 1500}]}"),
        1,
        &["value 1500 Hz is outside 30..1000 Hz"],
    );
    assert_refusal(
        toml_(
            "lung_pressure_pa = [\n  { t_s = 0, value = 0 },\n  { t_s = 0.1, value = 3500 },\n]\n",
        ),
        3,
        &[
            "`lung_pressure_pa`, breakpoint 2",
            "value 3500 Pa is outside 0..3000 Pa",
        ],
    );
    assert_refusal(
        json("{\"lung_pressure_pa\": [{\"t_s\": 0, \"value\": -5}]}"),
        1,
        &["value -5 Pa is outside 0..3000 Pa"],
    );
    assert_refusal(
        json("{\"f0_hz\": [\n{\"t_s\": 0.5, \"value\": 120},\n{\"t_s\": 0.2, \"value\": 100}]}"),
        3,
        &[
            "`f0_hz`, breakpoint 2",
            "`t_s` = 0.2 s is before the previous breakpoint at 0.5 s",
        ],
    );
}

#[test]
fn missing_fields_wrong_types_and_empty_scores_are_refused() {
    let missing = r#"{"start_s": 0.0, "end_s": 0.3, "target": "a"}"#;
    assert_refusal(
        json(&vowels_json(&[G1, missing])),
        5,
        &["tier `vowel`, gesture 2", "missing field `transition_s`"],
    );
    let wrong = G1.replace("0.3", "\"0.3\"");
    assert_refusal(
        json(&vowels_json(&[&wrong])),
        4,
        &["invalid type: string \"0.3\""],
    );
    assert_refusal(json("{}"), 1, &["the score is empty"]);
    assert_refusal(toml_(""), 1, &["the score is empty"]);
    assert_refusal(json("[]"), 1, &["invalid type"]);
    assert_refusal(
        json("{\"tiers\": {\"vowel\": {}}}"),
        1,
        &["invalid type: map"],
    );
}

#[test]
fn a_byte_order_mark_is_ignored() {
    let with_bom = format!("\u{feff}{AKA_JSON}");
    assert_eq!(json(&with_bom).unwrap(), json(AKA_JSON).unwrap());
}

#[test]
fn long_names_are_cut_short_and_get_no_hint() {
    let long = "k".repeat(100_000);
    let text = format!(
        "{{\"tiers\": {{\"lips\": [{{\"start_s\": 0, \"end_s\": 1, \"target\": \"{long}\", \
         \"transition_s\": 0}}]}}}}"
    );
    let (_, _, message) = refusal(json(&text));
    assert!(message.len() < 400, "{message}");
    assert!(
        message.contains(&format!("`{}…`", "k".repeat(64))),
        "{message}"
    );
    assert_eq!(quoted("ɛ"), "`ɛ`");
    assert_eq!(nearest(&"a".repeat(65), ["a"].into_iter()), None);
}

#[test]
fn nearest_names() {
    let names = ["k_back", "k_front", "modal", "a"];
    assert_eq!(nearest("kback", names.iter().copied()), Some("k_back"));
    assert_eq!(nearest("k_frnt", names.iter().copied()), Some("k_front"));
    assert_eq!(nearest("Modal", names.iter().copied()), Some("modal"));
    assert_eq!(nearest("xyz", names.iter().copied()), None);
    assert_eq!(
        nearest("x", names.iter().copied()),
        None,
        "one letter: no guess"
    );
    assert_eq!(nearest("A", names.iter().copied()), Some("a"));
    assert_eq!(
        nearest("velic", ["velum", "vowel"].into_iter()),
        Some("velum")
    );
    assert_eq!(edit_distance("kitten", "sitting"), 3);
    assert_eq!(edit_distance("", "ab"), 2);
    assert_eq!(edit_distance("ɛ", "e"), 1);
}

#[test]
fn formats_by_extension() {
    assert_eq!(Format::from_path(Path::new("a.json")), Some(Format::Json));
    assert_eq!(
        Format::from_path(Path::new("dir/a.TOML")),
        Some(Format::Toml)
    );
    assert_eq!(Format::from_path(Path::new("a.txt")), None);
    assert_eq!(Format::from_path(Path::new("json")), None);
}

#[test]
fn postures_are_refused_on_a_tier_they_are_not_made_for() {
    let lib = &tractus_core::LIBRARY;
    let on = |tier: &str, posture: &str| {
        parse_json(
            &format!(
                "{{\"tiers\": {{\"{tier}\": [{{\"start_s\": 0.0, \"end_s\": 0.5, \"target\": \"{posture}\", \"transition_s\": 0.05}}]}}}}"
            ),
            Path::new("t.json"),
            lib,
        )
    };
    assert_refusal(
        on("vowel", "k_back"),
        1,
        &[
            "tier `vowel`, gesture 1",
            "posture `k_back` is made for the `tongue_body` tier, not `vowel`",
        ],
    );
    assert_refusal(
        on("lips", "modal"),
        1,
        &["posture `modal` is made for the `glottis` tier, not `lips`"],
    );
    // The shared oral postures go where their own does: [m] on the lips.
    assert!(on("lips", "m").is_ok());
    assert!(on("vowel", "a").is_ok() && on("glottis", "voiceless").is_ok());
}
