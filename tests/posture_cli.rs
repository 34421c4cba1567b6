//! `tractus posture` as a user runs it: the first line, the files it writes, closures, and bad
//! input (a message listing what is valid, exit code 2, no output file).

#[path = "support/cli.rs"]
mod cli;

use cli::{scratch_dir, tractus};
use std::process::Output;

fn formants(out: &Output) -> [f64; 4] {
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text.lines().next().unwrap_or("");
    let v: Vec<f64> = line
        .split(' ')
        .enumerate()
        .map(|(i, f)| {
            let (k, v) = f.split_once('=').expect("KEY=VALUE");
            assert_eq!(k, format!("F{}", i + 1));
            v.parse().unwrap()
        })
        .collect();
    assert_eq!(v.len(), 4, "{line:?}");
    [v[0], v[1], v[2], v[3]]
}

#[test]
fn rest_prints_neutral_formants_and_writes_the_files() {
    let dir = scratch_dir("rest");
    let csv = dir.join("area.csv");
    let svg = dir.join("rest.svg");
    let out = tractus(&[
        "posture",
        "--area-out",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let [f1, f2, f3, f4] = formants(&out);
    assert!(
        (400.0..=650.0).contains(&f1) && (1200.0..=1800.0).contains(&f2),
        "{f1} {f2}"
    );
    assert!(f2 < f3 && f3 < f4);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("length_cm,area_cm2"));
    let rows: Vec<(f64, f64)> = lines
        .map(|l| {
            let (a, b) = l.split_once(',').unwrap();
            (a.parse().unwrap(), b.parse().unwrap())
        })
        .collect();
    let total: f64 = rows.iter().map(|r| r.0).sum();
    assert!(
        rows.len() > 20 && (15.0..20.0).contains(&total),
        "{} sections, {total} cm",
        rows.len()
    );
    let picture = std::fs::read_to_string(&svg).unwrap();
    assert!(picture.starts_with("<svg") && picture.contains("polyline"));
    // Reading the area function back gives the formants printed.
    let again = tractus(&["formants", csv.to_str().unwrap()]);
    assert!(again.status.success());
    let [g1, g2, ..] = formants(&again);
    assert!(
        (g1 - f1).abs() < 1.0 && (g2 - f2).abs() < 1.0,
        "{g1} {g2} vs {f1} {f2}"
    );
}

#[test]
fn ggp_raises_f2_and_hyo_lowers_it() {
    let rest = formants(&tractus(&["posture"]));
    let ggp = formants(&tractus(&["posture", "GGP=-15"]));
    let hyo = formants(&tractus(&["posture", "HYO=-15", "--jaw", "4"]));
    assert!(ggp[1] > rest[1] + 200.0, "GGP {ggp:?} rest {rest:?}");
    assert!(
        hyo[1] < rest[1] - 100.0 && hyo[0] > rest[0],
        "HYO {hyo:?} rest {rest:?}"
    );
}

#[test]
fn closed_lips_print_closed() {
    let out = tractus(&["posture", "--lip-aperture", "-5", "--settle", "0.3"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(text.lines().next(), Some("closed"));
}

#[test]
fn bad_input_lists_what_is_valid_exits_2_and_writes_nothing() {
    let dir = scratch_dir("bad");
    let csv = dir.join("area.csv");
    let svg = dir.join("out.svg");
    for (args, expect) in [
        (vec!["XYZ=-3"], "valid muscles: GGP"),
        (vec!["GGP=-25"], "within -20 to 20"),
        (vec!["VER=-12"], "within -10 to 10"),
        (vec!["GGA=soft"], "not a number"),
        (vec!["GGA"], "MUSCLE=DELTA_MM"),
        (vec!["GGP=-5", "GGP=-6"], "more than once"),
        (vec!["--jaw", "40"], "--jaw 40: must be within -3 to 12"),
        (vec!["--velum", "-1"], "--velum -1"),
        (vec!["--settle", "0"], "--settle"),
        (vec!["--lip-aperture", "nan"], "--lip-aperture"),
        (vec!["--larynx", "40"], "--larynx 40"),
        (vec!["--jaw-translation", "-2"], "--jaw-translation -2"),
    ] {
        let mut all = vec!["posture"];
        all.extend(args.iter());
        all.extend([
            "--area-out",
            csv.to_str().unwrap(),
            "--plot",
            svg.to_str().unwrap(),
        ]);
        let out = tractus(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(expect), "{args:?}: {err}");
        assert!(!csv.exists() && !svg.exists(), "{args:?} wrote a file");
    }
}

#[test]
fn the_larynx_and_the_condyle_are_commanded() {
    let length = |out: &Output| -> f32 {
        let text = String::from_utf8_lossy(&out.stdout).to_string();
        let second = text.lines().nth(1).expect("a second line").to_string();
        let cm = second
            .strip_prefix("tract ")
            .and_then(|r| r.split(" cm").next())
            .expect("the tract length");
        cm.parse().expect("a number")
    };
    let rest = tractus(&["posture", "--settle", "0.3"]);
    let up = tractus(&["posture", "--larynx", "8", "--settle", "0.3"]);
    let forward = tractus(&["posture", "--jaw-translation", "8", "--settle", "0.3"]);
    assert!(up.status.success() && forward.status.success());
    // Raising the larynx 8 mm shortens the pharynx by about 7 mm; the tongue root it lifts
    // gives part of that back to the oral cavity (longer arcs on the polar lines). Moving the
    // jaw forward changes the shape in front.
    let (l0, l1) = (length(&rest), length(&up));
    assert!(
        l0 - l1 > 0.2 && l0 - l1 < 0.8,
        "rest {l0} cm, larynx up {l1} cm"
    );
    assert_ne!(formants(&forward), formants(&rest));
}
