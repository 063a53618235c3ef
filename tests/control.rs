//! Control laws in the 6-DOF simulation: the seed-002 STOL's SAS stabilises its divergent
//! spiral, the closed-loop linear model A - B K predicts the nonlinear closed-loop decay, and
//! LinCov of the STOL approach against a Monte Carlo of the nonlinear model.

use crate::util::*;
use nalgebra::DMatrix;
use sortie::io::load::load_campaign;
use sortie::linear::modes::modes;
use sortie::linear::system::{NX, ix};
use sortie::linear::{Options, inputs_at_state, linearize};
use sortie::sim::{RunInputs, RunOutput, simulate};

fn nominal(rel: &str, overrides: &[(&str, &str)]) -> RunInputs {
    let ov: Vec<(String, String)> = overrides.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
    let loaded = load_campaign(&campaign(rel), &ov).unwrap();
    loaded.plan.nominal(0, 0).unwrap()
}

const STILL: (&str, &str) = ("winds", r#"[{"name": "still_air", "kind": "none"}]"#);

/// The STOL high up in still air, started from its trim with roll and sideslip disturbed.
fn disturbed(control: bool) -> (RunInputs, [[f64; NX]; 4]) {
    let inp =
        nominal("stol_approach.yaml", &[STILL, ("launch.alt_m", "3000"), ("termination.ground_alt_m", "0")]);
    let k = inp.control.as_ref().unwrap().gain_matrix();
    let lm = linearize(&inp, &Options::default()).unwrap();
    let mut x = lm.x0.clone();
    x[ix::PHI] += 5f64.to_radians();
    x[ix::V] += 1.0;
    let mut run = inputs_at_state(&inp, &x).unwrap();
    if !control {
        run.control = None;
    }
    run.termination.time_s = Some(30.0);
    run.trajectory_every_s = Some(0.5);
    (run, k)
}

fn fly(inp: &RunInputs) -> RunOutput {
    simulate(inp).unwrap()
}

fn roll_at(out: &RunOutput, t: f64) -> f64 {
    let p = out.trajectory.iter().find(|p| (p.t_s - t).abs() < 1e-9).unwrap();
    p.attitude_deg.unwrap()[0]
}

/// Open loop the STOL's spiral is nearly neutral in this model (-0.008/s at 3000 m; the seed
/// reports a divergent one): the disturbed bank stays. With the SAS (phi -> aileron, r ->
/// rudder) it returns to wings level.
#[test]
fn sas_stabilises_the_spiral_divergence() {
    let (open, _) = disturbed(false);
    let (closed, _) = disturbed(true);
    let (o, c) = (fly(&open), fly(&closed));
    let (o30, c30) = (roll_at(&o, 30.0), roll_at(&c, 30.0));
    println!("bank after 30 s from 5 deg: open loop {o30:.2} deg, with the SAS {c30:.5} deg");
    assert!(o30.abs() > 2.5, "open loop keeps its bank: {o30}");
    assert!(c30.abs() < 0.05, "closed loop converges: {c30}");
}

/// The closed-loop eigenvalues of A - B K: the spiral becomes stable, and its decay rate is the
/// one of the nonlinear closed-loop bank response once the faster modes have died out.
#[test]
fn closed_loop_eigenvalues_predict_the_nonlinear_decay() {
    let (inp, k) = disturbed(true);
    let lm = linearize(
        &nominal("stol_approach.yaml", &[STILL, ("launch.alt_m", "3000"), ("termination.ground_alt_m", "0")]),
        &Options::default(),
    )
    .unwrap();
    let kk = DMatrix::from_fn(4, NX, |i, j| k[i][j]);
    let a_cl = &lm.a - &lm.b * kk;
    let open = modes(&lm.a);
    let closed = modes(&a_cl);
    for (label, ms) in [("open", &open), ("closed", &closed)] {
        for m in ms.iter() {
            println!("{label:6} {:18} {:+.4} {:+.4}j", m.name, m.real_per_s, m.imag_radps);
        }
    }
    let spiral_open = open.iter().find(|m| m.name == "spiral").unwrap();
    let spiral_closed = closed.iter().find(|m| m.name == "spiral").unwrap();
    assert!(
        spiral_open.real_per_s > -0.02 && spiral_closed.real_per_s < -0.3,
        "the SAS stabilises the spiral"
    );
    // The slowest stable lateral mode of the closed loop (not the neutral heading).
    let slow = closed
        .iter()
        .filter(|m| m.longitudinal_share < 0.5 && m.real_per_s < -1e-3)
        .max_by(|a, b| a.real_per_s.total_cmp(&b.real_per_s))
        .unwrap();
    assert!(closed.iter().filter(|m| m.longitudinal_share < 0.5).all(|m| m.real_per_s < 1e-6));
    let out = fly(&inp);
    let (t1, t2) = (10.0, 16.0);
    let rate = (roll_at(&out, t2).abs() / roll_at(&out, t1).abs()).ln() / (t2 - t1);
    println!(
        "slowest closed-loop lateral mode {} {:.4}/s; nonlinear bank decay {rate:.4}/s",
        slow.name, slow.real_per_s
    );
    assert!((rate - slow.real_per_s).abs() < 0.1 * slow.real_per_s.abs(), "{rate} vs {}", slow.real_per_s);
}

/// The flight computer's samples are breakpoints: RK4 at the sample period or at half of it and
/// adaptive DOPRI5 fly the same closed loop (no step straddles a control update).
#[test]
fn integrators_agree_across_control_updates() {
    let (inp, _) = disturbed(true);
    let mut runs = Vec::new();
    for method in [
        sortie::sim::ode::Method::Rk4 { dt_s: 0.01 },
        sortie::sim::ode::Method::Rk4 { dt_s: 0.005 },
        sortie::sim::ode::Method::Dopri5 { rtol: 1e-10, atol: 1e-10, h_max_s: 0.05, h_init_s: 0.0 },
    ] {
        let mut i = inp.clone();
        i.method = method;
        i.termination.time_s = Some(5.0);
        let out = fly(&i);
        runs.push((roll_at(&out, 5.0), out.end_state[1], out.summary.steps));
    }
    println!("bank at 5 s, east, steps: {runs:?}");
    for r in &runs[1..] {
        assert!((r.0 - runs[0].0).abs() < 1e-6 && (r.1 - runs[0].1).abs() < 1e-6, "{r:?} vs {:?}", runs[0]);
    }
    // DOPRI5 steps are cut at every sample: at least one step per sample interval.
    assert!(runs[2].2 >= 500);
}

/// RMS about the mean and its 95 % confidence interval (chi-square, normal approximation).
fn rms_ci(x: &[f64]) -> (f64, f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let s = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let h = 1.96 / (2.0 * (n - 1.0)).sqrt();
    (s, s / (1.0 + h), s / (1.0 - h))
}

/// Monte Carlo of the nonlinear closed loop in scenario `w` of stol_approach.yaml: lateral
/// deviation (m), bank and heading (deg) at the 63.5 m window, per run.
fn monte_carlo(w: &str, n: u64) -> [Vec<f64>; 3] {
    let loaded = load_campaign(&campaign("stol_approach.yaml"), &[]).unwrap();
    let plan = &loaded.plan;
    let wi = plan.wind_index(w).unwrap();
    let mut out: [Vec<f64>; 3] = Default::default();
    for s in 0..n {
        let idx = plan.run_index_of(s, 0, wi);
        let mut inp = plan.run(idx).inputs.unwrap();
        inp.trajectory_every_s = None;
        let r = simulate(&inp).unwrap();
        let sm = &r.summary;
        out[0].push(sm.impact_crossrange_m.unwrap());
        let att = sm.impact_attitude_deg.unwrap();
        out[1].push(att[0]);
        out[2].push(att[2]);
    }
    out
}

/// LinCov against 2,000 runs of the nonlinear model at low turbulence intensity (W20 = 1.07
/// m/s, with the angular gust components): the RMS lateral deviation, bank and heading at the
/// window agree within the Monte Carlo 95 % confidence interval (widened by 2 % for the
/// continuous approximation of the 100 Hz flight computer and the end at a fixed time instead of
/// the altitude crossing).
#[test]
fn lincov_agrees_with_monte_carlo_at_low_intensity() {
    let loaded = load_campaign(&campaign("stol_approach.yaml"), &[]).unwrap();
    let plan = &loaded.plan;
    let w = "headwind_bl_light";
    let inp = plan.nominal(0, plan.wind_index(w).unwrap()).unwrap();
    let t0 = std::time::Instant::now();
    let lc = sortie::linear::lincov::lincov(&inp, &Default::default()).unwrap();
    println!("lincov {w}: {:.1} ms", t0.elapsed().as_secs_f64() * 1e3);
    let mc = monte_carlo(w, 2000);
    let deg = 180.0 / std::f64::consts::PI;
    for (k, (var, scale)) in
        [("crosstrack_m", 1.0), ("phi_rad", deg), ("psi_rad", deg)].into_iter().enumerate()
    {
        let l = lc.final_rms("total", var).unwrap() * scale;
        let (s, lo, hi) = rms_ci(&mc[k]);
        println!("{var}: lincov {l:.4}, Monte Carlo {s:.4} (95 % CI {lo:.4} .. {hi:.4})");
        assert!(l > lo * 0.98 && l < hi * 1.02, "{var}: {l} outside [{lo}, {hi}]");
    }
}

/// Seed 002's conclusion at the campaign's intensity (W20 = 10.7 m/s): the single-point
/// approximation (no angular gust components) underestimates the lateral deviation, in the
/// Monte Carlo of the nonlinear model as in LinCov, and the rolling gust p_g is the largest
/// single contribution in LinCov.
#[test]
fn point_approximation_underestimates_the_lateral_dispersion() {
    let loaded = load_campaign(&campaign("stol_approach.yaml"), &[]).unwrap();
    let plan = &loaded.plan;
    let mut rms = Vec::new();
    for w in ["headwind_bl_dryden", "headwind_bl_dryden_point"] {
        let inp = plan.nominal(0, plan.wind_index(w).unwrap()).unwrap();
        let lc = sortie::linear::lincov::lincov(&inp, &Default::default()).unwrap();
        let (s, lo, hi) = rms_ci(&monte_carlo(w, 1000)[0]);
        let l = lc.final_rms("total", "crosstrack_m").unwrap();
        println!(
            "{w}: cross-track RMS lincov {l:.4} m, Monte Carlo (1000) {s:.4} m (95 % CI {lo:.4} .. {hi:.4})"
        );
        rms.push((l, lo, hi));
        if w == "headwind_bl_dryden" {
            let p = lc.final_rms("p", "crosstrack_m").unwrap();
            for other in ["u", "v_with_r", "w_with_q"] {
                assert!(p > lc.final_rms(other, "crosstrack_m").unwrap(), "p_g dominates ({other})");
            }
        }
    }
    assert!(rms[1].2 < rms[0].1, "the point approximation's Monte Carlo RMS is below the full one's");
    assert!(rms[1].0 < 0.6 * rms[0].0);
}

/// `sortie lincov` end to end: the summary, and the Parquet file with one row per source,
/// variable and time whose end values are the library's.
#[test]
fn lincov_command_writes_parquet() {
    let dir = tempdir();
    let out_dir = dir.path().join("lc");
    let camp = campaign("stol_approach.yaml");
    let out = sortie_ok(
        dir.path(),
        &[
            "lincov",
            camp.to_str().unwrap(),
            "--scenario",
            "headwind_bl_dryden",
            "--out",
            out_dir.to_str().unwrap(),
        ],
    );
    let t = text(&out);
    assert!(t.contains("lincov headwind_bl_dryden: RMS at the end") && t.contains("p_only"), "{t}");
    let batches = read_parquet(&out_dir.join("lincov_headwind_bl_dryden.parquet"));
    let src = str_column(&batches, "source");
    let var = str_column(&batches, "variable");
    let ts = f64_column(&batches, "t_s");
    let rms = f64_column(&batches, "rms");
    let n_t = ts
        .iter()
        .zip(&src)
        .zip(&var)
        .filter(|((_, s), v)| s.as_deref() == Some("total") && v.as_deref() == Some("crosstrack_m"))
        .count();
    assert_eq!(src.len(), 12 * 13 * n_t);
    let loaded = load_campaign(&camp, &[]).unwrap();
    let inp = loaded.plan.nominal(0, loaded.plan.wind_index("headwind_bl_dryden").unwrap()).unwrap();
    let lc = sortie::linear::lincov::lincov(&inp, &Default::default()).unwrap();
    let want = lc.final_rms("p", "crosstrack_m").unwrap();
    let last = (0..src.len())
        .filter(|&i| src[i].as_deref() == Some("p") && var[i].as_deref() == Some("crosstrack_m"))
        .max_by(|&a, &b| ts[a].unwrap().total_cmp(&ts[b].unwrap()))
        .unwrap();
    assert_eq!(rms[last], Some(want));
    // No turbulence, no LinCov.
    let bad = sortie(
        dir.path(),
        &["lincov", campaign("stol_glideslope.yaml").to_str().unwrap(), "--scenario", "crosswind_bl"],
    );
    assert!(!bad.status.success() && text(&bad).contains("turbulence"), "{}", text(&bad));
}

/// Validation names the path of the offending value in the `control:` block.
#[test]
fn control_errors_name_their_path() {
    let cases = [
        (r#"{"feedback": {"ailerons": {"phi_rad": 0.5}}}"#, "control.feedback.ailerons"),
        (r#"{"feedback": {"aileron": {"phi": 0.5}}}"#, "control.feedback.aileron.phi"),
        (r#"{"pid": [{"name": "a", "measure": "theta_rad", "kp": 1.0}]}"#, "control.pid[0].output"),
        (
            r#"{"pid": [{"name": "a", "measure": "theta_rad", "output": "elevator"}, {"name": "b", "measure": "bank", "output": "aileron"}]}"#,
            "control.pid[1].measure",
        ),
        (
            r#"{"pid": [{"name": "a", "measure": "q_radps", "output": "elevator"}, {"name": "b", "measure": "theta_rad", "output_to": "a"}]}"#,
            "control.pid[1].output_to",
        ),
        (r#"{"actuators": {"throttle": {"limit_deg": 25}}}"#, "control.actuators.throttle"),
        (
            r#"{"actuators": {"elevator": {"time_constant_s": -0.05}}}"#,
            "control.actuators.elevator.time_constant_s",
        ),
        (r#"{"sample_rate_hz": 0}"#, "control.sample_rate_hz"),
    ];
    for (json, path) in cases {
        let ov = vec![("control".to_string(), json.to_string())];
        let err = match load_campaign(&campaign("stol_approach.yaml"), &ov) {
            Ok(l) => l.plan.nominal(0, 0).map(|_| ()).unwrap_err().to_string(),
            Err(e) => e.to_string(),
        };
        assert!(err.contains(path), "{json}: {err}");
    }
    let ov = vec![("control".to_string(), r#"{"gains": {}}"#.to_string())];
    assert!(load_campaign(&campaign("stol_approach.yaml"), &ov).is_err(), "unknown keys are rejected");
}

/// Seed 001's pitch-attitude and airspeed holds on the Aerosonde (campaigns/aerosonde_linear.yaml):
/// the trim is held, the +2 deg pitch step at 10 s and the +2 m/s airspeed step at 30 s are
/// followed without steady error (integral action), the wings stay level.
#[test]
fn aerosonde_pid_step_responses() {
    let mut inp = nominal("aerosonde_linear.yaml", &[STILL]);
    inp.trajectory_every_s = Some(0.1);
    let out = fly(&inp);
    let at = |t: f64| out.trajectory.iter().find(|p| (p.t_s - t).abs() < 1e-6).unwrap();
    let theta0 = at(0.0).attitude_deg.unwrap()[1];
    let v0 = at(0.0).airspeed_mps;
    for t in [5.0, 9.9] {
        assert!((at(t).attitude_deg.unwrap()[1] - theta0).abs() < 1e-3, "trim held at {t}");
    }
    let pitch: Vec<(f64, f64)> =
        out.trajectory.iter().map(|p| (p.t_s, p.attitude_deg.unwrap()[1] - theta0)).collect();
    let peak = pitch.iter().filter(|(t, _)| *t > 10.0 && *t < 30.0).map(|p| p.1).fold(f64::MIN, f64::max);
    let rise = pitch.iter().find(|(t, d)| *t > 10.0 && *d >= 0.9 * 2.0).map(|p| p.0 - 10.0);
    let settled = at(29.9).attitude_deg.unwrap()[1] - theta0;
    let v30 = at(29.9).airspeed_mps - v0;
    let v_end = at(60.0).airspeed_mps - v0;
    println!(
        "pitch step 2 deg: 90 % rise {rise:?} s, peak {peak:.3} deg, at 29.9 s {settled:.4} deg; airspeed at 29.9 s {v30:+.3} m/s, at 60 s {v_end:+.3} m/s (step +2)"
    );
    assert!(rise.is_some_and(|r| r < 5.0) && peak < 3.0);
    assert!((settled - 2.0).abs() < 0.05, "{settled}");
    assert!((v_end - 2.0).abs() < 0.2, "{v_end}");
    let roll = out.trajectory.iter().map(|p| p.attitude_deg.unwrap()[0].abs()).fold(0.0, f64::max);
    println!("largest bank {roll:.4} deg");
    assert!(roll < 0.5, "wings level: {roll}");
}

/// `sortie linearize --zn`: Ziegler-Nichols on the Aerosonde's pitch-attitude loop through its
/// elevator servo. Seed 001's K_P = -1.44407 lies well inside the stable range (its magnitude
/// is below the ultimate gain's); the pitch-rate loop has no ultimate gain (relative degree 2).
#[test]
fn ziegler_nichols_on_the_aerosonde_pitch_loop() {
    let dir = tempdir();
    let camp = campaign("aerosonde_linear.yaml");
    let out_dir = dir.path().join("lin");
    let out = sortie_ok(
        dir.path(),
        &[
            "linearize",
            camp.to_str().unwrap(),
            "--zn",
            "elevator:theta_rad",
            "--zn",
            "elevator:q_radps",
            "--out",
            out_dir.to_str().unwrap(),
        ],
    );
    let t = text(&out);
    println!("{t}");
    let line = t.lines().find(|l| l.contains("elevator <- theta_rad")).unwrap();
    let ku: f64 =
        line.split("ultimate gain ").nth(1).unwrap().split(',').next().unwrap().trim().parse().unwrap();
    assert!(ku < 0.0 && ku.abs() > 2.0 * 1.44407, "{ku}");
    assert!(t.contains("elevator <- q_radps: no ultimate gain"));
    // Loops that cannot be set up fail with the reason.
    for (spec, why) in [
        (
            "flaps:theta_rad",
            "unknown channel `flaps` (the vehicle's channels: elevator, aileron, rudder, throttle)",
        ),
        ("elevator:north_m", "a state other than north_m or east_m"),
        ("elevator:pitch", "unknown state `pitch`"),
        ("elevator", "a loop is CHANNEL:STATE"),
    ] {
        let o = sortie(dir.path(), &["linearize", camp.to_str().unwrap(), "--zn", spec]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains(why), "{spec}: {err}");
    }
}

/// Summaries of the first `n` runs of the canard-autopilot campaign with `overrides`.
fn projectile_runs(n: u64, overrides: &[(&str, &str)]) -> Vec<sortie::sim::Summary> {
    let ov: Vec<(String, String)> = overrides.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
    let loaded = load_campaign(&campaign("projectile_122mm_autopilot.yaml"), &ov).unwrap();
    (0..n)
        .map(|i| {
            let mut inp = loaded.plan.run(i).inputs.unwrap();
            inp.trajectory_every_s = None;
            simulate(&inp).unwrap().summary
        })
        .collect()
}

/// The seed-003 projectile with canard misalignment (campaigns/projectile_122mm_autopilot.yaml):
/// without roll damping it spins up open loop to thousands of deg/s; the roll cascade on the
/// canard mixer's roll channel holds it within a few deg/s. Without the spin the misalignment's
/// side force no longer averages out, and only the heading loops on the yaw channel bring the
/// crossrange back below the spinning round's.
#[test]
fn canard_autopilot_holds_the_roll_of_the_seed_003_projectile() {
    let n = 6;
    let open = projectile_runs(n, &[("control", "null")]);
    let roll_only = projectile_runs(n, &[("control.pid", &serde_json::to_string(&roll_loops()).unwrap())]);
    let closed = projectile_runs(n, &[]);
    let max_p =
        |r: &[sortie::sim::Summary]| r.iter().map(|s| s.max_abs_rates_dps.unwrap()[0]).fold(0.0, f64::max);
    let rms_cross = |r: &[sortie::sim::Summary]| {
        (r.iter().map(|s| s.impact_crossrange_m.unwrap().powi(2)).sum::<f64>() / r.len() as f64).sqrt()
    };
    for (name, r) in
        [("open loop", &open), ("roll loops only", &roll_only), ("roll and heading loops", &closed)]
    {
        println!("{name:>22}: max |p| {:8.1} deg/s, RMS crossrange {:6.1} m", max_p(r), rms_cross(r));
    }
    assert!(max_p(&open) > 1000.0);
    assert!(max_p(&roll_only) < 20.0 && max_p(&closed) < 20.0);
    assert!(rms_cross(&roll_only) > 2.0 * rms_cross(&open));
    assert!(rms_cross(&closed) < rms_cross(&roll_only) / 3.0);
}

/// The roll cascade of the autopilot campaign alone (its first two loops, as the campaign
/// file gives them).
fn roll_loops() -> serde_json::Value {
    let loaded = load_campaign(&campaign("projectile_122mm_autopilot.yaml"), &[]).unwrap();
    let pid = &loaded.plan.spec().control.as_ref().unwrap().pid;
    assert_eq!((pid[0].name.as_str(), pid[1].name.as_str()), ("roll_angle", "roll_rate"));
    serde_json::to_value(&pid[..2]).unwrap()
}

/// LinCov linearises PID loops too (integrals, filtered derivatives and cascades as augmented
/// states; the airspeed measurement sees the gusts): the Aerosonde with seed 001's pitch and
/// airspeed holds and the roll hold (campaigns/aerosonde_linear.yaml, set-point steps at 10 and
/// 30 s included in the nominal) at the lowest tabulated intensity (exceedance probability 0.2,
/// with the angular gust components). At 60 s the altitude, cross-track, bank and heading RMS
/// of 400 nonlinear runs contain LinCov's within their 95 % confidence intervals (widened by
/// 2 %, as above).
#[test]
fn lincov_with_pid_loops_agrees_with_monte_carlo() {
    let winds = r#"[{"name": "still_air", "kind": "none"}, {"name": "dryden_low", "kind": "none",
        "turbulence": {"model": "dryden_8785c", "exceedance": 0.2, "w20_mps": 2.0, "span_m": 2.9}}]"#;
    let ov = vec![("winds".to_string(), winds.to_string())];
    let loaded = load_campaign(&campaign("aerosonde_linear.yaml"), &ov).unwrap();
    let plan = &loaded.plan;
    let wi = plan.wind_index("dryden_low").unwrap();
    let nominal = plan.nominal(0, wi).unwrap();
    let t0 = std::time::Instant::now();
    let lc = sortie::linear::lincov::lincov(&nominal, &Default::default()).unwrap();
    println!("lincov: {:.1} ms", t0.elapsed().as_secs_f64() * 1e3);
    let mut still = nominal.clone();
    still.wind = sortie::wind::WindField::calm();
    still.trajectory_every_s = Some(60.0);
    let end = |inp: &RunInputs| simulate(inp).unwrap().trajectory.last().cloned().unwrap();
    let nom = end(&still);
    let mut mc: [Vec<f64>; 4] = Default::default();
    for s in 0..400 {
        let mut inp = plan.run(plan.run_index_of(s, 0, wi)).inputs.unwrap();
        inp.trajectory_every_s = Some(60.0);
        let p = end(&inp);
        assert_eq!(p.t_s, 60.0);
        let (a, b) = (p.attitude_deg.unwrap(), nom.attitude_deg.unwrap());
        mc[0].push(p.alt_m - nom.alt_m);
        mc[1].push(p.pos_ned_m[1] - nom.pos_ned_m[1]);
        mc[2].push(a[0] - b[0]);
        mc[3].push((a[2] - b[2] + 180.0).rem_euclid(360.0) - 180.0);
    }
    let deg = 180.0 / std::f64::consts::PI;
    for (k, (var, scale)) in
        [("alt_m", 1.0), ("crosstrack_m", 1.0), ("phi_rad", deg), ("psi_rad", deg)].into_iter().enumerate()
    {
        let l = lc.final_rms("total", var).unwrap() * scale;
        let (s, lo, hi) = rms_ci(&mc[k]);
        println!("{var}: lincov {l:.4}, Monte Carlo {s:.4} (95 % CI {lo:.4} .. {hi:.4})");
        assert!(l > lo * 0.98 && l < hi * 1.02, "{var}: {l} outside [{lo}, {hi}]");
    }
}
