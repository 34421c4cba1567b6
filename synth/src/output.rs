//! Output files that appear whole, together, or not at all; the WAV scale.
//!
//! **The rule.** A command that fails leaves every file it was given exactly as it was. Its
//! outputs are gathered in one [`Outputs`]: each regular file is written to a temporary file
//! beside its target (`.NAME.partial-PID`), and only when every output is complete are they all
//! renamed into place ([`Outputs::commit`]); if one of those renames fails, the ones already
//! made are undone and the files that were there before are put back. A failure before that, or
//! dropping the set without committing, removes the temporaries and touches nothing.
//!
//! **Devices and standard output.** `-` is standard output; a path under `/dev/` or `/proc/`,
//! or one that names a character device, a FIFO or a socket, is written directly, never renamed
//! over (renaming would replace the device node with a regular file). What reached such an
//! output cannot be taken back, so a command writes to it only what it has checked.
//!
//! **Aliases.** An output that is one of the command's inputs, or another of its outputs, is
//! refused before anything is done. Files are compared by device and inode when they exist,
//! and by their canonical folder and name when they do not, so `./x.wav`, `x.wav` and a
//! symbolic link to it are one file.
//!
//! **Signals.** SIGINT, SIGTERM and SIGHUP end the process through a handler
//! ([`ctrlc`](https://docs.rs/ctrlc) with its `termination` feature: it runs the handler on a
//! thread of its own, outside signal context, so the handler may take a lock and remove files)
//! that removes every registered temporary and exits with code 130. The handler and
//! [`Outputs::commit`] share one lock, so a signal during the renames waits until they are all
//! done: an interrupted command leaves either all its new outputs or none.
//!
//! **Scale.** WAV full scale is [`FULL_SCALE_PA`] of radiated sound pressure at 1 m; a render
//! whose peak is louder is scaled down as a whole so that its peak is full scale
//! ([`wav_scale`]).

use crate::error::{Error, Result};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, Once};

/// Sound pressure at 1 m that maps to WAV full scale, Pa.
pub const FULL_SCALE_PA: f32 = 0.5;

/// The factor from pascals to WAV units (`[-1, 1]`) for a render whose largest magnitude is
/// `peak_pa`: `1 / FULL_SCALE_PA`, or `1 / peak_pa` when the peak is louder than full scale.
pub fn wav_scale(peak_pa: f32) -> f32 {
    if peak_pa > FULL_SCALE_PA {
        1.0 / peak_pa
    } else {
        1.0 / FULL_SCALE_PA
    }
}

/// The largest magnitude of `samples`, Pa (0 for none).
pub fn peak_pa(samples: &[f32]) -> f32 {
    samples.iter().fold(0.0f32, |m, &p| m.max(p.abs()))
}

/// Whether a render that peaks at `peak_pa` is all zeros in 16-bit PCM.
pub fn is_silent(peak_pa: f32) -> bool {
    pcm16(peak_pa * wav_scale(peak_pa)) == 0
}

/// The warning for a render of `what` that peaks at `peak_pa`, above full scale, or `None`.
pub fn scaling_note(what: &str, peak_pa: f32) -> Option<String> {
    (peak_pa > FULL_SCALE_PA).then(|| {
        format!(
            "tractus: {what} peaks at {peak_pa:.3} Pa, above the {FULL_SCALE_PA} Pa full scale; \
             scaled down by {:.1} dB",
            20.0 * (peak_pa / FULL_SCALE_PA).log10()
        )
    })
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

/// The 44-byte header of a mono 16-bit PCM WAV file (RIFF, `fmt ` chunk of 16 bytes, `data`
/// chunk) holding `samples` samples at `sample_rate_hz`. Known before the first sample, so the
/// file can be written in one pass, to a pipe as well.
pub fn wav_header(samples: u64, sample_rate_hz: u32) -> Result<[u8; 44]> {
    let data = samples
        .checked_mul(2)
        .and_then(|d| u32::try_from(d).ok())
        .filter(|&d| d <= u32::MAX - 36)
        .ok_or_else(|| {
            Error::Usage(format!(
                "{samples} samples do not fit in a WAV file (at most 2 147 483 629 in 16 bits)"
            ))
        })?;
    let mut h = [0u8; 44];
    let mut put = |at: usize, b: &[u8]| h[at..at + b.len()].copy_from_slice(b);
    put(0, b"RIFF");
    put(4, &(36 + data).to_le_bytes());
    put(8, b"WAVEfmt ");
    put(16, &16u32.to_le_bytes());
    put(20, &1u16.to_le_bytes()); // PCM
    put(22, &1u16.to_le_bytes()); // mono
    put(24, &sample_rate_hz.to_le_bytes());
    put(28, &(2 * sample_rate_hz).to_le_bytes()); // bytes per second
    put(32, &2u16.to_le_bytes()); // bytes per frame
    put(34, &16u16.to_le_bytes()); // bits per sample
    put(36, b"data");
    put(40, &data.to_le_bytes());
    Ok(h)
}

/// Encodes mono samples in `[-1, 1]` as 16-bit PCM WAV bytes. Values outside are clipped.
pub fn wav_bytes(samples: &[f32], sample_rate_hz: u32) -> Result<Vec<u8>> {
    let mut v = Vec::with_capacity(44 + 2 * samples.len());
    v.extend_from_slice(&wav_header(samples.len() as u64, sample_rate_hz)?);
    for &s in samples {
        v.extend_from_slice(&pcm16(s).to_le_bytes());
    }
    Ok(v)
}

/// Writes the header line of a CSV table: the names, comma-separated.
pub fn write_csv_header(w: &mut dyn Write, columns: &[String]) -> std::io::Result<()> {
    for (j, c) in columns.iter().enumerate() {
        if j > 0 {
            w.write_all(b",")?;
        }
        w.write_all(c.as_bytes())?;
    }
    w.write_all(b"\n")
}

/// Writes one CSV row of numbers, each in the shortest form that reads back to the same f32
/// (as [`Trace::to_csv`](crate::engine::Trace::to_csv)).
pub fn write_csv_row(w: &mut dyn Write, row: &[f32]) -> std::io::Result<()> {
    for (j, v) in row.iter().enumerate() {
        if j > 0 {
            w.write_all(b",")?;
        }
        write!(w, "{v}")?;
    }
    w.write_all(b"\n")
}

/// Writes `bytes` to `path` as the only output of a command (see [`Outputs`]).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut outs = Outputs::new(&[])?;
    let id = outs.add(path)?;
    outs.write_all(id, bytes)?;
    outs.commit()
}

/// Writes mono samples in `[-1, 1]` to a 16-bit PCM WAV file as the only output of a command.
pub fn write_wav(path: &Path, samples: &[f32], sample_rate_hz: u32) -> Result<()> {
    write_atomic(path, &wav_bytes(samples, sample_rate_hz)?)
}

/// The temporaries of the process, removed by the signal handler; the lock is also held over
/// [`Outputs::commit`]'s renames.
static TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
static HANDLER: Once = Once::new();

fn temporaries() -> MutexGuard<'static, Vec<PathBuf>> {
    // A panic while holding the lock leaves a list that is still right.
    TEMPORARIES.lock().unwrap_or_else(|p| p.into_inner())
}

/// Exit code of a command ended by SIGINT, SIGTERM or SIGHUP.
pub const SIGNAL_EXIT_CODE: i32 = 130;

fn install_handler() {
    HANDLER.call_once(|| {
        // If a handler cannot be installed (one already is, in a host program), temporaries are
        // still removed on every error path; only a signal could leave one.
        let _ = ctrlc::set_handler(|| {
            let mut t = temporaries();
            for p in t.drain(..) {
                let _ = std::fs::remove_file(p);
            }
            eprintln!("tractus: interrupted; no output was written");
            std::process::exit(SIGNAL_EXIT_CODE);
        });
    });
}

fn register(p: &Path) {
    temporaries().push(p.to_path_buf());
}

fn unregister(p: &Path) {
    let mut t = temporaries();
    if let Some(i) = t.iter().position(|q| q == p) {
        t.swap_remove(i);
    }
}

/// What a path is, for telling aliases apart.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Identity {
    /// Standard output.
    Stdout,
    /// An existing file: device and inode.
    Node(u64, u64),
    /// A file still to be made: its canonical folder joined with its name.
    Path(PathBuf),
}

fn identity(path: &Path) -> Result<Identity> {
    use std::os::unix::fs::MetadataExt;
    if path.as_os_str() == "-" {
        return Ok(Identity::Stdout);
    }
    match std::fs::metadata(path) {
        Ok(m) => Ok(Identity::Node(m.dev(), m.ino())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            let name = path.file_name().ok_or_else(|| {
                Error::io(
                    path,
                    std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file name"),
                )
            })?;
            let parent = match path.parent() {
                Some(p) if !p.as_os_str().is_empty() => p,
                _ => Path::new("."),
            };
            let dir = parent.canonicalize().map_err(|e| Error::io(path, e))?;
            Ok(Identity::Path(dir.join(name)))
        }
        Err(e) => Err(Error::io(path, e)),
    }
}

/// Whether `path` is written directly rather than through a temporary and a rename.
fn is_direct(path: &Path) -> bool {
    use std::os::unix::fs::FileTypeExt;
    if path.starts_with("/dev") || path.starts_with("/proc") {
        return true;
    }
    std::fs::metadata(path).is_ok_and(|m| {
        let t = m.file_type();
        t.is_char_device() || t.is_block_device() || t.is_fifo() || t.is_socket()
    })
}

enum Sink {
    /// A temporary to be renamed onto `target`.
    Staged {
        tmp: PathBuf,
        target: PathBuf,
        file: BufWriter<File>,
    },
    /// A device written directly.
    Direct(BufWriter<File>),
    /// Standard output.
    Stdout(BufWriter<std::io::Stdout>),
}

struct Slot {
    path: PathBuf,
    identity: Identity,
    sink: Sink,
}

/// One output of an [`Outputs`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OutputId(usize);

/// The outputs of one command, replaced together when all are complete; see the module doc.
pub struct Outputs {
    inputs: Vec<(PathBuf, Identity)>,
    slots: Vec<Slot>,
    /// Folders made for outputs, removed again (if empty) when the set is not committed.
    made_dirs: Vec<PathBuf>,
}

impl std::fmt::Debug for Outputs {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let paths: Vec<&Path> = self.slots.iter().map(|s| s.path.as_path()).collect();
        f.debug_struct("Outputs").field("paths", &paths).finish()
    }
}

impl Outputs {
    /// An empty set for a command that reads `inputs` (which no output may be).
    pub fn new(inputs: &[&Path]) -> Result<Self> {
        let mut v = Vec::with_capacity(inputs.len());
        for &p in inputs {
            // An input that cannot be identified is reported when it is read.
            if let Ok(id) = identity(p) {
                v.push((p.to_path_buf(), id));
            }
        }
        Ok(Outputs {
            inputs: v,
            slots: Vec::new(),
            made_dirs: Vec::new(),
        })
    }

    /// Adds the output `path` and opens it: a temporary beside it, or the device or standard
    /// output itself. Refused (an input error naming the path) when it is an input or another
    /// output, a folder, or cannot be created; nothing is replaced until [`commit`](Self::commit).
    pub fn add(&mut self, path: &Path) -> Result<OutputId> {
        let id = identity(path)?;
        if let Some((input, _)) = self.inputs.iter().find(|(_, i)| *i == id) {
            return Err(Error::Usage(format!(
                "{}: this output is the input {}; it would be overwritten",
                path.display(),
                input.display()
            )));
        }
        if let Some(other) = self.slots.iter().find(|s| s.identity == id) {
            return Err(Error::Usage(format!(
                "{}: two outputs name the same file ({} and {})",
                path.display(),
                other.path.display(),
                path.display()
            )));
        }
        let sink = if id == Identity::Stdout {
            Sink::Stdout(BufWriter::new(std::io::stdout()))
        } else if is_direct(path) {
            let f = std::fs::OpenOptions::new()
                .write(true)
                .truncate(true)
                .open(path)
                .map_err(|e| Error::io(path, e))?;
            Sink::Direct(BufWriter::new(f))
        } else {
            if std::fs::metadata(path).is_ok_and(|m| m.is_dir()) {
                return Err(Error::io(
                    path,
                    std::io::Error::new(
                        std::io::ErrorKind::IsADirectory,
                        "is a folder; an output file cannot replace it",
                    ),
                ));
            }
            // A symbolic link stays: the file it points to is replaced.
            let target = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
            let tmp = temp_path(&target);
            install_handler();
            register(&tmp);
            let f = std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&tmp);
            match f {
                Ok(f) => Sink::Staged {
                    tmp,
                    target,
                    file: BufWriter::new(f),
                },
                Err(e) => {
                    unregister(&tmp);
                    return Err(Error::io(path, e));
                }
            }
        };
        self.slots.push(Slot {
            path: path.to_path_buf(),
            identity: id,
            sink,
        });
        Ok(OutputId(self.slots.len() - 1))
    }

    /// Creates the folder `dir` for outputs if it is missing (removed again if the set is not
    /// committed and it is still empty).
    pub fn make_dir(&mut self, dir: &Path) -> Result<()> {
        if dir.is_dir() {
            return Ok(());
        }
        let mut missing = Vec::new();
        let mut d = dir;
        while !d.as_os_str().is_empty() && !d.exists() {
            missing.push(d.to_path_buf());
            match d.parent() {
                Some(p) => d = p,
                None => break,
            }
        }
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        // Innermost first, so that removal goes from the leaf up.
        self.made_dirs.extend(missing);
        Ok(())
    }

    /// The path output `id` was added with.
    pub fn path(&self, id: OutputId) -> &Path {
        &self.slots[id.0].path
    }

    /// The writer of output `id` (buffered).
    pub fn writer(&mut self, id: OutputId) -> &mut dyn Write {
        match &mut self.slots[id.0].sink {
            Sink::Staged { file, .. } => file,
            Sink::Direct(file) => file,
            Sink::Stdout(out) => out,
        }
    }

    /// Writes `bytes` to output `id`; an error names its path.
    pub fn write_all(&mut self, id: OutputId, bytes: &[u8]) -> Result<()> {
        let path = self.slots[id.0].path.clone();
        self.writer(id)
            .write_all(bytes)
            .map_err(|e| Error::io(path, e))
    }

    /// An I/O error on output `id`.
    pub fn error(&self, id: OutputId, e: std::io::Error) -> Error {
        Error::io(self.path(id), e)
    }

    /// Whether output `id` is written directly (standard output or a device), so that what
    /// is written to it cannot be taken back.
    pub fn is_direct(&self, id: OutputId) -> bool {
        !matches!(self.slots[id.0].sink, Sink::Staged { .. })
    }

    /// Starts output `id` again from its first byte (a staged file only: what reached a device
    /// or standard output cannot be taken back, an internal error).
    pub fn rewind(&mut self, id: OutputId) -> Result<()> {
        use std::io::{Seek, SeekFrom};
        let s = &mut self.slots[id.0];
        match &mut s.sink {
            Sink::Staged { file, .. } => file
                .flush()
                .and_then(|()| file.get_mut().set_len(0))
                .and_then(|()| file.get_mut().seek(SeekFrom::Start(0)).map(|_| ()))
                .map_err(|e| Error::io(&s.path, e)),
            _ => Err(Error::Internal(format!(
                "{}: a device or standard output cannot be rewound",
                s.path.display()
            ))),
        }
    }

    /// Refuses `dir` as a folder of outputs when it is one of the inputs or output files.
    pub fn check_folder(&self, dir: &Path) -> Result<()> {
        let Ok(id) = identity(dir) else {
            return Ok(());
        };
        let clash = self
            .inputs
            .iter()
            .map(|(p, i)| (p, i))
            .chain(self.slots.iter().map(|s| (&s.path, &s.identity)))
            .find(|(_, i)| **i == id);
        match clash {
            Some((p, _)) => Err(Error::Usage(format!(
                "{}: the folder for the plots is also the file {}",
                dir.display(),
                p.display()
            ))),
            None => Ok(()),
        }
    }

    /// Finishes every output: flushes and syncs them, then renames every temporary onto its
    /// target, all or none.
    pub fn commit(mut self) -> Result<()> {
        for s in &mut self.slots {
            let r = match &mut s.sink {
                Sink::Staged { file, .. } => file.flush().and_then(|()| file.get_ref().sync_all()),
                Sink::Direct(file) => file.flush(),
                Sink::Stdout(out) => out.flush(),
            };
            r.map_err(|e| Error::io(&s.path, e))?;
        }
        let mut temps = temporaries();
        let mut done: Vec<(&Path, &Path, Option<PathBuf>)> = Vec::new();
        let mut failure = None;
        for s in &self.slots {
            let Sink::Staged { tmp, target, .. } = &s.sink else {
                continue;
            };
            let existing = std::fs::symlink_metadata(target);
            if existing.as_ref().is_ok_and(|m| m.is_dir()) {
                failure = Some(Error::io(
                    &s.path,
                    std::io::Error::new(
                        std::io::ErrorKind::IsADirectory,
                        "is a folder; an output file cannot replace it",
                    ),
                ));
                break;
            }
            let backup = if existing.is_ok() {
                let b = backup_path(target);
                if let Err(e) = std::fs::rename(target, &b) {
                    failure = Some(Error::io(&s.path, e));
                    break;
                }
                Some(b)
            } else {
                None
            };
            if let Err(e) = std::fs::rename(tmp, target) {
                if let Some(b) = &backup {
                    let _ = std::fs::rename(b, target);
                }
                failure = Some(Error::io(&s.path, e));
                break;
            }
            done.push((tmp.as_path(), target.as_path(), backup));
        }
        if let Some(e) = failure {
            // Undo, newest first: the new file back to its temporary, the old one back in place.
            for (tmp, target, backup) in done.into_iter().rev() {
                let _ = std::fs::rename(target, tmp);
                if let Some(b) = backup {
                    let _ = std::fs::rename(b, target);
                }
            }
            drop(temps);
            return Err(e);
        }
        for (tmp, _, backup) in done {
            if let Some(b) = backup {
                let _ = std::fs::remove_file(b);
            }
            if let Some(i) = temps.iter().position(|q| q == tmp) {
                temps.swap_remove(i);
            }
        }
        drop(temps);
        // Nothing left to clean up.
        self.slots.clear();
        self.made_dirs.clear();
        Ok(())
    }
}

impl Drop for Outputs {
    fn drop(&mut self) {
        for s in self.slots.drain(..) {
            if let Sink::Staged { tmp, file, .. } = s.sink {
                drop(file);
                let _ = std::fs::remove_file(&tmp);
                unregister(&tmp);
            }
        }
        for d in self.made_dirs.drain(..) {
            let _ = std::fs::remove_dir(d);
        }
    }
}

fn hidden_sibling(path: &Path, tag: &str) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    path.with_file_name(format!(".{name}.{tag}-{}", std::process::id()))
}

fn temp_path(path: &Path) -> PathBuf {
    hidden_sibling(path, "partial")
}

fn backup_path(path: &Path) -> PathBuf {
    hidden_sibling(path, "previous")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("tractus-out-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn leftovers(dir: &Path) -> Vec<String> {
        std::fs::read_dir(dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with('.'))
            .collect()
    }

    #[test]
    fn wav_round_trip_and_no_leftovers() {
        let dir = scratch("roundtrip");
        let path = dir.join("a.wav");
        let samples: Vec<f32> = (0..100).map(|i| (i as f32 / 50.0) - 1.0).collect();
        write_wav(&path, &samples, 16000).unwrap();
        let r = hound::WavReader::open(&path).unwrap();
        assert_eq!(r.spec().sample_rate, 16000);
        assert_eq!(r.spec().bits_per_sample, 16);
        assert_eq!(r.spec().channels, 1);
        let back: Vec<i16> = r.into_samples::<i16>().map(|s| s.unwrap()).collect();
        assert_eq!(back.len(), 100);
        assert_eq!(back[0], -32767);
        assert!(leftovers(&dir).is_empty());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_header_is_the_one_hound_writes() {
        let spec = hound::WavSpec {
            channels: 1,
            sample_rate: 22_050,
            bits_per_sample: 16,
            sample_format: hound::SampleFormat::Int,
        };
        let samples = [0.0f32, 0.5, -1.0, 2.0, f32::NAN];
        let mut cursor = std::io::Cursor::new(Vec::new());
        let mut w = hound::WavWriter::new(&mut cursor, spec).unwrap();
        for &s in &samples {
            w.write_sample(pcm16(s)).unwrap();
        }
        w.finalize().unwrap();
        assert_eq!(wav_bytes(&samples, 22_050).unwrap(), cursor.into_inner());
    }

    #[test]
    fn failed_write_leaves_nothing() {
        let path = Path::new("/nonexistent-dir-tractus/x.wav");
        assert!(write_wav(path, &[0.0], 16000).is_err());
        assert!(!path.exists());
    }

    #[test]
    fn outputs_not_committed_leave_the_old_files_and_no_temporaries() {
        let dir = scratch("uncommitted");
        let (a, b) = (dir.join("a.wav"), dir.join("b.csv"));
        std::fs::write(&a, "old a").unwrap();
        {
            let mut o = Outputs::new(&[]).unwrap();
            let ia = o.add(&a).unwrap();
            let ib = o.add(&b).unwrap();
            o.write_all(ia, b"new a").unwrap();
            o.write_all(ib, b"new b").unwrap();
        }
        assert_eq!(std::fs::read_to_string(&a).unwrap(), "old a");
        assert!(!b.exists());
        assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_failed_rename_puts_every_old_file_back() {
        let dir = scratch("rollback");
        let (a, b) = (dir.join("a.wav"), dir.join("b.csv"));
        std::fs::write(&a, "old a").unwrap();
        std::fs::write(&b, "old b").unwrap();
        let mut o = Outputs::new(&[]).unwrap();
        let ia = o.add(&a).unwrap();
        let ib = o.add(&b).unwrap();
        o.write_all(ia, b"new a").unwrap();
        o.write_all(ib, b"new b").unwrap();
        // The second target becomes a non-empty folder after it was added: its rename fails.
        std::fs::remove_file(&b).unwrap();
        std::fs::create_dir(&b).unwrap();
        std::fs::write(b.join("inside"), "x").unwrap();
        assert!(o.commit().is_err());
        assert_eq!(std::fs::read_to_string(&a).unwrap(), "old a");
        assert!(b.join("inside").exists());
        assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn aliases_are_refused_by_identity_not_spelling() {
        let dir = scratch("alias");
        let a = dir.join("a.wav");
        let mut o = Outputs::new(&[]).unwrap();
        o.add(&a).unwrap();
        let again = dir.join(".").join("a.wav");
        let e = o.add(&again).unwrap_err().to_string();
        assert!(e.contains("two outputs name the same file"), "{e}");
        drop(o);
        std::fs::write(&a, "input").unwrap();
        let link = dir.join("link.json");
        std::os::unix::fs::symlink(&a, &link).unwrap();
        let mut o = Outputs::new(&[&link]).unwrap();
        let e = o.add(&a).unwrap_err().to_string();
        assert!(e.contains("is the input"), "{e}");
        drop(o);
        assert_eq!(std::fs::read_to_string(&a).unwrap(), "input");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn devices_are_written_directly() {
        let mut o = Outputs::new(&[]).unwrap();
        let id = o.add(Path::new("/dev/null")).unwrap();
        assert!(o.is_direct(id));
        o.write_all(id, b"nothing").unwrap();
        o.commit().unwrap();
        use std::os::unix::fs::FileTypeExt;
        let t = std::fs::metadata("/dev/null").unwrap().file_type();
        assert!(t.is_char_device());
    }

    #[test]
    fn a_rewound_output_holds_only_what_was_written_after() {
        let dir = scratch("rewind");
        let a = dir.join("a.wav");
        let mut o = Outputs::new(&[]).unwrap();
        let id = o.add(&a).unwrap();
        o.write_all(id, b"first pass, longer").unwrap();
        o.rewind(id).unwrap();
        o.write_all(id, b"second").unwrap();
        o.commit().unwrap();
        assert_eq!(std::fs::read(&a).unwrap(), b"second");
        let mut o = Outputs::new(&[]).unwrap();
        let id = o.add(Path::new("-")).unwrap();
        assert!(o.is_direct(id) && o.rewind(id).is_err());
        drop(o);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn scale_is_full_scale_or_the_peak() {
        assert_eq!(wav_scale(0.1), 2.0);
        assert_eq!(wav_scale(FULL_SCALE_PA), 2.0);
        assert_eq!(wav_scale(2.0), 0.5);
        assert!(scaling_note("x", 0.4).is_none());
        assert!(
            scaling_note("x", 5.0)
                .unwrap()
                .contains("scaled down by 20.0 dB")
        );
    }
}
