//! Wall-clock cost of the acoustics and of the whole chain at 44.1 kHz, by criterion.
//!
//! - `acoustics`: the `voice` workload (a `Voice` through vowel, lip closure and release, nasal
//!   murmur; see `support/workloads.rs`), 10 ms per iteration, with the sample loop the CPU runs
//!   best (AVX2 where it has it) and with the portable one; criterion's throughput is samples
//!   per second, its time per iteration divided by 441 the time per sample.
//! - `pipeline`: the whole `Synthesizer` rendering the 3 s utterance \[aka ama asa\] from its
//!   start, in blocks of 64 samples; the real-time factor is 3 s over the time per iteration.
//!
//! The plant's step has its own bench (`benches/plant.rs`); the worst block time is measured
//! by `benches/blocks.rs`. Times on a shared machine are noisy: these are numbers for the
//! README, not gates (the deterministic gate is `scripts/callgrind-budget.sh`).

#[path = "support/workloads.rs"]
mod workloads;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

fn acoustics(c: &mut Criterion) {
    let mut g = c.benchmark_group("acoustics");
    g.throughput(Throughput::Elements(441));
    for (name, avx2) in [
        ("voice, 441 samples at 44.1 kHz", true),
        ("voice, portable loop, 441 samples at 44.1 kHz", false),
    ] {
        let mut voice = workloads::voice();
        voice.set_avx2(avx2);
        let mut block = [0.0f32; 441];
        let mut start = 0usize;
        g.bench_function(name, |b| {
            b.iter(|| {
                workloads::render_voice(&mut voice, start, &mut block);
                // On through the cycle of shapes; the wrap, after 1.76 s, falls on a whole
                // number of blocks and of control frames (176 samples).
                start = (start + block.len()) % (176 * block.len());
                black_box(block[0])
            })
        });
    }
    g.finish();
}

fn pipeline(c: &mut Criterion) {
    let mut synth = workloads::synthesizer();
    let score = workloads::utterance();
    let samples = workloads::utterance_samples();
    let mut block = [0.0f32; 64];
    let mut g = c.benchmark_group("pipeline");
    g.throughput(Throughput::Elements(samples as u64));
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(15));
    g.bench_function("3 s utterance at 44.1 kHz", |b| {
        b.iter(|| {
            synth.reset();
            let mut done = 0;
            while done < samples {
                let n = block.len().min(samples - done);
                synth.process(&score, &mut block[..n]);
                done += n;
            }
            black_box(block[0])
        })
    });
    g.finish();
}

criterion_group!(benches, acoustics, pipeline);
criterion_main!(benches);
