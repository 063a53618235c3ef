//! Raw serde types of the campaign's `control:` block: the flight computer of a 6-DOF aircraft
//! or canard body of revolution (state feedback about trim, PID loops, actuators; see
//! [`crate::sim::control`]). Values are
//! SI (gains in control units per SI unit of the state: rad per rad, rad per rad/s, throttle per
//! m/s), angles of the actuator limits in degrees (`_deg`). Unknown keys are rejected.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

fn default_rate_hz() -> f64 {
    100.0
}

/// The `control:` block.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlSpec {
    /// Sample rate of the flight computer, Hz.
    #[serde(default = "default_rate_hz")]
    pub sample_rate_hz: f64,
    /// State feedback gains K: channel (elevator, aileron, rudder, throttle) to state name (of
    /// the linear models: `phi_rad`, `r_radps`, ...) to gain; delta = delta_trim - K (x - x_ref).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub feedback: BTreeMap<String, BTreeMap<String, f64>>,
    /// PID loops, evaluated in order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub pid: Vec<PidSpec>,
    /// Actuators by channel name.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub actuators: BTreeMap<String, ActuatorSpec>,
}

/// One PID loop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PidSpec {
    /// A name (for `output_to` of an outer loop).
    pub name: String,
    /// The measured variable: a state name (`q_radps`, `theta_rad`, `alt_m`, `psi_rad`,
    /// `phi_rad`, `p_radps`, `r_radps`, ...) or `airspeed_mps`.
    pub measure: String,
    /// The control channel the output is added to.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub output: Option<String>,
    /// The later loop whose set point the output is added to (a cascade).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub output_to: Option<String>,
    /// Proportional gain.
    #[serde(default)]
    pub kp: f64,
    /// Integral gain, per s.
    #[serde(default)]
    pub ki: f64,
    /// Derivative gain, s.
    #[serde(default)]
    pub kd: f64,
    /// Time constant of the low-pass filter of the derivative, s (0: none).
    #[serde(default)]
    pub derivative_filter_s: f64,
    /// Lower limit of the output (an increment), SI units of the output.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub output_min: Option<f64>,
    /// Upper limit of the output.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub output_max: Option<f64>,
    /// Base set point in the SI unit of the measure (none: the value at t = 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub setpoint: Option<f64>,
    /// A step of the set point.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step: Option<StepSpec>,
}

/// A set-point step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepSpec {
    /// When, s.
    pub time_s: f64,
    /// Size, SI unit of the measure.
    pub size: f64,
}

/// An actuator: first-order lag with rate and position limits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorSpec {
    /// Time constant, s (0: no lag).
    #[serde(default)]
    pub time_constant_s: f64,
    /// Rate limit of a surface, deg/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate_limit_dps: Option<f64>,
    /// Symmetric position limit of a surface, deg.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limit_deg: Option<f64>,
    /// Rate limit of the throttle, per s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate_limit_per_s: Option<f64>,
    /// Throttle range lower end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    /// Throttle range upper end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
}
