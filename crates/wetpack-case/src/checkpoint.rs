//! Checkpoints: the whole state of a run in one file, `checkpoint/state.bin` in the run
//! folder, from which `wetpack run --restart DIR` continues bit for bit.
//!
//! Layout: the magic `WETPACK-CKPT`, the format version (u32), the length of the writing
//! program's version string (u32) and the string, the payload length (u64), the payload's
//! FNV-1a 64-bit checksum (u64), then the payload: the resolved case, the model (every field,
//! grain, contact history and solver state) and the driver's bookkeeping (series rows, output
//! count, next output time), encoded with bincode. A file written by another format version, cut
//! short or altered is refused with a message that says which.

use crate::error::CaseError;
use crate::model::Model;
use crate::output::pvd::PvdEntry;
use crate::output::series::SeriesRow;
use serde::{Deserialize, Serialize};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use wetpack_fluid::StepStats;

/// Version of the checkpoint layout and of the state it holds; bumped whenever either changes.
pub const FORMAT_VERSION: u32 = 11;

const MAGIC: &[u8; 12] = b"WETPACK-CKPT";

/// The checkpoint file of a run folder.
pub fn checkpoint_path(run_dir: &Path) -> PathBuf {
    run_dir.join("checkpoint").join("state.bin")
}

/// The driver's bookkeeping besides the model.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct DriverState {
    /// Solver statistics of the last step.
    pub last: Option<StepStats>,
    /// Phase-1 volume at the start, m3, and the rate the inlets inject it, m3/s.
    pub phase1: (f64, f64),
    /// Series rows written so far.
    pub rows: Vec<SeriesRow>,
    /// Datasets of run.pvd so far.
    pub pvd: Vec<PvdEntry>,
    /// Outputs written so far.
    pub count: usize,
    /// Simulated time of the next output, s.
    pub next_output: f64,
    /// Simulated time of the next checkpoint, s (infinite without `output.checkpoint_interval`).
    pub next_checkpoint: f64,
    /// Wall seconds spent before this checkpoint (over every earlier session of the run).
    pub wall: f64,
    /// The run's monitors so far.
    pub monitors: Monitors,
    /// Largest step CFL number since the last series row.
    pub row_cfl: f64,
    /// When phase 1 first reached an outlet, s.
    pub breakthrough: Option<f64>,
}

/// Largest values over the run of what a run watches (summary.json's `monitors`).
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
pub struct Monitors {
    /// Largest step CFL number of the run.
    pub max_cfl: f64,
    /// Largest |volume_error| of the series.
    pub max_volume_error: f64,
    /// Largest number of grains outside the domain (0 in a healthy run).
    pub grains_lost: usize,
    /// Most pressure iterations of one step.
    pub max_pressure_iterations: usize,
    /// Most viscous iterations (all components) of one step.
    pub max_viscous_iterations: usize,
    /// Largest max_divergence of the series, 1/s.
    pub max_divergence: f64,
}

/// What a checkpoint holds, borrowed for writing.
#[derive(Serialize)]
struct SnapshotRef<'a> {
    case_toml: &'a str,
    base_dir: &'a Path,
    model: &'a Model,
    driver: &'a DriverState,
}

/// What a checkpoint holds, read back.
#[derive(Deserialize)]
pub struct Snapshot {
    /// The resolved case the run was started with (TOML).
    pub case_toml: String,
    /// The folder the case's relative paths resolve against.
    pub base_dir: PathBuf,
    /// The model, exactly as it was.
    pub model: Model,
    /// The driver's bookkeeping.
    pub driver: DriverState,
}

/// 64-bit FNV-1a over bytes: `h = (h xor b) * 0x100000001b3` from `0xcbf29ce484222325`.
#[derive(Debug, Clone, Copy)]
struct Fnv1a(u64);

impl Fnv1a {
    fn new() -> Self {
        Fnv1a(0xcbf2_9ce4_8422_2325)
    }
    fn update(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
}

/// A writer that counts and checksums what passes through it.
struct Hashing<W: Write> {
    inner: W,
    hash: Fnv1a,
    len: u64,
}

impl<W: Write> Write for Hashing<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.hash.update(&buf[..n]);
        self.len += n as u64;
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

fn header() -> Vec<u8> {
    let version = env!("CARGO_PKG_VERSION").as_bytes();
    let mut head = Vec::with_capacity(MAGIC.len() + 24 + version.len());
    head.extend_from_slice(MAGIC);
    head.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    head.extend_from_slice(&(version.len() as u32).to_le_bytes());
    head.extend_from_slice(version);
    head.extend_from_slice(&[0; 16]);
    head
}

/// Write the whole checkpoint to `w`: the header with room for the length and checksum, the
/// payload streamed through the checksum, then the length and checksum patched in.
fn encode_to<W: Write + Seek>(
    mut w: W,
    case_toml: &str,
    base_dir: &Path,
    model: &Model,
    driver: &DriverState,
) -> std::io::Result<W> {
    let head = header();
    let start = w.stream_position()?;
    w.write_all(&head)?;
    let snap = SnapshotRef { case_toml, base_dir, model, driver };
    let mut hw = Hashing { inner: &mut w, hash: Fnv1a::new(), len: 0 };
    bincode::serialize_into(&mut hw, &snap).map_err(|e| std::io::Error::other(e.to_string()))?;
    let (len, hash) = (hw.len, hw.hash.0);
    let end = w.stream_position()?;
    w.seek(SeekFrom::Start(start + head.len() as u64 - 16))?;
    w.write_all(&len.to_le_bytes())?;
    w.write_all(&hash.to_le_bytes())?;
    w.seek(SeekFrom::Start(end))?;
    Ok(w)
}

/// Create `path`'s folder and write `fill`'s output to a temporary file beside it, synced, then
/// renamed over the old file: a crash mid-write keeps the previous checkpoint whole.
fn write_atomically(
    path: &Path,
    fill: impl FnOnce(std::io::BufWriter<std::fs::File>) -> std::io::Result<std::io::BufWriter<std::fs::File>>,
) -> Result<(), CaseError> {
    let err = |source| CaseError::Write { path: path.into(), cause: source };
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(err)?;
    }
    let tmp = path.with_extension("bin.partial");
    let f = std::io::BufWriter::with_capacity(1 << 20, std::fs::File::create(&tmp).map_err(err)?);
    let f = fill(f).map_err(err)?;
    let file = f.into_inner().map_err(|e| err(e.into_error()))?;
    file.sync_all().map_err(err)?;
    drop(file);
    std::fs::rename(&tmp, path).map_err(err)
}

/// Encode and write a checkpoint atomically, streaming (no second copy of the state in
/// memory); the file's size in bytes.
pub fn write(
    path: &Path,
    case_toml: &str,
    base_dir: &Path,
    model: &Model,
    driver: &DriverState,
) -> Result<u64, CaseError> {
    write_atomically(path, |f| encode_to(f, case_toml, base_dir, model, driver))?;
    std::fs::metadata(path).map(|m| m.len()).map_err(|cause| CaseError::Write { path: path.into(), cause })
}

/// Read and check a checkpoint: magic, format version, length and checksum, then decode.
pub fn read(path: &Path) -> Result<Snapshot, CaseError> {
    let refuse = |why: String| CaseError::Checkpoint { path: path.into(), reason: why };
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|mut f| f.read_to_end(&mut bytes))
        .map_err(|e| refuse(format!("cannot be read ({e}); a restart needs the folder of a run that wrote one (output.checkpoint_interval, or an interrupted run)")))?;
    if bytes.len() < MAGIC.len() + 8 || &bytes[..MAGIC.len()] != MAGIC {
        return Err(refuse("is not a Wetpack checkpoint (its first bytes are not WETPACK-CKPT)".into()));
    }
    let mut at = MAGIC.len();
    let u32_at = |b: &[u8], i: usize| u32::from_le_bytes(b[i..i + 4].try_into().expect("4 bytes"));
    let format = u32_at(&bytes, at);
    at += 4;
    let vlen = u32_at(&bytes, at) as usize;
    at += 4;
    if bytes.len() < at + vlen + 16 {
        return Err(refuse("is cut short inside its header".into()));
    }
    let writer = String::from_utf8_lossy(&bytes[at..at + vlen]).into_owned();
    at += vlen;
    if format != FORMAT_VERSION {
        return Err(refuse(format!(
            "has format version {format} (written by wetpack {writer}); this wetpack ({}) reads format {FORMAT_VERSION} only: rerun the case from its start",
            env!("CARGO_PKG_VERSION")
        )));
    }
    let u64_at = |b: &[u8], i: usize| u64::from_le_bytes(b[i..i + 8].try_into().expect("8 bytes"));
    let (len, hash) = (u64_at(&bytes, at), u64_at(&bytes, at + 8));
    at += 16;
    let payload = &bytes[at..];
    if payload.len() as u64 != len {
        return Err(refuse(format!(
            "is {} bytes long where its header says {len}: it was cut short or appended to",
            payload.len()
        )));
    }
    let mut h = Fnv1a::new();
    h.update(payload);
    if h.0 != hash {
        return Err(refuse(format!("is corrupt: checksum {:016x}, header says {hash:016x}", h.0)));
    }
    bincode::deserialize(payload)
        .map_err(|e| refuse(format!("does not decode ({e}); it was written by an incompatible build")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_the_published_test_vectors() {
        // The FNV reference vectors: "" and "a".
        let mut h = Fnv1a::new();
        assert_eq!(h.0, 0xcbf29ce484222325);
        h.update(b"a");
        assert_eq!(h.0, 0xaf63dc4c8601ec8c);
        let mut h = Fnv1a::new();
        h.update(b"foobar");
        assert_eq!(h.0, 0x85944171f73967e8);
    }
}
