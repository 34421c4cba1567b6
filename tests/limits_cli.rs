//! Time and memory stay bounded whatever the input: the input-size caps of score files and
//! area CSVs, the linear duplicate-tier check, and the peak memory of the largest accepted
//! input and of a long render (measured as the child's `VmHWM`).

#[path = "support/cli.rs"]
mod cli;

use cli::{scratch_dir, tractus, write};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use tractus_synth::area_csv::MAX_AREA_FILE_BYTES;
use tractus_synth::score_file::MAX_SCORE_FILE_BYTES;

/// Runs `tractus args`, sampling its peak resident memory (`VmHWM` in /proc) every few
/// milliseconds until it exits; returns its exit code, stderr and the largest value read, bytes.
fn run_measured(args: &[&str]) -> (Option<i32>, String, u64) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_tractus"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let status_path = format!("/proc/{}/status", child.id());
    let mut peak = 0u64;
    loop {
        if let Ok(status) = std::fs::read_to_string(&status_path)
            && let Some(kb) = status
                .lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|v| v.parse::<u64>().ok())
        {
            peak = peak.max(kb * 1024);
        }
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        peak,
    )
}

fn example(name: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("examples/scores")
            .join(name),
    )
    .unwrap()
}

/// Row 14: a score file over the cap is refused by its size before it is read, and one linked
/// to `/dev/zero` is refused after the cap, not read until memory runs out.
#[test]
fn score_and_area_files_over_the_cap_are_refused_before_they_are_read() {
    let dir = scratch_dir("caps");
    let big = dir.join("blank.toml");
    let f = std::fs::File::create(&big).unwrap();
    // 50 MB of blank lines, as a sparse file: its size alone refuses it.
    f.set_len(50_000_000).unwrap();
    let start = Instant::now();
    let (code, stderr, peak) = run_measured(&["score", "--file", big.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("50000000 bytes; a score file may have at most 4194304 bytes"),
        "{stderr}"
    );
    assert!(start.elapsed() < Duration::from_secs(5));
    assert!(peak < 32 << 20, "peak {peak} bytes");

    let zero = dir.join("zero.json");
    std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
    let (code, stderr, peak) = run_measured(&["score", "--file", zero.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(stderr.contains("not a regular file"), "{stderr}");
    assert!(
        peak < 2 * MAX_SCORE_FILE_BYTES + (32 << 20),
        "peak {peak} bytes"
    );

    let area = dir.join("zero.csv");
    std::os::unix::fs::symlink("/dev/zero", &area).unwrap();
    let (code, stderr, _) = run_measured(&["formants", area.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains(&format!(
            "an area CSV may have at most {MAX_AREA_FILE_BYTES} bytes"
        )),
        "{stderr}"
    );
}

/// Row 5: 200 000 tier names (2.9 MB, under the cap) are checked in linear time: refused at
/// once (an unknown tier), not after a quadratic search for duplicates.
#[test]
fn two_hundred_thousand_tiers_are_checked_in_linear_time() {
    let dir = scratch_dir("tiers");
    let mut text = String::from("{\"tiers\": {");
    for i in 0..200_000 {
        if i > 0 {
            text.push_str(", ");
        }
        text.push_str(&format!("\"t{i}\": []"));
    }
    text.push_str("}}");
    let path = write(&dir, "many.json", &text);
    let start = Instant::now();
    let out = tractus(&["score", "--file", path.to_str().unwrap()]);
    let took = start.elapsed();
    assert_eq!(out.status.code(), Some(2));
    assert!(took < Duration::from_secs(10), "took {took:?}");
    // Duplicates are still found, and named.
    let dup = write(
        &dir,
        "dup.json",
        r#"{"tiers": {"lips": [], "vowel": [], "lips": []}}"#,
    );
    let out = tractus(&["score", "--file", dup.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("tier `lips` appears twice"), "{stderr}");
}

/// The largest accepted inputs render within a stated memory: a TOML score and a JSON score
/// padded with blank lines to just under the 4 MiB cap (the TOML parser's worst case) each
/// render in at most 256 MiB.
#[test]
fn the_largest_accepted_score_renders_within_256_mib() {
    let dir = scratch_dir("largest");
    for (name, text) in [
        ("big.toml", example("aha.toml")),
        ("big.json", example("aka.json")),
    ] {
        let mut padded = text;
        let room = MAX_SCORE_FILE_BYTES as usize - padded.len();
        padded.push_str(&"\n".repeat(room));
        assert_eq!(padded.len() as u64, MAX_SCORE_FILE_BYTES);
        let path = write(&dir, name, &padded);
        let wav = dir.join("out.wav");
        let (code, stderr, peak) = run_measured(&[
            "render",
            path.to_str().unwrap(),
            "-o",
            wav.to_str().unwrap(),
            "--rate",
            "16000",
        ]);
        assert_eq!(code, Some(0), "{name}: {stderr}");
        println!("{name}: peak resident memory {} MiB", peak >> 20);
        assert!(peak < 256 << 20, "{name}: peak {peak} bytes");
    }
}

/// Streaming: a 60 s render at 44.1 kHz with its trace holds neither in memory; it peaks under
/// 16 MiB (holding the samples, as before, took 30 MB and more).
#[test]
fn a_long_render_streams_its_wav_and_trace() {
    let dir = scratch_dir("stream");
    let score = write(
        &dir,
        "long.json",
        r#"{"tiers": {"vowel": [{"start_s": 0.0, "end_s": 60.0, "target": "a", "transition_s": 0.05}]},
            "f0_hz": [{"t_s": 0.0, "value": 120.0}],
            "lung_pressure_pa": [{"t_s": 0.0, "value": 800.0}]}"#,
    );
    let wav = dir.join("long.wav");
    let csv = dir.join("long.csv");
    let (code, stderr, peak) = run_measured(&[
        "render",
        score.to_str().unwrap(),
        "-o",
        wav.to_str().unwrap(),
        "--trace",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(0), "{stderr}");
    let n = hound::WavReader::open(&wav).unwrap().duration();
    assert_eq!(n, (60.05f64 * 44_100.0).round() as u32);
    println!(
        "60 s render with trace: peak resident memory {} MiB",
        peak >> 20
    );
    assert!(peak < 16 << 20, "peak {peak} bytes");
}
