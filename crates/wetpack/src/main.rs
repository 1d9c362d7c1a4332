//! The `wetpack` command line: run, check, validate, bench and plot cases.

mod cmd;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Resolved CFD-DEM simulation of two-phase flow through deformable granular media.
#[derive(Parser)]
#[command(name = "wetpack", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a case and write its run folder.
    Run {
        /// The case file (TOML); not with --restart, which reads the case from the checkpoint.
        #[arg(required_unless_present = "restart", conflicts_with = "restart")]
        case: Option<PathBuf>,
        /// Continue the run in this folder from its checkpoint (checkpoint/state.bin).
        #[arg(long, value_name = "DIR")]
        restart: Option<PathBuf>,
        /// Overwrite the output folder when it already holds a run.
        #[arg(long)]
        force: bool,
        /// Output folder (default: runs/<case file stem>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a case key: --set time.end=0.5 (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// No progress bar or messages.
        #[arg(long)]
        quiet: bool,
    },
    /// Validate a case and print its size, memory and time-step estimates.
    Check {
        /// The case file (TOML).
        case: PathBuf,
        /// Override a case key (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// Run every case of a study (a base case, presets, axes of values) and write its report.
    Study {
        /// The study file (TOML).
        study: PathBuf,
        /// Preset of the study file (default: the file's own).
        #[arg(long)]
        preset: Option<String>,
        /// Output folder (default: runs/<study stem>-<preset>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Cases run at once (default: one per core).
        #[arg(long)]
        jobs: Option<usize>,
        /// Override a key of every case (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// No progress lines.
        #[arg(long)]
        quiet: bool,
    },
    /// Run the verification cases and print value, reference, error and tolerance.
    Validate {
        /// Also run the long, fine-resolution cases.
        #[arg(long)]
        full: bool,
        /// Only the cases whose name contains this.
        name: Option<String>,
        /// Write the figures of the cases that draw them (ten Cate's trajectories) here.
        #[arg(long, value_name = "DIR")]
        plots: Option<PathBuf>,
    },
    /// Run a benchmark (dem, flow, capillary-rise, couple, reference, scaling, roofline) and print its figures and ratios.
    Bench {
        /// Benchmark name: dem, flow, capillary-rise, couple or reference.
        name: String,
        /// Worker threads to measure (default: 1 and all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Smaller, quicker variant (for trying the benchmark out).
        #[arg(long)]
        quick: bool,
    },
    /// Draw the series plots of a run folder.
    Plot {
        /// The run folder (holding series.csv).
        dir: PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run { case, restart, force, out, set, threads, quiet } => {
            let opts = cmd::run::RunOptions { out, force, threads, quiet };
            match (case, restart) {
                (_, Some(dir)) => cmd::run::restart(&dir, &set, opts),
                (Some(case), None) => cmd::run::run(&case, &set, opts),
                (None, None) => unreachable!("clap requires the case or --restart"),
            }
        }
        Command::Check { case, set } => cmd::check::check(&case, &set),
        Command::Study { study, preset, out, jobs, set, quiet } => {
            cmd::study::study(&study, cmd::study::StudyOptions { preset, out, jobs, set, quiet })
        }
        Command::Validate { full, name, plots } => cmd::validate::validate(full, name.as_deref(), plots.as_deref()),
        Command::Bench { name, threads, quick } => cmd::bench::bench(&name, threads, quick),
        Command::Plot { dir } => cmd::plot::plot(&dir),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
