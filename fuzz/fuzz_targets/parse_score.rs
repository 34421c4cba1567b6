//! Fuzzes the score reader: any bytes, read as JSON and as TOML, must give either a located
//! score error or a score that satisfies the invariants and reads back equal after writing in
//! both formats — never a panic. The checks are those of the property tests
//! (`synth/tests/support/score_check.rs`).

#![no_main]

#[path = "../../synth/tests/support/postures.rs"]
mod postures;
#[path = "../../synth/tests/support/score_check.rs"]
mod score_check;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    score_check::check(postures::NAMES, &String::from_utf8_lossy(data));
});
