//! The consonant meters of `tests/consonants.rs` as a table, for any utterances and rates.
//!
//! ```sh
//! cargo run --release --example consonant_report                      # the whole set below
//! cargo run --release --example consonant_report -- asa aʃa aka --rate 16000 --rate 44100
//! ```
//!
//! Each utterance is rendered with `say`'s front end and engine; a vowel–consonant–vowel gets
//! its consonant's measures (the segments from its trace and score; `tests/support/meters.rs`
//! documents every measure and its source), any utterance its durations. Each number carries
//! its accepted range and `ok` or `FAIL`; the comparisons between utterances follow, and a count.

#[path = "../tests/support/meters.rs"]
mod meters;

use std::process::ExitCode;

/// The utterances measured by default: fricatives in three vowel contexts, stops, nasals, and the rate's two.
const DEFAULT: &[&str] = &[
    "asa", "aza", "aʃa", "afa", "ava", "isi", "izi", "iʃi", "ifi", "ivi", "usu", "uzu", "uʃu",
    "ufu", "uvu", "apa", "ata", "aka", "aba", "ada", "aga", "ama", "ana", "aŋa", "h ə l o",
];

fn main() -> ExitCode {
    let mut texts: Vec<String> = vec![];
    let mut rates: Vec<u32> = vec![];
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--rate" => match args.next().and_then(|r| r.parse().ok()) {
                Some(r) => rates.push(r),
                None => {
                    eprintln!("consonant_report: --rate needs a sample rate in Hz");
                    return ExitCode::from(2);
                }
            },
            "-h" | "--help" => {
                println!(
                    "usage: consonant_report [UTTERANCE ...] [--rate HZ ...]\n\
                     default: the consonant set at 44100 and 16000 Hz"
                );
                return ExitCode::SUCCESS;
            }
            _ => texts.push(a),
        }
    }
    if texts.is_empty() {
        texts = DEFAULT.iter().map(|s| s.to_string()).collect();
    }
    if rates.is_empty() {
        rates = vec![44_100, 16_000];
    }
    for t in &texts {
        if let Err(e) = tractus::synth::phonemes::parse(t) {
            eprintln!("consonant_report: {e}");
            return ExitCode::from(2);
        }
    }
    for &r in &rates {
        if !tractus::synth::engine::SAMPLE_RATES_HZ.contains(&r) {
            eprintln!(
                "consonant_report: sample rate {r} Hz: use one of {:?}",
                tractus::synth::engine::SAMPLE_RATES_HZ
            );
            return ExitCode::from(2);
        }
    }
    let mut reports = vec![];
    for &fs in &rates {
        for t in &texts {
            let r = meters::report(&meters::say(t, fs));
            print!("{}", r.show());
            reports.push(r);
        }
    }
    let cmp = meters::comparisons(&reports);
    if !cmp.is_empty() {
        println!("comparisons");
        for (what, m) in &cmp {
            println!("  {what}: {} {}", m.name, m.show());
        }
    }
    let judged: Vec<&meters::Measure> = reports
        .iter()
        .flat_map(|r| r.measures.iter())
        .chain(cmp.iter().map(|c| &c.1))
        .filter(|m| m.range.is_some())
        .collect();
    let failed = judged.iter().filter(|m| !m.passes()).count();
    println!(
        "{} of {} criteria met, {failed} failed",
        judged.len() - failed,
        judged.len()
    );
    ExitCode::SUCCESS
}
