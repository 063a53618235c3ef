//! NASA 6-DOF check cases 01, 02, 03, 06 and 09 (NASA/TM-2015-218675): the campaigns under
//! `campaigns/verification/nesc/` against the median of the reference simulations 04, 05 and
//! 06, within the tight tolerances of `suggested_tolerances.csv`, with RK4 at 0.01 s and with
//! Dormand-Prince. Reference data and tolerances: `tests/data/nesc/` (built by
//! `scripts/nesc_reference.py`, provenance in its README).

use crate::util::repo;
use sortie::atmosphere::Us1976;
use std::collections::HashMap;

const FT: f64 = 0.3048;
const SLUG_FT3: f64 = 515.378_818_393_195_7;
const LBF_FT2: f64 = 47.880_258_980_335_84;
const KNOT: f64 = 1852.0 / 3600.0;

/// Reference rows: column name -> values at t = 0, 0.1, ..., 30 s.
fn reference(case: &str) -> HashMap<String, Vec<Option<f64>>> {
    let text =
        std::fs::read_to_string(repo().join(format!("tests/data/nesc/atmos_{case}_reference.csv"))).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(str::to_string).collect();
    let mut cols: HashMap<String, Vec<Option<f64>>> =
        header.iter().map(|h| (h.clone(), Vec::new())).collect();
    for l in lines {
        for (h, v) in header.iter().zip(l.split(',')) {
            cols.get_mut(h).unwrap().push(v.parse().ok());
        }
    }
    cols
}

/// Tight tolerances of the case: column -> tolerance.
fn tolerances(case: &str) -> HashMap<String, f64> {
    let text = std::fs::read_to_string(repo().join("tests/data/nesc/suggested_tolerances.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let (ci, ti) = (
        header.iter().position(|h| *h == "column").unwrap(),
        header.iter().position(|h| *h == "tol_tight").unwrap(),
    );
    lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|f| f[0].starts_with(&format!("Atmos_{case}_")))
        .map(|f| (f[ci].to_string(), f[ti].parse().unwrap()))
        .collect()
}

fn campaign_path(case: &str) -> std::path::PathBuf {
    let dir = repo().join("campaigns/verification/nesc");
    std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.file_name().unwrap().to_string_lossy().starts_with(&format!("atmos_{case}_")))
        .unwrap_or_else(|| panic!("no campaign for case {case}"))
}

/// Our time history of a case, as columns in the reference's units.
fn ours(case: &str, overrides: &[(&str, &str)]) -> HashMap<&'static str, Vec<f64>> {
    let ov: Vec<(String, String)> = overrides.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
    let loaded = sortie::io::load::load_campaign(&campaign_path(case), &ov).unwrap();
    let run = loaded.plan.run(0);
    let out = sortie::sim::simulate(&run.inputs.unwrap()).unwrap();
    let tr = out.trajectory;
    assert_eq!(tr.len(), 301, "samples at 0.1 s from 0 to 30 s");
    let mut c: HashMap<&'static str, Vec<f64>> = HashMap::new();
    let mut put = |k: &'static str, v: f64| c.entry(k).or_default().push(v);
    for p in &tr {
        let air = Us1976::STANDARD.at(p.alt_m);
        put("time", p.t_s);
        put("altitudeMsl_ft", p.alt_m / FT);
        put("latitude_deg", p.lat_deg);
        put("longitude_deg", p.lon_deg);
        put("feVelocity_ft_s_X", p.vel_ned_mps[0] / FT);
        put("feVelocity_ft_s_Y", p.vel_ned_mps[1] / FT);
        put("feVelocity_ft_s_Z", p.vel_ned_mps[2] / FT);
        let a = p.attitude_deg.unwrap();
        put("eulerAngle_deg_Roll", a[0]);
        put("eulerAngle_deg_Pitch", a[1]);
        put("eulerAngle_deg_Yaw", a[2]);
        let r = p.rates_dps.unwrap();
        put("bodyAngularRateWrtEi_deg_s_Roll", r[0]);
        put("bodyAngularRateWrtEi_deg_s_Pitch", r[1]);
        put("bodyAngularRateWrtEi_deg_s_Yaw", r[2]);
        put("speedOfSound_ft_s", air.speed_of_sound_mps / FT);
        put("airDensity_slug_ft3", air.density_kgpm3 / SLUG_FT3);
        put("ambientPressure_lbf_ft2", air.pressure_pa / LBF_FT2);
        put("ambientTemperature_dgR", air.temperature_k * 1.8);
        put("mach", p.mach);
        put("dynamicPressure_lbf_ft2", p.qbar_pa / LBF_FT2);
        put("trueAirspeed_nmi_h", p.airspeed_mps / KNOT);
    }
    c
}

/// Largest deviation from the reference per column, with the column's tolerance; panics
/// listing every column beyond it.
fn check(case: &str, label: &str, overrides: &[(&str, &str)]) {
    let want = reference(case);
    let tol = tolerances(case);
    let got = ours(case, overrides);
    let mut failures = Vec::new();
    let mut report = Vec::new();
    for (col, t) in &tol {
        let (Some(g), Some(w)) = (got.get(col.as_str()), want.get(col)) else { continue };
        let angle = col.starts_with("eulerAngle");
        let mut worst = (0.0_f64, 0.0);
        for (i, (gv, wv)) in g.iter().zip(w).enumerate() {
            let Some(wv) = wv else { continue };
            let mut d = gv - wv;
            if angle {
                d = (d + 180.0).rem_euclid(360.0) - 180.0;
            }
            if d.abs() > worst.0 {
                worst = (d.abs(), i as f64 * 0.1);
            }
        }
        report.push(format!("  {col:34} max |err| {:10.3e} at {:4.1} s  (tol {t:.1e})", worst.0, worst.1));
        if worst.0 > *t {
            failures.push(format!("{col}: {:.3e} > {t:.1e} at {:.1} s", worst.0, worst.1));
        }
    }
    report.sort();
    println!("NESC case {case}, {label}:\n{}", report.join("\n"));
    assert!(
        failures.is_empty(),
        "case {case} ({label}) outside the tight tolerances:\n{}",
        failures.join("\n")
    );
}

const RK4: [(&str, &str); 0] = [];
const DOPRI5: [(&str, &str); 4] = [
    ("integrator.method", "dopri5"),
    ("integrator.rtol", "1e-12"),
    ("integrator.atol", "1e-10"),
    ("integrator.dt_s", "1.0"),
];

macro_rules! nesc_case {
    ($name:ident, $case:literal) => {
        #[test]
        fn $name() {
            check($case, "RK4 dt 0.01 s", &RK4);
            check($case, "Dormand-Prince 5(4)", &DOPRI5);
        }
    };
}

nesc_case!(nesc_01_dropped_sphere, "01");
nesc_case!(nesc_02_tumbling_brick_no_damping, "02");
nesc_case!(nesc_03_tumbling_brick_with_damping, "03");
nesc_case!(nesc_06_sphere_over_rotating_ellipsoid, "06");
nesc_case!(nesc_09_eastward_cannonball, "09");
