//! series.csv: one row per output interval, the columns of DESIGN section 3 then more; an
//! empty cell where a quantity does not apply (no fluid, no grains).

use std::io::Write;
use std::path::Path;

/// Column names, in order.
pub const COLUMNS: &[&str] = &[
    "time",
    "step",
    "dt",
    "injection_pressure",
    "mean_drag",
    "mean_particle_speed",
    "mean_normal_contact_force",
    "mean_dislocation",
    "invading_volume",
    "volume_error",
    "max_dislocation",
    "kinetic_energy",
    "contacts",
    "dem_steps",
    "wall_seconds",
    "max_speed",
    "max_divergence",
    "pressure_iterations",
    "viscous_iterations",
    "max_cfl",
    "grains_lost",
    "volume_relocated",
    "phase1_outflow",
];

/// One row; `None` writes an empty cell.
pub type SeriesRow = Vec<Option<f64>>;

/// Appends rows to series.csv, flushing each one.
pub struct SeriesWriter {
    file: std::io::BufWriter<std::fs::File>,
    /// Every row written so far (for plots and the summary).
    pub rows: Vec<SeriesRow>,
}

impl SeriesWriter {
    /// Create the file and write the header.
    pub fn create(path: &Path) -> std::io::Result<Self> {
        let mut file = std::io::BufWriter::new(std::fs::File::create(path)?);
        writeln!(file, "{}", COLUMNS.join(","))?;
        file.flush()?;
        Ok(SeriesWriter { file, rows: Vec::new() })
    }

    /// Rewrite the file with the header and `rows` (a run continued from a checkpoint drops
    /// what an interrupted session wrote after it), ready to append.
    pub fn resume(path: &Path, rows: Vec<SeriesRow>) -> std::io::Result<Self> {
        let mut w = SeriesWriter::create(path)?;
        for row in rows {
            w.push(row)?;
        }
        Ok(w)
    }

    /// Append and flush one row of `COLUMNS.len()` cells.
    pub fn push(&mut self, row: SeriesRow) -> std::io::Result<()> {
        assert_eq!(row.len(), COLUMNS.len());
        let cells: Vec<String> = row.iter().map(|c| c.map(|v| format!("{v:.10e}")).unwrap_or_default()).collect();
        writeln!(self.file, "{}", cells.join(","))?;
        self.file.flush()?;
        self.rows.push(row);
        Ok(())
    }
}

/// Read a series.csv back: header names and rows (empty cells as `None`).
pub fn read_series(path: &Path) -> Result<(Vec<String>, Vec<SeriesRow>), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().ok_or("series.csv is empty")?.split(',').map(str::to_string).collect();
    let mut rows = Vec::new();
    for (n, l) in lines.enumerate() {
        let row: Result<SeriesRow, String> = l
            .split(',')
            .map(|c| {
                if c.is_empty() {
                    Ok(None)
                } else {
                    c.parse().map(Some).map_err(|_| format!("line {}: `{c}` is not a number", n + 2))
                }
            })
            .collect();
        rows.push(row?);
    }
    Ok((header, rows))
}
