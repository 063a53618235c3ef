//! Ziegler–Nichols tuning on a linear model: the ultimate gain and period of a proportional
//! loop, then the classic rules (Ziegler and Nichols, "Optimum settings for automatic
//! controllers", Trans. ASME 64, 1942; seed 001's Table 2: P 0.5 K_u; PI 0.45 K_u, T_i = P_u / 1.2;
//! PID 0.6 K_u, T_i = P_u / 2, T_d = P_u / 8; K_i = K_p / T_i, K_d = K_p T_d).
//!
//! The loop is u = k (r - y) on the plant x' = A x + b u, y = c x (the closed loop
//! A - k b c), optionally through a first-order actuator of time constant tau (an extra state).
//! The ultimate gain K_u is the smallest |k| of the negative-feedback sign (k times the first
//! non-zero Markov parameter c A^i b of the loop, actuator included, positive) at which an
//! oscillatory pair of closed-loop eigenvalues reaches the imaginary axis, starting from a loop
//! whose oscillatory modes are stable at k = 0; P_u = 2 pi / omega there. Found by a logarithmic scan of |k| from
//! 1e-6 to 1e6 and bisection to 1e-10 relative. Non-oscillatory modes (the heading, altitude and
//! position integrators at zero, whose rounding may split into pairs with imaginary parts up to
//! about 1e-8 of the largest entry of A) do not count: oscillatory means |Im| > 1e-6 times that
//! entry. Pass the model without its horizontal position (its trivial integrators);
//! [`tune_loop`] sets up such a loop from a [`LinearModel`] by channel and state name. Pure.

use super::LinearModel;
use crate::sim::RunInputs;
use crate::sim::control::Mixer;
use nalgebra::DMatrix;
use thiserror::Error;

/// Why a loop could not be set up on a linear model.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LoopError {
    /// `CHANNEL:STATE` was not of that form.
    #[error("a loop is CHANNEL:STATE (got `{0}`)")]
    Syntax(String),
    /// The vehicle has no aerodynamic controls to move.
    #[error("the vehicle has no aerodynamic controls")]
    NoControls,
    /// No channel of that name in the vehicle's control mixer.
    #[error("unknown channel `{0}` (the vehicle's channels: {1})")]
    UnknownChannel(String, String),
    /// No state of that name in the linear model.
    #[error("unknown state `{0}`")]
    UnknownState(String),
    /// The horizontal position is left out (trivial integrators).
    #[error("the loop must measure a state other than north_m or east_m")]
    PositionState,
}

/// One proportional loop of a linear model and its ultimate point.
#[derive(Debug, Clone, PartialEq)]
pub struct Loop {
    /// The control channel the loop moves.
    pub channel: String,
    /// The state it measures.
    pub state: String,
    /// Time constant of the channel's actuator in the run's control law, s (0: none).
    pub actuator_tau_s: f64,
    /// The ultimate gain and period ([`ultimate`]); None if the loop has none.
    pub ultimate: Option<Ultimate>,
}

/// The loop `spec` = `CHANNEL:STATE` (e.g. `elevator:theta_rad`) of `model`, linearised from
/// the run `inputs`: the column of B that the channel of the vehicle's control mixer moves, the
/// state as output, through the actuator the run's control law gives the channel (if any), on
/// the model without its horizontal position; and its ultimate point.
pub fn tune_loop(model: &LinearModel, inputs: &RunInputs, spec: &str) -> Result<Loop, LoopError> {
    let (ch, st) = spec.split_once(':').ok_or_else(|| LoopError::Syntax(spec.to_string()))?;
    let mixer = Mixer::for_aero(&inputs.vehicle.aero).ok_or(LoopError::NoControls)?;
    let ci = mixer
        .channel_names()
        .iter()
        .position(|c| *c == ch)
        .ok_or_else(|| LoopError::UnknownChannel(ch.to_string(), mixer.channel_names().join(", ")))?;
    let si =
        model.states.iter().position(|s| *s == st).ok_or_else(|| LoopError::UnknownState(st.to_string()))?;
    let actuator_tau_s =
        inputs.control.as_ref().and_then(|l| l.actuators[ci]).map_or(0.0, |a| a.time_constant_s);
    // Without the horizontal position (the last two states: trivial integrators).
    let n = model.states.len() - 2;
    if si >= n {
        return Err(LoopError::PositionState);
    }
    let a = model.a.view((0, 0), (n, n)).into_owned();
    let b: Vec<f64> = model.channel_column(mixer, ci).into_iter().take(n).collect();
    let c: Vec<f64> = (0..n).map(|j| if j == si { 1.0 } else { 0.0 }).collect();
    Ok(Loop {
        channel: ch.to_string(),
        state: st.to_string(),
        actuator_tau_s,
        ultimate: ultimate(&a, &b, &c, actuator_tau_s),
    })
}

/// Ultimate gain (signed) and period, s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ultimate {
    /// K_u, control units per unit of y (the sign that destabilises first).
    pub gain: f64,
    /// P_u, s.
    pub period_s: f64,
}

/// Gains of one Ziegler–Nichols rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidGains {
    /// K_p.
    pub kp: f64,
    /// K_i, per s.
    pub ki: f64,
    /// K_d, s.
    pub kd: f64,
}

/// The classic rules (P, PI, PID) from the ultimate point.
#[must_use]
pub fn rules(u: &Ultimate) -> [(&'static str, PidGains); 3] {
    let (k, p) = (u.gain, u.period_s);
    let pi_kp = 0.45 * k;
    let pid_kp = 0.6 * k;
    [
        ("P", PidGains { kp: 0.5 * k, ki: 0.0, kd: 0.0 }),
        ("PI", PidGains { kp: pi_kp, ki: pi_kp / (p / 1.2), kd: 0.0 }),
        ("PID", PidGains { kp: pid_kp, ki: pid_kp / (p / 2.0), kd: pid_kp * p / 8.0 }),
    ]
}

/// The closed loop with gain k (actuator state appended when `tau_s` > 0).
fn closed(a: &DMatrix<f64>, b: &[f64], c: &[f64], tau_s: f64, k: f64) -> DMatrix<f64> {
    let n = a.nrows();
    if tau_s > 0.0 {
        let mut m = DMatrix::zeros(n + 1, n + 1);
        m.view_mut((0, 0), (n, n)).copy_from(a);
        for i in 0..n {
            m[(i, n)] = b[i];
            m[(n, i)] = -k * c[i] / tau_s;
        }
        m[(n, n)] = -1.0 / tau_s;
        m
    } else {
        DMatrix::from_fn(n, n, |i, j| a[(i, j)] - k * b[i] * c[j])
    }
}

/// Largest real part of the oscillatory eigenvalues and its imaginary part.
fn worst_oscillation(m: &DMatrix<f64>) -> Option<(f64, f64)> {
    let scale = m.iter().fold(0.0_f64, |s, v| s.max(v.abs())).max(1e-300);
    m.clone()
        .complex_eigenvalues()
        .iter()
        .filter(|e| e.im.abs() > 1e-6 * scale)
        .map(|e| (e.re, e.im.abs()))
        .max_by(|x, y| x.0.total_cmp(&y.0))
}

/// The ultimate gain and period of the loop from the control column `b` to the output row `c`
/// of `a`, through an actuator of time constant `tau_s` (0: none); None if no gain of either
/// sign up to 1e6 makes an oscillatory mode marginally stable.
#[must_use]
pub fn ultimate(a: &DMatrix<f64>, b: &[f64], c: &[f64], tau_s: f64) -> Option<Ultimate> {
    let unstable = |k: f64| worst_oscillation(&closed(a, b, c, tau_s, k)).is_some_and(|w| w.0 > 0.0);
    if unstable(0.0) {
        return None;
    }
    // Negative feedback: k times the first non-zero Markov parameter c A^i b of the loop
    // (actuator included) is positive.
    let n = a.nrows();
    let (aa, bb, cc) = if tau_s > 0.0 {
        let mut m = DMatrix::zeros(n + 1, n + 1);
        m.view_mut((0, 0), (n, n)).copy_from(a);
        for i in 0..n {
            m[(i, n)] = b[i];
        }
        m[(n, n)] = -1.0 / tau_s;
        let mut bv = vec![0.0; n + 1];
        bv[n] = 1.0 / tau_s;
        let mut cv = c.to_vec();
        cv.push(0.0);
        (m, bv, cv)
    } else {
        (a.clone(), b.to_vec(), c.to_vec())
    };
    let mut v = nalgebra::DVector::from_vec(bb);
    let cvec = nalgebra::DVector::from_vec(cc);
    let mut sign = 0.0;
    for _ in 0..=aa.nrows() {
        let m = cvec.dot(&v);
        if m.abs() > 1e-12 * (cvec.norm() * v.norm()).max(1e-300) {
            sign = m.signum();
            break;
        }
        v = &aa * v;
    }
    if sign == 0.0 {
        return None;
    }
    let mut lo = 0.0;
    let mut mag = 1e-6;
    let mut hi = None;
    while mag <= 1e6 {
        if unstable(sign * mag) {
            hi = Some(mag);
            break;
        }
        lo = mag;
        mag *= 1.25;
    }
    let mut hi = hi?;
    while hi - lo > 1e-10 * hi {
        let mid = 0.5 * (lo + hi);
        if unstable(sign * mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let k = sign * hi;
    let omega = worst_oscillation(&closed(a, b, c, tau_s, k)).map_or(0.0, |w| w.1);
    (omega > 0.0).then(|| Ultimate { gain: k, period_s: 2.0 * std::f64::consts::PI / omega })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 1 / (s + 1)^3: K_u = 8, omega_u = sqrt(3).
    #[test]
    fn third_order_lag_has_the_textbook_ultimate_point() {
        let a = DMatrix::from_row_slice(3, 3, &[-1.0, 0.0, 0.0, 1.0, -1.0, 0.0, 0.0, 1.0, -1.0]);
        let u = ultimate(&a, &[1.0, 0.0, 0.0], &[0.0, 0.0, 1.0], 0.0).unwrap();
        assert!((u.gain - 8.0).abs() < 1e-6, "{u:?}");
        assert!((u.period_s - 2.0 * std::f64::consts::PI / 3f64.sqrt()).abs() < 1e-6);
        // The same plant as a second-order lag behind an actuator of tau = 1 s.
        let a2 = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 1.0, -1.0]);
        let u2 = ultimate(&a2, &[1.0, 0.0], &[0.0, 1.0], 1.0).unwrap();
        assert!((u2.gain - u.gain).abs() < 1e-6 && (u2.period_s - u.period_s).abs() < 1e-6);
        // A first-order plant never oscillates: no ultimate point; a negative plant gain flips
        // the sign of K_u.
        assert!(ultimate(&DMatrix::from_element(1, 1, -1.0), &[1.0], &[1.0], 0.0).is_none());
        let neg = ultimate(&a, &[-1.0, 0.0, 0.0], &[0.0, 0.0, 1.0], 0.0).unwrap();
        assert!((neg.gain + 8.0).abs() < 1e-6);
        let r = rules(&u);
        assert!((r[1].1.kp - 3.6).abs() < 1e-8);
        assert!((r[2].1.kd - 4.8 * u.period_s / 8.0).abs() < 1e-8);
    }
}
