//! Trajectory simulation: resolved run inputs in, summary metrics and time history out.
//!
//! Everything here is pure: a run is a function of its [`RunInputs`] (already sampled and
//! validated by [`crate::plan`]). A run that cannot complete (non-finite state, time budget
//! exhausted) returns a [`SimFailure`], which the executor records as a failed row.
//!
//! Frames: flat, non-rotating Earth (the seeds' default frame, NASA RP-1207 §2); position is
//! NED relative to the launch point (north, east, down, m), velocity is over the ground in
//! NED (m/s). Altitude is `launch.alt_m - pos_d_m` above mean sea level.

pub mod integrator;
pub mod ode;
pub mod point_mass;

pub use point_mass::simulate;

use crate::atmosphere::Atmosphere;
use crate::table::Table1;
use crate::wind::WindField;

/// WGS-84 semi-major axis, m.
pub const WGS84_A_M: f64 = 6_378_137.0;
/// WGS-84 first eccentricity squared.
pub const WGS84_E2: f64 = 6.694_379_990_14e-3;
/// Mean Earth radius (IUGG R1), m, for inverse-square gravity.
pub const EARTH_MEAN_RADIUS_M: f64 = 6_371_008.8;

/// WGS-84 normal gravity on the ellipsoid at geodetic latitude `lat_rad` (Somigliana formula,
/// NIMA TR8350.2 eq. 4-1), m/s².
#[must_use]
pub fn wgs84_normal_gravity_mps2(lat_rad: f64) -> f64 {
    let s2 = lat_rad.sin().powi(2);
    9.780_325_335_9 * (1.0 + 1.931_852_652_41e-3 * s2) / (1.0 - WGS84_E2 * s2).sqrt()
}

/// A rocket motor: thrust-time table with impulse and burn-time scale factors.
#[derive(Debug, Clone, PartialEq)]
pub struct Motor {
    /// Nominal thrust against time from ignition.
    pub thrust_n: Table1,
    /// Total impulse multiplier.
    pub impulse_scale: f64,
    /// Burn time multiplier.
    pub burn_time_scale: f64,
    /// Nominal total impulse of the table, N s.
    pub table_impulse_ns: f64,
}

impl Motor {
    /// End of the burn (last time of the table, scaled), s.
    #[must_use]
    pub fn burn_time_s(&self) -> f64 {
        self.thrust_n.x()[self.thrust_n.x().len() - 1] * self.burn_time_scale
    }

    /// Thrust at time `t_s` after ignition, N.
    #[must_use]
    pub fn thrust_at(&self, t_s: f64) -> f64 {
        if t_s < 0.0 || t_s > self.burn_time_s() {
            return 0.0;
        }
        self.impulse_scale / self.burn_time_scale * self.thrust_n.eval(t_s / self.burn_time_scale)
    }

    /// Fraction of the total impulse delivered by time `t_s`, in [0, 1].
    #[must_use]
    pub fn impulse_fraction(&self, t_s: f64) -> f64 {
        (self.thrust_n.integral_to(t_s / self.burn_time_scale) / self.table_impulse_ns).clamp(0.0, 1.0)
    }
}

/// A point-mass vehicle in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    /// Drag reference area, m².
    pub ref_area_m2: f64,
    /// Dry mass, kg.
    pub dry_mass_kg: f64,
    /// Propellant mass, kg.
    pub propellant_mass_kg: f64,
    /// Drag coefficient against Mach.
    pub cd: Table1,
    /// Drag coefficient multiplier.
    pub cd_scale: f64,
    /// Motor, if any.
    pub motor: Option<Motor>,
}

impl Vehicle {
    /// Mass at time `t_s`: propellant is expended in proportion to delivered impulse, kg.
    #[must_use]
    pub fn mass_kg(&self, t_s: f64) -> f64 {
        match &self.motor {
            Some(m) => self.dry_mass_kg + self.propellant_mass_kg * (1.0 - m.impulse_fraction(t_s)),
            None => self.dry_mass_kg + self.propellant_mass_kg,
        }
    }
}

/// Launch conditions in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Launch {
    /// Site geodetic latitude, rad.
    pub lat_rad: f64,
    /// Site longitude, rad.
    pub lon_rad: f64,
    /// Site altitude above mean sea level, m.
    pub alt_m: f64,
    /// Initial velocity over the ground, NED, m/s.
    pub vel_ned_mps: [f64; 3],
    /// Unit launch direction (the rail), NED.
    pub dir_ned: [f64; 3],
    /// Downrange azimuth, rad clockwise from north.
    pub azimuth_rad: f64,
    /// Rail length, m (0: no rail).
    pub rail_length_m: f64,
}

/// Gravity model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Gravity {
    /// The same gravity at every altitude, m/s².
    Constant {
        /// Gravity, m/s².
        g_mps2: f64,
    },
    /// Inverse-square decrease with altitude above the site's sea level.
    InverseSquare {
        /// Gravity at mean sea level, m/s².
        g0_mps2: f64,
    },
}

impl Gravity {
    /// Gravity (positive down) at altitude `alt_m` above mean sea level, m/s².
    #[must_use]
    pub fn at(&self, alt_m: f64) -> f64 {
        match *self {
            Gravity::Constant { g_mps2 } => g_mps2,
            Gravity::InverseSquare { g0_mps2 } => {
                let r = EARTH_MEAN_RADIUS_M / (EARTH_MEAN_RADIUS_M + alt_m);
                g0_mps2 * r * r
            }
        }
    }
}

/// Events that end a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Termination {
    /// Ground-impact altitude above mean sea level, m.
    pub ground_alt_m: f64,
    /// End at apogee.
    pub at_apogee: bool,
    /// End at this time, s.
    pub time_s: Option<f64>,
}

/// Everything one run needs, validated and in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct RunInputs {
    /// Vehicle.
    pub vehicle: Vehicle,
    /// Launch conditions.
    pub launch: Launch,
    /// Atmosphere.
    pub atmosphere: Atmosphere,
    /// Gravity.
    pub gravity: Gravity,
    /// Wind.
    pub wind: WindField,
    /// Fixed RK4 step, s.
    pub dt_s: f64,
    /// Time budget, s.
    pub max_time_s: f64,
    /// Termination events.
    pub termination: Termination,
    /// Trajectory sampling interval, s (None: no time history).
    pub trajectory_every_s: Option<f64>,
    /// Campaign seed, for the run's random streams (turbulence).
    pub seed: u64,
    /// Run index, for the run's random streams.
    pub run_index: u64,
}

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndEvent {
    /// Ground impact.
    Ground,
    /// Apogee (with `termination.at_apogee`).
    Apogee,
    /// The termination time.
    Time,
}

impl EndEvent {
    /// Name written to the `end_event` column.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            EndEvent::Ground => "ground",
            EndEvent::Apogee => "apogee",
            EndEvent::Time => "time",
        }
    }
}

/// Names of the summary metric columns, in the order of [`Summary::values`].
pub const SUMMARY_COLUMNS: [&str; 22] = [
    "flight_time_s",
    "apogee_alt_m",
    "apogee_t_s",
    "apogee_downrange_m",
    "burnout_t_s",
    "burnout_alt_m",
    "burnout_speed_mps",
    "rail_exit_t_s",
    "rail_exit_speed_mps",
    "impact_n_m",
    "impact_e_m",
    "impact_downrange_m",
    "impact_crossrange_m",
    "impact_range_m",
    "impact_lat_deg",
    "impact_lon_deg",
    "impact_speed_mps",
    "impact_angle_deg",
    "max_speed_mps",
    "max_mach",
    "max_qbar_pa",
    "max_accel_mps2",
];

/// Summary metrics of one run. `None` where a metric does not apply (no impact when the run
/// ends at apogee, no burnout without a motor).
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// The event that ended the run.
    pub end_event: EndEvent,
    /// Time of the end event, s.
    pub flight_time_s: f64,
    /// Highest altitude above mean sea level, m.
    pub apogee_alt_m: f64,
    /// Time of apogee, s.
    pub apogee_t_s: f64,
    /// Downrange distance at apogee, m.
    pub apogee_downrange_m: f64,
    /// Motor burnout time, s.
    pub burnout_t_s: Option<f64>,
    /// Altitude at burnout, m.
    pub burnout_alt_m: Option<f64>,
    /// Speed over the ground at burnout, m/s.
    pub burnout_speed_mps: Option<f64>,
    /// Time of leaving the rail, s.
    pub rail_exit_t_s: Option<f64>,
    /// Speed at rail exit, m/s.
    pub rail_exit_speed_mps: Option<f64>,
    /// Impact point north of the launch point, m.
    pub impact_n_m: Option<f64>,
    /// Impact point east of the launch point, m.
    pub impact_e_m: Option<f64>,
    /// Impact distance along the launch azimuth, m.
    pub impact_downrange_m: Option<f64>,
    /// Impact distance to the right of the launch azimuth, m.
    pub impact_crossrange_m: Option<f64>,
    /// Horizontal distance from launch to impact, m.
    pub impact_range_m: Option<f64>,
    /// Impact latitude (local tangent plane mapped with WGS-84 radii of curvature), deg.
    pub impact_lat_deg: Option<f64>,
    /// Impact longitude, deg.
    pub impact_lon_deg: Option<f64>,
    /// Speed over the ground at impact, m/s.
    pub impact_speed_mps: Option<f64>,
    /// Flight-path angle below the horizontal at impact, deg.
    pub impact_angle_deg: Option<f64>,
    /// Highest speed over the ground, m/s.
    pub max_speed_mps: f64,
    /// Highest Mach number.
    pub max_mach: f64,
    /// Highest dynamic pressure, Pa.
    pub max_qbar_pa: f64,
    /// Highest specific force (what an accelerometer reads), m/s².
    pub max_accel_mps2: f64,
    /// Integration steps taken.
    pub steps: u64,
}

impl Summary {
    /// Metric values in the order of [`SUMMARY_COLUMNS`] (`steps` and `end_event` are
    /// columns of their own).
    #[must_use]
    pub fn values(&self) -> [Option<f64>; 22] {
        [
            Some(self.flight_time_s),
            Some(self.apogee_alt_m),
            Some(self.apogee_t_s),
            Some(self.apogee_downrange_m),
            self.burnout_t_s,
            self.burnout_alt_m,
            self.burnout_speed_mps,
            self.rail_exit_t_s,
            self.rail_exit_speed_mps,
            self.impact_n_m,
            self.impact_e_m,
            self.impact_downrange_m,
            self.impact_crossrange_m,
            self.impact_range_m,
            self.impact_lat_deg,
            self.impact_lon_deg,
            self.impact_speed_mps,
            self.impact_angle_deg,
            Some(self.max_speed_mps),
            Some(self.max_mach),
            Some(self.max_qbar_pa),
            Some(self.max_accel_mps2),
        ]
    }
}

/// Names of the trajectory columns (after `run_index`), in the order of
/// [`TrajectoryPoint::values`].
pub const TRAJECTORY_COLUMNS: [&str; 11] = [
    "t_s",
    "pos_n_m",
    "pos_e_m",
    "alt_m",
    "vel_n_mps",
    "vel_e_mps",
    "vel_d_mps",
    "mach",
    "qbar_pa",
    "mass_kg",
    "accel_mps2",
];

/// One sample of a time history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectoryPoint {
    /// Time since launch, s.
    pub t_s: f64,
    /// Position north of the launch point, m.
    pub pos_n_m: f64,
    /// Position east of the launch point, m.
    pub pos_e_m: f64,
    /// Altitude above mean sea level, m.
    pub alt_m: f64,
    /// Velocity north, m/s.
    pub vel_n_mps: f64,
    /// Velocity east, m/s.
    pub vel_e_mps: f64,
    /// Velocity down, m/s.
    pub vel_d_mps: f64,
    /// Mach number.
    pub mach: f64,
    /// Dynamic pressure, Pa.
    pub qbar_pa: f64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Specific force magnitude, m/s².
    pub accel_mps2: f64,
}

impl TrajectoryPoint {
    /// Values in the order of [`TRAJECTORY_COLUMNS`].
    #[must_use]
    pub fn values(&self) -> [f64; 11] {
        [
            self.t_s,
            self.pos_n_m,
            self.pos_e_m,
            self.alt_m,
            self.vel_n_mps,
            self.vel_e_mps,
            self.vel_d_mps,
            self.mach,
            self.qbar_pa,
            self.mass_kg,
            self.accel_mps2,
        ]
    }
}

/// The result of a successful run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutput {
    /// Summary metrics.
    pub summary: Summary,
    /// Time history (empty unless requested).
    pub trajectory: Vec<TrajectoryPoint>,
}

/// Why a run failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct SimFailure {
    /// Human-readable reason, written to the `message` column.
    pub message: String,
}
