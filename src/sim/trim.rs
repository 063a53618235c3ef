//! Trim of an aircraft in steady straight flight.
//!
//! Finds the angle of attack alpha, the elevator deflection and the throttle at which the
//! rigid-body model flies a straight line at a given airspeed and flight-path angle gamma in
//! still air, wings level, with zero sideslip and zero body rates: the body-axis accelerations
//! du/dt and dw/dt and the pitch acceleration dq/dt vanish (the lateral equations are
//! satisfied by symmetry with the other controls at their given values). The pitch attitude
//! is theta = alpha + gamma and the heading is the launch azimuth.
//!
//! Method: Newton's method on the three residuals (du/dt and dw/dt in m/s², dq/dt in
//! rad/s², i.e. the pitch acceleration times a 1 m lever arm), with the Jacobian by central differences
//! and a backtracking line search on the residual norm (a damped Newton method, Dennis and
//! Schnabel 1983, §6.3). It fails with a message when the iteration does not converge or the
//! solution leaves the admissible region (|alpha| < 30 deg, |elevator| < 45 deg, throttle in
//! [0, 1]): a trim that needs more than full throttle does not exist.

use super::flight::{Dynamics, Phase};
use super::rigid_body::RigidBody;
use super::{ModelKind, RunInputs};
use crate::math::{mul_vec, norm, quat};
use std::fmt;

/// What to trim for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimTarget {
    /// Airspeed (= speed over the ground: the trim is in still air), m/s.
    pub airspeed_mps: f64,
    /// Flight-path angle, positive climbing, rad.
    pub flight_path_rad: f64,
}

/// A trim solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trim {
    /// Angle of attack, rad.
    pub alpha_rad: f64,
    /// Elevator deflection, rad.
    pub elevator_rad: f64,
    /// Throttle, 0..1.
    pub throttle: f64,
    /// Pitch attitude, rad.
    pub pitch_rad: f64,
    /// Newton iterations taken.
    pub iterations: u32,
    /// Largest residual at the solution (accelerations in m/s², pitch acceleration in rad/s²).
    pub residual: f64,
}

/// Why no trim was found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct TrimError(pub String);

impl fmt::Display for TrimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "no trim: {}", self.0)
    }
}

/// Sets the launch state of `inp` to straight flight at `target` with angle of attack `alpha`.
fn set_state(inp: &mut RunInputs, target: &TrimTarget, alpha: f64) {
    let l = &mut inp.launch;
    let (sa, ca) = l.azimuth_rad.sin_cos();
    let (sg, cg) = target.flight_path_rad.sin_cos();
    let v = target.airspeed_mps;
    l.vel_ned_mps = [v * cg * ca, v * cg * sa, -v * sg];
    l.attitude_rad = [l.azimuth_rad, alpha + target.flight_path_rad, 0.0];
    l.body_rates_radps = [0.0; 3];
    l.body_rates_inertial = false;
    l.rail_length_m = 0.0;
}

fn with_controls(inp: &RunInputs, elevator: f64, throttle: f64) -> RunInputs {
    let mut c = inp.vehicle.aero.controls_at(0.0);
    c.0[0] = elevator;
    c.0[3] = throttle;
    let mut out = inp.clone();
    out.vehicle.aero.fix_controls(c);
    out
}

/// Residuals (du/dt, dw/dt in m/s², dq/dt in rad/s²) of straight flight at `x` = (alpha,
/// elevator, throttle). Control schedules are replaced by the fixed trim values, and a
/// rocket motor, if any, is not burning.
fn residual(inp: &RunInputs, target: &TrimTarget, x: [f64; 3]) -> Result<[f64; 3], TrimError> {
    let mut trial = with_controls(inp, x[1], x[2]);
    set_state(&mut trial, target, x[0]);
    trial.wind = crate::wind::WindField::calm();
    let mut model = RigidBody::new(&trial, None).map_err(|e| TrimError(e.message))?;
    let y = model.initial_state(&trial);
    let phase = Phase { on_rail: false, burning: false, gust_origin_m: [f64::NAN; 3] };
    let (d, _) = model.eval(&trial, &phase, 0.0, &y);
    let c_b_i = quat::dcm(&[y[6], y[7], y[8], y[9]]);
    let a_b = mul_vec(&c_b_i, [d[3], d[4], d[5]]);
    // The pitch acceleration times a 1 m lever arm has the units of an acceleration.
    let r = [a_b[0], a_b[2], d[11]];
    if r.iter().any(|v| !v.is_finite()) {
        return Err(TrimError(format!("non-finite residual at alpha = {:.2} deg", x[0].to_degrees())));
    }
    Ok(r)
}

/// Trims a rigid-body aircraft (an aircraft aerodynamic model with elevator and throttle) in
/// steady straight flight; returns the solution and the inputs set to it.
pub fn trim_straight(inp: &RunInputs, target: &TrimTarget) -> Result<(Trim, RunInputs), TrimError> {
    if inp.model != ModelKind::RigidBody {
        return Err(TrimError("trim needs the six_dof model".into()));
    }
    if !inp.vehicle.aero.is_aircraft() {
        return Err(TrimError("trim needs an aircraft aerodynamic model (elevator and throttle)".into()));
    }
    if target.airspeed_mps.is_nan() || target.airspeed_mps <= 0.0 {
        return Err(TrimError("the airspeed must be > 0".into()));
    }
    let c0 = inp.vehicle.aero.controls_at(0.0);
    let mut x = [0.05, c0.0[0], c0.0[3].clamp(0.05, 0.95)];
    let h = [1e-6, 1e-6, 1e-6];
    let mut r = residual(inp, target, x)?;
    let mut iterations = 0;
    while norm(r) > 1e-10 {
        iterations += 1;
        if iterations > 60 {
            return Err(TrimError(format!("Newton iteration did not converge (residual {:.3e})", norm(r))));
        }
        let mut j = [[0.0; 3]; 3];
        for k in 0..3 {
            let (mut xp, mut xm) = (x, x);
            xp[k] += h[k];
            xm[k] -= h[k];
            let (rp, rm) = (residual(inp, target, xp)?, residual(inp, target, xm)?);
            for i in 0..3 {
                j[i][k] = (rp[i] - rm[i]) / (2.0 * h[k]);
            }
        }
        let Some(dx) = crate::math::inverse(&j).map(|inv| mul_vec(&inv, r)) else {
            return Err(TrimError("singular Jacobian: the controls do not act on the residuals".into()));
        };
        // Backtracking: halve the step until the residual decreases.
        let mut lambda = 1.0;
        loop {
            let xn = [x[0] - lambda * dx[0], x[1] - lambda * dx[1], x[2] - lambda * dx[2]];
            let rn = residual(inp, target, xn)?;
            if norm(rn) < norm(r) || lambda < 1e-4 {
                (x, r) = (xn, rn);
                break;
            }
            lambda *= 0.5;
        }
    }
    let (alpha, elevator, throttle) = (x[0], x[1], x[2]);
    if alpha.abs() > 30f64.to_radians() {
        return Err(TrimError(format!("angle of attack {:.1} deg beyond 30 deg", alpha.to_degrees())));
    }
    if elevator.abs() > 45f64.to_radians() {
        return Err(TrimError(format!("elevator {:.1} deg beyond 45 deg", elevator.to_degrees())));
    }
    if !(0.0..=1.0).contains(&throttle) {
        return Err(TrimError(format!(
            "throttle {throttle:.3} needed, outside [0, 1] at {} m/s",
            target.airspeed_mps
        )));
    }
    let mut out = with_controls(inp, elevator, throttle);
    set_state(&mut out, target, alpha);
    let trim = Trim {
        alpha_rad: alpha,
        elevator_rad: elevator,
        throttle,
        pitch_rad: alpha + target.flight_path_rad,
        iterations,
        residual: r.iter().fold(0.0_f64, |m, v| m.max(v.abs())),
    };
    Ok((trim, out))
}
