//! summary.json: what a run did and its final values.

use crate::output::series::COLUMNS;
use serde::Serialize;
use std::collections::BTreeMap;

/// Contents of summary.json.
#[derive(Debug, Clone, Serialize)]
pub struct RunSummary {
    /// Case name.
    pub name: String,
    /// Outer (flow) steps; equals the grain steps in a grains-only run.
    pub steps: u64,
    /// Grain steps.
    pub dem_steps: u64,
    /// Wall-clock seconds of the run (after building).
    pub wall_seconds: f64,
    /// Grid cells.
    pub cells: usize,
    /// Grains.
    pub particles: usize,
    /// Simulated time reached, s.
    pub end_time: f64,
    /// First time the invading fluid reached an outlet, s (null without fluid or before it happens).
    pub breakthrough_time: Option<f64>,
    /// Share of the pack region's top-view pixels that are open fluid at the end but were grain
    /// at the start, percent (null without grains; see `fracture.rs` and docs/method.md).
    pub fracture_percent: Option<f64>,
    /// Share of the grains that moved more than their radius, percent (null without grains).
    pub displaced_percent: Option<f64>,
    /// Share of the pore volume that holds the invading fluid at the end (at breakthrough when
    /// the run stops there; null for a single-phase flow; `pattern.rs`, docs/method.md).
    pub displacement_efficiency: Option<f64>,
    /// Box-counting dimension of the invaded pixels of the top view at the end (null for a
    /// single phase or a pattern spanning fewer than three box sizes).
    pub fractal_dimension: Option<f64>,
    /// The box sizes of that fit, pixels.
    pub fractal_box_sizes: Option<Vec<usize>>,
    /// Finger width `2 A / L` of the invaded top view at the end, m (null without an interface).
    pub finger_width: Option<f64>,
    /// Last series row, by column name (missing where not applicable).
    pub final_values: BTreeMap<String, f64>,
    /// Largest values over the run of the monitors (max_cfl, max_volume_error, grains_lost,
    /// solver iterations, max_divergence).
    pub monitors: crate::checkpoint::Monitors,
    /// Peak resident memory of the process, bytes (null where the system does not tell).
    pub peak_memory_bytes: Option<u64>,
    /// Size of the last checkpoint, bytes (the whole state of the run).
    pub state_bytes: u64,
    /// Wall time of each stage of the coupled steps, and of the outputs, summed over this
    /// process's part of the run, s (DEM, tracking, VOF, curvature, predictor, pressure,
    /// forcing with the second projection, forces, output; null for runs without grains and
    /// fluid together).
    pub stage_seconds: Option<BTreeMap<String, f64>>,
    /// The fault that stopped the run (also in fault.json); absent for a run that reached its
    /// end or its breakthrough. The values above are then those of the state the faulted step
    /// left, the end-state metrics left out when the fault is a value that is not finite.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fault: Option<crate::faults::Fault>,
}

impl RunSummary {
    /// Fill `final_values` from the last series row.
    pub fn set_final(&mut self, row: &[Option<f64>]) {
        self.final_values = COLUMNS.iter().zip(row).filter_map(|(c, v)| v.map(|v| (c.to_string(), v))).collect();
    }
}
