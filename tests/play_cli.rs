//! `tractus play` and `tractus live` as commands: present in the help of every build; without
//! the `audio` feature they refuse with exit code 2 and a message that says how to get it; with
//! it, bad device options are refused before a device is opened.

#[path = "support/cli.rs"]
mod cli;

use cli::tractus;

#[test]
fn play_and_live_are_listed_in_the_help() {
    let out = tractus(&["--help"]);
    let help = String::from_utf8_lossy(&out.stdout);
    assert!(help.contains("play"), "{help}");
    assert!(help.contains("live"), "{help}");
}

#[cfg(not(feature = "audio"))]
#[test]
fn without_the_audio_feature_they_say_how_to_get_it() {
    for args in [&["play", "--say", "aka"][..], &["live"][..]] {
        let out = tractus(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(out.stdout.is_empty());
        for needle in ["--features audio", "libasound2-dev pkg-config"] {
            assert!(stderr.contains(needle), "{args:?}: {stderr}");
        }
    }
}

#[cfg(feature = "audio")]
#[test]
fn bad_device_options_are_refused_before_any_device_is_opened() {
    for (args, needle) in [
        (
            &["play", "--say", "aka", "--rate", "8000"][..],
            "--rate 8000 Hz",
        ),
        (
            &["play", "--say", "aka", "--buffer", "0"][..],
            "--buffer 0 frames",
        ),
        (&["live", "--rate", "44101"][..], "--rate 44101 Hz"),
    ] {
        let out = tractus(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
        assert!(!stderr.contains("playing"), "{args:?}: {stderr}");
    }
}
