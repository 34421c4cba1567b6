//! The subcommands of the `tractus` command line, one module each. `main.rs` only parses the
//! arguments, dispatches, and turns an [`Error`](crate::Error) into its message and exit code.

pub mod fit_postures;
pub mod formants;
pub mod live;
pub mod loops;
pub mod play;
pub mod posture;
pub mod render;
pub mod say;
pub mod score;
pub mod vowel;
