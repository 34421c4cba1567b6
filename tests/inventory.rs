//! The English inventory's new phonemes, each against a published acoustic cue measured on the
//! audio of `say` (formants by the project's LPC, levels and spectra by the consonants' meters,
//! `tests/support/meters.rs`; segments from the render's trace and score), at 44.1 and 16 kHz:
//!
//! - \[ɹ\] in \[aɹa\]: F3 at most 2000 Hz at its extreme (Hagiwara 1995, "Acoustic realizations of
//!   American /r/ as produced by women and men", UCLA Working Papers in Phonetics 90: about
//!   1600 Hz for men).
//! - \[w\] in \[awa\]: F2 at most 1000 Hz at its extreme; \[j\] in \[aja\]: F2 at least 2000 Hz
//!   (Stevens 1998, *Acoustic Phonetics*, §9.3).
//! - \[ɪ\] and \[ɝ\] said alone: F1 and F2 within the mean ± 1.5 SD of Hillenbrand et al. (1995,
//!   men); the F3 of \[ɝ\] at most 1800 Hz (its r-colouring).
//! - The diphthongs \[aɪ aʊ ɔɪ eɪ oʊ\] said alone: F1 and F2 near the start nearer to the first
//!   vowel said alone than to the second, near the end nearer to the second; \[aɪ\]'s F2 rises
//!   by at least 600 Hz.
//! - The affricates \[tʃ dʒ\] in \[atʃa\] \[adʒa\]: one closure, then noise of 40–120 ms (10 ms
//!   frames from the burst with most of their power above 2 kHz) whose spectral centroid is
//!   within 1 kHz of \[ʃ\]'s hold in \[aʃa\] (the fricative it releases into).
//!
//! `cargo test --release --test inventory -- --nocapture` prints every number.

#[path = "support/meters.rs"]
mod meters;

use meters::{Utterance, band_top, closures, formant_track, gestures, mean_formants, say};
use tractus::core::score::Tier;

const RATES: [u32; 2] = [44_100, 16_000];

/// The span of `u`'s gestures on `tier`: the first's approach onset to the last's release
/// (its end plus its hand-back transition) and 30 ms more, the plant's lag.
fn span(u: &Utterance, tier: Tier) -> (f64, f64) {
    let g = gestures(u, tier);
    let (first, last) = (g.first().expect("a gesture"), g.last().expect("a gesture"));
    (
        f64::from(first.start_s),
        f64::from(last.end_s + last.transition_s) + 0.03,
    )
}

/// The extreme of formant `k` (1 = F1) over the glide's span in \[aCa\], every 5 ms: the lowest
/// when `lowest`, else the highest.
fn glide_extreme(text: &str, fs: u32, tier: Tier, k: usize, lowest: bool) -> f64 {
    let u = say(text, fs);
    let (t0, t1) = span(&u, tier);
    let track = formant_track(&u, t0, t1, 0.005);
    assert!(
        track.len() >= 5,
        "[{text}] at {fs} Hz: {} LPC frames",
        track.len()
    );
    let values = track.iter().map(|(_, f)| f[k - 1]);
    let extreme = if lowest {
        values.fold(f64::INFINITY, f64::min)
    } else {
        values.fold(f64::NEG_INFINITY, f64::max)
    };
    println!("[{text}] {fs} Hz: F{k} extreme {extreme:.0} Hz over {t0:.3}–{t1:.3} s");
    extreme
}

#[test]
fn r_lowers_f3_to_at_most_2000_hz() {
    for fs in RATES {
        let f3 = glide_extreme("aɹa", fs, Tier::TongueTip, 3, true);
        assert!(f3 <= 2000.0, "[aɹa] at {fs} Hz: F3 {f3:.0} Hz");
    }
}

#[test]
fn w_lowers_f2_to_at_most_1000_hz() {
    for fs in RATES {
        let f2 = glide_extreme("awa", fs, Tier::TongueBody, 2, true);
        assert!(f2 <= 1000.0, "[awa] at {fs} Hz: F2 {f2:.0} Hz");
    }
}

#[test]
fn j_raises_f2_to_at_least_2000_hz() {
    for fs in RATES {
        let f2 = glide_extreme("aja", fs, Tier::TongueBody, 2, false);
        assert!(f2 >= 2000.0, "[aja] at {fs} Hz: F2 {f2:.0} Hz");
    }
}

/// F1–F3 of a vowel (or diphthong) said alone over `[from, to]` of its audible span
/// (fractions), mean of LPC windows every 10 ms.
fn alone(text: &str, fs: u32, from: f64, to: f64) -> [f64; 3] {
    let u = say(text, fs);
    let (a, b) = meters::audible_span(&u);
    let f = mean_formants(&u, a + from * (b - a), a + to * (b - a));
    println!(
        "[{text}] {fs} Hz, {:.0}–{:.0} % of its span: F1 {:.0}, F2 {:.0}, F3 {:.0} Hz",
        from * 100.0,
        to * 100.0,
        f[0],
        f[1],
        f[2]
    );
    f
}

#[test]
fn lax_i_and_r_coloured_schwa_are_within_hillenbrand_men() {
    // Hillenbrand et al. (1995), men, mean and SD of F1, F2 (synth/data/vowels_hillenbrand_1995.csv).
    let goals = [
        ("ɪ", [(429.4, 31.3), (2033.9, 121.9)]),
        ("ɝ", [(474.9, 28.9), (1379.1, 78.1)]),
    ];
    for fs in RATES {
        for (v, goal) in goals {
            let f = alone(v, fs, 0.3, 0.8);
            for (k, (mean, sd)) in goal.iter().enumerate() {
                let z = (f[k] - mean) / sd;
                assert!(
                    z.abs() <= 1.5,
                    "[{v}] at {fs} Hz: F{} {:.0} Hz, {z:+.2} SD from {mean:.0}",
                    k + 1,
                    f[k]
                );
            }
            if v == "ɝ" {
                assert!(f[2] <= 1800.0, "[ɝ] at {fs} Hz: F3 {:.0} Hz", f[2]);
            }
        }
    }
}

/// Distance of `a` from `b` in the F1–F2 plane, relative to `b`'s values.
fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    (((a[0] - b[0]) / b[0]).powi(2) + ((a[1] - b[1]) / b[1]).powi(2)).sqrt()
}

#[test]
fn diphthongs_move_from_their_first_vowel_to_their_second() {
    let diphthongs = [
        ("aɪ", "a", "ɪ"),
        ("aʊ", "a", "ʊ"),
        ("ɔɪ", "ɔ", "ɪ"),
        ("eɪ", "e", "ɪ"),
        ("oʊ", "o", "ʊ"),
    ];
    for fs in RATES {
        for (d, first, second) in diphthongs {
            let (v1, v2) = (alone(first, fs, 0.3, 0.8), alone(second, fs, 0.3, 0.8));
            let (start, end) = (alone(d, fs, 0.1, 0.25), alone(d, fs, 0.75, 0.9));
            assert!(
                distance(start, v1) < distance(start, v2),
                "[{d}] at {fs} Hz starts at F1 {:.0} F2 {:.0}, nearer [{second}] than [{first}]",
                start[0],
                start[1]
            );
            assert!(
                distance(end, v2) < distance(end, v1),
                "[{d}] at {fs} Hz ends at F1 {:.0} F2 {:.0}, nearer [{first}] than [{second}]",
                end[0],
                end[1]
            );
            if d == "aɪ" {
                let rise = end[1] - start[1];
                assert!(rise >= 600.0, "[aɪ] at {fs} Hz: F2 rises {rise:.0} Hz");
            }
        }
    }
}

/// The spectral centroid over 0.5–11 kHz (0.95 of Nyquist at 16 kHz) of `u` between `t0` and
/// `t1` s, Welch spectra of 10 ms Hann windows (the consonants' centroid).
fn centroid(u: &Utterance, t0: f64, t1: f64) -> f64 {
    let fs = f64::from(u.fs);
    let (f, p) = meters::welch(u.span(t0, t1), fs, 0.01);
    meters::spectral_centroid(&f, &p, 500.0, band_top(fs, 11_000.0))
}

/// Fraction of a 10 ms frame's power above 2 kHz from which the frame is noise: a vowel's is a
/// few per cent, a postalveolar's noise most of its power.
const NOISE_FRACTION: f64 = 0.3;

/// The noise after `t0` s (an affricate's burst) in `u`: the run of 10 ms frames from `t0`
/// whose fraction of power above 2 kHz is at least [`NOISE_FRACTION`], up to `t1`.
fn noise(u: &Utterance, t0: f64, t1: f64) -> (f64, f64) {
    let fs = f64::from(u.fs);
    let mut t = t0;
    while t + 0.01 <= t1
        && meters::fraction_above(u.span(t, t + 0.01), fs, 2000.0) >= NOISE_FRACTION
    {
        t += 0.01;
    }
    (t0, t)
}

#[test]
fn affricates_close_once_then_release_into_sh_noise_of_40_to_120_ms() {
    for fs in RATES {
        // [ʃ]'s hold as the consonants' meters find it in the trace.
        let sh = say("aʃa", fs);
        let hold = meters::vcv(&sh).expect("[aʃa] is a VCV").hold;
        let sh_centroid = centroid(&sh, hold.0, hold.1);
        for text in ["atʃa", "adʒa"] {
            let u = say(text, fs);
            let (t0, t1) = span(&u, Tier::TongueTip);
            let closed = closures(&u, t0, t1);
            assert_eq!(closed.len(), 1, "[{text}] at {fs} Hz: closures {closed:?}");
            let burst = meters::burst_onset(&u, closed[0].1);
            let (n0, n1) = noise(&u, burst, t1);
            let ms = (n1 - n0) * 1e3;
            let c = centroid(&u, n0, n1);
            println!(
                "[{text}] {fs} Hz: closure {:.0} ms, noise {ms:.0} ms, centroid {c:.0} Hz \
                 ([aʃa] {sh_centroid:.0} Hz)",
                (closed[0].1 - closed[0].0) * 1e3
            );
            assert!(
                (40.0..=120.0).contains(&ms),
                "[{text}] at {fs} Hz: noise {ms:.0} ms"
            );
            assert!(
                (c - sh_centroid).abs() <= 1000.0,
                "[{text}] at {fs} Hz: centroid {c:.0} Hz, [ʃ]'s {sh_centroid:.0} Hz"
            );
        }
    }
}
