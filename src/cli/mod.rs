//! The command-line interface: argument parsing, progress display, logging and exit codes.
//! Every decision is the library's; this module only wires it to the terminal.
//!
//! Exit codes: 0 the campaign completed (failed runs are data, counted in the output),
//! 2 usage, spec or I/O error, 130 interrupted by Ctrl-C (finished runs are kept; run again to
//! resume).

/// Writes a line to stderr, ignoring failures (a closed pipe must not abort a campaign).
macro_rules! note {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

mod args;
mod progress;

use anyhow::{Context, Result};
use args::{CampaignArgs, Cli, Command, WindCommand};
use clap::Parser;
use sortie::exec::{self, NoProgress, Options};
use sortie::io::load::{Loaded, load_campaign, parse_override};
use sortie::io::parquet::{plan_batch, plan_schema, wind_sample_batch, write_file, writer_properties};
use sortie::io::store::{self, Store};
use sortie::plan::{Plan, spec_hash};
use sortie::wind::sample::{StraightPath, sample_path};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

/// Entry point.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    init_logging(cli.verbose, cli.quiet);
    match dispatch(cli) {
        Ok(code) => code,
        Err(e) => {
            note!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn init_logging(verbose: u8, quiet: bool) {
    let level = match (quiet, verbose) {
        (true, _) => "error",
        (false, 0) => "warn",
        (false, 1) => "info",
        _ => "debug",
    };
    let filter = tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| level.into());
    tracing_subscriber::fmt().with_env_filter(filter).with_writer(std::io::stderr).with_target(false).init();
}

fn dispatch(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Validate { campaign } => {
            let loaded = load(&campaign)?;
            print!("{}", describe(&loaded.plan));
            Ok(ExitCode::SUCCESS)
        }
        Command::Plan { campaign, out } => {
            let loaded = load(&campaign)?;
            let dir = out_dir(out, &loaded.plan);
            let path = write_plan(&loaded.plan, &dir)?;
            print!("{}", describe(&loaded.plan));
            println!("run table: {}", path.display());
            Ok(ExitCode::SUCCESS)
        }
        Command::Run { campaign, out, threads, restart, no_progress, log_interval_s } => {
            let loaded = load(&campaign)?;
            let dir = out_dir(out, &loaded.plan);
            run(
                &loaded,
                &dir,
                threads.unwrap_or(0),
                restart,
                !no_progress && std::io::stderr().is_terminal(),
                log_interval_s,
                cli.quiet,
            )
        }
        Command::Status { dir, json } => {
            let s = store::status(&dir).with_context(|| format!("reading {}", dir.display()))?;
            if json {
                println!("{}", serde_json::to_string_pretty(&s)?);
            } else {
                println!("campaign   {}", s.name);
                println!("directory  {}", dir.display());
                println!("spec hash  {}", s.spec_hash);
                println!("planned    {}", s.planned);
                println!("done       {} ({} ok, {} failed)", s.done, s.ok, s.failed);
                println!("pending    {}", s.pending);
                println!("chunks     {}/{}", s.chunks_done, s.chunks);
                println!("written    {}", s.last_written.as_deref().unwrap_or("never"));
                println!(
                    "state      {}",
                    if s.running {
                        "running"
                    } else if s.pending == 0 {
                        "complete"
                    } else {
                        "stopped"
                    }
                );
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Wind {
            command:
                WindCommand::Sample {
                    campaign,
                    scenario,
                    sample,
                    agl_m,
                    end_agl_m,
                    airspeed_mps,
                    heading_deg,
                    duration_s,
                    dt_s,
                    out,
                },
        } => {
            let loaded = load(&campaign)?;
            let plan = &loaded.plan;
            let w = match &scenario {
                Some(name) => {
                    plan.wind_index(name).with_context(|| format!("no wind scenario named `{name}`"))?
                }
                None => 0,
            };
            anyhow::ensure!(sample < plan.n_samples(), "--sample must be below runs = {}", plan.n_samples());
            anyhow::ensure!(
                duration_s > 0.0 && dt_s > 0.0 && airspeed_mps >= 0.0,
                "--duration-s and --dt-s must be > 0, --airspeed-mps >= 0"
            );
            let run = plan.run(plan.run_index_of(sample, 0, w));
            let inputs = run.inputs.map_err(|e| anyhow::anyhow!("this sample's inputs are invalid: {e}"))?;
            let site = inputs.launch.alt_m;
            let path = StraightPath {
                site_alt_m: site,
                start_alt_m: site + agl_m,
                end_alt_m: site + end_agl_m.unwrap_or(agl_m),
                airspeed_mps,
                heading_rad: heading_deg.to_radians(),
                duration_s,
                dt_s,
            };
            let samples = sample_path(&inputs.wind, &path, inputs.seed, inputs.run_index)?;
            let batch = wind_sample_batch(&samples)?;
            let file = std::fs::File::create(&out).with_context(|| format!("creating {}", out.display()))?;
            let props = writer_properties(plan, &spec_hash(plan.spec()), "wind_sample");
            write_file(file, batch.schema(), props, [batch])?;
            note!(
                "{} samples of wind scenario `{}` -> {}",
                samples.len(),
                plan.scenarios()[w as usize].name,
                out.display()
            );
            Ok(ExitCode::SUCCESS)
        }
        Command::Bench { campaign } => {
            let loaded = load(&campaign)?;
            bench(&loaded)
        }
    }
}

fn load(c: &CampaignArgs) -> Result<Loaded> {
    let overrides = c
        .overrides
        .iter()
        .map(|s| parse_override(s))
        .collect::<Result<Vec<_>, String>>()
        .map_err(anyhow::Error::msg)?;
    Ok(load_campaign(&c.campaign, &overrides)?)
}

fn out_dir(out: Option<PathBuf>, plan: &Plan) -> PathBuf {
    out.unwrap_or_else(|| Path::new("results").join(&plan.spec().name))
}

fn describe(plan: &Plan) -> String {
    let s = plan.spec();
    let mut o = String::new();
    let vehicle = s.vehicle.as_ref().map_or("?", |v| v.name.as_str());
    o += &format!("campaign {} (model point_mass, vehicle {vehicle})\n", s.name);
    o += &format!(
        "  {} samples x {} grid cells x {} wind scenarios = {} runs, in {} chunks of up to {}\n",
        plan.n_samples(),
        plan.n_cells(),
        plan.n_winds(),
        plan.total_runs(),
        plan.n_chunks(),
        plan.chunk_runs()
    );
    let kind = |k: &sortie::spec::WindKind| {
        serde_json::to_value(k).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_default()
    };
    let winds: Vec<String> = s.winds.iter().map(|w| format!("{} ({})", w.name, kind(&w.kind))).collect();
    o += &format!("  wind scenarios: {}\n", winds.join(", "));
    for g in &s.grid {
        o += &format!("  grid axis: {}\n", g.param);
    }
    for d in &s.dispersions {
        let apply =
            serde_json::to_value(d.apply).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_default();
        o += &format!("  dispersion: {} ({apply})\n", d.param);
    }
    o += &format!("  seed {}, spec hash {}\n", s.seed, &spec_hash(s)[..16]);
    match &s.output.trajectories {
        Some(t) => o += &format!("  outputs: run summaries, trajectories every {} s\n", t.every_s),
        None => o += "  outputs: run summaries\n",
    }
    o
}

fn write_plan(plan: &Plan, dir: &Path) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let path = dir.join("plan.parquet");
    let tmp = dir.join(".plan.parquet.tmp");
    let file = std::fs::File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
    let props = writer_properties(plan, &spec_hash(plan.spec()), "plan");
    let batches = (0..plan.n_chunks()).map(|k| {
        let (a, b) = plan.chunk_range(k);
        let runs: Vec<_> = (a..b).map(|i| plan.run(i)).collect();
        plan_batch(plan, &runs).expect("the plan schema matches its batches")
    });
    let file = write_file(file, plan_schema(plan), props, batches)?;
    file.sync_all()?;
    std::fs::rename(&tmp, &path)?;
    Ok(path)
}

fn run(
    loaded: &Loaded,
    dir: &Path,
    threads: usize,
    restart: bool,
    bar: bool,
    log_interval_s: f64,
    quiet: bool,
) -> Result<ExitCode> {
    let plan = &loaded.plan;
    let mut store = Store::open(dir, plan, &loaded.source, restart)?;
    static CANCEL: AtomicBool = AtomicBool::new(false);
    ctrlc::set_handler(|| {
        if CANCEL.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
        note!("\nstopping: finishing the chunks in hand (Ctrl-C again to quit at once)");
    })
    .context("installing the Ctrl-C handler")?;
    let progress = progress::CliProgress::new(bar && !quiet, !quiet, log_interval_s);
    let report = exec::execute(plan, &mut store, Options { threads, cancel: &CANCEL }, &progress)?;
    progress.finish();
    let t = &report.timing;
    if !quiet {
        note!(
            "{}: {} of {} runs done ({} failed); {} executed now in {:.1} s ({:.0} runs/s, {} threads) -> {}",
            plan.spec().name,
            report.done,
            report.planned,
            report.failed,
            t.runs,
            t.wall_s,
            t.runs as f64 / t.wall_s.max(1e-9),
            t.threads,
            dir.display()
        );
    }
    if report.interrupted {
        note!("interrupted: run the same command again to resume");
        return Ok(ExitCode::from(130));
    }
    Ok(ExitCode::SUCCESS)
}

fn bench(loaded: &Loaded) -> Result<ExitCode> {
    let plan = &loaded.plan;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!(
        "benchmark: campaign {} ({} runs), {} cores available, sortie {}",
        plan.spec().name,
        plan.total_runs(),
        cores,
        sortie::SORTIE_VERSION
    );
    println!("threads  wall_s   runs/s     steps/s  ns/step  sim_share  inputs_share  write_s  outside_sim");
    let cancel = AtomicBool::new(false);
    let mut thread_counts = vec![1];
    if cores > 1 {
        thread_counts.push(cores);
    }
    for threads in thread_counts {
        let dir = std::env::temp_dir().join(format!("sortie-bench-{}-{threads}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let mut store = Store::open(&dir, plan, &loaded.source, true)?;
        let r = exec::execute(plan, &mut store, Options { threads, cancel: &cancel }, &NoProgress)?;
        drop(store);
        std::fs::remove_dir_all(&dir).ok();
        let t = r.timing;
        let capacity = t.threads as f64 * t.wall_s;
        println!(
            "{:>7}  {:>6.2}  {:>7.0}  {:>10.3e}  {:>7.1}  {:>8.1}%  {:>11.1}%  {:>7.2}  {:>10.1}%",
            t.threads,
            t.wall_s,
            t.runs as f64 / t.wall_s,
            t.steps as f64 / t.wall_s,
            t.sim_ok_s / t.steps.max(1) as f64 * 1e9,
            100.0 * t.sim_s / capacity,
            100.0 * t.plan_s / capacity,
            t.write_s,
            100.0 * (1.0 - t.sim_s / capacity)
        );
    }
    println!(
        "ns/step is simulation time per integration step on one thread (4 derivative evaluations); \
         outside_sim = 1 - simulation time / (threads x wall): building inputs, writing, and idle time"
    );
    Ok(ExitCode::SUCCESS)
}
