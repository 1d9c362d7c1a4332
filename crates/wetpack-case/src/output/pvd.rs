//! ParaView collection (.pvd) listing every output file with its time; rewritten after each
//! output so that an interrupted run is still viewable.

use std::fmt::Write as _;
use std::path::Path;

/// One dataset of the collection.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct PvdEntry {
    /// Simulated time, s.
    pub time: f64,
    /// Part index (0 fields, 1 grains).
    pub part: usize,
    /// File path relative to the .pvd.
    pub file: String,
}

/// Write the collection.
pub fn write_pvd(path: &Path, entries: &[PvdEntry]) -> std::io::Result<()> {
    let mut s = String::new();
    let _ = writeln!(s, "<?xml version=\"1.0\"?>");
    let _ = writeln!(s, "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">");
    let _ = writeln!(s, "  <Collection>");
    for e in entries {
        let _ =
            writeln!(s, "    <DataSet timestep=\"{:e}\" group=\"\" part=\"{}\" file=\"{}\"/>", e.time, e.part, e.file);
    }
    let _ = writeln!(s, "  </Collection>");
    let _ = writeln!(s, "</VTKFile>");
    super::write_atomic(path, s.as_bytes())
}
