//! `tractus vowel` as a user runs it: a mono 16-bit WAV of the requested length and rate, whose
//! formants are those of `tractus formants`, and bad input refused without a WAV.

#[path = "support/cli.rs"]
mod cli;

use cli::{BAD_AREA_CSVS, assert_refused, scratch_dir, tractus, tube_csv, write};
use std::path::Path;

#[test]
fn writes_a_mono_16_bit_wav_of_the_requested_length_at_every_rate() {
    let dir = scratch_dir("vowel-rates");
    let csv = write(&dir, "tube.csv", &tube_csv(35, 0.5, 3.0));
    for rate in ["16000", "22050", "44100", "48000"] {
        let wav = dir.join(format!("v{rate}.wav"));
        let out = tractus(&[
            "vowel",
            csv.to_str().unwrap(),
            "-o",
            wav.to_str().unwrap(),
            "--duration",
            "0.4",
            "--rate",
            rate,
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let r = hound::WavReader::open(&wav).unwrap();
        let spec = r.spec();
        assert_eq!(spec.channels, 1);
        assert_eq!(spec.bits_per_sample, 16);
        assert_eq!(spec.sample_format, hound::SampleFormat::Int);
        assert_eq!(spec.sample_rate, rate.parse::<u32>().unwrap());
        let n = r.len() as f64;
        assert!(
            (n / spec.sample_rate as f64 - 0.4).abs() < 1e-3,
            "{n} samples"
        );
        let samples: Vec<i16> = r.into_samples::<i16>().map(|s| s.unwrap()).collect();
        let peak = samples.iter().map(|s| s.unsigned_abs()).max().unwrap();
        assert!(peak > 1000, "audible: peak {peak}");
    }
}

#[test]
fn the_vowel_has_the_formants_of_its_area_function() {
    // A two-tube /a/-like shape: its F1 is high and F2 low; the rendered vowel, measured by
    // the project's LPC, must agree with `tractus formants` on the same file.
    let dir = scratch_dir("vowel-formants");
    let mut text = String::from("length_cm,area_cm2\n");
    for k in 0..36 {
        let area = if k < 18 { 0.8 } else { 6.0 };
        text.push_str(&format!("0.5,{area}\n"));
    }
    let csv = write(&dir, "a.csv", &text);
    let wav = dir.join("a.wav");
    let out = tractus(&[
        "vowel",
        csv.to_str().unwrap(),
        "-o",
        wav.to_str().unwrap(),
        "--f0",
        "100",
    ]);
    assert!(out.status.success());
    let f = tractus(&["formants", csv.to_str().unwrap()]);
    let line = String::from_utf8(f.stdout).unwrap();
    let reference: Vec<f64> = line
        .lines()
        .next()
        .unwrap()
        .split(' ')
        .map(|kv| kv.split_once('=').unwrap().1.parse().unwrap())
        .collect();
    let mut r = hound::WavReader::open(&wav).unwrap();
    let fs = r.spec().sample_rate;
    let y: Vec<f32> = r
        .samples::<i16>()
        .map(|s| s.unwrap() as f32 / 32768.0)
        .collect();
    use tractus_acoustics::lpc::{Config, Lpc, TrackFrame};
    let mut lpc = Lpc::new(Config::default()).unwrap();
    let dur = y.len() as f64 / fs as f64;
    let mut frames = vec![TrackFrame::default(); lpc.vowel_frames(0.25 * dur, 0.75 * dur)];
    let v = lpc
        .measure_vowel(&y, fs, 0.25 * dur, 0.75 * dur, &mut frames)
        .unwrap();
    let got = v.formants.frequencies_hz();
    for (i, tol) in [0.06, 0.04, 0.04].into_iter().enumerate() {
        let err = (got[i] - reference[i]).abs() / reference[i];
        assert!(err < tol, "F{}: {} vs {}", i + 1, got[i], reference[i]);
    }
}

#[test]
fn bad_input_is_refused_without_a_wav() {
    let dir = scratch_dir("vowel-bad");
    let wav = dir.join("out.wav");
    let w = wav.to_str().unwrap();
    for (name, text, row) in BAD_AREA_CSVS {
        let path = write(&dir, name, text);
        assert_refused(
            &["vowel", path.to_str().unwrap(), "-o", w],
            &["tractus: ", name, row],
        );
        assert!(!wav.exists(), "{name}: a WAV was written");
    }
    let missing = dir.join("missing.csv");
    assert_refused(
        &["vowel", missing.to_str().unwrap(), "-o", w],
        &["missing.csv"],
    );
    let ok = write(&dir, "ok.csv", &tube_csv(35, 0.5, 3.0));
    let ok = ok.to_str().unwrap();
    for (flag, value) in [
        ("--f0", "49"),
        ("--f0", "501"),
        ("--f0", "NaN"),
        ("--duration", "-1"),
        ("--duration", "0"),
        ("--rate", "8000"),
        ("--lung-pressure", "5000"),
        ("--nasal-coupling", "-0.1"),
        ("--open-quotient", "1.5"),
        ("--f0", "abc"),
    ] {
        assert_refused(&["vowel", ok, "-o", w, flag, value], &[flag]);
        assert!(!wav.exists(), "{flag} {value}: a WAV was written");
    }
    assert_refused(&["vowel", ok, "-o", w, "--bogus"], &["--bogus"]);
    assert_refused(&["vowel", ok], &["--output"]);
    assert!(!wav.exists());
    // No partial file either where the output cannot be written.
    let nowhere = dir.join("no/such/dir/out.wav");
    assert_refused(
        &["vowel", ok, "-o", nowhere.to_str().unwrap()],
        &["out.wav"],
    );
}

/// Row 9: `--return-phase 5`, the documented maximum, is accepted (5 ms was turned into
/// 0.005000000237 s by multiplying by an f32 1e-3, above the glottis's 0.005 s bound).
#[test]
fn the_largest_documented_return_phase_is_accepted() {
    let dir = cli::scratch_dir("vowel-return-phase");
    let area = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/area/uniform.csv");
    let wav = dir.join("v.wav");
    let out = cli::tractus(&[
        "vowel",
        area.to_str().unwrap(),
        "-o",
        wav.to_str().unwrap(),
        "--return-phase",
        "5",
        "--duration",
        "0.1",
    ]);
    assert!(out.status.success(), "{out:?}");
    assert!(wav.exists());
}
