//! `--plot DIR` on `tractus say` and `tractus render`: the plots appear beside the WAV, the
//! midsagittal drawings at the asked instants, and a bad directory or instant is refused with
//! exit code 2 before anything is written.

#[path = "support/cli.rs"]
mod cli;

use cli::{scratch_dir, tractus};
use std::path::Path;

fn names(dir: &Path) -> Vec<String> {
    let mut n: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    n.sort();
    n
}

fn ok(args: &[&str]) {
    let out = tractus(args);
    assert!(
        out.status.success(),
        "tractus {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    // The progress bar is for a terminal: with stderr a pipe, nothing is drawn.
    assert!(
        out.stderr.is_empty(),
        "tractus {args:?} printed {:?}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn say_and_render_write_every_plot() {
    let dir = scratch_dir("plot-say");
    let wav = dir.join("aka.wav");
    let plots = dir.join("plots").join("aka");
    ok(&[
        "say",
        "aka",
        "-o",
        wav.to_str().unwrap(),
        "--plot",
        plots.to_str().unwrap(),
    ]);
    assert!(wav.is_file());
    let n = names(&plots);
    for f in ["area.svg", "trajectories.svg", "waveform.svg"] {
        assert!(n.contains(&f.to_string()), "{f} in {n:?}");
    }
    let mids = n.iter().filter(|f| f.starts_with("midsagittal_")).count();
    // [aka]: the first vowel, the [k], the second vowel.
    assert_eq!(mids, 3, "{n:?}");
    for f in &n {
        let text = std::fs::read_to_string(plots.join(f)).unwrap();
        assert!(text.trim_start().starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    }

    // render, with chosen instants: exactly those drawings.
    let score = dir.join("s.json");
    let printed = tractus(&["score", "aka"]);
    std::fs::write(&score, &printed.stdout).unwrap();
    let plots2 = dir.join("chosen");
    ok(&[
        "render",
        score.to_str().unwrap(),
        "-o",
        dir.join("r.wav").to_str().unwrap(),
        "--plot",
        plots2.to_str().unwrap(),
        "--plot-times",
        "100,312.4",
    ]);
    let n = names(&plots2);
    let mids: Vec<&String> = n.iter().filter(|f| f.starts_with("midsagittal_")).collect();
    assert_eq!(mids, ["midsagittal_100ms.svg", "midsagittal_312ms.svg"]);
}

#[test]
fn a_bad_plot_request_is_refused_and_nothing_is_written() {
    let dir = scratch_dir("plot-bad");
    let file = dir.join("taken");
    std::fs::write(&file, b"x").unwrap();
    let wav = dir.join("out.wav");
    let trace = dir.join("out.csv");
    let w = wav.to_str().unwrap();
    let t = trace.to_str().unwrap();
    let below = file.join("plots");
    let fresh = dir.join("fresh");
    let f = fresh.to_str().unwrap();
    let cases: Vec<Vec<&str>> = vec![
        vec!["--plot", file.to_str().unwrap()],
        vec!["--plot", below.to_str().unwrap()],
        vec!["--plot", "/proc/tractus-plots"],
        vec!["--plot", f, "--plot-times", "100,abc"],
        vec!["--plot", f, "--plot-times", "-5"],
        vec!["--plot", f, "--plot-times", "60000"],
        vec!["--plot-times", "100"],
        vec!["--plot", w],
    ];
    for extra in cases {
        let mut args = vec!["say", "aka", "-o", w, "--trace", t];
        args.extend(&extra);
        let out = tractus(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{extra:?}: {stderr}");
        assert!(
            !wav.exists() && !trace.exists(),
            "{extra:?}: an output was written"
        );
        assert!(!fresh.exists(), "{extra:?}: the plot directory was created");
        assert_eq!(std::fs::read(&file).unwrap(), b"x");
    }
    assert_eq!(names(&dir), ["taken"]);
}
