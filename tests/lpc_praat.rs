//! The LPC formant estimator against known resonances and against Praat.
//!
//! A vowel-like signal with known formants (an impulse train through a −6 dB/octave source
//! slope and five two-pole resonators: a known all-pole filter) is written as a 44.1 kHz WAV and
//! measured twice: by `tractus_acoustics::lpc` and by Praat's Burg method through
//! `scripts/praat-formants.sh -c 5000`. Both must find the resonances.
//!
//! `cargo test --test lpc_praat -- --nocapture` prints the numbers.

#[path = "support/praat.rs"]
mod praat;

use std::f64::consts::PI;
use tractus::acoustics::lpc::{Config, Lpc, TrackFrame};

const FS_HZ: u32 = 44_100;

/// Tolerances, %: F1 carries the harmonic bias of LPC with a strictly periodic source (see the
/// `lpc` module doc), F2 and F3 do not.
const F1_RTOL_PCT: f64 = 5.0;
const UPPER_RTOL_PCT: f64 = 2.0;

/// 16-bit samples of the test vowel: impulses at `f0_hz`, a one-pole slope above 50 Hz,
/// resonators of unit DC gain at `(frequency, bandwidth)` Hz; peak at half of full scale.
fn vowel(f0_hz: f64, formants: &[(f64, f64)], dur_s: f64) -> Vec<i16> {
    let fs = f64::from(FS_HZ);
    let n = (dur_s * fs) as usize;
    let mut x = vec![0.0f64; n];
    let mut k = 0.0;
    while (k * fs / f0_hz).round() < n as f64 {
        x[(k * fs / f0_hz).round() as usize] = 1.0;
        k += 1.0;
    }
    let slope = (-2.0 * PI * 50.0 / fs).exp();
    for i in 1..n {
        x[i] += slope * x[i - 1];
    }
    for &(f, b) in formants {
        let r = (-PI * b / fs).exp();
        let c = 2.0 * r * (2.0 * PI * f / fs).cos();
        let g = 1.0 - c + r * r;
        let (mut y1, mut y2) = (0.0, 0.0);
        for v in x.iter_mut() {
            let y = g * *v + c * y1 - r * r * y2;
            y2 = y1;
            y1 = y;
            *v = y;
        }
    }
    let peak = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    x.iter()
        .map(|v| (0.5 * 32767.0 * v / peak).round() as i16)
        .collect()
}

fn write_wav(path: &std::path::Path, samples: &[i16]) {
    let spec = hound::WavSpec {
        channels: 1,
        sample_rate: FS_HZ,
        bits_per_sample: 16,
        sample_format: hound::SampleFormat::Int,
    };
    let mut w = hound::WavWriter::create(path, spec).unwrap();
    for &s in samples {
        w.write_sample(s).unwrap();
    }
    w.finalize().unwrap();
}

fn assert_close(who: &str, got: [f64; 3], want: &[(f64, f64)]) {
    for i in 0..3 {
        let err = 100.0 * (got[i] - want[i].0) / want[i].0;
        let tol = if i == 0 { F1_RTOL_PCT } else { UPPER_RTOL_PCT };
        assert!(
            err.abs() < tol,
            "{who}: F{} = {:.1} Hz, known {} Hz ({err:+.2} %)",
            i + 1,
            got[i],
            want[i].0
        );
    }
}

#[test]
fn lpc_and_praat_both_recover_known_formants() {
    let vowels: [(&str, [(f64, f64); 5]); 3] = [
        (
            "neutral",
            [
                (500.0, 60.0),
                (1500.0, 90.0),
                (2500.0, 120.0),
                (3500.0, 150.0),
                (4500.0, 200.0),
            ],
        ),
        (
            "ɑ",
            [
                (730.0, 80.0),
                (1090.0, 90.0),
                (2440.0, 120.0),
                (3400.0, 150.0),
                (4300.0, 200.0),
            ],
        ),
        (
            "ɛ",
            [
                (530.0, 60.0),
                (1840.0, 90.0),
                (2480.0, 120.0),
                (3500.0, 150.0),
                (4500.0, 200.0),
            ],
        ),
    ];
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let mut lpc = Lpc::new(Config::default()).unwrap();
    for (name, formants) in &vowels {
        for f0 in [100.0, 120.0] {
            let samples = vowel(f0, formants, 1.0);
            let wav = dir.join(format!("lpc_praat_{name}_{f0}.wav"));
            write_wav(&wav, &samples);

            // Ours, on the very samples in the file, over the middle half as the script does.
            let x: Vec<f32> = samples.iter().map(|&s| f32::from(s) / 32768.0).collect();
            let mut frames = vec![TrackFrame::default(); lpc.vowel_frames(0.25, 0.75)];
            let v = lpc
                .measure_vowel(&x, FS_HZ, 0.25, 0.75, &mut frames)
                .unwrap();
            let ours = [1, 2, 3].map(|n| v.formants.f_hz(n).unwrap());
            println!(
                "/{name}/ F0 {f0}: known {:?}, ours {ours:.1?}",
                formants.map(|f| f.0)
            );
            assert_close(&format!("tractus LPC /{name}/ F0 {f0}"), ours, formants);

            if let Some((f1, f2, f3, f0_praat)) = praat::measure_vowel(&wav, 5000.0) {
                println!("/{name}/ F0 {f0}: praat [{f1:.1}, {f2:.1}, {f3:.1}], F0 {f0_praat:.1}");
                assert_close(&format!("Praat /{name}/ F0 {f0}"), [f1, f2, f3], formants);
                assert!((f0_praat - f0).abs() < 0.01 * f0, "Praat F0 {f0_praat} Hz");
                // The two meters agree with each other at least as well as with the truth.
                for (ours, theirs) in ours.iter().zip([f1, f2, f3]) {
                    assert!((ours - theirs).abs() / theirs < 0.05, "{ours} vs {theirs}");
                }
            }
            let _ = std::fs::remove_file(&wav);
        }
    }
}
