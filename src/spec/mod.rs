//! Raw campaign types: the YAML schema (v1), one-to-one.
//!
//! These types mirror the campaign file exactly. Unknown keys are rejected
//! (`deny_unknown_fields`), enums are externally tagged or plain strings (serde buffering of
//! untagged or internally tagged enums would lose line and column), and no unit conversion or
//! semantic check happens here: that is the job of [`crate::plan`], which turns a
//! [`CampaignSpec`] into a validated plan in SI units and names the spec path of every invalid
//! value.
//!
//! Units are in the key names. Angles are degrees at this edge (`_deg`); everything else is SI.
//! Wind directions are meteorological "from" azimuths; launch azimuth is clockwise from north;
//! elevation is above the local horizontal.
//!
//! [`parse`] reads a campaign document (YAML errors carry line and column), [`path`] gives the
//! dotted-path syntax shared by `--set`, grids and dispersions, and [`RunDoc`] is the
//! per-run document those paths address.

pub mod aero;
pub mod control;
pub mod path;

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// An error in a campaign document or a `--set` override.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SpecError {
    /// The YAML could not be parsed into the schema. The message holds line, column and a
    /// snippet.
    #[error("{origin}: {message}")]
    Yaml {
        /// The file or other origin of the document.
        origin: String,
        /// The parser's message, with line and column.
        message: String,
        /// 1-based line, when known.
        line: Option<u64>,
        /// 1-based column, when known.
        column: Option<u64>,
    },
    /// A `--set KEY=VALUE` override could not be applied.
    #[error("--set {key}={value}: {message}")]
    Override {
        /// The dotted path.
        key: String,
        /// The value as given.
        value: String,
        /// What went wrong.
        message: String,
    },
}

fn one() -> f64 {
    1.0
}
fn schema_v1() -> u32 {
    1
}
fn default_winds() -> Vec<WindSpec> {
    vec![WindSpec { name: "calm".into(), kind: WindKind::None, ..WindSpec::default() }]
}

/// A whole campaign file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignSpec {
    /// Schema version; only 1 exists.
    #[serde(default = "schema_v1")]
    pub schema_version: u32,
    /// Campaign name: the default output directory is `results/<name>/`.
    pub name: String,
    /// Free text.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Campaign seed of every random stream.
    pub seed: u64,
    /// Monte Carlo samples per grid cell and wind scenario.
    pub runs: u64,
    /// Vehicle model.
    pub model: ModelKind,
    /// The vehicle, inline.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vehicle: Option<VehicleSpec>,
    /// The vehicle, as a path to a YAML file relative to the campaign file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vehicle_file: Option<String>,
    /// Launch or start conditions.
    pub launch: LaunchSpec,
    /// Atmosphere model.
    #[serde(default)]
    pub atmosphere: AtmosphereSpec,
    /// Earth model (shape, rotation, gravitation).
    #[serde(default)]
    pub earth: EarthSpec,
    /// Gravity of the flat Earth.
    #[serde(default)]
    pub gravity: GravitySpec,
    /// Wind scenarios, each crossed with every grid cell.
    #[serde(default = "default_winds")]
    pub winds: Vec<WindSpec>,
    /// Parameter grid axes (full factorial).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub grid: Vec<GridAxisSpec>,
    /// Monte Carlo dispersions.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub dispersions: Vec<DispersionSpec>,
    /// Integrator settings.
    pub integrator: IntegratorSpec,
    /// Termination events.
    #[serde(default)]
    pub termination: TerminationSpec,
    /// Trim every run in steady straight flight before it starts (6-DOF aircraft).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trim: Option<TrimSpec>,
    /// The flight computer: state feedback, PID loops and actuators (6-DOF aircraft or canard body of revolution).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub control: Option<control::ControlSpec>,
    /// What to write.
    #[serde(default)]
    pub output: OutputSpec,
}

/// The dynamics model of every run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelKind {
    /// 3-DOF translational point mass.
    PointMass,
    /// 6-DOF rigid body (needs `vehicle.mass_properties` and `vehicle.aero`).
    SixDof,
}

/// Earth model.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EarthSpec {
    /// Shape.
    #[serde(default)]
    pub model: EarthModelSpec,
    /// Sphere radius; default the mean radius 6 371 008.8 m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_m: Option<f64>,
    /// Gravitational parameter; default WGS-84 3.986004418e14 m^3/s^2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gm_m3ps2: Option<f64>,
    /// Rotation rate about the polar axis; default WGS-84 7.292115e-5 rad/s (0: non-rotating).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega_radps: Option<f64>,
    /// Second zonal harmonic of the ellipsoid's gravitation; default WGS-84 1.08262982e-3.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub j2: Option<f64>,
}

/// Earth shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EarthModelSpec {
    /// Flat and non-rotating, with the `gravity` block's gravity.
    #[default]
    Flat,
    /// Sphere with inverse-square gravitation, rotating unless `omega_radps: 0`.
    Sphere,
    /// WGS-84 ellipsoid, rotating, with J2 gravitation.
    Wgs84,
}

/// A point-mass vehicle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    /// Vehicle name.
    pub name: String,
    /// Free text: provenance and assumptions.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Reference diameter; the reference area is pi d^2 / 4. Give this or `reference_area_m2`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_diameter_m: Option<f64>,
    /// Reference area of the drag coefficient.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_area_m2: Option<f64>,
    /// Mass without propellant.
    pub dry_mass_kg: f64,
    /// Propellant mass, expended in proportion to the delivered impulse.
    #[serde(default)]
    pub propellant_mass_kg: f64,
    /// Drag coefficient table against Mach number (the point-mass model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drag: Option<DragSpec>,
    /// Multiplier of the drag coefficient (for dispersions).
    #[serde(default = "one")]
    pub cd_scale: f64,
    /// Rocket motor, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor: Option<MotorSpec>,
    /// CG and inertia, full and empty (the 6-DOF model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_properties: Option<MassPropertiesSpec>,
    /// Aerodynamic model (the 6-DOF model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aero: Option<aero::AeroSpec>,
}

/// Mass properties of a rigid body in body axes (x forward, y right, z down), positions
/// relative to a structural reference point of the user's choice. Inertia tensors are about
/// the CG, as `[ixx, iyy, izz, ixy, ixz, iyz]` with the products of inertia defined
/// positive, I_xy = integral of x y dm (the tensor is [[ixx, -ixy, -ixz], [-ixy, iyy, -iyz],
/// [-ixz, -iyz, izz]], NASA RP-1207 §2). Between full and empty, values are interpolated
/// linearly in burned propellant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassPropertiesSpec {
    /// CG position with full propellant.
    #[serde(default)]
    pub cg_full_m: [f64; 3],
    /// CG position after burnout; default: the full one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cg_empty_m: Option<[f64; 3]>,
    /// Inertia about the CG with full propellant.
    pub inertia_full_kgm2: [f64; 6],
    /// Inertia about the CG after burnout; default: the full one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia_empty_kgm2: Option<[f64; 6]>,
    /// Point about which the aerodynamic moments are given; default: the full CG.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub moment_reference_m: Option<[f64; 3]>,
}

/// Drag coefficient against Mach number (zero-lift drag along the air-relative velocity).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DragSpec {
    /// Mach numbers, strictly increasing.
    pub mach: Vec<f64>,
    /// Drag coefficients.
    pub cd: Vec<f64>,
}

/// A thrust-time table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorSpec {
    /// Times from ignition, strictly increasing, starting at 0.
    pub t_s: Vec<f64>,
    /// Thrust at those times; zero after the last time.
    pub thrust_n: Vec<f64>,
    /// Multiplier of the total impulse (thrust scaled at the same burn time).
    #[serde(default = "one")]
    pub impulse_scale: f64,
    /// Multiplier of the burn time (thrust divided by it, so the impulse is unchanged).
    #[serde(default = "one")]
    pub burn_time_scale: f64,
    /// Thrust misalignment in pitch: the thrust vector is rotated from body x toward -z
    /// (nose-up side) by this angle (6-DOF).
    #[serde(default)]
    pub misalignment_pitch_deg: f64,
    /// Thrust misalignment in yaw: rotated from body x toward +y (6-DOF).
    #[serde(default)]
    pub misalignment_yaw_deg: f64,
    /// Point of application of the thrust (nozzle exit centre) in body axes; its lateral
    /// components are the thrust offset (6-DOF). Default: on the axis at the full CG.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position_m: Option<[f64; 3]>,
}

/// Launch site and initial velocity.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LaunchSpec {
    /// Geodetic latitude of the site.
    pub lat_deg: f64,
    /// Longitude of the site.
    pub lon_deg: f64,
    /// Site altitude above mean sea level (the start altitude).
    pub alt_m: f64,
    /// Altitude of the ground under the start point, above mean sea level: the reference of
    /// every height above ground (wind profiles, turbulence, gust triggers) and the default
    /// ground-impact altitude. Default: `alt_m` (a launch from the ground); an aircraft that
    /// starts in the air gives the terrain altitude here.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ground_alt_m: Option<f64>,
    /// Initial speed along the launch direction (with `elevation_deg` and `azimuth_deg`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_mps: Option<f64>,
    /// Launch elevation above the horizontal.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elevation_deg: Option<f64>,
    /// Launch azimuth, clockwise from north; also the downrange direction.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub azimuth_deg: Option<f64>,
    /// Initial velocity over the ground, NED (instead of speed, elevation and azimuth).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vel_ned_mps: Option<[f64; 3]>,
    /// Launch rail length: motion is constrained to the launch direction until this distance.
    #[serde(default)]
    pub rail_length_m: f64,
    /// Initial yaw (Euler 3-2-1, relative to local NED; 6-DOF); default: the azimuth.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yaw_deg: Option<f64>,
    /// Initial pitch; default: the elevation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pitch_deg: Option<f64>,
    /// Initial roll; default 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roll_deg: Option<f64>,
    /// Initial body rates (p, q, r) in body axes (6-DOF; zero with a rail).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body_rates_dps: Option<[f64; 3]>,
    /// What `body_rates_dps` are relative to.
    #[serde(default)]
    pub body_rates_frame: RatesFrame,
}

/// Reference of initial body rates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RatesFrame {
    /// Relative to the Earth (the body at rest on a rotating Earth has zero rates).
    #[default]
    Earth,
    /// Relative to inertial space.
    Inertial,
}

/// Atmosphere model.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AtmosphereSpec {
    /// Model name.
    #[serde(default)]
    pub model: AtmosphereModel,
    /// Offset added to the temperature at every altitude (hot day > 0).
    #[serde(default)]
    pub temperature_offset_k: f64,
    /// Tabulated atmosphere file (CSV, see `atmosphere/README.md`), relative to the campaign
    /// file; loading inlines it into `profile`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// Tabulated atmosphere, inline (or loaded from `file`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profile: Option<AtmosphereProfileSpec>,
}

/// A tabulated atmosphere: temperature and pressure against altitude above mean sea level.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AtmosphereProfileSpec {
    /// Geometric altitudes above mean sea level, strictly increasing.
    pub alt_m: Vec<f64>,
    /// Temperatures.
    pub temperature_k: Vec<f64>,
    /// Pressures.
    pub pressure_pa: Vec<f64>,
}

/// Atmosphere models.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AtmosphereModel {
    /// U.S. Standard Atmosphere 1976.
    #[default]
    Us1976,
    /// A tabulated profile (a sounding), joined to US 1976 outside its altitude range.
    Table,
}

/// Gravity model.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GravitySpec {
    /// Model name.
    #[serde(default)]
    pub model: GravityModel,
    /// Surface gravity; default: WGS-84 normal gravity at the site latitude.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub g0_mps2: Option<f64>,
}

/// Gravity models.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GravityModel {
    /// g0 at every altitude.
    Constant,
    /// g0 (R / (R + h))^2 with the mean Earth radius R.
    #[default]
    InverseSquare,
}

/// One wind scenario. Fields not used by `kind` must be absent.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindSpec {
    /// Scenario name, unique in the campaign; a column of the results.
    pub name: String,
    /// Model.
    pub kind: WindKind,
    /// Named parameter set, expanded when the campaign is loaded (see [`WindPreset`]); keys
    /// given explicitly win over the preset's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<WindPreset>,
    /// Wind speed (constant); the speed at `ref_height_m` (power law, log law); W20, the speed
    /// at 20 ft above ground (MIL-F-8785C shear).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_mps: Option<f64>,
    /// Direction the wind blows from, clockwise from north.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from_deg: Option<f64>,
    /// Reference height above ground of the power law.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ref_height_m: Option<f64>,
    /// Power-law exponent n.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exponent: Option<f64>,
    /// Height above ground above which the power-law speed stays constant (gradient height).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cap_height_m: Option<f64>,
    /// Roughness length z0 (log law; MIL-F-8785C shear, default 0.04572 m = 0.15 ft).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roughness_m: Option<f64>,
    /// Tabulated profile file (CSV, see `atmosphere/README.md`), relative to the campaign file.
    /// Loading inlines it into `profile`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// Tabulated profile, inline (or loaded from `file`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profile: Option<WindProfileSpec>,
    /// Multiplier of a tabulated profile's components (for dispersions; default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_scale: Option<f64>,
    /// Clockwise rotation of a tabulated profile's "from" direction (for dispersions; default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from_offset_deg: Option<f64>,
    /// An Oseguera-Bowles downburst added to the mean wind (any kind).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub downburst: Option<DownburstSpec>,
    /// MIL-F-8785C discrete gusts, at most one per axis, added to the wind (any kind).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub gusts: Vec<GustSpec>,
    /// Continuous turbulence added to the wind (any kind).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub turbulence: Option<TurbulenceSpec>,
}

/// Turbulence spectra.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TurbulenceModelSpec {
    /// Dryden, MIL-F-8785C form.
    #[serde(rename = "dryden_8785c")]
    Dryden8785C,
    /// Dryden, MIL-HDBK-1797 form (the same turbulence, handbook scale-length symbols).
    #[serde(rename = "dryden_1797")]
    Dryden1797,
    /// von Karman, by the MathWorks rational filters.
    VonKarman,
}

/// Turbulence severity presets (MIL-F-8785C, as in the MathWorks blocks): W20 = 15, 30, 45 kt
/// and exceedance probability 1e-2, 1e-3, 1e-5.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SeveritySpec {
    /// Light.
    Light,
    /// Moderate.
    Moderate,
    /// Severe.
    Severe,
}

/// Continuous turbulence of a wind scenario (MIL-F-8785C intensities and scale lengths: low
/// altitude from W20, medium/high altitude from the probability of exceedance, parameters
/// interpolated between 1000 and 2000 ft).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurbulenceSpec {
    /// Spectra.
    pub model: TurbulenceModelSpec,
    /// Preset for `w20_mps` and `exceedance`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub severity: Option<SeveritySpec>,
    /// Mean wind at 20 ft for the low-altitude intensities (overrides the preset).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub w20_mps: Option<f64>,
    /// Probability of exceedance of the medium/high-altitude intensities: 0.2, 0.1, 1e-2 ...
    /// 1e-6 (overrides the preset).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exceedance: Option<f64>,
    /// Span for the angular gust components p, q, r (reported by `sortie wind sample`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub span_m: Option<f64>,
    /// Interval of the fixed noise grid (independent of the integrator step).
    #[serde(default = "default_turbulence_grid_dt_s")]
    pub grid_dt_s: f64,
}

fn default_turbulence_grid_dt_s() -> f64 {
    0.01
}

/// An Oseguera-Bowles (NASA TM-100632) downburst.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DownburstSpec {
    /// North position of the downdraft axis relative to the launch point.
    pub center_n_m: f64,
    /// East position of the downdraft axis relative to the launch point.
    pub center_e_m: f64,
    /// Radius R of the downdraft column.
    pub radius_m: f64,
    /// Peak horizontal outflow speed u_max.
    pub peak_outflow_mps: f64,
    /// Height above ground of the peak outflow z_m.
    pub peak_outflow_agl_m: f64,
    /// Depth z_h of the outflow: above it the vertical wind is held (default: unlimited).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outflow_depth_m: Option<f64>,
}

/// Axis of a discrete gust, in the flight-path axes of the vehicle relative to the mean wind
/// (u along the air-relative velocity, v horizontal to its right, w completing the triad,
/// downward for level flight).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GustAxisSpec {
    /// Along the air-relative velocity.
    U,
    /// Horizontal, to its right.
    V,
    /// Completing the triad (down in level flight).
    W,
}

/// Shape of a discrete gust.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GustShapeSpec {
    /// MIL-F-8785C: 1 - cos ramp over `length_m`, then held.
    #[default]
    RampAndHold,
    /// Full 1 - cos pulse over twice `length_m` (14 CFR 25.341 shape).
    Pulse,
}

/// A MIL-F-8785C "1-cosine" discrete gust.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GustSpec {
    /// Time the gust starts (give this or `start_agl_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start_s: Option<f64>,
    /// Height above ground whose first crossing (up or down) starts the gust.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start_agl_m: Option<f64>,
    /// Distance flown through the air over which the gust builds up (d_m).
    pub length_m: f64,
    /// Gust amplitude (air velocity along the +axis once built up).
    pub amplitude_mps: f64,
    /// Axis.
    pub axis: GustAxisSpec,
    /// Shape.
    #[serde(default)]
    pub shape: GustShapeSpec,
}

/// Named wind parameter sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WindPreset {
    /// The rural planetary boundary layer of Nahon (UTIAS TN 240, 1983; seed 002), for
    /// `kind: power_law`: n = 0.16, gradient height h_G = 305 m, gradient wind W_G = 20.1 m/s
    /// (`speed_mps: 20.1, ref_height_m: 305, exponent: 0.16, cap_height_m: 305`).
    NahonRural,
}

impl WindSpec {
    /// Fills the keys of the preset that are not given. Returns the name of a key that the
    /// preset cannot serve (a preset for another kind).
    pub fn expand_preset(&mut self) -> Result<(), &'static str> {
        match (self.preset.take(), self.kind) {
            (None, _) => Ok(()),
            (Some(WindPreset::NahonRural), WindKind::PowerLaw) => {
                self.speed_mps.get_or_insert(20.1);
                self.ref_height_m.get_or_insert(305.0);
                self.exponent.get_or_insert(0.16);
                self.cap_height_m.get_or_insert(305.0);
                Ok(())
            }
            (Some(WindPreset::NahonRural), _) => Err("nahon_rural is a preset of kind power_law"),
        }
    }
}

/// Height reference of a tabulated profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HeightRef {
    /// Above ground level (the launch site altitude).
    #[default]
    Agl,
    /// Above mean sea level.
    Msl,
}

/// A tabulated wind profile: velocity components of the air against height.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindProfileSpec {
    /// Height reference of `height_m`.
    pub height_ref: HeightRef,
    /// Heights, strictly increasing.
    pub height_m: Vec<f64>,
    /// North component (air moving north is positive).
    pub north_mps: Vec<f64>,
    /// East component.
    pub east_mps: Vec<f64>,
    /// Down component.
    pub down_mps: Vec<f64>,
}

/// Wind models.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WindKind {
    /// Still air.
    #[default]
    None,
    /// The same wind at every height.
    Constant,
    /// Power-law boundary layer.
    PowerLaw,
    /// Logarithmic boundary layer.
    LogLaw,
    /// MIL-F-8785C low-altitude wind shear.
    #[serde(rename = "mil_8785c_shear")]
    MilShear,
    /// Tabulated profile (`file` or `profile`).
    Table,
}

/// A grid axis: one parameter and its values. Give exactly one of `values`, `linspace`,
/// `range`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridAxisSpec {
    /// Parameter path, e.g. `launch.elevation_deg`.
    pub param: String,
    /// Explicit values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<f64>>,
    /// `num` evenly spaced values from `start` to `stop` inclusive.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub linspace: Option<LinspaceSpec>,
    /// Values from `start` by `step` up to and including `stop`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range: Option<RangeSpec>,
}

/// Evenly spaced values, both ends included.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinspaceSpec {
    /// First value.
    pub start: f64,
    /// Last value.
    pub stop: f64,
    /// Number of values (>= 1).
    pub num: u64,
}

/// Values start, start + step, ... not beyond stop (stop included when reached).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RangeSpec {
    /// First value.
    pub start: f64,
    /// Upper (or lower, for a negative step) bound.
    pub stop: f64,
    /// Increment, non-zero.
    pub step: f64,
}

/// How a drawn value x combines with the nominal value of the parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Apply {
    /// nominal + x (absolute deviation in the parameter's unit).
    #[default]
    Offset,
    /// nominal (1 + x) (x is a fraction of the nominal).
    Relative,
    /// nominal x (x is a factor, e.g. a lognormal around 1).
    Scale,
    /// x (the distribution gives the value itself).
    Value,
}

/// A Monte Carlo dispersion: one parameter, one distribution. Give exactly one distribution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DispersionSpec {
    /// Parameter path, e.g. `vehicle.dry_mass_kg`.
    pub param: String,
    /// How the draw combines with the nominal value.
    #[serde(default)]
    pub apply: Apply,
    /// Normal distribution.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal: Option<NormalSpec>,
    /// Uniform distribution on [min, max).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uniform: Option<UniformSpec>,
    /// Normal distribution truncated to [min, max].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub truncated_normal: Option<TruncatedNormalSpec>,
    /// Triangular distribution.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub triangular: Option<TriangularSpec>,
    /// Lognormal distribution: ln x is normal with mean `mu` and standard deviation `sigma`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lognormal: Option<LognormalSpec>,
}

/// Normal distribution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NormalSpec {
    /// Mean (default 0).
    #[serde(default)]
    pub mean: f64,
    /// Standard deviation, >= 0.
    pub std: f64,
}

/// Uniform distribution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UniformSpec {
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}

/// Truncated normal distribution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TruncatedNormalSpec {
    /// Mean of the parent normal (default 0).
    #[serde(default)]
    pub mean: f64,
    /// Standard deviation of the parent normal, > 0.
    pub std: f64,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}

/// Triangular distribution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TriangularSpec {
    /// Lower bound.
    pub min: f64,
    /// Most likely value.
    pub peak: f64,
    /// Upper bound.
    pub max: f64,
}

/// Lognormal distribution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LognormalSpec {
    /// Mean of ln x (default 0, i.e. median 1).
    #[serde(default)]
    pub mu: f64,
    /// Standard deviation of ln x, >= 0.
    pub sigma: f64,
}

/// Integrator settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntegratorSpec {
    /// Method.
    #[serde(default)]
    pub method: IntegratorMethod,
    /// Step size (RK4) or largest step (DOPRI5).
    pub dt_s: f64,
    /// Relative error tolerance per step (DOPRI5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rtol: Option<f64>,
    /// Absolute error tolerance per step (DOPRI5), in the units of each state.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub atol: Option<f64>,
    /// Time budget: a run that reaches it without a termination event fails.
    pub max_time_s: f64,
}

/// Integration methods.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorMethod {
    /// Classical fixed-step fourth-order Runge-Kutta.
    #[default]
    Rk4,
    /// Dormand-Prince 5(4), adaptive, with error control.
    Dopri5,
}

/// Steady flight to trim for, in still air, heading along `launch.azimuth_deg` at t = 0:
/// straight flight at `flight_path_deg` (level, climbing or descending), optionally with a
/// steady sideslip, or a steady turn given by its turn rate or its bank angle. Six variables
/// are solved (see [`TrimVarSpec`] and `free`); the solution replaces the launch velocity,
/// attitude and body rates and fixes the four controls.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrimSpec {
    /// Airspeed.
    pub airspeed_mps: f64,
    /// Flight-path angle, positive climbing.
    #[serde(default)]
    pub flight_path_deg: f64,
    /// Turn rate (rate of change of heading), positive turning right; none: straight flight
    /// unless `bank_deg` is given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub turn_rate_dps: Option<f64>,
    /// Bank angle (Euler roll), positive right wing down; none: wings level unless
    /// `turn_rate_dps` is given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bank_deg: Option<f64>,
    /// Sideslip; none: zero sideslip unless both `turn_rate_dps` and `bank_deg` are given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sideslip_deg: Option<f64>,
    /// The six free variables; none: alpha, elevator, aileron, rudder, throttle and the one of
    /// beta, bank and turn rate that is not given. A free variable with a given value starts
    /// from it; the others keep their given value (controls: the vehicle's at t = 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub free: Option<Vec<TrimVarSpec>>,
    /// Trim relative to the air mass: airspeed and flight-path angle relative to the steady wind
    /// at the start point, whose velocity is added to the start velocity over the ground
    /// (false: in still air, the wind ignored).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub air_mass: bool,
}

/// A trim variable of `trim.free`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrimVarSpec {
    /// Angle of attack (always free).
    Alpha,
    /// Sideslip.
    Beta,
    /// Bank angle.
    Bank,
    /// Turn rate.
    TurnRate,
    /// Flight-path angle.
    FlightPath,
    /// Elevator.
    Elevator,
    /// Aileron.
    Aileron,
    /// Rudder.
    Rudder,
    /// Throttle.
    Throttle,
}

/// Termination events. Ground impact always ends a run.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TerminationSpec {
    /// Altitude (above mean sea level) of the ground-impact event; default: the site altitude.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ground_alt_m: Option<f64>,
    /// End the run at apogee.
    #[serde(default)]
    pub at_apogee: bool,
    /// End the run (successfully) at this time.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_s: Option<f64>,
}

fn default_chunk_runs() -> u64 {
    1_000
}

/// Output settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Runs per part file (and per resume unit).
    #[serde(default = "default_chunk_runs")]
    pub chunk_runs: u64,
    /// Decimated time histories, if wanted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trajectories: Option<TrajectorySpec>,
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self { chunk_runs: default_chunk_runs(), trajectories: None }
    }
}

/// Trajectory output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectorySpec {
    /// Sampling interval of the time histories (the start and the final event are always
    /// included).
    pub every_s: f64,
}

/// The document one run is built from: everything a parameter path can address.
///
/// Paths of grids and dispersions name a number in this document: `vehicle.*`, `launch.*`,
/// `earth.*`, `atmosphere.*`, `gravity.*`, `integrator.*`, `termination.*`, `trim.*`, and
/// `wind.*`, which is the run's wind scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunDoc {
    /// The dynamics model.
    pub model: ModelKind,
    /// The Earth.
    pub earth: EarthSpec,
    /// The vehicle.
    pub vehicle: VehicleSpec,
    /// Launch conditions.
    pub launch: LaunchSpec,
    /// Atmosphere.
    pub atmosphere: AtmosphereSpec,
    /// Gravity.
    pub gravity: GravitySpec,
    /// The run's wind scenario.
    pub wind: WindSpec,
    /// Integrator.
    pub integrator: IntegratorSpec,
    /// Termination events.
    pub termination: TerminationSpec,
    /// Trim.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trim: Option<TrimSpec>,
    /// Control law.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub control: Option<control::ControlSpec>,
}

fn yaml_error(origin: &str, e: serde_saphyr::Error) -> SpecError {
    let loc = e.location();
    let message = e.to_string();
    SpecError::Yaml {
        origin: origin.to_string(),
        message: message.strip_prefix("error: ").unwrap_or(&message).to_string(),
        line: loc.map(|l| l.line()),
        column: loc.map(|l| l.column()),
    }
}

/// Parses a campaign document. `origin` names it in errors (usually the file path).
pub fn parse(src: &str, origin: &str) -> Result<CampaignSpec, SpecError> {
    serde_saphyr::from_str(src).map_err(|e| yaml_error(origin, e))
}

/// Parses a vehicle document (the contents of a `vehicle_file`).
pub fn parse_vehicle(src: &str, origin: &str) -> Result<VehicleSpec, SpecError> {
    serde_saphyr::from_str(src).map_err(|e| yaml_error(origin, e))
}

/// Applies one `--set KEY=VALUE` override to a spec and re-checks it against the schema.
///
/// `KEY` is a dotted path into the campaign document (`runs`, `integrator.dt_s`,
/// `winds[1].speed_mps`, `vehicle.dry_mass_kg`). `VALUE` is read as JSON when it parses as
/// JSON (numbers, `true`, `null`, `[1, 2]`, `"text"`), otherwise as a plain string. The key must
/// name an existing value or a missing key of an existing mapping; the result must satisfy
/// the schema (unknown keys and wrong types are rejected).
pub fn apply_override(spec: &CampaignSpec, key: &str, value: &str) -> Result<CampaignSpec, SpecError> {
    let err = |message: String| SpecError::Override { key: key.into(), value: value.into(), message };
    let p = path::Path::parse(key).map_err(|e| err(e.to_string()))?;
    let mut doc = serde_json::to_value(spec).map_err(|e| err(e.to_string()))?;
    let new: serde_json::Value =
        serde_json::from_str(value).unwrap_or_else(|_| serde_json::Value::String(value.to_string()));
    p.set(&mut doc, new).map_err(|e| err(e.to_string()))?;
    serde_json::from_value(doc).map_err(|e| err(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = "\
name: t
seed: 1
runs: 2
model: point_mass
vehicle:
  name: ball
  reference_area_m2: 0.01
  dry_mass_kg: 1.0
  drag: { mach: [0, 1], cd: [0.5, 0.5] }
launch: { lat_deg: 0, lon_deg: 0, alt_m: 0, speed_mps: 10, elevation_deg: 45, azimuth_deg: 0 }
integrator: { dt_s: 0.01, max_time_s: 10 }
";

    #[test]
    fn parses_minimal_campaign_with_defaults() {
        let s = parse(MINIMAL, "t.yaml").unwrap();
        assert_eq!(s.runs, 2);
        assert_eq!(s.winds.len(), 1);
        assert_eq!(s.output.chunk_runs, 1000);
        assert_eq!(s.vehicle.unwrap().cd_scale, 1.0);
    }

    #[test]
    fn unknown_key_is_rejected_with_line_and_column() {
        let bad = MINIMAL.replace("dry_mass_kg: 1.0", "dry_mass_kgg: 1.0");
        match parse(&bad, "t.yaml") {
            Err(SpecError::Yaml { line, column, message, .. }) => {
                assert_eq!(line, Some(8), "{message}");
                assert_eq!(column, Some(3), "{message}");
                assert!(message.contains("dry_mass_kgg"), "{message}");
            }
            other => panic!("expected a YAML error, got {other:?}"),
        }
    }

    #[test]
    fn override_sets_scalars_and_rejects_unknown_keys() {
        let s = parse(MINIMAL, "t.yaml").unwrap();
        let s2 = apply_override(&s, "runs", "5000").unwrap();
        assert_eq!(s2.runs, 5000);
        let s3 = apply_override(&s2, "integrator.dt_s", "0.005").unwrap();
        assert_eq!(s3.integrator.dt_s, 0.005);
        let s4 = apply_override(&s3, "vehicle.dry_mass_kg", "2").unwrap();
        assert_eq!(s4.vehicle.as_ref().unwrap().dry_mass_kg, 2.0);
        assert!(apply_override(&s, "integrator.dtt_s", "1").is_err());
        assert!(apply_override(&s, "runs", "many").is_err());
        assert!(apply_override(&s, "nothing.here", "1").is_err());
    }
}
