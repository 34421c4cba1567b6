//! The real audio path end to end: cpal's stream on ALSA's default device, which the
//! repository's `tests/alsa/file-sink.conf` turns into a file, and the samples that reached the
//! file compared with the offline rendering of the same score — bit for bit in f32, and after
//! the same 16-bit conversion as the WAV files in i16. Needs `--features audio`.
//!
//! The sink is not paced (it takes frames as fast as the callback makes them), so each run
//! stops once the utterance has been said and some silence after it.

#[path = "support/audio.rs"]
mod audio;

use audio::{is_child, read_f32, read_i16, run_in_child, scratch_dir};
use std::path::Path;
use std::time::Duration;
use tractus_core::LIBRARY;
use tractus_synth::engine::{self, EngineSettings};
use tractus_synth::output::pcm16;
use tractus_synth::realtime::device::{Output, Request, SampleFormat};
use tractus_synth::realtime::{self, unit_sample};
use tractus_synth::{HostScore, phonemes};

/// The offline rendering of `score` at `rate`, in output units.
fn offline(score: &HostScore, rate: u32) -> Vec<f32> {
    let settings = EngineSettings {
        sample_rate_hz: rate,
        ..EngineSettings::default()
    };
    engine::render(score, &settings, false, &mut |_| {})
        .unwrap()
        .samples
        .iter()
        .map(|&p| unit_sample(p, 1.0))
        .collect()
}

/// Plays `text` through the device as `request` asks, then checks what reached the file.
fn play_and_compare(text: &str, request: Request, sink: &Path) {
    let score = phonemes::score(text, &LIBRARY).unwrap();
    let output = Output::open_default(&request).unwrap();
    assert_eq!(Some(output.sample_rate_hz()), request.sample_rate_hz);
    assert_eq!(Some(output.channels()), request.channels);
    assert_eq!(Some(output.format()), request.format);
    assert_eq!(output.buffer_frames(), request.buffer_frames);
    let rate = output.sample_rate_hz();
    let channels = output.channels() as usize;
    let settings = EngineSettings {
        sample_rate_hz: rate,
        ..EngineSettings::default()
    };
    let reference = offline(&score, rate);
    let (mut controls, renderer) = realtime::channel(&settings).unwrap();
    controls.speak(score).unwrap();
    println!("{output}");
    let playing = output.start(renderer).unwrap();
    let n = reference.len() as u64;
    let stall = Duration::from_secs(5);
    controls
        .wait_until(|s| s.utterances_ended >= 1 && s.frames >= n + 4096, stall)
        .unwrap();
    controls.stop().unwrap();
    controls.wait_until(|s| s.stopped, stall).unwrap();
    drop(playing);
    controls.collect();
    assert_eq!(controls.scores_out(), 0, "the score came back to be freed");
    let s = controls.stats();
    println!("{s:?}");
    println!(
        "{}",
        tractus_synth::cli::play::report(&s, settings.sample_rate_hz)
    );
    assert_eq!(s.utterances_completed, 1);
    assert!(s.callbacks > n / 256, "{} callbacks", s.callbacks);
    assert_eq!(
        (
            s.xruns,
            s.stream_errors,
            s.non_finite,
            s.lost_scores,
            s.refused
        ),
        (0, 0, 0, 0, 0)
    );

    // Every frame handed to the device is in the file, interleaved, from the first callback on.
    let frames_in_file;
    match request.format {
        Some(SampleFormat::F32) => {
            let x = read_f32(sink);
            assert_eq!(x.len() % channels, 0);
            frames_in_file = x.len() / channels;
            for (k, frame) in x.chunks_exact(channels).enumerate() {
                let want = reference.get(k).copied().unwrap_or(0.0);
                assert!(
                    frame.iter().all(|v| v.to_bits() == want.to_bits()),
                    "frame {k}: {frame:?}, offline {want}"
                );
            }
        }
        Some(SampleFormat::I16) => {
            let x = read_i16(sink);
            assert_eq!(x.len() % channels, 0);
            frames_in_file = x.len() / channels;
            for (k, frame) in x.chunks_exact(channels).enumerate() {
                let want = reference.get(k).map_or(0, |&v| pcm16(v));
                assert!(
                    frame.iter().all(|&v| v == want),
                    "frame {k}: {frame:?}, offline {want}"
                );
            }
        }
        None => unreachable!(),
    }
    assert!(
        frames_in_file as u64 >= n + 4096,
        "{frames_in_file} frames in the file, {n} in the utterance"
    );
    let peak = reference.iter().fold(0.0f32, |m, v| m.max(v.abs()));
    assert!(peak > 0.01, "[{text}] is nearly silent: peak {peak}");
    println!("{frames_in_file} frames reached the file; the first {n} equal the offline rendering");
}

#[test]
fn f32_stereo_samples_are_the_offline_rendering() {
    const NAME: &str = "f32_stereo_samples_are_the_offline_rendering";
    if is_child(NAME) {
        let sink = std::env::var_os(audio::SINK_FILE_VAR).unwrap();
        let request = Request {
            sample_rate_hz: Some(44_100),
            buffer_frames: Some(256),
            channels: Some(2),
            format: Some(SampleFormat::F32),
        };
        play_and_compare("aka", request, Path::new(&sink));
        return;
    }
    let dir = scratch_dir("f32");
    run_in_child(NAME, &dir.join("out.raw"));
}

#[test]
fn i16_mono_samples_are_the_offline_rendering_in_16_bits() {
    const NAME: &str = "i16_mono_samples_are_the_offline_rendering_in_16_bits";
    if is_child(NAME) {
        let sink = std::env::var_os(audio::SINK_FILE_VAR).unwrap();
        let request = Request {
            sample_rate_hz: Some(16_000),
            buffer_frames: Some(100),
            channels: Some(1),
            format: Some(SampleFormat::I16),
        };
        play_and_compare("iki", request, Path::new(&sink));
        return;
    }
    let dir = scratch_dir("i16");
    run_in_child(NAME, &dir.join("out.raw"));
}

/// `tractus play` itself: the binary as a user runs it, on the device's default
/// configuration (which it reports), the score file's samples in the file.
#[test]
fn tractus_play_puts_the_score_on_the_device() {
    let dir = scratch_dir("play");
    let sink = dir.join("out.raw");
    let score_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/scores/aka.json");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_tractus"))
        .arg("play")
        .arg(&score_path)
        .args(["--buffer", "512"])
        .env("ALSA_CONFIG_PATH", audio::sink_config())
        .env(audio::SINK_FILE_VAR, &sink)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("{stderr}");
    assert!(out.status.success(), "{stderr}");
    // "playing … on Default Audio Device: 48000 Hz, 2 channels, f32, 512-frame buffer"
    let line = stderr.lines().find(|l| l.contains("playing")).unwrap();
    let rate: u32 = line
        .split(" Hz")
        .next()
        .and_then(|s| s.rsplit(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no rate in `{line}`"));
    let channels: usize = line
        .split(" channel")
        .next()
        .and_then(|s| s.rsplit(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no channel count in `{line}`"));
    assert!(line.ends_with("512-frame buffer"), "{line}");
    let report = stderr.lines().last().unwrap();
    assert!(report.contains(" 0 underruns"), "{report}");
    assert!(report.contains(" 0 clipped samples"), "{report}");

    let score = tractus_synth::read_score(&score_path, &LIBRARY).unwrap();
    let reference = offline(&score, rate);
    let frames: Vec<Vec<f32>> = if line.contains(", f32,") {
        read_f32(&sink)
            .chunks_exact(channels)
            .map(<[f32]>::to_vec)
            .collect()
    } else {
        assert!(line.contains(", i16,"), "{line}");
        read_i16(&sink)
            .chunks_exact(channels)
            .map(|f| f.iter().map(|&v| v as f32).collect())
            .collect()
    };
    assert!(frames.len() > reference.len());
    for (k, frame) in frames.iter().enumerate() {
        let want = reference.get(k).copied().unwrap_or(0.0);
        let want = if line.contains(", f32,") {
            want
        } else {
            pcm16(want) as f32
        };
        assert!(
            frame.iter().all(|v| v.to_bits() == want.to_bits()),
            "frame {k}: {frame:?}, offline {want}"
        );
    }
}

/// `tractus live` with commands on stdin: a bad line gets an error naming the valid commands
/// and the stream goes on; the first utterance is the offline rendering, the next follows it.
#[test]
fn tractus_live_speaks_the_commands_it_reads() {
    use std::io::Write;
    let dir = scratch_dir("live");
    let sink = dir.join("out.raw");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_tractus"))
        .args(["live", "--rate", "22050", "--buffer", "128"])
        .env("ALSA_CONFIG_PATH", audio::sink_config())
        .env(audio::SINK_FILE_VAR, &sink)
        .stdin(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(b"say aka\nsing aka\nf0 9000\n\n# comment\nsay iki\n")
        .unwrap();
    // The end of the input is `quit`: what was asked for is said first.
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("{stderr}");
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("line 2: unknown command `sing`; the commands are say PHONEMES"),
        "{stderr}"
    );
    assert!(
        stderr.contains("line 3: f0 9000 Hz is out of range"),
        "{stderr}"
    );
    let report = stderr.lines().last().unwrap();
    assert!(report.contains(" 0 underruns"), "{report}");

    // The device's default here is f32 stereo; live asked for 22 050 Hz.
    let x = read_f32(&sink);
    let left: Vec<f32> = x.iter().step_by(2).copied().collect();
    let aka = offline(&phonemes::score("aka", &LIBRARY).unwrap(), 22_050);
    let iki = offline(&phonemes::score("iki", &LIBRARY).unwrap(), 22_050);
    // The stream runs before the first line is read: silence (exact zeros) until it is, for as
    // many buffers as the machine's load makes that take. The utterance then starts whole.
    let heard = left
        .iter()
        .position(|v| *v != 0.0)
        .expect("nothing was said");
    let leading = aka.iter().position(|v| *v != 0.0).unwrap();
    assert!(heard >= leading, "sound before the first command");
    let begin = heard - leading;
    assert!(left.len() >= begin + aka.len() + iki.len());
    assert_eq!(&left[begin..begin + aka.len()], &aka[..]);
    let rms = |v: &[f32]| (v.iter().map(|a| a * a).sum::<f32>() / v.len() as f32).sqrt();
    let second = &left[begin + aka.len()..begin + aka.len() + iki.len()];
    assert!(
        rms(second) > 0.3 * rms(&iki),
        "[iki] after [aka]: rms {} vs {} offline",
        rms(second),
        rms(&iki)
    );
}

/// Runs `tractus live` on the file sink with `input` on stdin; returns its stderr and the left
/// channel of what reached the device. `during` runs while stdin is still open (all of the
/// input written), with the child's process id.
fn live_session(test: &str, input: &[u8], during: impl FnOnce(u32)) -> (String, Vec<f32>) {
    use std::io::Write;
    let dir = scratch_dir(test);
    let sink = dir.join("out.raw");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_tractus"))
        .args(["live", "--rate", "22050", "--buffer", "128"])
        .env("ALSA_CONFIG_PATH", audio::sink_config())
        .env(audio::SINK_FILE_VAR, &sink)
        .stdin(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    stdin.write_all(input).unwrap();
    during(child.id());
    drop(stdin);
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{stderr}");
    let report = stderr.lines().last().unwrap_or_default();
    assert!(
        report.contains(" underruns reported"),
        "no final report: {stderr}"
    );
    let x = read_f32(&sink);
    (stderr, x.iter().step_by(2).copied().collect())
}

/// Row 6: a line of invalid UTF-8 gets a numbered error, and what comes after it is said.
#[test]
fn live_survives_a_line_of_invalid_utf8() {
    let (stderr, left) = live_session("live-utf8", b"say aka\n\xff\xfe\nsay iki\n", |_| {});
    assert!(
        stderr.contains("line 2: not UTF-8 text (byte 1 of the line); skipped"),
        "{stderr}"
    );
    let aka = offline(&phonemes::score("aka", &LIBRARY).unwrap(), 22_050);
    let iki = offline(&phonemes::score("iki", &LIBRARY).unwrap(), 22_050);
    let first = left.iter().position(|v| *v != 0.0).expect("nothing said");
    let last = left.iter().rposition(|v| *v != 0.0).unwrap();
    // Both utterances were said: the sound spans at least their two lengths less the leading
    // and trailing silence of each.
    assert!(
        last - first > aka.len() + iki.len() / 2,
        "sound over {} samples; [aka] is {}, [iki] {}",
        last - first,
        aka.len(),
        iki.len()
    );
}

/// The peak resident memory of process `pid` so far, bytes (`VmHWM`).
fn peak_rss_bytes(pid: u32) -> u64 {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap();
    let line = status.lines().find(|l| l.starts_with("VmHWM:")).unwrap();
    let kb: u64 = line.split_whitespace().nth(1).unwrap().parse().unwrap();
    kb * 1024
}

/// Row 7: a line of 64 MiB is refused with its number while it is read, without being held:
/// the process stays within 32 MiB, and the next line is carried out.
#[test]
fn live_refuses_an_overlong_line_without_holding_it() {
    let mut input = b"say ".to_vec();
    input.resize(64 << 20, b'a');
    input.extend_from_slice(b"\nsay aka\n");
    let mut peak = 0;
    let (stderr, left) = live_session("live-long", &input, |pid| {
        std::thread::sleep(Duration::from_millis(200));
        peak = peak_rss_bytes(pid);
    });
    assert!(
        stderr.contains("line 1: longer than 1048576 bytes; skipped"),
        "{stderr}"
    );
    assert!(peak < 32 << 20, "peak resident memory {peak} bytes");
    assert!(left.iter().any(|v| *v != 0.0), "[aka] after the long line");
}

/// Row 8: a burst of commands faster than the callback takes them is never dropped: the
/// reader waits for room in the 16-slot command queue and for room among the 9 utterances
/// out at once, and no error is reported.
#[test]
fn live_waits_for_room_and_never_drops_a_command() {
    let mut input = String::new();
    for _ in 0..2000 {
        input.push_str("f0 140\n");
    }
    // More utterances than may be out at once (9): each waits for room.
    for _ in 0..12 {
        input.push_str("say aka\n");
    }
    input.push_str("quit\n");
    let (stderr, left) = live_session("live-burst", input.as_bytes(), |_| {});
    assert!(!stderr.contains("error"), "{stderr}");
    assert!(!stderr.contains("line "), "{stderr}");
    let aka = offline(&phonemes::score("aka", &LIBRARY).unwrap(), 22_050);
    let first = left.iter().position(|v| *v != 0.0).expect("nothing said");
    let last = left.iter().rposition(|v| *v != 0.0).unwrap();
    assert!(
        last - first > 11 * aka.len(),
        "twelve [aka] said: sound over {} samples, [aka] is {}",
        last - first,
        aka.len()
    );
}
