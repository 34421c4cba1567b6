//! `tractus formants` as a user runs it: output format, physics of a known tube, and bad input
//! (a message naming the file and row, exit code 2, never a panic).
//!
//! These tests live in the root package, which owns the `tractus` binary: Cargo gives
//! `CARGO_BIN_EXE_tractus` only to the integration tests of the package that owns it.

#[path = "support/cli.rs"]
mod cli;

use cli::{BAD_AREA_CSVS, Scratch, assert_refused, tractus, tube_csv, write};

fn scratch_dir(test: &str) -> Scratch {
    cli::scratch_dir(&format!("formants-{test}"))
}

/// Parses `K1=v K2=v K3=v K4=v` with the given key letter; `None` for `nan`.
fn parse_line(line: &str, key: char) -> Vec<Option<f64>> {
    let fields: Vec<&str> = line.split(' ').collect();
    assert_eq!(fields.len(), 4, "four fields in {line:?}");
    fields
        .iter()
        .enumerate()
        .map(|(i, field)| {
            let (k, v) = field.split_once('=').expect("key=value");
            assert_eq!(k, format!("{key}{}", i + 1), "in {line:?}");
            if v == "nan" {
                None
            } else {
                Some(v.parse::<f64>().expect("a number"))
            }
        })
        .collect()
}

#[test]
fn prints_formants_then_bandwidths_in_the_documented_format() {
    let dir = scratch_dir("format");
    let csv = write(&dir, "tube.csv", &tube_csv(35, 0.5, 3.0));
    let out = tractus(&["formants", csv.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    let mut lines = stdout.lines();
    let f = parse_line(lines.next().unwrap(), 'F');
    let b = parse_line(lines.next().unwrap(), 'B');
    assert_eq!(
        lines.next(),
        None,
        "no antiresonance line with the port closed"
    );
    // The lossy uniform tube of REFERENCE.md §2: 507.1, 1427.9, 2377.2, 3336.6 Hz and
    // 36, 60, 100, 145 Hz from the independent solver.
    for (got, want) in f.iter().zip([507.1, 1427.9, 2377.2, 3336.6]) {
        let got = got.unwrap();
        assert!((got - want).abs() < 0.01 * want, "{got} vs {want}");
    }
    for (got, want) in b.iter().zip([36.0, 60.0, 100.0, 145.0]) {
        let got = got.unwrap();
        assert!((got - want).abs() < 0.1 * want, "{got} vs {want}");
    }
}

#[test]
fn lossless_uniform_tube_gives_odd_quarter_waves() {
    let dir = scratch_dir("lossless");
    let csv = write(&dir, "tube.csv", &tube_csv(35, 0.5, 3.0));
    let out = tractus(&["formants", "--lossless", csv.to_str().unwrap()]);
    assert!(out.status.success());
    let stdout = String::from_utf8(out.stdout).unwrap();
    let f = parse_line(stdout.lines().next().unwrap(), 'F');
    for (got, want) in f.iter().zip([500.0, 1500.0, 2500.0, 3500.0]) {
        assert!((got.unwrap() - want).abs() < 0.005 * want);
    }
    // Lossless peaks are infinitely sharp: no bandwidth.
    let b = parse_line(stdout.lines().nth(1).unwrap(), 'B');
    assert!(b.iter().all(Option::is_none));
}

#[test]
fn missing_formants_print_nan_and_the_nasal_port_adds_antiresonances() {
    let dir = scratch_dir("nasal");
    let csv = write(&dir, "tube.csv", &tube_csv(35, 0.5, 3.0));
    let path = csv.to_str().unwrap();
    let out = tractus(&["formants", path, "--max-freq", "2000"]);
    assert!(out.status.success());
    let stdout = String::from_utf8(out.stdout).unwrap();
    let f = parse_line(stdout.lines().next().unwrap(), 'F');
    assert!(f[0].is_some() && f[1].is_some() && f[2].is_none() && f[3].is_none());

    let out = tractus(&["formants", path, "--nasal-coupling", "1"]);
    assert!(out.status.success());
    let stdout = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 3, "{stdout}");
    assert!(lines[2].starts_with("Z1="), "{stdout}");
    let z1: f64 = lines[2].split(' ').next().unwrap()[3..].parse().unwrap();
    assert!(z1 > 300.0 && z1 < 2000.0, "Z1 = {z1}");
}

#[test]
fn spectrum_csv_holds_the_grid_and_peaks_at_f1() {
    let dir = scratch_dir("spectrum");
    let csv = write(&dir, "tube.csv", &tube_csv(35, 0.5, 3.0));
    let spectrum = dir.join("spectrum.csv");
    let out = tractus(&[
        "formants",
        csv.to_str().unwrap(),
        "--max-freq",
        "1000",
        "--spectrum",
        spectrum.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let text = std::fs::read_to_string(&spectrum).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("f_hz,gain_db"));
    let rows: Vec<(f64, f64)> = lines
        .map(|l| {
            let (f, g) = l.split_once(',').unwrap();
            (f.parse().unwrap(), g.parse().unwrap())
        })
        .collect();
    assert_eq!(rows.len(), 981, "20..=1000 Hz in 1 Hz steps");
    let (f_peak, _) =
        rows.iter().copied().fold(
            (0.0, f64::NEG_INFINITY),
            |a, r| if r.1 > a.1 { r } else { a },
        );
    assert!((f_peak - 507.0).abs() <= 1.0, "peak at {f_peak}");
}

/// Runs `tractus formants` on bad input and checks the contract: exit code 2, a message on
/// stderr that contains every one of `needles`, and no panic.
#[test]
fn bad_input_is_refused_with_file_and_row() {
    let dir = scratch_dir("bad");
    for (name, text, row) in BAD_AREA_CSVS {
        let path = write(&dir, name, text);
        let p = path.to_str().unwrap();
        assert_refused(&["formants", p], &["tractus: ", name, row]);
    }
    // A file that does not exist.
    let missing = dir.join("missing.csv");
    assert_refused(
        &["formants", missing.to_str().unwrap()],
        &["tractus: ", "missing.csv"],
    );
    // Flags: unknown, out of range, not a number.
    let ok = write(&dir, "ok.csv", &tube_csv(35, 0.5, 3.0));
    let ok = ok.to_str().unwrap();
    assert_refused(&["formants", ok, "--bogus"], &["--bogus"]);
    assert_refused(
        &["formants", ok, "--nasal-coupling", "-1"],
        &["--nasal-coupling"],
    );
    assert_refused(
        &["formants", ok, "--nasal-coupling", "x"],
        &["--nasal-coupling"],
    );
    assert_refused(&["formants", ok, "--max-freq", "30000"], &["--max-freq"]);
    assert_refused(&["formants", ok, "--min-area", "0"], &["--min-area"]);
    assert_refused(
        &["formants", ok, "--lossless", "--losses", "none"],
        &["--lossless"],
    );
    assert_refused(&["formants"], &["AREA.csv"]);
    // A tract too short for the nasal port (9 cm from the glottis) with the port open.
    let short = write(&dir, "short.csv", &tube_csv(10, 0.5, 3.0));
    assert_refused(
        &[
            "formants",
            short.to_str().unwrap(),
            "--nasal-coupling",
            "0.5",
        ],
        &["tractus: ", "short.csv", "port"],
    );
}

#[test]
fn a_failed_run_leaves_no_spectrum_file() {
    let dir = scratch_dir("atomic");
    let bad = write(&dir, "bad.csv", "length_cm,area_cm2\n0.5,-3\n");
    let spectrum = dir.join("never.csv");
    let out = tractus(&[
        "formants",
        bad.to_str().unwrap(),
        "--spectrum",
        spectrum.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(!spectrum.exists());
}

/// Row 12: a tract with no resonance in the search range (0.035 cm long, or sound at 10³⁰ cm/s)
/// is refused with its length and its quarter-wave resonance, not printed as `F1=nan`.
#[test]
fn an_impossible_tract_is_refused_not_printed_as_nan() {
    let dir = scratch_dir("impossible");
    let tiny = write(&dir, "tiny.csv", &tube_csv(35, 0.001, 3.0));
    assert_refused(
        &["formants", tiny.to_str().unwrap()],
        &[
            "tiny.csv: no resonance between 20 and",
            "the tract is 0.035 cm long",
            "near 250000 Hz",
        ],
    );
    let tube = write(&dir, "tube.csv", &tube_csv(20, 0.875, 3.0));
    assert_refused(
        &["formants", tube.to_str().unwrap(), "--sound-speed", "1e30"],
        &["no resonance", "the tract is 17.500 cm long"],
    );
    // A formant above --max-freq alone still prints as nan, as documented.
    let out = tractus(&["formants", tube.to_str().unwrap(), "--max-freq", "600"]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("F2=nan"));
}
