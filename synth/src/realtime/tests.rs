//! The renderer without a device: the callback's body called on buffers of odd sizes.

use super::*;
use crate::phonemes;
use tractus_core::LIBRARY;

const FS: u32 = 16_000;

fn settings() -> EngineSettings {
    EngineSettings {
        sample_rate_hz: FS,
        ..EngineSettings::default()
    }
}

fn score(text: &str) -> Box<HostScore> {
    phonemes::score(text, &LIBRARY).unwrap()
}

/// The offline rendering of `text`, in output units.
fn offline(text: &str) -> Vec<f32> {
    engine::render(&*score(text), &settings(), false, &mut |_| {})
        .unwrap()
        .samples
        .iter()
        .map(|&p| unit_sample(p, 1.0))
        .collect()
}

/// `n` mono frames from the renderer, in callbacks of 333 frames (the last one shorter).
fn pull(r: &mut Renderer, n: usize) -> Vec<f32> {
    let mut out = vec![f32::NAN; n];
    for block in out.chunks_mut(333) {
        r.render(block, 1);
    }
    out
}

fn rms(x: &[f32]) -> f32 {
    (x.iter().map(|v| v * v).sum::<f32>() / x.len().max(1) as f32).sqrt()
}

/// f0 from the autocorrelation peak between 2 and 14 ms, Hz.
fn f0_hz(x: &[f32]) -> f32 {
    let lag = |l: usize| x.iter().zip(&x[l..]).map(|(a, b)| a * b).sum::<f32>();
    let lo = (0.002 * FS as f32) as usize;
    let hi = (0.014 * FS as f32) as usize;
    let best = (lo..hi).max_by(|&a, &b| lag(a).total_cmp(&lag(b))).unwrap();
    FS as f32 / best as f32
}

#[test]
fn the_first_utterance_is_the_offline_rendering_bit_for_bit() {
    let reference = offline("aka");
    let (mut c, mut r) = channel(&settings()).unwrap();
    c.speak(score("aka")).unwrap();
    assert!(c.speaking());
    // Stereo f32 in callbacks of 97 frames, then idle silence.
    let frames = reference.len() + 500;
    let mut out = vec![f32::NAN; 2 * frames];
    for block in out.chunks_mut(2 * 97) {
        r.render(block, 2);
    }
    let left: Vec<f32> = out.iter().step_by(2).copied().collect();
    let right: Vec<f32> = out.iter().skip(1).step_by(2).copied().collect();
    assert_eq!(left, right);
    assert_eq!(&left[..reference.len()], &reference[..]);
    assert!(left[reference.len()..].iter().all(|&v| v == 0.0));
    assert!(rms(&reference) > 1e-3, "[aka] is silent");
    // 16-bit output is the WAV conversion of the same values.
    let (mut c16, mut r16) = channel(&settings()).unwrap();
    c16.speak(score("aka")).unwrap();
    let mut pcm = vec![0i16; frames];
    for block in pcm.chunks_mut(256) {
        r16.render(block, 1);
    }
    let expected: Vec<i16> = reference.iter().map(|&v| crate::output::pcm16(v)).collect();
    assert_eq!(&pcm[..reference.len()], &expected[..]);

    let s = c.stats();
    assert_eq!((s.utterances_completed, s.utterances_ended), (1, 1));
    assert_eq!(s.frames, frames as u64);
    assert_eq!(
        (s.clipped, s.non_finite, s.lost_scores, s.refused),
        (0, 0, 0, 0)
    );
    assert!(!c.speaking());
    // The score came back to be freed here.
    assert_eq!(c.collect(), 1);
    assert_eq!(c.collect(), 0);
}

#[test]
fn utterances_follow_one_another_without_a_gap() {
    let aka = offline("aka");
    let iki = offline("iki");
    let (mut c, mut r) = channel(&settings()).unwrap();
    c.speak(score("aka")).unwrap();
    c.speak(score("iki")).unwrap();
    let out = pull(&mut r, aka.len() + iki.len() + 800);
    assert_eq!(&out[..aka.len()], &aka[..]);
    // [iki] starts on the next sample, from where [aka] left the tract: its opening 50 ms
    // rest is silent as offline (the lung pressure rises from 0), then it speaks, as loud as
    // the offline [iki] within a few dB.
    let second = &out[aka.len()..aka.len() + iki.len()];
    let ratio = rms(second) / rms(&iki);
    assert!((0.5..2.0).contains(&ratio), "rms ratio {ratio}");
    assert!(out[aka.len() + iki.len()..].iter().all(|&v| v == 0.0));
    let s = c.stats();
    assert_eq!((s.utterances_completed, s.utterances_ended), (2, 2));
    assert_eq!(c.collect(), 2);
}

#[test]
fn pause_fades_out_freezes_and_resume_goes_on_from_there() {
    let fade = (FADE_S * FS as f32).round() as usize;
    let (mut ca, mut a) = channel(&settings()).unwrap();
    let (mut cb, mut b) = channel(&settings()).unwrap();
    ca.hold("a").unwrap();
    cb.hold("a").unwrap();
    let n = 4000;
    let before = pull(&mut a, n);
    assert_eq!(before, pull(&mut b, n));
    assert!(rms(&before[2000..]) > 1e-3, "a held [a] is silent");
    ca.pause().unwrap();
    let paused = pull(&mut a, 3000);
    assert!(ca.stats().paused);
    // A linear fade over FADE_S to silence, then nothing.
    let continuous = pull(&mut b, fade);
    for (i, (&p, &q)) in paused.iter().zip(&continuous).enumerate() {
        let gain = (fade - i) as f32 / fade as f32;
        assert!(
            (p - q * gain).abs() <= 1e-6,
            "fade sample {i}: {p} vs {q}·{gain}"
        );
    }
    assert!(paused[fade..].iter().all(|&v| v == 0.0));
    // Resumed, the tract goes on where it stood: after a fade-in, the same samples as the
    // renderer that never paused.
    ca.resume().unwrap();
    let resumed = pull(&mut a, 2000);
    let reference = pull(&mut b, 2000);
    assert!(!ca.stats().paused);
    assert!(resumed[0].abs() <= reference[0].abs());
    assert_eq!(&resumed[fade..], &reference[fade..]);
}

#[test]
fn hush_drops_what_is_said_and_queued_and_the_stream_goes_on() {
    let (mut c, mut r) = channel(&settings()).unwrap();
    c.speak(score("aka")).unwrap();
    c.speak(score("iki")).unwrap();
    pull(&mut r, 5000);
    c.hush().unwrap();
    let after = pull(&mut r, 4000);
    let fade = (FADE_S * FS as f32).round() as usize;
    assert!(after[fade..].iter().all(|&v| v == 0.0));
    let s = c.stats();
    assert_eq!((s.utterances_ended, s.utterances_completed), (2, 0));
    assert!(!c.speaking());
    assert_eq!(c.collect(), 2);
    // The next utterance is said, faded in.
    c.speak(score("aka")).unwrap();
    let again = pull(&mut r, 10_000);
    assert!(rms(&again) > 1e-3);
    assert_eq!(c.stats().utterances_ended, 2);
}

#[test]
fn an_utterance_sent_right_after_a_hush_is_said() {
    let (mut c, mut r) = channel(&settings()).unwrap();
    c.speak(score("aka")).unwrap();
    c.speak(score("iki")).unwrap();
    pull(&mut r, 5000);
    // Both commands reach the same callback: the hush's fade has not begun when [a] arrives.
    c.hush().unwrap();
    c.speak(score("a")).unwrap();
    let a = score("a");
    let samples = engine::render(&*a, &settings(), false, &mut |_| {})
        .unwrap()
        .samples
        .len();
    let out = pull(&mut r, samples + 4000);
    let s = c.stats();
    assert_eq!(
        (s.utterances_ended, s.utterances_completed),
        (3, 1),
        "{s:?}"
    );
    assert!(rms(&out[2000..samples]) > 1e-3);
}

#[test]
fn a_held_posture_sounds_until_the_next_utterance_and_f0_follows_the_override() {
    let (mut c, mut r) = channel(&settings()).unwrap();
    c.hold("a").unwrap();
    let held = pull(&mut r, 8000);
    let f = f0_hz(&held[3200..]);
    // No f0 contour in a hold: the controller's default 120 Hz.
    assert!((f - 120.0).abs() < 4.0, "held f0 {f} Hz");
    c.set_f0(Some(180.0)).unwrap();
    let high = pull(&mut r, 8000);
    let f = f0_hz(&high[3200..]);
    assert!((f - 180.0).abs() < 6.0, "overridden f0 {f} Hz");
    // Still sounding long after a score would have ended.
    assert!(rms(&pull(&mut r, 16_000)[8000..]) > 1e-3);
    // An utterance interrupts the hold at once (and follows the override too).
    c.speak(score("a")).unwrap();
    let said = pull(&mut r, 12_000);
    let f = f0_hz(&said[4000..8000]);
    assert!((f - 180.0).abs() < 6.0, "f0 of the utterance {f} Hz");
    c.set_f0(None).unwrap();
    assert_eq!(c.stats().refused, 0);
}

#[test]
fn stop_sends_every_score_back_and_silences_for_good() {
    let (mut c, mut r) = channel(&settings()).unwrap();
    for text in ["aka", "iki", "uku"] {
        c.speak(score(text)).unwrap();
    }
    pull(&mut r, 3000);
    c.stop().unwrap();
    let fade = (FADE_S * FS as f32).round() as usize;
    let out = pull(&mut r, 3000);
    assert!(out[fade..].iter().all(|&v| v == 0.0));
    assert!(c.stats().stopped);
    assert_eq!(c.collect(), 3);
    // After a stop an utterance is handed straight back, unsaid.
    c.speak(score("aka")).unwrap();
    c.hold("a").unwrap();
    assert!(pull(&mut r, 3000).iter().all(|&v| v == 0.0));
    assert_eq!(c.collect(), 1);
    let s = c.stats();
    assert_eq!(
        (s.utterances_ended, s.utterances_completed, s.lost_scores),
        (4, 0, 0)
    );
}

#[test]
fn the_controls_refuse_what_the_renderer_could_not_do() {
    let (mut c, mut r) = channel(&settings()).unwrap();
    let msg = c.set_f0(Some(5.0)).unwrap_err().to_string();
    assert!(msg.contains("30 to 1000 Hz"), "{msg}");
    assert!(c.set_f0(Some(f32::NAN)).is_err());
    let msg = c.hold("kback").unwrap_err().to_string();
    assert!(msg.contains("did you mean `k_back`?"), "{msg}");
    for _ in 0..MAX_SCORES_OUT {
        c.speak(score("a")).unwrap();
    }
    // A callback that never runs: waiting for room ends after STALL with a device error.
    let e = c.speak(score("a")).unwrap_err();
    assert!(matches!(e, Error::Device(_)), "{e}");
    assert!(e.to_string().contains("it has stopped"), "{e}");
    // The renderer takes them all: one said, the rest queued, nothing refused or lost.
    pull(&mut r, 100);
    let s = c.stats();
    assert_eq!((s.refused, s.lost_scores), (0, 0));
    // The command queue itself is bounded: a callback that never runs stops taking commands,
    // and the sender says so once it has waited STALL.
    let (mut idle, _r) = channel(&settings()).unwrap();
    for _ in 0..COMMAND_QUEUE {
        idle.pause().unwrap();
    }
    let start = std::time::Instant::now();
    let e = idle.pause().unwrap_err();
    assert!(matches!(e, Error::Device(_)), "{e}");
    assert!(start.elapsed() >= STALL);
}

/// Back-pressure: commands and utterances sent faster than the callback takes them all get
/// through; the sender waits for room instead of failing.
#[test]
fn a_full_queue_waits_for_room_and_drops_nothing() {
    let (mut c, mut r) = channel(&settings()).unwrap();
    let run = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(true));
    let audio = {
        let run = run.clone();
        std::thread::spawn(move || {
            let mut buf = [0.0f32; 256];
            while run.load(std::sync::atomic::Ordering::Relaxed) {
                r.render(&mut buf, 1);
                std::thread::sleep(std::time::Duration::from_micros(200));
            }
            r
        })
    };
    for i in 0..500 {
        c.set_f0(Some(100.0 + (i % 50) as f32)).unwrap();
    }
    // More utterances than may be out at once: each waits for the one before to end.
    for _ in 0..MAX_SCORES_OUT + 3 {
        c.speak(score("a")).unwrap();
    }
    c.hush().unwrap();
    run.store(false, std::sync::atomic::Ordering::Relaxed);
    let _r = audio.join().unwrap();
    let s = c.stats();
    assert_eq!((s.refused, s.lost_scores), (0, 0));
    assert!(s.utterances_ended >= 3, "{s:?}");
}

#[test]
fn the_callback_mark_is_set_only_inside_render() {
    assert!(!in_audio_callback());
    let (_c, mut r) = channel(&settings()).unwrap();
    let mut buf = [0.0f32; 64];
    r.render(&mut buf, 1);
    assert!(!in_audio_callback());
}
