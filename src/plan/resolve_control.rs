//! Validation of the `control:` block into a [`ControlLaw`] (SI units). Errors name the path
//! (`control.pid[2].kp`, `control.feedback.aileron.phi_rad`, `control.actuators.elevator`).

use super::resolve::{Invalid, bad, check, non_negative, positive};
use crate::sim::control::{Actuator, ControlLaw, Measure, Mixer, PidLoop, PidOutput, STATE_NAMES};
use crate::spec::control::ControlSpec;

/// The control law of `c` for a vehicle whose controls the channels reach through `mixer`
/// (aircraft: direct; canards: roll, pitch, yaw, squeeze).
pub fn resolve_control(c: &ControlSpec, mixer: Mixer) -> Result<ControlLaw, Invalid> {
    let names = mixer.channel_names();
    let channel = |path: &str, name: &str| -> Result<usize, Invalid> {
        names.iter().position(|c| *c == name).map_or_else(
            || bad(path, format!("unknown control channel `{name}` (one of {})", names.join(", "))),
            Ok,
        )
    };
    let is_throttle = |i: usize| mixer == Mixer::Direct && i == 3;
    let rate = positive("control.sample_rate_hz", c.sample_rate_hz)?;
    let mut feedback = Vec::new();
    for (ch, row) in &c.feedback {
        let path = format!("control.feedback.{ch}");
        let i = channel(&path, ch)?;
        for (state, gain) in row {
            let p = format!("{path}.{state}");
            let Some(s) = STATE_NAMES.iter().position(|n| n == state) else {
                return bad(&p, format!("unknown state `{state}` (one of {})", STATE_NAMES.join(", ")));
            };
            feedback.push((i, s, check(&p, *gain, true, "finite")?));
        }
    }
    let mut pids = Vec::new();
    for (j, p) in c.pid.iter().enumerate() {
        let at = |k: &str| format!("control.pid[{j}].{k}");
        if c.pid[..j].iter().any(|o| o.name == p.name) {
            return bad(&at("name"), format!("duplicate loop name `{}`", p.name));
        }
        let measure = Measure::from_name(&p.measure).map_or_else(
            || bad(&at("measure"), format!("unknown measure `{}` (a state name or airspeed_mps)", p.measure)),
            Ok,
        )?;
        let output = match (&p.output, &p.output_to) {
            (Some(ch), None) => PidOutput::Channel(channel(&at("output"), ch)?),
            (None, Some(name)) => match c.pid.iter().position(|o| &o.name == name) {
                Some(l) if l > j => PidOutput::Loop(l),
                Some(_) => return bad(&at("output_to"), format!("loop `{name}` must come after this one")),
                None => return bad(&at("output_to"), format!("no loop named `{name}`")),
            },
            _ => return bad(&at("output"), "give exactly one of output (a channel) and output_to (a loop)"),
        };
        let output_min = p.output_min.unwrap_or(f64::NEG_INFINITY);
        let output_max = p.output_max.unwrap_or(f64::INFINITY);
        if output_min.is_nan() || output_max.is_nan() || output_min >= output_max {
            return bad(
                &at("output_min"),
                format!("must be below output_max ({output_min} vs {output_max})"),
            );
        }
        let step = match &p.step {
            Some(s) => Some((
                non_negative(&at("step.time_s"), s.time_s)?,
                check(&at("step.size"), s.size, true, "finite")?,
            )),
            None => None,
        };
        pids.push(PidLoop {
            measure,
            output,
            kp: check(&at("kp"), p.kp, true, "finite")?,
            ki: check(&at("ki"), p.ki, true, "finite")?,
            kd: check(&at("kd"), p.kd, true, "finite")?,
            derivative_filter_s: non_negative(&at("derivative_filter_s"), p.derivative_filter_s)?,
            output_min,
            output_max,
            setpoint: p.setpoint.map(|v| check(&at("setpoint"), v, true, "finite")).transpose()?,
            step,
        });
    }
    let mut actuators = [None; 4];
    for (ch, a) in &c.actuators {
        let path = format!("control.actuators.{ch}");
        let i = channel(&path, ch)?;
        let throttle = is_throttle(i);
        let (surface_keys, throttle_keys) = (
            a.rate_limit_dps.is_some() || a.limit_deg.is_some(),
            a.rate_limit_per_s.is_some() || a.min.is_some() || a.max.is_some(),
        );
        if throttle && surface_keys {
            return bad(&path, "the throttle takes rate_limit_per_s, min and max (not _deg limits)");
        }
        if !throttle && throttle_keys {
            return bad(
                &path,
                "a surface takes rate_limit_dps and limit_deg (not min, max, rate_limit_per_s)",
            );
        }
        let tau = non_negative(&format!("{path}.time_constant_s"), a.time_constant_s)?;
        let act = if throttle {
            let min = a.min.unwrap_or(0.0);
            let max = a.max.unwrap_or(1.0);
            if !(min.is_finite() && max.is_finite() && min < max) {
                return bad(&format!("{path}.min"), format!("must be finite and below max ({min} vs {max})"));
            }
            let rate =
                a.rate_limit_per_s.map(|r| positive(&format!("{path}.rate_limit_per_s"), r)).transpose()?;
            Actuator { time_constant_s: tau, rate_max_per_s: rate.unwrap_or(f64::INFINITY), min, max }
        } else {
            let lim = a.limit_deg.map(|l| positive(&format!("{path}.limit_deg"), l)).transpose()?;
            let rate =
                a.rate_limit_dps.map(|r| positive(&format!("{path}.rate_limit_dps"), r)).transpose()?;
            let lim = lim.map_or(f64::INFINITY, f64::to_radians);
            Actuator {
                time_constant_s: tau,
                rate_max_per_s: rate.map_or(f64::INFINITY, f64::to_radians),
                min: -lim,
                max: lim,
            }
        };
        actuators[i] = Some(act);
    }
    Ok(ControlLaw { sample_s: 1.0 / rate, feedback, pids, actuators, mixer, reference: None })
}
