//! Short-time Fourier transform: the spectrogram of a rendered waveform.
//!
//! Frame `k` is centred at `t_k = k·hop` (s from the first sample); its `N` samples
//! `x[c_k − N/2 + n]`, `c_k = round(t_k·fs)`, are weighted by the periodic Hann window
//! `w[n] = 0.5 − 0.5·cos(2πn/N)` (Harris 1978, "On the use of windows for harmonic analysis with
//! the discrete Fourier transform", Proc. IEEE 66:51–83), zero-padded to `L ≥ N` points (a power
//! of two) and transformed by an iterative radix-2 decimation-in-time FFT (Cooley & Tukey 1965).
//! Samples outside the signal count as silence. The power of bin `m` (frequency `m·fs/L` Hz) is
//! reported as
//!
//! ```text
//! P_k[m] = 10·log10( |X_k[m]|² / (Σ w[n])² )   dB re 1 (unit²)
//! ```
//!
//! so that a sinusoid of amplitude `A` centred on a bin reads `20·log10(A/2)`; a floor of
//! −300 dB stands in for exact silence.
//!
//! Units: seconds, hertz, decibels; samples are whatever the signal is in (Pa for the engine).

use crate::error::{Error, Result};
use std::f64::consts::PI;

/// Power of an exactly silent bin, dB.
pub const FLOOR_DB: f32 = -300.0;

/// How a spectrogram is computed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StftConfig {
    /// Window length, s. Default 0.006 (a wide-band spectrogram, about 300 Hz resolution, that
    /// shows formants rather than harmonics at a man's f0).
    pub window_s: f64,
    /// Frame step, s. Default 0.004.
    pub hop_s: f64,
    /// Zero-padding factor: the FFT length is the power of two at or above `pad · N`. Default 4.
    pub pad: usize,
}

impl Default for StftConfig {
    fn default() -> Self {
        StftConfig {
            window_s: 0.006,
            hop_s: 0.004,
            pad: 4,
        }
    }
}

/// A spectrogram: power per frame and bin.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrogram {
    /// Centre of each frame, s.
    pub times_s: Vec<f64>,
    /// Bin spacing, Hz (bin `m` is at `m·bin_hz`).
    pub bin_hz: f64,
    /// Window length, samples.
    pub window_samples: usize,
    /// FFT length.
    pub fft_len: usize,
    /// `power_db[k][m]`: frame `k`, bin `m` (0 to `fft_len/2`), dB re 1.
    pub power_db: Vec<Vec<f32>>,
}

/// In-place radix-2 FFT, `X[m] = Σ x[n] e^{−2πi·mn/L}`; `re.len() == im.len()`, a power of two.
pub fn fft(re: &mut [f64], im: &mut [f64]) {
    let n = re.len();
    debug_assert!(n.is_power_of_two() && im.len() == n);
    // Bit-reversal permutation.
    let mut j = 0usize;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let ang = -2.0 * PI / len as f64;
        let (wr, wi) = (ang.cos(), ang.sin());
        for start in (0..n).step_by(len) {
            let (mut cr, mut ci) = (1.0f64, 0.0f64);
            for k in 0..len / 2 {
                let a = start + k;
                let b = a + len / 2;
                let tr = re[b] * cr - im[b] * ci;
                let ti = re[b] * ci + im[b] * cr;
                re[b] = re[a] - tr;
                im[b] = im[a] - ti;
                re[a] += tr;
                im[a] += ti;
                let next = cr * wr - ci * wi;
                ci = cr * wi + ci * wr;
                cr = next;
            }
        }
        len <<= 1;
    }
}

/// The periodic Hann window of `n` points.
pub fn hann(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / n as f64).cos())
        .collect()
}

/// The spectrogram of `x` sampled at `fs_hz`: frames centred every `hop_s` from 0 up to the
/// signal's end.
pub fn spectrogram(x: &[f32], fs_hz: u32, cfg: &StftConfig) -> Result<Spectrogram> {
    let fs = f64::from(fs_hz);
    let ok = |v: f64, lo: f64, hi: f64| v.is_finite() && v >= lo && v <= hi;
    if fs_hz == 0 || !ok(cfg.window_s, 4.0 / fs, 1.0) {
        return Err(Error::Usage(format!(
            "STFT window {} s: use at least 4 samples and at most 1 s",
            cfg.window_s
        )));
    }
    // A hop may be as long as the signal (one frame per hop still covers it, sparsely): a plot
    // of a long utterance draws a bounded number of frames with a hop over 1 s.
    let duration_s = x.len() as f64 / fs;
    let max_hop_s = duration_s.max(1.0);
    if !ok(cfg.hop_s, 1.0 / fs, max_hop_s) || !(1..=64).contains(&cfg.pad) {
        return Err(Error::Usage(format!(
            "STFT hop {} s (one sample to the signal's duration or 1 s, whichever is longer) \
             or padding {} (1 to 64) out of range",
            cfg.hop_s, cfg.pad
        )));
    }
    let n = (cfg.window_s * fs).round() as usize;
    let fft_len = (n * cfg.pad).next_power_of_two();
    let w = hann(n);
    let gain: f64 = w.iter().sum();
    let frames = (duration_s / cfg.hop_s).floor() as usize + 1;
    let mut times_s = Vec::with_capacity(frames);
    let mut power_db = Vec::with_capacity(frames);
    let mut re = vec![0.0f64; fft_len];
    let mut im = vec![0.0f64; fft_len];
    for k in 0..frames {
        let t = k as f64 * cfg.hop_s;
        let first = (t * fs).round() as i64 - (n / 2) as i64;
        re.iter_mut().for_each(|v| *v = 0.0);
        im.iter_mut().for_each(|v| *v = 0.0);
        for (i, wi) in w.iter().enumerate() {
            let s = first + i as i64;
            if s >= 0 && (s as usize) < x.len() {
                re[i] = f64::from(x[s as usize]) * wi;
            }
        }
        fft(&mut re, &mut im);
        let row: Vec<f32> = (0..=fft_len / 2)
            .map(|m| {
                let p = (re[m] * re[m] + im[m] * im[m]) / (gain * gain);
                if p > 0.0 {
                    (10.0 * p.log10()).max(f64::from(FLOOR_DB)) as f32
                } else {
                    FLOOR_DB
                }
            })
            .collect();
        times_s.push(t);
        power_db.push(row);
    }
    Ok(Spectrogram {
        times_s,
        bin_hz: fs / fft_len as f64,
        window_samples: n,
        fft_len,
        power_db,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fft_matches_the_direct_dft() {
        let n = 64;
        let x: Vec<f64> = (0..n)
            .map(|i| ((i * 7919) % 31) as f64 / 31.0 - 0.4 + (i as f64 * 0.3).sin())
            .collect();
        let (mut re, mut im) = (x.clone(), vec![0.0; n]);
        fft(&mut re, &mut im);
        for m in 0..n {
            let (mut dr, mut di) = (0.0, 0.0);
            for (i, v) in x.iter().enumerate() {
                let a = -2.0 * PI * (m * i) as f64 / n as f64;
                dr += v * a.cos();
                di += v * a.sin();
            }
            assert!(
                (re[m] - dr).abs() < 1e-9 && (im[m] - di).abs() < 1e-9,
                "bin {m}"
            );
        }
    }

    #[test]
    fn a_sinusoid_peaks_at_its_frequency_with_its_amplitude() {
        let fs = 16_000u32;
        let (f, a) = (1_250.0f64, 0.3f64);
        let x: Vec<f32> = (0..8000)
            .map(|i| (a * (2.0 * PI * f * i as f64 / f64::from(fs)).sin()) as f32)
            .collect();
        let cfg = StftConfig {
            window_s: 0.016,
            hop_s: 0.01,
            pad: 1,
        };
        let s = spectrogram(&x, fs, &cfg).unwrap();
        assert_eq!(s.fft_len, 256);
        assert_eq!(s.times_s.len(), 51);
        let row = &s.power_db[20];
        let peak = (0..row.len())
            .max_by(|&i, &j| row[i].total_cmp(&row[j]))
            .unwrap();
        assert!(
            (peak as f64 * s.bin_hz - f).abs() <= s.bin_hz / 2.0,
            "peak bin {peak}"
        );
        // 1250 Hz is bin 20 exactly at 62.5 Hz spacing: the amplitude reads A/2.
        let expect = 20.0 * (a / 2.0).log10();
        assert!(
            (f64::from(row[peak]) - expect).abs() < 0.05,
            "{} dB",
            row[peak]
        );
        // Far from the tone the Hann sidelobes are at least 60 dB down.
        assert!(row[60] < row[peak] - 60.0);
        // The first frame is half outside the signal, the silence before it.
        assert!(s.power_db[0][peak] < row[peak] - 3.0);
    }

    #[test]
    fn silence_is_at_the_floor_and_bad_settings_are_refused() {
        let s = spectrogram(&[0.0; 1000], 16_000, &StftConfig::default()).unwrap();
        assert!(s.power_db.iter().flatten().all(|&p| p == FLOOR_DB));
        let bad = StftConfig {
            window_s: 0.0,
            ..StftConfig::default()
        };
        assert!(spectrogram(&[0.0; 10], 16_000, &bad).is_err());
        let bad = StftConfig {
            hop_s: f64::NAN,
            ..StftConfig::default()
        };
        assert!(spectrogram(&[0.0; 10], 16_000, &bad).is_err());
    }

    #[test]
    fn a_hop_over_one_second_for_a_long_signal_is_accepted() {
        // 260 s at 1 kHz, the hop a 250-frame plot asks for: 1.04 s.
        let fs = 1000;
        let x: Vec<f32> = (0..260 * fs)
            .map(|i| ((i % 7) as f32 - 3.0) * 0.1)
            .collect();
        let cfg = StftConfig {
            window_s: 0.01,
            hop_s: 260.0 / 250.0,
            ..StftConfig::default()
        };
        let spec = spectrogram(&x, fs as u32, &cfg).unwrap();
        assert_eq!(spec.times_s.len(), 251);
        // Still refused: a hop longer than both the signal and 1 s.
        let short = vec![0.0f32; 500];
        assert!(spectrogram(&short, fs as u32, &StftConfig { hop_s: 1.5, ..cfg }).is_err());
    }
}
