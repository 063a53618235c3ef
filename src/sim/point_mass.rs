//! 3-DOF point-mass trajectory over a flat, non-rotating Earth.
//!
//! Equations of motion (NED, the flat-Earth point-mass form of NASA RP-1207 and of the SR-71
//! performance program in seed 000):
//!
//! ```text
//! d pos_ned / dt = vel_ned
//! d vel_ned / dt = (T u_T + D) / m + (0, 0, g(h))
//! D = -1/2 rho |v_air| v_air S CD(M) cd_scale,  v_air = vel_ned - wind_ned(h_agl),  M = |v_air| / a(h)
//! ```
//!
//! Thrust acts along the rail direction while on the rail and along the air-relative
//! velocity afterwards (a statically stable body weathercocks into the relative wind); at zero
//! airspeed it falls back to the launch direction. Mass falls with delivered impulse
//! (see [`super::Vehicle::mass_kg`]). While on the rail the motion is constrained to the rail
//! line (the rail reacts every force component across it) and the vehicle is held in place
//! while the force along the rail is negative at rest.
//!
//! Steps are fixed RK4 steps on the grid k dt, shortened to land exactly on the burnout time
//! and the termination time, where the forces change discontinuously; each phase (on rail or
//! free, burning or coasting) is evaluated with its own forces, so a step never straddles a
//! discontinuity. Rail exit, apogee (vertical velocity crossing zero upward to downward) and
//! ground impact (altitude crossing `ground_alt_m` downward) are located inside the step on
//! the cubic Hermite interpolant; the run continues from the exact rail-exit point. Maxima of
//! speed, Mach, dynamic pressure and specific force are taken at step ends and event points.

use super::integrator::{State, StepSpan, rk4_step};
use super::{EndEvent, RunInputs, RunOutput, SimFailure, Summary, TrajectoryPoint, WGS84_A_M, WGS84_E2};
use crate::wind::flight_path_axes;
use crate::wind::realisation::{Realisation, TurbulenceConfig, turbulence_ned};

/// Phase flags that select the force model of a step.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Phase {
    on_rail: bool,
    burning: bool,
    /// Air distance (state 6) at the start of each axis's gust; NaN before it starts.
    gust_origin_m: [f64; 3],
}

/// Mutable companions of a run's state: its turbulence realisation.
struct Env {
    turbulence: Option<Realisation>,
}

/// Quantities derived while evaluating the derivative.
#[derive(Debug, Clone, Copy, Default)]
struct Aux {
    mach: f64,
    qbar_pa: f64,
    mass_kg: f64,
    accel_mps2: f64,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// State derivative and auxiliary outputs at (t, y) in `phase`.
fn eval(inp: &RunInputs, env: &mut Env, phase: Phase, t: f64, y: &State) -> (State, Aux) {
    let alt_m = inp.launch.alt_m - y[2];
    let air = inp.atmosphere.at(alt_m);
    // Steady wind, then the gusts and the turbulence, whose axes follow the velocity relative
    // to the steady wind.
    let steady = inp.wind.steady_ned_mps(y[0], y[1], -y[2], alt_m);
    let v_rel = [y[3] - steady[0], y[4] - steady[1], y[5] - steady[2]];
    let mut w = steady;
    if inp.wind.gusts.iter().any(Option::is_some) {
        let axes = flight_path_axes(v_rel);
        for (i, g) in inp.wind.gusts.iter().enumerate() {
            if let Some(g) = g.as_ref().filter(|_| phase.gust_origin_m[i].is_finite()) {
                let v = g.velocity_mps(y[6] - phase.gust_origin_m[i]);
                for k in 0..3 {
                    w[k] += v * axes[i][k];
                }
            }
        }
    }
    if let Some(turb) = env.turbulence.as_mut() {
        let sample = turb.at(t, norm(&v_rel), -y[2]);
        let g = turbulence_ned(&sample, -y[2], steady, v_rel);
        for k in 0..3 {
            w[k] += g[k];
        }
    }
    let v_air = [y[3] - w[0], y[4] - w[1], y[5] - w[2]];
    let airspeed = norm(&v_air);
    let mach = airspeed / air.speed_of_sound_mps;
    let qbar_pa = 0.5 * air.density_kgpm3 * airspeed * airspeed;
    let veh = &inp.vehicle;
    let drag_n = qbar_pa * veh.ref_area_m2 * veh.cd.eval(mach) * veh.cd_scale;
    let (thrust_n, mass_kg) = match (&veh.motor, phase.burning) {
        (Some(m), true) => (m.thrust_at(t), veh.mass_kg(t)),
        _ => (0.0, veh.mass_kg(f64::INFINITY)),
    };
    let dir_t = if phase.on_rail || airspeed < 1e-9 {
        inp.launch.dir_ned
    } else {
        [v_air[0] / airspeed, v_air[1] / airspeed, v_air[2] / airspeed]
    };
    let mut f = [0.0; 3];
    for i in 0..3 {
        f[i] = thrust_n * dir_t[i];
        if airspeed > 0.0 {
            f[i] -= drag_n * v_air[i] / airspeed;
        }
    }
    let g = inp.gravity.at(alt_m);
    let mut a = [f[0] / mass_kg, f[1] / mass_kg, f[2] / mass_kg + g];
    if phase.on_rail {
        let u = inp.launch.dir_ned;
        let mut a_along = dot(&a, &u);
        if dot(&y[3..6], &u) <= 0.0 && a_along < 0.0 {
            a_along = 0.0;
        }
        a = [a_along * u[0], a_along * u[1], a_along * u[2]];
    }
    let accel_mps2 = norm(&[a[0], a[1], a[2] - g]);
    ([y[3], y[4], y[5], a[0], a[1], a[2], airspeed], Aux { mach, qbar_pa, mass_kg, accel_mps2 })
}

/// Running maxima.
#[derive(Debug, Clone, Copy, Default)]
struct Maxima {
    speed_mps: f64,
    mach: f64,
    qbar_pa: f64,
    accel_mps2: f64,
    alt_m: f64,
    alt_t_s: f64,
    alt_downrange_m: f64,
}

impl Maxima {
    fn update(&mut self, inp: &RunInputs, t: f64, y: &State, aux: &Aux) {
        self.speed_mps = self.speed_mps.max(norm(&y[3..6]));
        self.mach = self.mach.max(aux.mach);
        self.qbar_pa = self.qbar_pa.max(aux.qbar_pa);
        self.accel_mps2 = self.accel_mps2.max(aux.accel_mps2);
        let alt = inp.launch.alt_m - y[2];
        if alt > self.alt_m {
            self.alt_m = alt;
            self.alt_t_s = t;
            self.alt_downrange_m = downrange(inp, y);
        }
    }
}

fn downrange(inp: &RunInputs, y: &State) -> f64 {
    let az = inp.launch.azimuth_rad;
    y[0] * az.cos() + y[1] * az.sin()
}

fn point(inp: &RunInputs, t: f64, y: &State, aux: &Aux) -> TrajectoryPoint {
    TrajectoryPoint {
        t_s: t,
        pos_n_m: y[0],
        pos_e_m: y[1],
        alt_m: inp.launch.alt_m - y[2],
        vel_n_mps: y[3],
        vel_e_mps: y[4],
        vel_d_mps: y[5],
        mach: aux.mach,
        qbar_pa: aux.qbar_pa,
        mass_kg: aux.mass_kg,
        accel_mps2: aux.accel_mps2,
    }
}

/// Time-history sampler on the grid k `every_s`.
struct Sampler {
    every_s: f64,
    next_k: u64,
    points: Vec<TrajectoryPoint>,
}

impl Sampler {
    /// Samples the interpolant of `span` at grid times in (span.t0, t_end].
    fn sample(&mut self, inp: &RunInputs, env: &mut Env, phase: Phase, span: &StepSpan, t_end: f64) {
        loop {
            let ts = self.next_k as f64 * self.every_s;
            if ts > t_end * (1.0 + 1e-14) {
                break;
            }
            let y = span.state_at(ts);
            let (_, aux) = eval(inp, env, phase, ts, &y);
            self.points.push(point(inp, ts, &y, &aux));
            self.next_k += 1;
        }
    }
}

/// What a flight has recorded so far, besides its state.
struct Record {
    max: Maxima,
    sampler: Option<Sampler>,
    steps: u64,
    /// (time, altitude, speed) at burnout.
    burnout: Option<(f64, f64, f64)>,
    /// (time, speed) at rail exit.
    rail_exit: Option<(f64, f64)>,
}

/// Simulates one run.
pub fn simulate(inp: &RunInputs) -> Result<RunOutput, SimFailure> {
    let l = &inp.launch;
    let burnout_s = inp.vehicle.motor.as_ref().map(|m| m.burn_time_s());
    let gust_start = inp.wind.gusts.map(|g| g.map_or(f64::INFINITY, |g| g.start_s));
    let mut phase = Phase {
        on_rail: l.rail_length_m > 0.0,
        burning: burnout_s.is_some_and(|b| b > 0.0),
        gust_origin_m: std::array::from_fn(|i| {
            let at_start = gust_start[i] <= 0.0 || inp.wind.gust_start_alt_m[i] == Some(l.alt_m);
            if at_start { 0.0 } else { f64::NAN }
        }),
    };
    // The point mass has no attitude: it uses the linear gust components only, so the angular
    // ones (and their filters) are not generated.
    let turbulence = match &inp.wind.turbulence {
        Some(c) => Some(
            Realisation::new(&TurbulenceConfig { span_m: None, ..*c }, inp.seed, inp.run_index, inp.dt_s)
                .map_err(|e| SimFailure { message: format!("turbulence: {e}") })?,
        ),
        None => None,
    };
    let env = &mut Env { turbulence };
    let mut t = 0.0;
    let mut y: State = [0.0, 0.0, 0.0, l.vel_ned_mps[0], l.vel_ned_mps[1], l.vel_ned_mps[2], 0.0];
    let (mut f0, aux0) = eval(inp, env, phase, t, &y);
    let mut rec = Record {
        max: Maxima { alt_m: l.alt_m, ..Maxima::default() },
        sampler: inp.trajectory_every_s.map(|every_s| Sampler {
            every_s,
            next_k: 1,
            points: vec![point(inp, 0.0, &y, &aux0)],
        }),
        steps: 0,
        burnout: None,
        rail_exit: None,
    };
    rec.max.update(inp, t, &y, &aux0);
    let mut apogee_seen = false;
    let ground = inp.termination.ground_alt_m;
    let alt_of = |s: &State| l.alt_m - s[2];
    let rail_s = |s: &State| dot(&s[0..3], &l.dir_ned) - l.rail_length_m;

    loop {
        if t >= inp.max_time_s {
            return Err(SimFailure {
                message: format!(
                    "no termination event within max_time_s = {} s (altitude {:.1} m at the end)",
                    inp.max_time_s,
                    alt_of(&y)
                ),
            });
        }
        // Next grid point, then the breakpoints that shorten the step.
        let mut t1 = (((t / inp.dt_s) * (1.0 + 1e-12)).floor() + 1.0) * inp.dt_s;
        t1 = t1.min(inp.max_time_s);
        let breakpoints = [burnout_s.filter(|_| phase.burning), inp.termination.time_s].into_iter().flatten();
        for bp in breakpoints.chain(gust_start) {
            if bp > t && bp < t1 {
                t1 = bp;
            }
        }
        let h = t1 - t;
        let y1 = rk4_step(&mut |tt, yy| eval(inp, env, phase, tt, yy).0, t, &y, &f0, h);
        rec.steps += 1;
        if y1.iter().any(|v| !v.is_finite()) {
            return Err(SimFailure { message: format!("non-finite state at t = {t1} s") });
        }
        let (f1, aux1) = eval(inp, env, phase, t1, &y1);
        let span = StepSpan { t0: t, t1, y0: y, y1, f0, f1 };

        // Rail exit restarts the integration from the exact exit point with free-flight forces.
        if phase.on_rail && rail_s(&y1) >= 0.0 {
            let te = span.locate(rail_s);
            let ye = span.state_at(te);
            if let Some(s) = rec.sampler.as_mut() {
                s.sample(inp, env, phase, &span, te);
            }
            rec.rail_exit = Some((te, norm(&ye[3..6])));
            phase.on_rail = false;
            let (fe, auxe) = eval(inp, env, phase, te, &ye);
            rec.max.update(inp, te, &ye, &auxe);
            (t, y, f0) = (te, ye, fe);
            continue;
        }

        // Gusts triggered by altitude start at the located crossing; the gust is zero there
        // with zero slope, so the step need not be repeated.
        let mut gust_started = false;
        for (i, alt) in inp.wind.gust_start_alt_m.iter().enumerate() {
            if let Some(a) = alt.filter(|_| phase.gust_origin_m[i].is_nan()) {
                let (g0, g1) = (alt_of(&y) - a, alt_of(&y1) - a);
                if g0 != 0.0 && (g1 == 0.0 || g0.signum() != g1.signum()) {
                    let te = span.locate(|s| alt_of(s) - a);
                    phase.gust_origin_m[i] = span.state_at(te)[6];
                    gust_started = true;
                }
            }
        }

        if !apogee_seen && y[5] < 0.0 && y1[5] >= 0.0 {
            apogee_seen = true;
            let ta = span.locate(|s| s[5]);
            let ya = span.state_at(ta);
            let alt = alt_of(&ya);
            if alt >= rec.max.alt_m {
                rec.max.alt_m = alt;
                rec.max.alt_t_s = ta;
                rec.max.alt_downrange_m = downrange(inp, &ya);
            }
            if inp.termination.at_apogee {
                return Ok(finish(inp, env, rec, (EndEvent::Apogee, ta, &ya), &span, phase));
            }
        }

        if alt_of(&y) > ground && alt_of(&y1) <= ground {
            let te = span.locate(|s| alt_of(s) - ground);
            let ye = span.state_at(te);
            return Ok(finish(inp, env, rec, (EndEvent::Ground, te, &ye), &span, phase));
        }

        if let Some(s) = rec.sampler.as_mut() {
            s.sample(inp, env, phase, &span, t1);
        }
        rec.max.update(inp, t1, &y1, &aux1);
        (t, y, f0) = (t1, y1, f1);
        if gust_started {
            f0 = eval(inp, env, phase, t, &y).0;
        }

        if inp.termination.time_s == Some(t) {
            return Ok(finish(inp, env, rec, (EndEvent::Time, t, &y), &span, phase));
        }
        for (origin, start) in phase.gust_origin_m.iter_mut().zip(gust_start) {
            if start == t {
                *origin = y[6];
            }
        }
        if phase.burning && burnout_s == Some(t) {
            rec.burnout = Some((t, alt_of(&y), norm(&y[3..6])));
            phase.burning = false;
            f0 = eval(inp, env, phase, t, &y).0;
        }
    }
}

/// The outputs of a flight that ended with `end = (event, te, ye)` inside `span`.
fn finish(
    inp: &RunInputs,
    env: &mut Env,
    rec: Record,
    end: (EndEvent, f64, &State),
    span: &StepSpan,
    phase: Phase,
) -> RunOutput {
    let (end_event, te, ye) = end;
    let Record { mut max, sampler, steps, burnout, rail_exit } = rec;
    let (_, aux) = eval(inp, env, phase, te, ye);
    max.update(inp, te, ye, &aux);
    let trajectory = match sampler {
        Some(mut s) => {
            s.sample(inp, env, phase, span, te);
            if s.points.last().is_none_or(|p| p.t_s < te) {
                s.points.push(point(inp, te, ye, &aux));
            }
            s.points
        }
        None => Vec::new(),
    };
    let impact = (end_event == EndEvent::Ground).then(|| {
        let l = &inp.launch;
        let (n, e) = (ye[0], ye[1]);
        let (s, c) = l.azimuth_rad.sin_cos();
        let sl = l.lat_rad.sin();
        let den = 1.0 - WGS84_E2 * sl * sl;
        let r_meridian = WGS84_A_M * (1.0 - WGS84_E2) / den.powf(1.5) + l.alt_m;
        let r_normal = WGS84_A_M / den.sqrt() + l.alt_m;
        let v_h = ye[3].hypot(ye[4]);
        (
            n,
            e,
            n * c + e * s,
            -n * s + e * c,
            n.hypot(e),
            (l.lat_rad + n / r_meridian).to_degrees(),
            (l.lon_rad + e / (r_normal * l.lat_rad.cos())).to_degrees(),
            norm(&ye[3..6]),
            ye[5].atan2(v_h).to_degrees(),
        )
    });
    let summary = Summary {
        end_event,
        flight_time_s: te,
        apogee_alt_m: max.alt_m,
        apogee_t_s: max.alt_t_s,
        apogee_downrange_m: max.alt_downrange_m,
        burnout_t_s: burnout.map(|b| b.0),
        burnout_alt_m: burnout.map(|b| b.1),
        burnout_speed_mps: burnout.map(|b| b.2),
        rail_exit_t_s: rail_exit.map(|r| r.0),
        rail_exit_speed_mps: rail_exit.map(|r| r.1),
        impact_n_m: impact.map(|i| i.0),
        impact_e_m: impact.map(|i| i.1),
        impact_downrange_m: impact.map(|i| i.2),
        impact_crossrange_m: impact.map(|i| i.3),
        impact_range_m: impact.map(|i| i.4),
        impact_lat_deg: impact.map(|i| i.5),
        impact_lon_deg: impact.map(|i| i.6),
        impact_speed_mps: impact.map(|i| i.7),
        impact_angle_deg: impact.map(|i| i.8),
        max_speed_mps: max.speed_mps,
        max_mach: max.mach,
        max_qbar_pa: max.qbar_pa,
        max_accel_mps2: max.accel_mps2,
        steps,
    };
    RunOutput { summary, trajectory }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atmosphere::{Atmosphere, Us1976};
    use crate::sim::{Gravity, Launch, Motor, Termination, Vehicle};
    use crate::table::Table1;
    use crate::wind::WindField;

    fn vacuum_inputs(speed: f64, elev_deg: f64, az_deg: f64, g: f64, dt: f64) -> RunInputs {
        let (e, a) = (elev_deg.to_radians(), az_deg.to_radians());
        let dir = [e.cos() * a.cos(), e.cos() * a.sin(), -e.sin()];
        RunInputs {
            vehicle: Vehicle {
                ref_area_m2: 0.01,
                dry_mass_kg: 1.0,
                propellant_mass_kg: 0.0,
                cd: Table1::new(vec![0.0, 1.0], vec![0.0, 0.0]).unwrap(),
                cd_scale: 1.0,
                motor: None,
            },
            launch: Launch {
                lat_rad: 0.5,
                lon_rad: 0.2,
                alt_m: 0.0,
                vel_ned_mps: [speed * dir[0], speed * dir[1], speed * dir[2]],
                dir_ned: dir,
                azimuth_rad: a,
                rail_length_m: 0.0,
            },
            atmosphere: Atmosphere::Standard(Us1976::STANDARD),
            gravity: Gravity::Constant { g_mps2: g },
            wind: WindField::calm(),
            dt_s: dt,
            max_time_s: 1_000.0,
            termination: Termination { ground_alt_m: 0.0, at_apogee: false, time_s: None },
            trajectory_every_s: Some(1.0),
            seed: 0,
            run_index: 0,
        }
    }

    #[test]
    fn vacuum_matches_closed_form_range_and_apogee() {
        let (v, el, g) = (300.0, 40.0_f64, 9.80665);
        let out = simulate(&vacuum_inputs(v, el, 30.0, g, 0.037)).unwrap();
        let s = out.summary;
        let e = el.to_radians();
        let range = v * v * (2.0 * e).sin() / g;
        let apogee = (v * e.sin()).powi(2) / (2.0 * g);
        let tof = 2.0 * v * e.sin() / g;
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        assert!(rel(s.impact_range_m.unwrap(), range) < 1e-9, "{:?} {range}", s.impact_range_m);
        assert!(rel(s.impact_downrange_m.unwrap(), range) < 1e-9);
        assert!(s.impact_crossrange_m.unwrap().abs() < 1e-6);
        assert!(rel(s.apogee_alt_m, apogee) < 1e-9, "{} {apogee}", s.apogee_alt_m);
        assert!(rel(s.flight_time_s, tof) < 1e-9);
        assert!(rel(s.apogee_t_s, tof / 2.0) < 1e-9);
        assert!(rel(s.impact_speed_mps.unwrap(), v) < 1e-9);
        assert!((s.impact_angle_deg.unwrap() - el).abs() < 1e-7);
        assert_eq!(s.end_event, EndEvent::Ground);
        // Time history: every second plus the impact point.
        let tr = out.trajectory;
        assert_eq!(tr.len(), tof.floor() as usize + 2);
        assert_eq!(tr[1].t_s, 1.0);
        assert!((tr.last().unwrap().t_s - tof).abs() < 1e-9);
    }

    #[test]
    fn time_budget_exhaustion_is_a_failure() {
        let mut inp = vacuum_inputs(300.0, 40.0, 0.0, 9.80665, 0.01);
        inp.max_time_s = 5.0;
        let err = simulate(&inp).unwrap_err();
        assert!(err.message.contains("max_time_s"), "{}", err.message);
    }

    #[test]
    fn apogee_and_time_terminations() {
        let mut inp = vacuum_inputs(100.0, 90.0, 0.0, 10.0, 0.03);
        inp.termination.at_apogee = true;
        let s = simulate(&inp).unwrap().summary;
        assert_eq!(s.end_event, EndEvent::Apogee);
        assert!((s.flight_time_s - 10.0).abs() < 1e-9 && (s.apogee_alt_m - 500.0).abs() < 1e-8);
        assert!(s.impact_range_m.is_none());
        inp.termination = Termination { ground_alt_m: 0.0, at_apogee: false, time_s: Some(3.0) };
        let s = simulate(&inp).unwrap().summary;
        assert_eq!(s.end_event, EndEvent::Time);
        assert_eq!(s.flight_time_s, 3.0);
    }

    #[test]
    fn rail_and_motor_burnout_are_exact() {
        // Vertical launch from rest, constant thrust 3 g0 in vacuum-like drag-free flight.
        let mut inp = vacuum_inputs(0.0, 90.0, 0.0, 10.0, 0.013);
        inp.launch.rail_length_m = 5.0;
        inp.vehicle.motor = Some(Motor {
            thrust_n: Table1::new(vec![0.0, 2.0], vec![30.0, 30.0]).unwrap(),
            impulse_scale: 1.0,
            burn_time_scale: 1.0,
            table_impulse_ns: 60.0,
        });
        let s = simulate(&inp).unwrap().summary;
        // a = 20 m/s^2 on and after the rail until burnout at 2 s.
        let t_rail = (2.0f64 * 5.0 / 20.0).sqrt();
        assert!((s.rail_exit_t_s.unwrap() - t_rail).abs() < 1e-9);
        assert!((s.rail_exit_speed_mps.unwrap() - 20.0 * t_rail).abs() < 1e-8);
        assert_eq!(s.burnout_t_s, Some(2.0));
        assert!((s.burnout_speed_mps.unwrap() - 40.0).abs() < 1e-9);
        assert!((s.burnout_alt_m.unwrap() - 40.0).abs() < 1e-9);
        // Coast: apogee 40 + 40^2 / 20.
        assert!((s.apogee_alt_m - 120.0).abs() < 1e-8, "{}", s.apogee_alt_m);
        assert!((s.max_accel_mps2 - 30.0).abs() < 1e-9);
    }

    #[test]
    fn held_on_rail_while_thrust_is_below_weight() {
        let mut inp = vacuum_inputs(0.0, 90.0, 0.0, 10.0, 0.01);
        inp.launch.rail_length_m = 2.0;
        inp.vehicle.motor = Some(Motor {
            thrust_n: Table1::new(vec![0.0, 1.0, 3.0], vec![0.0, 20.0, 20.0]).unwrap(),
            impulse_scale: 1.0,
            burn_time_scale: 1.0,
            table_impulse_ns: 50.0,
        });
        let out = simulate(&inp).unwrap();
        // The vehicle sits until thrust exceeds weight at t = 0.5 s, never sinks below the pad.
        assert!(out.trajectory.iter().all(|p| p.alt_m >= -1e-12));
        assert!(out.summary.rail_exit_t_s.unwrap() > 0.5);
    }
}
