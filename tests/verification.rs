//! Verification of the whole pipeline against closed-form and published results.

use crate::util::*;

/// A drag-free point mass under constant gravity: range V^2 sin(2 e) / g and apogee
/// (V sin e)^2 / (2 g), through YAML, planner, executor and Parquet.
#[test]
fn vacuum_trajectory_matches_closed_form_to_1e_6() {
    let t = tempdir();
    let yaml = "\
name: vacuum
seed: 3
runs: 1
model: point_mass
vehicle:
  name: shot
  reference_area_m2: 0.01
  dry_mass_kg: 5.0
  drag: { mach: [0, 5], cd: [0, 0] }
launch: { lat_deg: 45, lon_deg: 7, alt_m: 250, speed_mps: 500, elevation_deg: 35, azimuth_deg: 120 }
gravity: { model: constant, g0_mps2: 9.80665 }
grid:
  - { param: launch.elevation_deg, values: [15, 35, 60, 85] }
integrator: { dt_s: 0.05, max_time_s: 200 }
";
    let c = write_campaign(t.path(), "vacuum.yaml", yaml);
    sortie_ok(t.path(), &["run", c.to_str().unwrap(), "--out", "v"]);
    let b = read_dataset(&t.path().join("v/runs"));
    let elev = f64_column(&b, "launch_elevation_deg");
    let range = f64_column(&b, "impact_range_m");
    let down = f64_column(&b, "impact_downrange_m");
    let apogee = f64_column(&b, "apogee_alt_m");
    let tof = f64_column(&b, "flight_time_s");
    let g = 9.80665;
    assert_eq!(elev.len(), 4);
    for i in 0..4 {
        let e = elev[i].unwrap().to_radians();
        let want_range = 500f64.powi(2) * (2.0 * e).sin() / g;
        let want_apogee = 250.0 + (500.0 * e.sin()).powi(2) / (2.0 * g);
        let want_tof = 2.0 * 500.0 * e.sin() / g;
        let rel = |a: Option<f64>, b: f64| (a.unwrap() - b).abs() / b;
        assert!(rel(range[i], want_range) < 1e-6, "range {:?} vs {want_range}", range[i]);
        assert!(rel(down[i], want_range) < 1e-6);
        assert!(rel(apogee[i], want_apogee) < 1e-6, "apogee {:?} vs {want_apogee}", apogee[i]);
        assert!(rel(tof[i], want_tof) < 1e-6);
    }
}

/// The seed-003 projectile, ballistic case (Table 7), against the 2-D point-mass check of
/// the project's reference notes (vehicles, §1.9): 1197 m/s at burnout, apogee 15.6 km, range 40.6 km.
/// Tolerances allow for the check's gravity model and its own step size (0.5 % on speed, 2 %
/// on apogee and range).
#[test]
fn projectile_122mm_matches_the_reference_point_mass_check() {
    let loaded =
        sortie::io::load::load_campaign(&campaign("verification/projectile_122mm_ballistic.yaml"), &[])
            .unwrap();
    let run = loaded.plan.run(0);
    let out = sortie::sim::simulate(&run.inputs.unwrap()).unwrap();
    let s = out.summary;
    assert_eq!(s.burnout_t_s, Some(3.6));
    let near = |got: f64, want: f64, tol: f64| (got - want).abs() / want < tol;
    assert!(near(s.burnout_speed_mps.unwrap(), 1197.0, 0.005), "burnout speed {:?}", s.burnout_speed_mps);
    assert!(near(s.max_speed_mps, 1197.0, 0.005));
    assert!(near(s.apogee_alt_m, 15_600.0, 0.02), "apogee {}", s.apogee_alt_m);
    assert!(near(s.impact_range_m.unwrap(), 40_600.0, 0.02), "range {:?}", s.impact_range_m);
    // Launched due east: the impact is east of the site, on its latitude.
    assert!(s.impact_crossrange_m.unwrap().abs() < 1e-6);
    assert!(s.impact_lon_deg.unwrap() > 20.956);
}
