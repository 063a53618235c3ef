//! Turbulence cost: ns per turbulence update (one grid interval of the shaping filters) and the
//! cost it adds to one point-mass run. Prints figures; asserts nothing.
//!
//!     cargo bench --bench turbulence

use sortie::io::load::load_campaign;
use sortie::wind::realisation::{Query, Realisation, TurbulenceConfig};
use sortie::wind::turbulence::{Exceedance, TurbulenceForm};
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

fn main() {
    for form in [TurbulenceForm::Dryden8785C, TurbulenceForm::Dryden1797, TurbulenceForm::VonKarman] {
        for span_m in [None, Some(2.0)] {
            let cfg = TurbulenceConfig {
                form,
                w20_mps: 15.4,
                exceedance: Exceedance::P1em3,
                span_m,
                grid_dt_s: 0.01,
            };
            let mut r = Realisation::new(&cfg, 1, 0, 0.01).expect("valid");
            let n = 2_000_000u64;
            let t0 = Instant::now();
            for k in 0..n {
                let query = || Query { airspeed_mps: 60.0, axes: [0.6, 0.8, 0.28, 0.96] };
                black_box(r.at(k as f64 * 0.01, query, 150.0 + (k % 1000) as f64));
            }
            let ns = t0.elapsed().as_nanos() as f64 / n as f64;
            println!(
                "{form:?}, span {span_m:?}: {ns:.1} ns per turbulence update (parameters, filters, 3-4 normal draws, rotation to NED)"
            );
        }
    }
    let campaign = Path::new(env!("CARGO_MANIFEST_DIR")).join("campaigns/wind_profiles.yaml");
    let time_runs = |set: &[(&str, &str)]| {
        let overrides: Vec<(String, String)> =
            set.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        let loaded = load_campaign(&campaign, &overrides).expect("loads");
        let plan = &loaded.plan;
        let w = plan.wind_index("rough_day").expect("scenario");
        let t0 = Instant::now();
        let mut steps = 0;
        let n = 50;
        for s in 0..n {
            let run = plan.run(plan.run_index_of(s, 0, w));
            steps += sortie::sim::simulate(&run.inputs.expect("valid")).expect("flies").summary.steps;
        }
        (t0.elapsed().as_secs_f64() / n as f64, steps / n)
    };
    let base = [("winds[6].gusts", "[]"), ("winds[6].downburst", "null")];
    let (with, steps) = time_runs(&base);
    let (without, _) = time_runs(&[base[0], base[1], ("winds[6].turbulence", "null")]);
    println!(
        "point-mass run (SR-100, {steps} RK4 steps): {:.2} ms with moderate Dryden turbulence, {:.2} ms without: +{:.0} %",
        with * 1e3,
        without * 1e3,
        100.0 * (with / without - 1.0)
    );
}
