//! Small signal-analysis helpers for tests: power spectra (by the spectrogram's FFT), levels,
//! spectral moments.
//!
//! Include it with `#[path = "support/dsp.rs"] mod dsp;`.

#![allow(dead_code)]

use std::f64::consts::PI;
use tractus::synth::stft::fft;

/// Power spectrum of `x` zero-padded to `n` (a power of two): `(frequencies Hz, |X|²)` for the
/// bins `0..=n/2`, with an optional Hann window.
pub fn power_spectrum(x: &[f32], fs: f64, n: usize, hann: bool) -> (Vec<f64>, Vec<f64>) {
    let mut re = vec![0.0; n];
    let mut im = vec![0.0; n];
    let m = x.len().min(n);
    for i in 0..m {
        let w = if hann {
            0.5 - 0.5 * (2.0 * PI * i as f64 / m as f64).cos()
        } else {
            1.0
        };
        re[i] = x[i] as f64 * w;
    }
    fft(&mut re, &mut im);
    let f = (0..=n / 2).map(|k| k as f64 * fs / n as f64).collect();
    let p = (0..=n / 2).map(|k| re[k] * re[k] + im[k] * im[k]).collect();
    (f, p)
}

/// The first `count` spectral peaks of `p` in `[lo, hi]` Hz, refined by a parabola through
/// the log magnitudes. A peak must stand 1 dB above the lowest point within 150 Hz on either
/// side, and no more than 40 dB below the strongest point of the band, so that ripple (in the
/// deep trough between the formants of a back vowel, say) does not count.
pub fn peaks(f: &[f64], p: &[f64], lo: f64, hi: f64, count: usize) -> Vec<f64> {
    let df = f[1] - f[0];
    let reach = (150.0 / df).ceil() as usize;
    let strongest = f
        .iter()
        .zip(p)
        .filter(|(f, _)| **f >= lo && **f <= hi)
        .map(|(_, p)| *p)
        .fold(0.0, f64::max);
    let floor = strongest * 1e-4;
    let mut out = vec![];
    for k in 1..p.len() - 1 {
        if f[k] < lo || f[k] > hi {
            continue;
        }
        let left = p[k.saturating_sub(reach)..k]
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min);
        let right = p[k + 1..(k + 1 + reach).min(p.len())]
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min);
        let prominent = p[k] > 1.26 * left && p[k] > 1.26 * right && p[k] >= floor;
        if prominent && p[k] > p[k - 1] && p[k] >= p[k + 1] {
            let (a, b, c) = (p[k - 1].ln(), p[k].ln(), p[k + 1].ln());
            let d = a - 2.0 * b + c;
            let off = if d != 0.0 { 0.5 * (a - c) / d } else { 0.0 };
            out.push(f[k] + off * df);
            if out.len() == count {
                break;
            }
        }
    }
    out
}

/// Root-mean-square of `x`.
pub fn rms(x: &[f32]) -> f64 {
    (x.iter().map(|&v| (v as f64) * (v as f64)).sum::<f64>() / x.len().max(1) as f64).sqrt()
}

/// Level of `x` in dB re `reference`.
pub fn db(x: f64, reference: f64) -> f64 {
    20.0 * (x / reference).log10()
}

/// Fraction of the power of `x` above `f_hz` (DC excluded).
pub fn fraction_above(x: &[f32], fs: f64, f_hz: f64) -> f64 {
    let n = x.len().next_power_of_two();
    let (f, p) = power_spectrum(x, fs, n, true);
    let total: f64 = f
        .iter()
        .zip(&p)
        .filter(|(f, _)| **f > 20.0)
        .map(|(_, p)| p)
        .sum();
    let high: f64 = f
        .iter()
        .zip(&p)
        .filter(|(f, _)| **f > f_hz)
        .map(|(_, p)| p)
        .sum();
    high / total
}

/// Spectral centroid of `x` over the band `(lo_hz, hi_hz]`, Hz.
pub fn centroid(x: &[f32], fs: f64, lo_hz: f64, hi_hz: f64) -> f64 {
    let n = x.len().next_power_of_two();
    let (f, p) = power_spectrum(x, fs, n, true);
    let (mut num, mut den) = (0.0, 0.0);
    for (f, p) in f.iter().zip(&p) {
        if *f > lo_hz && *f <= hi_hz {
            num += f * p;
            den += p;
        }
    }
    num / den
}
