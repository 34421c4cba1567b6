//! Output files that appear whole or not at all.
//!
//! Everything is first written to a temporary file beside the target and renamed into place only
//! once complete, so a failed or interrupted command never leaves a partial WAV, CSV or SVG.

use crate::error::{Error, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    path.with_file_name(format!(".{name}.partial-{}", std::process::id()))
}

/// Writes `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = temp_path(path);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(Error::io(path, e));
    }
    Ok(())
}

/// A sample in `[-1, 1]` as 16-bit PCM: clipped to the range, scaled by 32 767 and rounded; a
/// non-finite value is 0. The WAV files and real-time playback in 16 bits use this one
/// conversion.
pub fn pcm16(s: f32) -> i16 {
    let v = if s.is_finite() {
        s.clamp(-1.0, 1.0)
    } else {
        0.0
    };
    (v * 32767.0).round() as i16
}

/// Encodes mono samples in `[-1, 1]` as 16-bit PCM WAV bytes. Values outside are clipped.
pub fn wav_bytes(samples: &[f32], sample_rate_hz: u32) -> Result<Vec<u8>> {
    let spec = hound::WavSpec {
        channels: 1,
        sample_rate: sample_rate_hz,
        bits_per_sample: 16,
        sample_format: hound::SampleFormat::Int,
    };
    let mut cursor = std::io::Cursor::new(Vec::with_capacity(44 + 2 * samples.len()));
    {
        let mut w = hound::WavWriter::new(&mut cursor, spec)
            .map_err(|e| Error::Internal(format!("WAV encoder: {e}")))?;
        for &s in samples {
            w.write_sample(pcm16(s))
                .map_err(|e| Error::Internal(format!("WAV encoder: {e}")))?;
        }
        w.finalize()
            .map_err(|e| Error::Internal(format!("WAV encoder: {e}")))?;
    }
    Ok(cursor.into_inner())
}

/// Writes mono samples in `[-1, 1]` to a 16-bit PCM WAV file, atomically.
pub fn write_wav(path: &Path, samples: &[f32], sample_rate_hz: u32) -> Result<()> {
    write_atomic(path, &wav_bytes(samples, sample_rate_hz)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wav_round_trip_and_no_leftovers() {
        let dir = std::env::temp_dir().join(format!("tractus-out-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.wav");
        let samples: Vec<f32> = (0..100).map(|i| (i as f32 / 50.0) - 1.0).collect();
        write_wav(&path, &samples, 16000).unwrap();
        let r = hound::WavReader::open(&path).unwrap();
        assert_eq!(r.spec().sample_rate, 16000);
        let back: Vec<i16> = r.into_samples::<i16>().map(|s| s.unwrap()).collect();
        assert_eq!(back.len(), 100);
        assert_eq!(back[0], -32767);
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().contains("partial"))
            .collect();
        assert!(leftovers.is_empty());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn failed_write_leaves_nothing() {
        let path = Path::new("/nonexistent-dir-tractus/x.wav");
        assert!(write_wav(path, &[0.0], 16000).is_err());
        assert!(!path.exists());
    }
}
