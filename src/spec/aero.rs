//! Raw aerodynamic model specs of the 6-DOF vehicle: the YAML schema of `vehicle.aero`, one to
//! one.
//!
//! No unit conversion or semantic check happens here; [`crate::plan::resolve_aero`] validates a
//! spec into a [`crate::aero::Aero`] model in SI units (angles in rad) and names the spec path
//! of every invalid value.
//!
//! Conventions (see [`crate::aero`] for the equations): body axes x forward, y right, z down;
//! angle of attack alpha = atan2(w, u), sideslip beta = asin(v / V); coefficients and
//! derivatives are per rad, rate derivatives are taken with respect to the non-dimensional rates
//! p l / (2 V) (l the reference length of that axis); control deflections are in degrees at this
//! edge (`_deg`), throttle is a fraction 0..1.
//!
//! [`AeroSpec`] and [`PropulsionSpec`] are tagged by `model` (`none`, `axisymmetric`,
//! `aircraft`; the propulsion models), and a coefficient or control value is either a number or
//! a table. Serde's derived internally tagged and untagged enums buffer their input, which
//! loses the YAML location of an error inside them; these enums deserialize by hand instead
//! (the visitors at the end of this file), without buffering: a number, list or mapping is told
//! apart by its kind, and the tagged mapping is read straight into its variant when `model` is
//! its first key. Then an error inside `vehicle.aero` reports the line and column of the
//! offending key or value. A mapping whose `model` comes later is buffered (as a JSON value)
//! and its errors carry no location (the message says so and names the key or value).

use serde::{Deserialize, Serialize};

fn one() -> f64 {
    1.0
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// Aerodynamic model of a 6-DOF vehicle, tagged by `model`.
///
/// ```yaml
/// aero:
///   model: none          # no aerodynamic force or moment (NESC case 02)
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "model", rename_all = "snake_case")]
pub enum AeroSpec {
    /// No aerodynamic force or moment.
    None(NoAeroSpec),
    /// Body of revolution with Mach-dependent derivatives (seed 003 classic model).
    Axisymmetric(AxisymmetricSpec),
    /// Stability-and-control-derivative aircraft (seeds 001, 002; Beard and McLain ch. 4).
    Aircraft(AircraftSpec),
}

/// `model: none` takes no other key.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoAeroSpec {}

/// A coefficient: one number at every Mach number, or one value per entry of the model's
/// `mach` grid.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum MachCoefSpec {
    /// The same value at every Mach number.
    Const(f64),
    /// Values at the Mach numbers of `mach`, interpolated linearly and held at the end values
    /// outside the grid.
    Table(Vec<f64>),
}

impl Default for MachCoefSpec {
    fn default() -> Self {
        Self::Const(0.0)
    }
}

/// Axisymmetric (missile, projectile) model: the "classic" model of seed 003 (Sahbon and
/// Welcer, Aerospace 11(3) 189, 2024, eqs. 12-19) in total-angle-of-attack form.
///
/// Every coefficient is per rad and either a number or a list on the `mach` grid. The damping
/// derivatives are per unit of q d / (2 V). Canard derivatives are per canard; canards 1 and 3
/// act in pitch (nose-up command: delta_3 = -delta_1 > 0), 2 and 4 in yaw (nose-right command:
/// delta_4 = -delta_2 > 0), all four with one sign in roll.
///
/// The seed-003 projectile (abridged: the lists have one value per Mach number):
///
/// ```yaml
/// aero:
///   model: axisymmetric
///   ref_length_m: 0.122            # reference area pi d^2 / 4 = 0.011690 m^2
///   mach: [0.2, 0.4, 0.6]
///   cd0: [0.388, 0.334, 0.320]
///   cl_alpha_per_rad: [21.181, 21.475, 22.129]
///   cm_alpha_per_rad: [-124.737, -125.694, -128.947]
///   cm_q_per_rad: [-789.640, -775.414, -760.700]
///   cm_alphadot_per_rad: [-789.640, -775.414, -760.700]
///   cd_delta_per_rad: [0.321, 0.330, 0.347]
///   cl_delta_per_rad: [1.814, 1.839, 1.880]
///   cell_delta_per_rad: [0.932, 0.945, 0.966]
///   cm_delta_per_rad: [14.365, 14.565, 14.888]
///   controls:
///     canards_deg: [0, 0, 0, 0]
/// ```
///
/// The NESC sphere (TM-2015-218675): constant drag only.
///
/// ```yaml
/// aero:
///   model: axisymmetric
///   ref_length_m: 0.1524           # 6 in: S = 0.01824147 m^2
///   cd0: 0.1
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisymmetricSpec {
    /// Reference length d (the diameter): the moment reference length and the length of the
    /// non-dimensional rates q d / (2 V).
    pub ref_length_m: f64,
    /// Reference area; default pi d^2 / 4.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ref_area_m2: Option<f64>,
    /// Lower bound of the airspeed in the non-dimensional rates q d / (2 V) (the dynamic
    /// pressure uses the true airspeed); default 0.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub min_airspeed_mps: f64,
    /// Mach grid of the tabulated coefficients, strictly increasing, >= 0; required when any
    /// coefficient is a list. Coefficients are held at the end values outside the grid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mach: Option<Vec<f64>>,
    /// Zero-lift drag coefficient C_D0.
    pub cd0: MachCoefSpec,
    /// Lift-curve slope C_L_alpha; the side-force slope is C_Y_beta = -C_L_alpha. Default 0.
    #[serde(default)]
    pub cl_alpha_per_rad: MachCoefSpec,
    /// Static pitching-moment slope C_m_alpha (< 0: statically stable); the yawing-moment
    /// slope is C_n_beta = -C_m_alpha. Default 0.
    #[serde(default)]
    pub cm_alpha_per_rad: MachCoefSpec,
    /// Pitch damping C_m_q per unit q d / (2 V) (< 0: damped); also the yaw damping C_n_r.
    /// Default 0.
    #[serde(default)]
    pub cm_q_per_rad: MachCoefSpec,
    /// C_m_alphadot per unit alphadot d / (2 V) (also -C_n_betadot), applied with alphadot = q
    /// and betadot = -r, i.e. added to `cm_q_per_rad`. Default 0.
    #[serde(default)]
    pub cm_alphadot_per_rad: MachCoefSpec,
    /// Roll damping C_l_p per unit p d / (2 V) (seed 003 has none). Default 0.
    #[serde(default)]
    pub cell_p_per_rad: MachCoefSpec,
    /// Drag per canard deflection: C_D += C_D_delta sum |delta_i|. Default 0.
    #[serde(default)]
    pub cd_delta_per_rad: MachCoefSpec,
    /// Lift (and side force) per canard: C_L += C_L_delta (delta_3 - delta_1),
    /// C_Y += C_L_delta (delta_4 - delta_2). Default 0.
    #[serde(default)]
    pub cl_delta_per_rad: MachCoefSpec,
    /// Rolling moment per canard: C_l += C_l_delta sum delta_i. Default 0.
    #[serde(default)]
    pub cell_delta_per_rad: MachCoefSpec,
    /// Pitching (and yawing) moment per canard: C_m += C_m_delta (delta_3 - delta_1),
    /// C_n += C_m_delta (delta_4 - delta_2). Default 0.
    #[serde(default)]
    pub cm_delta_per_rad: MachCoefSpec,
    /// Induced-drag factor k: C_D += k C_L_total^2 (the seed's 1 / (pi e Lambda)). Default 0.
    #[serde(default)]
    pub cd_induced_k: MachCoefSpec,
    /// Multiplier of the whole drag coefficient (for dispersions).
    #[serde(default = "one")]
    pub cd_scale: f64,
    /// Multiplier of C_L_alpha (and so C_Y_beta).
    #[serde(default = "one")]
    pub cl_alpha_scale: f64,
    /// Multiplier of C_m_alpha (and so C_n_beta).
    #[serde(default = "one")]
    pub cm_alpha_scale: f64,
    /// Multiplier of the pitch and yaw damping C_m_q + C_m_alphadot.
    #[serde(default = "one")]
    pub cm_q_scale: f64,
    /// Canard deflections; default all zero. Only `canards_deg` applies.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controls: Option<ControlsSpec>,
}

/// Aircraft stability-and-control-derivative model (seeds 001 and 002; Beard and McLain, Small
/// Unmanned Aircraft, 2012, ch. 4).
///
/// Lift and drag act in stability axes; side force and moments in body axes. Every
/// coefficient is per rad (of alpha, beta, deflection, or of the non-dimensional rates
/// p b / (2 V), q c / (2 V), r b / (2 V)) and defaults to 0. `alpha_dot` derivatives are not
/// modelled.
///
/// The Aerosonde, Beard and McLain first printing (set (a) of vehicles.md §3.1; abridged):
///
/// ```yaml
/// aero:
///   model: aircraft
///   ref_area_m2: 0.55
///   span_m: 2.8956
///   chord_m: 0.18994
///   cl0: 0.28
///   cl_alpha_per_rad: 3.45
///   cl_de_per_rad: -0.36
///   stall: { blend_rate_per_rad: 50, alpha0_deg: 27.0 }
///   drag_polar: { cd_p: 0.0437, oswald_efficiency: 0.9 }
///   cy_beta_per_rad: -0.98
///   cy_dr_per_rad: -0.17
///   cell_beta_per_rad: -0.12
///   cell_p_per_rad: -0.26
///   cell_r_per_rad: 0.14
///   cell_da_per_rad: 0.08
///   cell_dr_per_rad: 0.105
///   cm0: -0.02338
///   cm_alpha_per_rad: -0.38
///   cm_q_per_rad: -3.6
///   cm_de_per_rad: -0.5
///   cn_beta_per_rad: 0.25
///   cn_p_per_rad: 0.022
///   cn_r_per_rad: -0.35
///   cn_da_per_rad: 0.06
///   cn_dr_per_rad: -0.032
///   propulsion: { model: beard_propeller, prop_area_m2: 0.2027, c_prop: 1.0, k_motor: 80 }
///   controls: { elevator_deg: -5.0, throttle: 0.6 }
/// ```
///
/// The NESC brick of case 03 (rate damping only):
///
/// ```yaml
/// aero:
///   model: aircraft
///   ref_area_m2: 0.020645      # 0.22222 ft^2
///   span_m: 0.101599           # 0.33333 ft
///   chord_m: 0.203201          # 0.66667 ft
///   min_airspeed_mps: 0.1524   # 0.5 ft/s
///   cell_p_per_rad: -1.0
///   cm_q_per_rad: -1.0
///   cn_r_per_rad: -1.0
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AircraftSpec {
    /// Wing reference area S.
    pub ref_area_m2: f64,
    /// Span b: lateral moment reference length, and of p b / (2 V), r b / (2 V).
    pub span_m: f64,
    /// Mean aerodynamic chord c: pitching-moment reference length, and of q c / (2 V).
    pub chord_m: f64,
    /// Lower bound of the airspeed in the non-dimensional rates (the dynamic pressure uses the
    /// true airspeed); default 0. NESC uses 0.5 ft/s = 0.1524 m/s.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub min_airspeed_mps: f64,
    /// Lift coefficient at alpha = 0, C_L0.
    #[serde(default)]
    pub cl0: f64,
    /// Lift-curve slope C_L_alpha.
    #[serde(default)]
    pub cl_alpha_per_rad: f64,
    /// C_L_q.
    #[serde(default)]
    pub cl_q_per_rad: f64,
    /// C_L_delta_e.
    #[serde(default)]
    pub cl_de_per_rad: f64,
    /// Beard's stall blending of C_L0 + C_L_alpha alpha into flat-plate lift; absent: linear.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stall: Option<StallSpec>,
    /// Linear drag C_D0 (with `cd_alpha_per_rad`); must be 0 with `drag_polar`.
    #[serde(default)]
    pub cd0: f64,
    /// Linear drag slope C_D_alpha; must be 0 with `drag_polar`.
    #[serde(default)]
    pub cd_alpha_per_rad: f64,
    /// Drag polar C_D = C_Dp + (C_L0 + C_L_alpha alpha)^2 / (pi e AR), AR = b^2 / S, instead of
    /// the linear C_D0 + C_D_alpha alpha.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drag_polar: Option<DragPolarSpec>,
    /// C_D_q.
    #[serde(default)]
    pub cd_q_per_rad: f64,
    /// C_D_delta_e (applied to delta_e as signed, as in Beard and McLain).
    #[serde(default)]
    pub cd_de_per_rad: f64,
    /// Side force C_Y0.
    #[serde(default)]
    pub cy0: f64,
    /// C_Y_beta.
    #[serde(default)]
    pub cy_beta_per_rad: f64,
    /// C_Y_p.
    #[serde(default)]
    pub cy_p_per_rad: f64,
    /// C_Y_r.
    #[serde(default)]
    pub cy_r_per_rad: f64,
    /// C_Y_delta_a.
    #[serde(default)]
    pub cy_da_per_rad: f64,
    /// C_Y_delta_r.
    #[serde(default)]
    pub cy_dr_per_rad: f64,
    /// Rolling moment C_l0 (Beard's C_ell: "ell" keeps it apart from the lift C_L).
    #[serde(default)]
    pub cell0: f64,
    /// C_l_beta.
    #[serde(default)]
    pub cell_beta_per_rad: f64,
    /// C_l_p.
    #[serde(default)]
    pub cell_p_per_rad: f64,
    /// C_l_r.
    #[serde(default)]
    pub cell_r_per_rad: f64,
    /// C_l_delta_a.
    #[serde(default)]
    pub cell_da_per_rad: f64,
    /// C_l_delta_r.
    #[serde(default)]
    pub cell_dr_per_rad: f64,
    /// Pitching moment C_m0.
    #[serde(default)]
    pub cm0: f64,
    /// C_m_alpha.
    #[serde(default)]
    pub cm_alpha_per_rad: f64,
    /// C_m_q.
    #[serde(default)]
    pub cm_q_per_rad: f64,
    /// C_m_delta_e.
    #[serde(default)]
    pub cm_de_per_rad: f64,
    /// Yawing moment C_n0.
    #[serde(default)]
    pub cn0: f64,
    /// C_n_beta.
    #[serde(default)]
    pub cn_beta_per_rad: f64,
    /// C_n_p.
    #[serde(default)]
    pub cn_p_per_rad: f64,
    /// C_n_r.
    #[serde(default)]
    pub cn_r_per_rad: f64,
    /// C_n_delta_a.
    #[serde(default)]
    pub cn_da_per_rad: f64,
    /// C_n_delta_r.
    #[serde(default)]
    pub cn_dr_per_rad: f64,
    /// Propulsion along body x through the moment reference point; absent: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub propulsion: Option<PropulsionSpec>,
    /// Elevator, aileron, rudder and throttle; default all zero.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controls: Option<ControlsSpec>,
}

/// Beard and McLain's stall blending (eqs. 4.9-4.10):
/// sigma = [1 + e^(-M (a - a0)) + e^(M (a + a0))] / [(1 + e^(-M (a - a0))) (1 + e^(M (a + a0)))],
/// C_L(a) = (1 - sigma)(C_L0 + C_L_alpha a) + sigma 2 sign(a) sin^2 a cos a.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StallSpec {
    /// Transition rate M (per rad of alpha); Beard uses 50.
    pub blend_rate_per_rad: f64,
    /// Stall angle of attack alpha_0 (Beard: 0.4712 rad = 27 deg).
    pub alpha0_deg: f64,
}

/// Parabolic drag polar C_D = C_Dp + (C_L0 + C_L_alpha alpha)^2 / (pi e AR).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DragPolarSpec {
    /// Parasitic drag C_Dp.
    pub cd_p: f64,
    /// Oswald efficiency factor e.
    pub oswald_efficiency: f64,
}

/// Aircraft propulsion, tagged by `model`.
///
/// ```yaml
/// propulsion: { model: beard_propeller, prop_area_m2: 0.2027, c_prop: 1.0, k_motor: 80 }
/// propulsion: { model: throttle_thrust, max_thrust_n: 60, density_exponent: 1.0 }
/// propulsion: { model: motor_propeller, diameter_m: 0.508, max_voltage_v: 44.4,
///               kv_vs_per_rad: 0.065852, kq_nm_per_a: 0.065852, resistance_ohm: 0.042,
///               no_load_current_a: 1.5, c_t: [0.09357, -0.06044, -0.1079],
///               c_q: [0.005230, 0.004970, -0.01664] }
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "model", rename_all = "snake_case")]
pub enum PropulsionSpec {
    /// Beard and McLain's simple propeller (eqs. 4.17-4.18):
    /// F = 1/2 rho S_prop C_prop [(k_motor delta_t)^2 - V^2] along body x, and the torque
    /// -k_Tp (k_Omega delta_t)^2 about body x.
    BeardPropeller(BeardPropellerSpec),
    /// McLain's DC motor and propeller: the propeller speed balances motor and propeller
    /// torque at the voltage max_voltage_v delta_t; thrust and torque coefficients are
    /// quadratic in the advance ratio J = 2 pi V / (Omega D).
    MotorPropeller(MotorPropellerSpec),
    /// T = max_thrust_n delta_t (rho / 1.225)^density_exponent along body x.
    ThrottleThrust(ThrottleThrustSpec),
}

/// Beard and McLain's simple propeller.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeardPropellerSpec {
    /// Propeller disc area S_prop.
    pub prop_area_m2: f64,
    /// Propeller coefficient C_prop.
    pub c_prop: f64,
    /// Motor constant k_motor: the propeller exit speed at full throttle, m/s.
    pub k_motor: f64,
    /// Torque constant k_Tp (N m s^2 / rad^2); default 0.
    #[serde(default)]
    pub k_tp: f64,
    /// Propeller speed at full throttle k_Omega (rad/s); default 0.
    #[serde(default)]
    pub k_omega: f64,
}

/// McLain's DC motor and propeller.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorPropellerSpec {
    /// Propeller diameter D.
    pub diameter_m: f64,
    /// Motor voltage at full throttle V_max (battery voltage).
    pub max_voltage_v: f64,
    /// Back-EMF constant K_V in V s/rad (60 / (2 pi KV_rpm_per_volt)).
    pub kv_vs_per_rad: f64,
    /// Torque constant K_Q in N m/A (equal to K_V in SI units for an ideal motor).
    pub kq_nm_per_a: f64,
    /// Winding resistance R.
    pub resistance_ohm: f64,
    /// No-load current i_0.
    pub no_load_current_a: f64,
    /// Thrust coefficient C_T(J) = c_t[0] + c_t[1] J + c_t[2] J^2.
    pub c_t: [f64; 3],
    /// Torque coefficient C_Q(J) = c_q[0] + c_q[1] J + c_q[2] J^2.
    pub c_q: [f64; 3],
}

/// Thrust proportional to throttle and a power of the density ratio.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThrottleThrustSpec {
    /// Thrust at full throttle and sea-level density 1.225 kg/m^3.
    pub max_thrust_n: f64,
    /// Exponent of rho / 1.225; default 0 (thrust independent of density).
    #[serde(default)]
    pub density_exponent: f64,
}

/// Control positions, fixed or scheduled in time (from the start of the run). Aircraft take
/// `elevator_deg`, `aileron_deg`, `rudder_deg` and `throttle`; axisymmetric vehicles take
/// `canards_deg`. A key not given is 0.
///
/// The derivatives multiply the signed deflections, so the sign convention of a deflection is
/// that of its derivative source (Beard and McLain: positive elevator is trailing edge down,
/// nose-down with C_m_delta_e < 0; canards: see [`AxisymmetricSpec`]).
///
/// ```yaml
/// controls:
///   elevator_deg: -2.5
///   throttle: { t_s: [0, 10, 20], value: [0.5, 0.5, 0.8] }
/// ```
///
/// ```yaml
/// controls:
///   canards_deg: { t_s: [0, 1, 2], value: [[0, 0, 0, 0], [-2, 0, 2, 0], [0, 0, 0, 0]] }
/// ```
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlsSpec {
    /// Elevator delta_e (aircraft).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elevator_deg: Option<ControlValueSpec>,
    /// Aileron delta_a (aircraft).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aileron_deg: Option<ControlValueSpec>,
    /// Rudder delta_r (aircraft).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rudder_deg: Option<ControlValueSpec>,
    /// Throttle delta_t in [0, 1] (aircraft).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub throttle: Option<ControlValueSpec>,
    /// Canard deflections delta_1..delta_4 (axisymmetric).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub canards_deg: Option<CanardsSpec>,
}

/// One control: fixed, or a time schedule.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum ControlValueSpec {
    /// The same value at all times.
    Fixed(f64),
    /// Interpolated linearly in time, held at the end values outside the schedule.
    Schedule(ScheduleSpec),
}

/// A control schedule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScheduleSpec {
    /// Times, strictly increasing (at least 2).
    pub t_s: Vec<f64>,
    /// Values at those times, in the unit of the control.
    pub value: Vec<f64>,
}

/// The four canard deflections: fixed, or a time schedule.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum CanardsSpec {
    /// [delta_1, delta_2, delta_3, delta_4] at all times.
    Fixed([f64; 4]),
    /// Interpolated linearly in time, held at the end values outside the schedule.
    Schedule(CanardScheduleSpec),
}

/// A schedule of the four canard deflections.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CanardScheduleSpec {
    /// Times, strictly increasing (at least 2).
    pub t_s: Vec<f64>,
    /// [delta_1, delta_2, delta_3, delta_4] at those times.
    pub value: Vec<[f64; 4]>,
}

// Deserialization of the tagged and the number-or-table enums without buffering (see the
// module documentation).

use serde::de::value::{MapAccessDeserializer, SeqAccessDeserializer};
use serde::de::{Deserializer, Error as _, MapAccess, SeqAccess, Visitor};
use std::fmt;

/// Reads a mapping tagged by `model` with `variant`, which makes the variant of the model's
/// name from a deserializer of the mapping's other keys: straight from the YAML when `model`
/// is the first key, else from the mapping buffered as a JSON value.
fn tagged_map<'de, A, T>(
    mut map: A,
    variant: impl Fn(&str, MapAccessDeserializer<A>) -> Result<T, A::Error>,
    buffered: impl Fn(&str, serde_json::Value) -> Result<T, serde_json::Error>,
) -> Result<T, A::Error>
where
    A: MapAccess<'de>,
{
    let Some(first) = map.next_key::<String>()? else {
        return Err(A::Error::missing_field("model"));
    };
    if first == "model" {
        let model: String = map.next_value()?;
        return variant(&model, MapAccessDeserializer::new(map));
    }
    let mut rest = serde_json::Map::new();
    rest.insert(first, map.next_value()?);
    while let Some((k, v)) = map.next_entry::<String, serde_json::Value>()? {
        rest.insert(k, v);
    }
    match rest.remove("model") {
        Some(serde_json::Value::String(model)) => {
            buffered(&model, serde_json::Value::Object(rest)).map_err(|e| {
                A::Error::custom(format!(
                    "{e} (in the mapping of `model: {model}`, which is not its first key: with `model` \
                     first the error's line and column are reported)"
                ))
            })
        }
        Some(other) => Err(A::Error::custom(format!("invalid type for `model`: {other}, expected a string"))),
        None => Err(A::Error::missing_field("model")),
    }
}

/// Implements `Deserialize` for `$enum` by a visitor with the given methods, which the
/// deserializer drives through `$drive` (`deserialize_map`, `deserialize_any`).
macro_rules! deserialize_by_visitor {
    ($enum:ident, $expecting:literal, $drive:ident, { $($methods:tt)* }) => {
        impl<'de> Deserialize<'de> for $enum {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                struct V;
                impl<'de> Visitor<'de> for V {
                    type Value = $enum;
                    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                        f.write_str($expecting)
                    }
                    $($methods)*
                }
                d.$drive(V)
            }
        }
    };
}

/// Implements `Deserialize` for an enum tagged by `model` whose variants each hold a struct.
macro_rules! tagged_enum {
    ($enum:ident, $expecting:literal, $($name:literal => $variant:ident($spec:ty)),+ $(,)?) => {
        deserialize_by_visitor!($enum, $expecting, deserialize_map, {
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<$enum, A::Error> {
                const NAMES: &[&str] = &[$($name),+];
                fn pick<'de, E: serde::de::Error, X: Deserializer<'de, Error = E>>(
                    model: &str,
                    x: X,
                ) -> Result<$enum, E> {
                    match model {
                        $($name => <$spec>::deserialize(x).map($enum::$variant),)+
                        other => Err(E::unknown_variant(other, NAMES)),
                    }
                }
                tagged_map(map, pick, pick)
            }
        });
    };
}

tagged_enum!(AeroSpec, "an aerodynamic model: a mapping with `model: none`, `axisymmetric` or `aircraft`",
    "none" => None(NoAeroSpec),
    "axisymmetric" => Axisymmetric(AxisymmetricSpec),
    "aircraft" => Aircraft(AircraftSpec),
);

tagged_enum!(PropulsionSpec, "a propulsion model: a mapping with `model: beard_propeller`, `motor_propeller` or `throttle_thrust`",
    "beard_propeller" => BeardPropeller(BeardPropellerSpec),
    "motor_propeller" => MotorPropeller(MotorPropellerSpec),
    "throttle_thrust" => ThrottleThrust(ThrottleThrustSpec),
);

/// Implements `Deserialize` for an enum that is a number (`num`), a list (`seq`) or a mapping
/// (`map`), told apart by the kind of the YAML value.
macro_rules! number_or_table {
    ($enum:ident, $expecting:literal, $(num => $num:ident,)? $(seq => $seq:ident($seq_ty:ty),)? $(map => $map:ident($map_ty:ty),)?) => {
        deserialize_by_visitor!($enum, $expecting, deserialize_any, {
            $(fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<$enum, E> {
                Ok($enum::$num(v))
            }
            #[allow(clippy::cast_precision_loss)]
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<$enum, E> {
                Ok($enum::$num(v as f64))
            }
            #[allow(clippy::cast_precision_loss)]
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<$enum, E> {
                Ok($enum::$num(v as f64))
            })?
            $(fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<$enum, A::Error> {
                <$seq_ty>::deserialize(SeqAccessDeserializer::new(seq)).map($enum::$seq)
            })?
            $(fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<$enum, A::Error> {
                <$map_ty>::deserialize(MapAccessDeserializer::new(map)).map($enum::$map)
            })?
        });
    };
}

number_or_table!(MachCoefSpec, "a number or a list of numbers (one per `mach` entry)",
    num => Const, seq => Table(Vec<f64>),);
number_or_table!(ControlValueSpec, "a number or a schedule mapping `{ t_s: [...], value: [...] }`",
    num => Fixed, map => Schedule(ScheduleSpec),);
number_or_table!(CanardsSpec,
    "four deflections `[d1, d2, d3, d4]` or a schedule mapping `{ t_s: [...], value: [...] }`",
    seq => Fixed([f64; 4]), map => Schedule(CanardScheduleSpec),);

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(src: &str) -> Result<AeroSpec, serde_saphyr::Error> {
        serde_saphyr::from_str(src)
    }

    fn round_trip(s: &AeroSpec) {
        let json = serde_json::to_value(s).unwrap();
        let back: AeroSpec = serde_json::from_value(json).unwrap();
        assert_eq!(&back, s);
    }

    /// (line, column) of a parse error, 1-based.
    fn error_at(src: &str) -> (String, usize, usize) {
        let e = parse(src).unwrap_err();
        let l = e.location().expect("a location");
        (e.to_string(), l.line() as usize, l.column() as usize)
    }

    #[test]
    fn errors_inside_the_model_keep_their_line() {
        // An unknown key, a wrong type in a Mach list, in a control schedule and in the
        // propulsion: each reported on its own line, not at the `aero` mapping.
        let head = "model: axisymmetric\nref_length_m: 0.122\nmach: [0.2, 0.4]\n";
        let (m, line, _) = error_at(&format!("{head}cd0: [0.3, 0.3]\ncl_alfa_per_rad: 20\n"));
        assert_eq!(line, 5, "{m}");
        assert!(m.contains("cl_alfa_per_rad"), "{m}");
        let (m, line, col) = error_at(&format!("{head}cd0: [0.3, high]\n"));
        assert_eq!((line, col), (4, 12), "{m}");
        let (m, line, _) =
            error_at(&format!("{head}cd0: 0.3\ncontrols:\n  canards_deg: {{ t_s: [0, 1], valu: [] }}\n"));
        assert_eq!(line, 6, "{m}");
        let aircraft =
            "model: aircraft\nref_area_m2: 0.55\npropulsion:\n  model: throttle_thrust\n  max_thrust: 10\n";
        let (m, line, _) = error_at(aircraft);
        assert_eq!(line, 5, "{m}");
        let (m, _, _) = error_at("model: rocket\n");
        assert!(m.contains("rocket") && m.contains("axisymmetric"), "{m}");
        assert!(parse("ref_length_m: 1\n").unwrap_err().to_string().contains("model"));
    }

    #[test]
    fn model_may_come_after_other_keys() {
        let late =
            parse("ref_length_m: 0.1524\ncd0: [0.1, 0.2]\nmach: [1, 2]\nmodel: axisymmetric\n").unwrap();
        let first =
            parse("model: axisymmetric\nref_length_m: 0.1524\ncd0: [0.1, 0.2]\nmach: [1, 2]\n").unwrap();
        assert_eq!(late, first);
        let e = parse("cd0: 0.1\nmodel: none\n").unwrap_err().to_string();
        assert!(e.contains("cd0") && e.contains("not its first key"), "{e}");
    }

    #[test]
    fn parses_none() {
        let s = parse("model: none\n").unwrap();
        assert_eq!(s, AeroSpec::None(NoAeroSpec {}));
        round_trip(&s);
        assert!(parse("model: none\ncd0: 0.1\n").is_err());
    }

    #[test]
    fn parses_axisymmetric() {
        let src = "\
model: axisymmetric
ref_length_m: 0.122
mach: [0.2, 0.4, 0.6]
cd0: [0.388, 0.334, 0.320]
cl_alpha_per_rad: [21.181, 21.475, 22.129]
cm_alpha_per_rad: -125
cm_q_per_rad: [-789.640, -775.414, -760.700]
cd_induced_k: 0.09
cm_q_scale: 1.1
controls:
  canards_deg: { t_s: [0, 1], value: [[0, 0, 0, 0], [-2, 0, 2, 0]] }
";
        let AeroSpec::Axisymmetric(a) = parse(src).unwrap() else { panic!("not axisymmetric") };
        assert_eq!(a.ref_length_m, 0.122);
        assert_eq!(a.mach.as_deref(), Some(&[0.2, 0.4, 0.6][..]));
        assert_eq!(a.cd0, MachCoefSpec::Table(vec![0.388, 0.334, 0.320]));
        assert_eq!(a.cm_alpha_per_rad, MachCoefSpec::Const(-125.0));
        assert_eq!(a.cell_delta_per_rad, MachCoefSpec::Const(0.0));
        assert_eq!((a.cd_scale, a.cm_q_scale), (1.0, 1.1));
        let Some(ControlsSpec { canards_deg: Some(CanardsSpec::Schedule(c)), .. }) = &a.controls else {
            panic!("no canard schedule")
        };
        assert_eq!(c.value[1], [-2.0, 0.0, 2.0, 0.0]);
        round_trip(&AeroSpec::Axisymmetric(a));

        let sphere = parse("model: axisymmetric\nref_length_m: 0.1524\ncd0: 0.1\n").unwrap();
        round_trip(&sphere);
        let fixed =
            parse("model: axisymmetric\nref_length_m: 1\ncd0: 0\ncontrols: {canards_deg: [1, 2, 3, 4]}")
                .unwrap();
        let AeroSpec::Axisymmetric(f) = &fixed else { panic!() };
        assert_eq!(f.controls.as_ref().unwrap().canards_deg, Some(CanardsSpec::Fixed([1.0, 2.0, 3.0, 4.0])));
    }

    #[test]
    fn parses_aircraft() {
        let src = "\
model: aircraft
ref_area_m2: 0.55
span_m: 2.8956
chord_m: 0.18994
cl0: 0.28
cl_alpha_per_rad: 3.45
stall: { blend_rate_per_rad: 50, alpha0_deg: 27 }
drag_polar: { cd_p: 0.0437, oswald_efficiency: 0.9 }
cn_r_per_rad: -0.35
propulsion: { model: beard_propeller, prop_area_m2: 0.2027, c_prop: 1, k_motor: 80 }
controls:
  elevator_deg: -5
  throttle: { t_s: [0, 10], value: [0.5, 0.8] }
";
        let AeroSpec::Aircraft(a) = parse(src).unwrap() else { panic!("not aircraft") };
        assert_eq!(a.cn_r_per_rad, -0.35);
        assert_eq!(a.cm_alpha_per_rad, 0.0);
        assert_eq!(a.stall, Some(StallSpec { blend_rate_per_rad: 50.0, alpha0_deg: 27.0 }));
        assert!(matches!(
            a.propulsion,
            Some(PropulsionSpec::BeardPropeller(BeardPropellerSpec { k_motor: 80.0, k_tp: 0.0, .. }))
        ));
        let c = a.controls.clone().unwrap();
        assert_eq!(c.elevator_deg, Some(ControlValueSpec::Fixed(-5.0)));
        assert_eq!(
            c.throttle,
            Some(ControlValueSpec::Schedule(ScheduleSpec { t_s: vec![0.0, 10.0], value: vec![0.5, 0.8] }))
        );
        round_trip(&AeroSpec::Aircraft(a));
        let simple = "model: aircraft\nref_area_m2: 1\nspan_m: 1\nchord_m: 1\n\
                      propulsion: { model: throttle_thrust, max_thrust_n: 100 }\n";
        round_trip(&parse(simple).unwrap());
    }

    #[test]
    fn rejects_unknown_keys_and_models() {
        let bad = [
            "model: axisymmetric\nref_length_m: 0.1\ncd0: 0.1\ncm_alpha: -3\n",
            "model: aircraft\nref_area_m2: 1\nspan_m: 1\nchord_m: 1\ncl_alpha: 5\n",
            "model: aircraft\nref_area_m2: 1\nspan_m: 1\nchord_m: 1\nstall: {blend_rate_per_rad: 50, alpha0_rad: 0.4}\n",
            "model: aircraft\nref_area_m2: 1\nspan_m: 1\nchord_m: 1\ncontrols: {elevator: 1}\n",
            "model: aircraft\nref_area_m2: 1\nspan_m: 1\nchord_m: 1\n\
             controls: {throttle: {t_s: [0, 1], value: [0, 1], extra: 2}}\n",
            "model: aircraft\nref_area_m2: 1\nspan_m: 1\nchord_m: 1\npropulsion: {model: jet}\n",
            "model: glider\n",
            "ref_length_m: 0.1\ncd0: 0.1\n",
        ];
        for src in bad {
            assert!(parse(src).is_err(), "accepted:\n{src}");
        }
        let e = parse(bad[0]).unwrap_err().to_string();
        assert!(e.contains("cm_alpha"), "{e}");
    }
}
