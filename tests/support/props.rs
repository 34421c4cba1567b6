//! The property tests' case count: each test's own default, or `PROPTEST_CASES` when set, so
//! that `PROPTEST_CASES=20000 cargo test --release --test plant_stability` searches deeper.
//!
//! Include it with `#[path = "support/props.rs"] mod props;`.

/// `PROPTEST_CASES` if set to a number, else `default`.
pub fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}
