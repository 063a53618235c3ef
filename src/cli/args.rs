//! Command-line arguments (clap derive). No logic here.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// Batch Monte Carlo and wind-scenario campaign runner for flight dynamics.
#[derive(Debug, Parser)]
#[command(name = "sortie", version, about, propagate_version = true)]
pub struct Cli {
    /// More log output (-v info, -vv debug); RUST_LOG overrides.
    #[arg(short, long, action = clap::ArgAction::Count, global = true)]
    pub verbose: u8,
    /// Less output: errors only.
    #[arg(short, long, global = true)]
    pub quiet: bool,
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// A campaign file and its overrides.
#[derive(Debug, Args)]
pub struct CampaignArgs {
    /// The campaign YAML file.
    pub campaign: PathBuf,
    /// Override a value of the spec by its dotted path, e.g. --set runs=5000 --set integrator.dt_s=0.005.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub overrides: Vec<String>,
}

/// `sortie wind` subcommands.
#[derive(Debug, Subcommand)]
pub enum WindCommand {
    /// Evaluate one wind scenario along a straight constant-airspeed path and write the time
    /// series as Parquet.
    Sample {
        #[command(flatten)]
        campaign: CampaignArgs,
        /// Wind scenario name [default: the first].
        #[arg(long)]
        scenario: Option<String>,
        /// Monte Carlo sample whose dispersed scenario (and random streams) to use.
        #[arg(long, default_value_t = 0)]
        sample: u64,
        /// Height above ground at the start, m.
        #[arg(long, default_value_t = 100.0)]
        agl_m: f64,
        /// Height above ground at the end, m [default: the start height].
        #[arg(long)]
        end_agl_m: Option<f64>,
        /// True airspeed, m/s.
        #[arg(long, default_value_t = 50.0)]
        airspeed_mps: f64,
        /// Heading, degrees clockwise from north.
        #[arg(long, default_value_t = 0.0)]
        heading_deg: f64,
        /// Duration, s.
        #[arg(long, default_value_t = 60.0)]
        duration_s: f64,
        /// Sampling interval, s.
        #[arg(long, default_value_t = 0.01)]
        dt_s: f64,
        /// Output Parquet file.
        #[arg(long)]
        out: PathBuf,
    },
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Parse and validate a campaign; describe what it expands to.
    Validate {
        #[command(flatten)]
        campaign: CampaignArgs,
    },
    /// Dry run: expand the campaign, print counts and write the run table (plan.parquet).
    Plan {
        #[command(flatten)]
        campaign: CampaignArgs,
        /// Output directory [default: results/<campaign name>].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Execute a campaign; on an existing output directory, resume it.
    Run {
        #[command(flatten)]
        campaign: CampaignArgs,
        /// Output directory [default: results/<campaign name>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads [default: one per core].
        #[arg(long)]
        threads: Option<usize>,
        /// Delete earlier results in the output directory and start afresh.
        #[arg(long)]
        restart: bool,
        /// No progress bar (log lines instead).
        #[arg(long)]
        no_progress: bool,
        /// Seconds between progress log lines when stderr is not a terminal.
        #[arg(long, default_value_t = 10.0)]
        log_interval_s: f64,
    },
    /// Show planned, done, failed and pending runs of a results directory.
    Status {
        /// The results directory.
        dir: PathBuf,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Wind scenario tools.
    Wind {
        #[command(subcommand)]
        command: WindCommand,
    },
    /// Benchmark a campaign on 1 thread and on all cores (results go to a temporary directory).
    Bench {
        #[command(flatten)]
        campaign: CampaignArgs,
    },
}
