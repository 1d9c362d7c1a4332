//! `wetpack plot DIR`: redraw the series plots of a run folder.

use anyhow::anyhow;
use std::path::Path;
use std::process::ExitCode;
use wetpack_case::output::series::{read_series, COLUMNS};
use wetpack_case::run::write_plots;

/// Read DIR/series.csv and write DIR/plots/*.png.
pub fn plot(dir: &Path) -> anyhow::Result<ExitCode> {
    let (header, rows) = read_series(&dir.join("series.csv")).map_err(|e| anyhow!(e))?;
    if header.len() < COLUMNS.len() || header.iter().zip(COLUMNS).any(|(a, b)| a != b) {
        return Err(anyhow!(
            "{}: the header does not match wetpack's series columns",
            dir.join("series.csv").display()
        ));
    }
    for p in write_plots(dir, &rows)? {
        println!("{}", p.display());
    }
    Ok(ExitCode::SUCCESS)
}
