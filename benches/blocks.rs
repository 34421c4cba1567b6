//! The time of each block of the real-time callback: the whole `Synthesizer` rendering the 3 s
//! utterance \[aka ama asa\] (`support/workloads.rs`) in blocks of 64 samples at 44.1 kHz, each
//! block timed on its own. Prints, against the block's duration (64/44 100 s = 1.451 ms), p50,
//! p99, p99.9 and the maximum of
//! - every block of every run: what a callback on this machine met, preemption included;
//! - each block's fastest run: the cost of the block itself, with the time the scheduler gave
//!   to other processes mostly taken out (the same block renders the same samples every run);
//!
//! then the real-time factor and the machine's load average (from `/proc/loadavg`, where there
//! is one), which says how much the first list owes to other work.
//!
//! `cargo bench --bench blocks [-- RUNS]` (default 10 runs after one warm-up run). A measuring
//! harness, not a test: the machine is shared, so nothing here asserts a time.

#[path = "support/workloads.rs"]
mod workloads;

use std::hint::black_box;
use std::time::{Duration, Instant};

const BLOCK: usize = 64;

/// Renders the utterance once; appends each block's time to `times`.
fn run(
    synth: &mut tractus::acoustics::Synthesizer,
    score: &workloads::UtteranceScore,
    times: &mut Vec<Duration>,
) {
    let samples = workloads::utterance_samples();
    let mut block = [0.0f32; BLOCK];
    synth.reset();
    let mut done = 0;
    while done < samples {
        let n = BLOCK.min(samples - done);
        let t0 = Instant::now();
        synth.process(score, &mut block[..n]);
        times.push(t0.elapsed());
        black_box(&block);
        done += n;
    }
}

fn main() {
    let runs: usize = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .find_map(|a| a.parse().ok())
        .unwrap_or(10);
    let mut synth = workloads::synthesizer();
    let score = workloads::utterance();
    let mut warm = Vec::new();
    run(&mut synth, &score, &mut warm);
    let mut times = Vec::with_capacity(runs * warm.len());
    let wall = Instant::now();
    for _ in 0..runs {
        run(&mut synth, &score, &mut times);
    }
    let wall = wall.elapsed();
    let per_run = warm.len();
    let mut fastest: Vec<Duration> = (0..per_run)
        .map(|i| {
            (0..runs)
                .map(|r| times[r * per_run + i])
                .min()
                .unwrap_or_default()
        })
        .collect();
    times.sort_unstable();
    fastest.sort_unstable();
    let deadline = Duration::from_secs_f64(BLOCK as f64 / f64::from(workloads::FS));
    let us = |d: Duration| d.as_secs_f64() * 1e6;
    let audio_s = runs as f64 * f64::from(workloads::UTTERANCE_S);
    println!(
        "blocks: {per_run} of {BLOCK} samples at {} Hz per run of the {} s utterance, {runs} runs; \
         deadline {:.1} µs",
        workloads::FS,
        workloads::UTTERANCE_S,
        us(deadline)
    );
    for (what, sorted) in [
        ("every block of every run", &times),
        ("each block's fastest run", &fastest),
    ] {
        println!("  {what}:");
        for (name, q) in [("p50", 0.5), ("p99", 0.99), ("p99.9", 0.999), ("max", 1.0)] {
            let t = quantile(sorted, q);
            println!(
                "    {name:>5}: {:9.1} µs  ({:6.1}x under the deadline)",
                us(t),
                deadline.as_secs_f64() / t.as_secs_f64()
            );
        }
    }
    println!(
        "  real-time factor: {:.0}x ({audio_s} s of audio in {:.3} s)",
        audio_s / wall.as_secs_f64(),
        wall.as_secs_f64()
    );
    if let Ok(load) = std::fs::read_to_string("/proc/loadavg") {
        let load: Vec<&str> = load.split_whitespace().take(3).collect();
        println!(
            "  load average {} on {} cores",
            load.join(" "),
            std::thread::available_parallelism().map_or(0, |n| n.get())
        );
    }
}

/// The `q` quantile of `sorted` (nearest rank).
fn quantile(sorted: &[Duration], q: f64) -> Duration {
    let rank = (q * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}
