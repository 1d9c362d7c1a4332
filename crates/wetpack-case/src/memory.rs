//! Memory: what a case will need (printed by `wetpack check`, and a case that does not fit this
//! machine is refused before anything is allocated), and what a run did use.
//!
//! The estimate counts bytes per padded grid cell (ghost layers included) for the kind of run,
//! plus bytes per grain, plus a fixed base. The per-cell figures are the peak resident memory
//! per padded cell measured on runs of each kind at 0.3 to 2.6 million cells (summary.json's
//! `peak_memory_bytes`): the model's arrays (fluid fields, multigrid levels and solver work
//! arrays, the colour and its curvature, the coupling's cover) and the transient arrays of an
//! output. A test runs cases of each kind and asserts the estimate within 20 % of the peak.

use crate::schema::Case;

/// Resident memory of the program before it builds anything (binary, thread pool, allocator), bytes.
pub const BASE_BYTES: f64 = 10.0 * 1024.0 * 1024.0;

/// Bytes per padded cell of a single-phase flow (measured 245 in 2D, 238 in 3D).
pub const FLOW_BYTES_PER_CELL: f64 = 242.0;
/// Extra bytes per padded cell of a two-phase flow: colour, curvature, VOF work (measured in
/// all 255 in 2D, 286 in 3D).
pub const TWO_PHASE_BYTES_PER_CELL: f64 = 30.0;
/// Extra bytes per padded cell of a coupled run: the grains' cover and solid fractions
/// (measured 133 above the same flow without grains in a sparse gap-averaged pack, 388 in all,
/// whose estimate is then 15 % high, and 246 in a settled 3D pack half solid, 532 in all, 16 %
/// low).
pub const COUPLED_BYTES_PER_CELL: f64 = 175.0;
/// Bytes per padded cell of a grains-only run: the output's solid fraction, mask and images
/// (measured 44).
pub const GRAINS_ONLY_BYTES_PER_CELL: f64 = 44.0;
/// Bytes per grain: state, neighbour list, contact histories, per-chunk accumulators.
pub const BYTES_PER_GRAIN: f64 = 2000.0;

/// What a case needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MemoryEstimate {
    /// Bytes in all.
    pub bytes: f64,
    /// Bytes per (owned) grid cell.
    pub per_cell: f64,
}

/// Padded cell count of the case's grid (two ghost layers per side, none across a 2D grid).
fn padded_cells(case: &Case) -> f64 {
    let n = case.domain.cells;
    let ghost = |k: usize| if k == 2 && n[2] == 1 { 0.0 } else { 4.0 };
    (0..3).map(|k| n[k] as f64 + ghost(k)).product()
}

/// The memory a run of `case` with `grains` grains will need.
pub fn estimate(case: &Case, grains: usize) -> MemoryEstimate {
    let padded = padded_cells(case);
    let per_padded = match (&case.fluids, grains > 0) {
        (None, _) => GRAINS_ONLY_BYTES_PER_CELL,
        (Some(_), coupled) => {
            let mut b = FLOW_BYTES_PER_CELL;
            if case.is_two_phase() {
                b += TWO_PHASE_BYTES_PER_CELL;
            }
            if coupled {
                b += COUPLED_BYTES_PER_CELL;
            }
            b
        }
    };
    let bytes = BASE_BYTES + padded * per_padded + grains as f64 * BYTES_PER_GRAIN;
    let cells = case.domain.cells.iter().product::<usize>() as f64;
    MemoryEstimate { bytes, per_cell: (bytes - BASE_BYTES) / cells.max(1.0) }
}

/// A field of /proc/self/status or /proc/meminfo, in bytes (the files give kB).
fn proc_kb(file: &str, key: &str) -> Option<u64> {
    let text = std::fs::read_to_string(file).ok()?;
    let line = text.lines().find(|l| l.starts_with(key))?;
    let kb: u64 = line[key.len()..].trim().trim_end_matches("kB").trim().parse().ok()?;
    Some(kb * 1024)
}

/// Resident memory of this process now, bytes (Linux; None elsewhere).
pub fn resident_bytes() -> Option<u64> {
    proc_kb("/proc/self/status", "VmRSS:")
}

/// Peak resident memory of this process so far, bytes (Linux; None elsewhere).
pub fn peak_resident_bytes() -> Option<u64> {
    proc_kb("/proc/self/status", "VmHWM:")
}

/// Memory this machine can give a new run without swapping, bytes (Linux; None elsewhere).
pub fn available_bytes() -> Option<u64> {
    proc_kb("/proc/meminfo", "MemAvailable:")
}
