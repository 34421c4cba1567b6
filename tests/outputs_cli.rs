//! The rule for output files, through the `tractus` binary: a failed command leaves every file
//! it was given exactly as it was; outputs are replaced only when all are complete; devices,
//! FIFOs and standard output are written directly, never renamed over; an interrupted command
//! leaves no temporary file; an output that is the input or another output is refused.

#[path = "support/cli.rs"]
mod cli;

use cli::{scratch_dir, tractus, write};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Every hidden file (temporaries are `.NAME.partial-PID`) under `dir`, recursively.
fn hidden_files(dir: &Path) -> Vec<String> {
    let mut found = Vec::new();
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') {
            found.push(e.path().display().to_string());
        }
        if e.file_type().unwrap().is_dir() {
            found.extend(hidden_files(&e.path()));
        }
    }
    found
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Row 1: the WAV cannot be written, and the trace that was there stays.
#[test]
fn a_failed_wav_write_keeps_the_existing_trace() {
    let dir = scratch_dir("keep-trace");
    let keep = write(&dir, "keep.csv", "keep\n");
    let out = tractus(&[
        "say",
        "aka",
        "-o",
        "/nonexistent-tractus-dir/x.wav",
        "--trace",
        keep.to_str().unwrap(),
        "--rate",
        "16000",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("/nonexistent-tractus-dir/x.wav"),
        "{stderr}"
    );
    assert_eq!(read(&keep), b"keep\n");
    assert!(hidden_files(&dir).is_empty(), "{:?}", hidden_files(&dir));
}

/// Row 2: a plot that cannot be written (a folder where `waveform.svg` goes) leaves the
/// previous WAV, trace and plots as they were.
#[test]
fn a_plot_failure_keeps_the_previous_wav_trace_and_plots() {
    let dir = scratch_dir("keep-plots");
    let wav = dir.join("prev.wav");
    let csv = dir.join("prev.csv");
    let plots = dir.join("p");
    let args = |text: &str| {
        vec![
            "say".to_string(),
            text.to_string(),
            "-o".into(),
            wav.display().to_string(),
            "--trace".into(),
            csv.display().to_string(),
            "--plot".into(),
            plots.display().to_string(),
            "--rate".into(),
            "16000".into(),
        ]
    };
    let run = |text: &str| {
        Command::new(env!("CARGO_BIN_EXE_tractus"))
            .args(args(text))
            .output()
            .unwrap()
    };
    let first = run("aka");
    assert!(first.status.success(), "{first:?}");
    let before: Vec<(String, Vec<u8>)> = [&wav, &csv]
        .into_iter()
        .cloned()
        .chain(
            std::fs::read_dir(&plots)
                .unwrap()
                .flatten()
                .map(|e| e.path()),
        )
        .filter(|p| !p.ends_with("waveform.svg"))
        .map(|p| (p.display().to_string(), read(&p)))
        .collect();
    assert!(before.len() >= 5, "{} files", before.len());
    std::fs::remove_file(plots.join("waveform.svg")).unwrap();
    std::fs::create_dir(plots.join("waveform.svg")).unwrap();
    let second = run("iki");
    assert_eq!(second.status.code(), Some(2), "{second:?}");
    let stderr = String::from_utf8_lossy(&second.stderr);
    assert!(stderr.contains("waveform.svg"), "{stderr}");
    for (p, bytes) in &before {
        assert!(read(Path::new(p)) == *bytes, "{p} changed");
    }
    assert!(plots.join("waveform.svg").is_dir());
    assert!(hidden_files(&dir).is_empty(), "{:?}", hidden_files(&dir));
}

/// Row 3: a FIFO given as the output is written through, not replaced by a regular file.
#[test]
fn a_fifo_output_is_written_through_not_renamed_over() {
    use std::os::unix::fs::FileTypeExt;
    let dir = scratch_dir("fifo");
    let fifo = dir.join("pipe.wav");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    let out = tractus(&[
        "say",
        "aka",
        "-o",
        fifo.to_str().unwrap(),
        "--rate",
        "16000",
    ]);
    assert!(out.status.success(), "{out:?}");
    // Checked before waiting for the reader: a FIFO renamed over is never opened.
    let kind = std::fs::metadata(&fifo).unwrap().file_type();
    assert!(kind.is_fifo(), "the FIFO was replaced by {kind:?}");
    let got = reader.join().unwrap();
    let file = dir.join("file.wav");
    let out = tractus(&[
        "say",
        "aka",
        "-o",
        file.to_str().unwrap(),
        "--rate",
        "16000",
    ]);
    assert!(out.status.success(), "{out:?}");
    assert!(got == read(&file), "the FIFO got the same WAV as the file");
    assert!(hidden_files(&dir).is_empty(), "{:?}", hidden_files(&dir));
}

/// Row 3: `-o -` writes the WAV to standard output, the same bytes as a file gets.
#[test]
fn dash_writes_the_wav_to_standard_output() {
    let dir = scratch_dir("stdout");
    let file = dir.join("file.wav");
    let out = tractus(&[
        "say",
        "aka",
        "-o",
        file.to_str().unwrap(),
        "--rate",
        "16000",
    ]);
    assert!(out.status.success(), "{out:?}");
    let piped = tractus(&["say", "aka", "-o", "-", "--rate", "16000"]);
    assert!(piped.status.success(), "{piped:?}");
    assert!(piped.stdout == read(&file), "stdout is the WAV");
}

/// Row 3: as root, in a private mount namespace with a scratch `/dev`, `-o /dev/null`,
/// `/dev/full` and `/dev/stdout` leave the device nodes as they are (and `/dev/full` fails).
/// Skipped, saying so, where `unshare` or root is not available.
#[test]
fn device_outputs_stay_devices() {
    let dir = scratch_dir("devnodes");
    let probe = Command::new("unshare")
        .args(["-m", "true"])
        .stderr(Stdio::null())
        .status();
    if !probe.is_ok_and(|s| s.success()) {
        eprintln!("skipped: `unshare -m` is not available here (needs root)");
        return;
    }
    let bin = env!("CARGO_BIN_EXE_tractus");
    let script = format!(
        r#"set -e
d={dir}/dev
mkdir -p "$d"
mknod "$d/null" c 1 3
mknod "$d/full" c 1 7
ln -s /proc/self/fd/1 "$d/stdout"
mount --bind "$d" /dev
{bin} say aka -o /dev/null --rate 16000
if {bin} say aka -o /dev/full --rate 16000 2>/dev/null; then echo "full: exit 0"; fi
{bin} say aka -o /dev/stdout --rate 16000 > {dir}/via-stdout.wav
test -c /dev/null && test -c /dev/full && test -L /dev/stdout && echo "devices intact"
ls -A /dev
"#,
        dir = dir.display(),
    );
    let out = Command::new("unshare")
        .args(["-m", "sh", "-c", &script])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stdout}{stderr}");
    assert!(stdout.contains("devices intact"), "{stdout}{stderr}");
    assert!(!stdout.contains("full: exit 0"), "{stdout}");
    assert!(!stdout.contains("partial"), "{stdout}");
    let file = dir.join("file.wav");
    let made = tractus(&[
        "say",
        "aka",
        "-o",
        file.to_str().unwrap(),
        "--rate",
        "16000",
    ]);
    assert!(made.status.success());
    assert!(read(&dir.join("via-stdout.wav")) == read(&file));
}

/// Row 4: SIGINT or SIGTERM while the outputs are being made leaves no temporary file, and
/// the files that were there stay as they were.
#[test]
fn an_interrupted_render_leaves_no_temporary_and_the_old_files() {
    let dir = scratch_dir("signal");
    // A long utterance: one vowel held for 200 s.
    let score = write(
        &dir,
        "long.json",
        r#"{"tiers": {"vowel": [{"start_s": 0.0, "end_s": 200.0, "target": "a", "transition_s": 0.05}]},
            "f0_hz": [{"t_s": 0.0, "value": 120.0}],
            "lung_pressure_pa": [{"t_s": 0.0, "value": 800.0}]}"#,
    );
    let wav = write(&dir, "out.wav", "old wav");
    let csv = write(&dir, "out.csv", "old csv");
    for signal in ["INT", "TERM"] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_tractus"))
            .args(["render", score.to_str().unwrap(), "-o"])
            .arg(&wav)
            .arg("--trace")
            .arg(&csv)
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Wait for the temporaries to appear, then signal.
        let start = Instant::now();
        while hidden_files(&dir).len() < 2 {
            assert!(
                start.elapsed() < Duration::from_secs(60),
                "no temporary appeared"
            );
            assert!(
                child.try_wait().unwrap().is_none(),
                "ended before the signal"
            );
            std::thread::sleep(Duration::from_millis(5));
        }
        std::thread::sleep(Duration::from_millis(100));
        let killed = Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let out = child.wait_with_output().unwrap();
        assert!(!out.status.success(), "SIG{signal}: {out:?}");
        assert!(
            hidden_files(&dir).is_empty(),
            "SIG{signal}: {:?}",
            hidden_files(&dir)
        );
        assert_eq!(read(&wav), b"old wav");
        assert_eq!(read(&csv), b"old csv");
    }
}

/// Row 11: an output that is the input, or the other output under another spelling, is
/// refused, and the file stays as it was.
#[test]
fn an_output_that_is_the_input_or_the_other_output_is_refused() {
    let dir = scratch_dir("alias");
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/scores/aka.json"),
    )
    .unwrap();
    let score = write(&dir, "v.json", &text);
    let out = tractus(&[
        "render",
        score.to_str().unwrap(),
        "-o",
        score.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("is the input"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&score).unwrap(), text);

    let wav = dir.join("x.wav");
    let out = Command::new(env!("CARGO_BIN_EXE_tractus"))
        .args(["say", "aka", "-o", "x.wav", "--trace", "./x.wav"])
        .current_dir(&*dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("two outputs name the same file"),
        "{stderr}"
    );
    assert!(!wav.exists());

    let csv = write(&dir, "area.csv", &cli::tube_csv(20, 0.875, 3.0));
    let out = tractus(&[
        "vowel",
        csv.to_str().unwrap(),
        "-o",
        dir.join(".").join("area.csv").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    assert_eq!(
        std::fs::read_to_string(&csv).unwrap(),
        cli::tube_csv(20, 0.875, 3.0)
    );
    assert!(hidden_files(&dir).is_empty(), "{:?}", hidden_files(&dir));
}

/// Row 15: `fit-postures --out` into a missing folder is refused at once, before any fit.
#[test]
fn fit_postures_into_a_missing_folder_is_refused_before_the_fit() {
    let start = Instant::now();
    let out = tractus(&[
        "fit-postures",
        "--only",
        "a",
        "--out",
        "/nonexistent-tractus-dir/x.rs",
    ]);
    let took = start.elapsed();
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("/nonexistent-tractus-dir/x.rs"), "{stderr}");
    assert!(out.stdout.is_empty(), "no posture was fitted");
    assert!(took < Duration::from_secs(5), "took {took:?}");
}

/// Row 15: a standard output that cannot be written is an error, not ignored.
#[test]
fn a_standard_output_that_fails_is_an_error() {
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full");
    let Ok(full) = full else {
        eprintln!("skipped: no /dev/full here");
        return;
    };
    for args in [
        &["score", "aka"][..],
        &["fit-postures", "--check", "--only", "a"],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_tractus"))
            .args(args)
            .stdout(full.try_clone().unwrap())
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}: {out:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains("<stdout>"), "{args:?}: {stderr}");
    }
}
