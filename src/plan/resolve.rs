//! Validation of one run document into simulation inputs in SI units.
//!
//! Every check names the path of the offending value in the run document (`vehicle.*`,
//! `launch.*`, `wind.*`, ...); the planner maps `wind.*` back to `winds[i].*` for errors in
//! the campaign file. The same function validates the nominal documents at plan time and every
//! dispersed document at run time, where a violation (say a dispersed mass below zero) makes
//! that run a failed row rather than aborting the campaign.

use crate::atmosphere::{Atmosphere, Tabulated, Us1976};
use crate::sim::{Gravity, Launch, Motor, RunInputs, Termination, Vehicle, wgs84_normal_gravity_mps2};
use crate::spec::AtmosphereModel;
use crate::spec::{
    DownburstSpec, GustAxisSpec, GustShapeSpec, GustSpec, SeveritySpec, TurbulenceModelSpec, TurbulenceSpec,
};
use crate::spec::{GravityModel, HeightRef, RunDoc, WindKind, WindSpec};
use crate::table::Table1;
use crate::wind::discrete::{Downburst, GustAxis, GustShape, OneCosineGust};
use crate::wind::realisation::TurbulenceConfig;
use crate::wind::turbulence::{Exceedance, Severity, TurbulenceForm};
use crate::wind::{MeanWind, WindField, dir_to_ned};
use std::fmt;

/// An invalid value: where and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Invalid {
    /// Path in the run document.
    pub path: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for Invalid {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path, self.message)
    }
}

fn bad<T>(path: &str, message: impl Into<String>) -> Result<T, Invalid> {
    Err(Invalid { path: path.into(), message: message.into() })
}

fn check(path: &str, v: f64, ok: bool, rule: &str) -> Result<f64, Invalid> {
    if !v.is_finite() {
        return bad(path, format!("must be finite (got {v})"));
    }
    if !ok {
        return bad(path, format!("must be {rule} (got {v})"));
    }
    Ok(v)
}

fn positive(path: &str, v: f64) -> Result<f64, Invalid> {
    check(path, v, v > 0.0, "> 0")
}

fn non_negative(path: &str, v: f64) -> Result<f64, Invalid> {
    check(path, v, v >= 0.0, ">= 0")
}

fn table(path: &str, x: &[f64], y: &[f64], xname: &str) -> Result<Table1, Invalid> {
    Table1::new(x.to_vec(), y.to_vec())
        .map_err(|e| Invalid { path: format!("{path}.{xname}"), message: e.to_string() })
}

/// Resolves a run document into simulation inputs (with seed and run index 0: the planner
/// sets the run's own).
pub fn resolve(doc: &RunDoc, trajectory_every_s: Option<f64>) -> Result<RunInputs, Invalid> {
    let vehicle = resolve_vehicle(doc)?;
    let launch = resolve_launch(doc)?;
    let g = &doc.gravity;
    let g0 = match g.g0_mps2 {
        Some(v) => positive("gravity.g0_mps2", v)?,
        None => wgs84_normal_gravity_mps2(launch.lat_rad),
    };
    let gravity = match g.model {
        GravityModel::Constant => Gravity::Constant { g_mps2: g0 },
        GravityModel::InverseSquare => Gravity::InverseSquare { g0_mps2: g0 },
    };
    let dt = check(
        "atmosphere.temperature_offset_k",
        doc.atmosphere.temperature_offset_k,
        doc.atmosphere.temperature_offset_k > -180.0,
        "> -180 K (temperature must stay positive)",
    )?;
    let atmosphere = resolve_atmosphere(doc, dt)?;
    let (gusts, gust_start_alt_m) = resolve_gusts(&doc.wind.gusts, launch.alt_m)?;
    let wind = WindField {
        mean: resolve_wind(&doc.wind)?,
        downburst: doc.wind.downburst.as_ref().map(resolve_downburst).transpose()?,
        gusts,
        gust_start_alt_m,
        turbulence: doc.wind.turbulence.as_ref().map(resolve_turbulence).transpose()?,
    };
    let i = &doc.integrator;
    let dt_s = positive("integrator.dt_s", i.dt_s)?;
    let max_time_s = positive("integrator.max_time_s", i.max_time_s)?;
    if dt_s > max_time_s {
        return bad("integrator.dt_s", format!("must not exceed max_time_s ({dt_s} > {max_time_s})"));
    }
    let t = &doc.termination;
    let ground_alt_m = match t.ground_alt_m {
        Some(v) => {
            check("termination.ground_alt_m", v, v <= launch.alt_m, "<= launch.alt_m (the site is below it)")?
        }
        None => launch.alt_m,
    };
    let time_s = t.time_s.map(|v| positive("termination.time_s", v)).transpose()?;
    Ok(RunInputs {
        vehicle,
        launch,
        atmosphere,
        gravity,
        wind,
        dt_s,
        max_time_s,
        termination: Termination { ground_alt_m, at_apogee: t.at_apogee, time_s },
        trajectory_every_s,
        seed: 0,
        run_index: 0,
    })
}

fn resolve_atmosphere(doc: &RunDoc, offset_k: f64) -> Result<Atmosphere, Invalid> {
    let a = &doc.atmosphere;
    if a.file.is_some() {
        return bad(
            "atmosphere.file",
            "was not loaded (campaign files are loaded by sortie::io::load::load_campaign)",
        );
    }
    match (a.model, &a.profile) {
        (AtmosphereModel::Us1976, None) => {
            Ok(Atmosphere::Standard(Us1976 { temperature_offset_k: offset_k }))
        }
        (AtmosphereModel::Us1976, Some(_)) => bad("atmosphere.profile", "is used only by model: table"),
        (AtmosphereModel::Table, None) => bad("atmosphere.profile", "is required by model: table (or file)"),
        (AtmosphereModel::Table, Some(p)) => {
            if p.pressure_pa.len() != p.alt_m.len() {
                return bad("atmosphere.profile.pressure_pa", "must have as many values as alt_m");
            }
            if let Some(i) = p.pressure_pa.iter().position(|v| v.is_nan() || *v <= 0.0) {
                return bad(&format!("atmosphere.profile.pressure_pa[{i}]"), "must be > 0");
            }
            if let Some(i) = p.temperature_k.iter().position(|v| v.is_nan() || *v + offset_k <= 0.0) {
                return bad(
                    &format!("atmosphere.profile.temperature_k[{i}]"),
                    "must stay > 0 K with the offset",
                );
            }
            let t = table("atmosphere.profile", &p.alt_m, &p.temperature_k, "alt_m")?;
            let lp: Vec<f64> = p.pressure_pa.iter().map(|v| v.ln()).collect();
            let lp = table("atmosphere.profile", &p.alt_m, &lp, "alt_m")?;
            Ok(Atmosphere::Tabulated(Tabulated::new(t, lp, offset_k)))
        }
    }
}

fn resolve_vehicle(doc: &RunDoc) -> Result<Vehicle, Invalid> {
    let v = &doc.vehicle;
    let ref_area_m2 = match (v.reference_diameter_m, v.reference_area_m2) {
        (Some(d), None) => std::f64::consts::PI * positive("vehicle.reference_diameter_m", d)?.powi(2) / 4.0,
        (None, Some(a)) => positive("vehicle.reference_area_m2", a)?,
        _ => return bad("vehicle", "give exactly one of reference_diameter_m and reference_area_m2"),
    };
    let cd = table("vehicle.drag", &v.drag.mach, &v.drag.cd, "mach")?;
    if let Some(i) = cd.y().iter().position(|c| *c < 0.0) {
        return bad(&format!("vehicle.drag.cd[{i}]"), "drag coefficients must be >= 0");
    }
    if let Some(m) = cd.x().first().filter(|m| **m < 0.0) {
        return bad("vehicle.drag.mach[0]", format!("Mach numbers must be >= 0 (got {m})"));
    }
    let motor = match &v.motor {
        None => None,
        Some(m) => {
            let thrust_n = table("vehicle.motor", &m.t_s, &m.thrust_n, "t_s")?;
            if thrust_n.x()[0] != 0.0 {
                return bad(
                    "vehicle.motor.t_s[0]",
                    format!("the table starts at ignition, t = 0 (got {})", thrust_n.x()[0]),
                );
            }
            if let Some(i) = thrust_n.y().iter().position(|f| *f < 0.0) {
                return bad(&format!("vehicle.motor.thrust_n[{i}]"), "thrust must be >= 0");
            }
            let table_impulse_ns = thrust_n.integral_to(f64::INFINITY);
            if table_impulse_ns <= 0.0 {
                return bad("vehicle.motor.thrust_n", "the total impulse must be > 0");
            }
            Some(Motor {
                thrust_n,
                impulse_scale: positive("vehicle.motor.impulse_scale", m.impulse_scale)?,
                burn_time_scale: positive("vehicle.motor.burn_time_scale", m.burn_time_scale)?,
                table_impulse_ns,
            })
        }
    };
    Ok(Vehicle {
        ref_area_m2,
        dry_mass_kg: positive("vehicle.dry_mass_kg", v.dry_mass_kg)?,
        propellant_mass_kg: non_negative("vehicle.propellant_mass_kg", v.propellant_mass_kg)?,
        cd,
        cd_scale: non_negative("vehicle.cd_scale", v.cd_scale)?,
        motor,
    })
}

fn resolve_launch(doc: &RunDoc) -> Result<Launch, Invalid> {
    let l = &doc.launch;
    let lat = check("launch.lat_deg", l.lat_deg, l.lat_deg.abs() <= 90.0, "in [-90, 90]")?;
    let lon = check("launch.lon_deg", l.lon_deg, l.lon_deg.abs() <= 360.0, "in [-360, 360]")?;
    let alt_m =
        check("launch.alt_m", l.alt_m, l.alt_m > -1_000.0 && l.alt_m < 86_000.0, "in (-1000, 86000)")?;
    let rail_length_m = non_negative("launch.rail_length_m", l.rail_length_m)?;
    let (vel_ned_mps, dir_ned, azimuth_rad) = match (
        l.speed_mps,
        l.elevation_deg,
        l.azimuth_deg,
        l.vel_ned_mps,
    ) {
        (Some(speed), Some(el), Some(az), None) => {
            let speed = non_negative("launch.speed_mps", speed)?;
            let el = check("launch.elevation_deg", el, el.abs() <= 90.0, "in [-90, 90]")?.to_radians();
            let az = check("launch.azimuth_deg", az, true, "")?.to_radians();
            let dir = [el.cos() * az.cos(), el.cos() * az.sin(), -el.sin()];
            ([speed * dir[0], speed * dir[1], speed * dir[2]], dir, az)
        }
        (None, None, None, Some(v)) => {
            for (i, c) in v.iter().enumerate() {
                check(&format!("launch.vel_ned_mps[{i}]"), *c, true, "")?;
            }
            let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            if speed == 0.0 {
                return bad(
                    "launch.vel_ned_mps",
                    "a zero velocity gives no launch direction; use speed_mps, elevation_deg and azimuth_deg",
                );
            }
            (v, [v[0] / speed, v[1] / speed, v[2] / speed], v[1].atan2(v[0]))
        }
        _ => return bad("launch", "give either speed_mps, elevation_deg and azimuth_deg, or vel_ned_mps"),
    };
    Ok(Launch {
        lat_rad: lat.to_radians(),
        lon_rad: lon.to_radians(),
        alt_m,
        vel_ned_mps,
        dir_ned,
        azimuth_rad,
        rail_length_m,
    })
}

fn resolve_downburst(d: &DownburstSpec) -> Result<Downburst, Invalid> {
    let at = |k: &str| format!("wind.downburst.{k}");
    check(&at("center_n_m"), d.center_n_m, true, "")?;
    check(&at("center_e_m"), d.center_e_m, true, "")?;
    positive(&at("radius_m"), d.radius_m)?;
    non_negative(&at("peak_outflow_mps"), d.peak_outflow_mps)?;
    positive(&at("peak_outflow_agl_m"), d.peak_outflow_agl_m)?;
    let depth = match d.outflow_depth_m {
        Some(v) => positive(&at("outflow_depth_m"), v)?,
        None => f64::INFINITY,
    };
    Downburst::from_peak_outflow(
        d.center_n_m,
        d.center_e_m,
        d.radius_m,
        d.peak_outflow_mps,
        d.peak_outflow_agl_m,
        depth,
    )
    .ok_or_else(|| Invalid {
        path: "wind.downburst".into(),
        message: "these parameters give no valid downburst".into(),
    })
}

fn resolve_turbulence(t: &TurbulenceSpec) -> Result<TurbulenceConfig, Invalid> {
    let at = |k: &str| format!("wind.turbulence.{k}");
    let form = match t.model {
        TurbulenceModelSpec::Dryden8785C => TurbulenceForm::Dryden8785C,
        TurbulenceModelSpec::Dryden1797 => TurbulenceForm::Dryden1797,
        TurbulenceModelSpec::VonKarman => TurbulenceForm::VonKarman,
    };
    let preset = t.severity.map(|s| match s {
        SeveritySpec::Light => Severity::Light,
        SeveritySpec::Moderate => Severity::Moderate,
        SeveritySpec::Severe => Severity::Severe,
    });
    let w20_mps = match (t.w20_mps, preset) {
        (Some(w), _) => non_negative(&at("w20_mps"), w)?,
        (None, Some(p)) => p.w20_mps(),
        (None, None) => {
            return bad(&at("w20_mps"), "give severity (light, moderate, severe) or w20_mps and exceedance");
        }
    };
    let exceedance = match (t.exceedance, preset) {
        (Some(p), _) => Exceedance::from_probability(p).ok_or_else(|| Invalid {
            path: at("exceedance"),
            message: format!("must be 0.2, 0.1, 1e-2, 1e-3, 1e-4, 1e-5 or 1e-6 (got {p})"),
        })?,
        (None, Some(s)) => s.exceedance(),
        (None, None) => {
            return bad(
                &at("exceedance"),
                "give severity (light, moderate, severe) or w20_mps and exceedance",
            );
        }
    };
    let span_m = t.span_m.map(|b| positive(&at("span_m"), b)).transpose()?;
    let grid_dt_s = positive(&at("grid_dt_s"), t.grid_dt_s)?;
    Ok(TurbulenceConfig { form, w20_mps, exceedance, span_m, grid_dt_s })
}

/// Gusts by axis, and the altitude (above mean sea level) that triggers each.
type Gusts = ([Option<OneCosineGust>; 3], [Option<f64>; 3]);

fn resolve_gusts(gusts: &[GustSpec], site_alt_m: f64) -> Result<Gusts, Invalid> {
    let mut out = [None; 3];
    let mut alts = [None; 3];
    for (i, g) in gusts.iter().enumerate() {
        let at = |k: &str| format!("wind.gusts[{i}].{k}");
        let axis = match g.axis {
            GustAxisSpec::U => GustAxis::U,
            GustAxisSpec::V => GustAxis::V,
            GustAxisSpec::W => GustAxis::W,
        };
        if out[axis.index()].is_some() {
            return bad(&at("axis"), "at most one gust per axis");
        }
        let start_s = match (g.start_s, g.start_agl_m) {
            (Some(t), None) => non_negative(&at("start_s"), t)?,
            (None, Some(h)) => {
                alts[axis.index()] = Some(site_alt_m + check(&at("start_agl_m"), h, true, "")?);
                f64::INFINITY
            }
            _ => return bad(&at("start_s"), "give exactly one of start_s and start_agl_m"),
        };
        out[axis.index()] = Some(OneCosineGust {
            start_s,
            length_m: positive(&at("length_m"), g.length_m)?,
            amplitude_mps: check(&at("amplitude_mps"), g.amplitude_mps, true, "")?,
            axis,
            shape: match g.shape {
                GustShapeSpec::RampAndHold => GustShape::RampAndHold,
                GustShapeSpec::Pulse => GustShape::Pulse,
            },
        });
    }
    Ok((out, alts))
}

/// The YAML name of a wind kind.
fn kind_name(k: WindKind) -> String {
    serde_json::to_value(k).ok().and_then(|v| v.as_str().map(str::to_string)).unwrap_or_default()
}

fn resolve_wind(w: &WindSpec) -> Result<MeanWind, Invalid> {
    let fields = [
        ("speed_mps", w.speed_mps.is_some()),
        ("from_deg", w.from_deg.is_some()),
        ("ref_height_m", w.ref_height_m.is_some()),
        ("exponent", w.exponent.is_some()),
        ("cap_height_m", w.cap_height_m.is_some()),
        ("roughness_m", w.roughness_m.is_some()),
        ("profile", w.profile.is_some()),
        ("speed_scale", w.speed_scale.is_some()),
        ("from_offset_deg", w.from_offset_deg.is_some()),
    ];
    let (required, optional): (&[&str], &[&str]) = match w.kind {
        WindKind::None => (&[], &[]),
        WindKind::Constant => (&["speed_mps", "from_deg"], &[]),
        WindKind::PowerLaw => (&["speed_mps", "from_deg", "ref_height_m", "exponent"], &["cap_height_m"]),
        WindKind::LogLaw => (&["speed_mps", "from_deg", "ref_height_m", "roughness_m"], &[]),
        WindKind::MilShear => (&["speed_mps", "from_deg"], &["roughness_m"]),
        WindKind::Table => (&["profile"], &["speed_scale", "from_offset_deg"]),
    };
    if w.file.is_some() {
        return bad(
            "wind.file",
            "was not loaded (campaign files are loaded by sortie::io::load::load_campaign)",
        );
    }
    for (name, given) in fields {
        let path = format!("wind.{name}");
        if given && !required.contains(&name) && !optional.contains(&name) {
            return bad(&path, format!("is not used by wind kind {}", kind_name(w.kind)));
        }
        if !given && required.contains(&name) {
            let hint = if name == "profile" { " (or file)" } else { "" };
            return bad(&path, format!("is required by wind kind {}{hint}", kind_name(w.kind)));
        }
    }
    let dir = || -> Result<[f64; 3], Invalid> {
        Ok(dir_to_ned(check("wind.from_deg", w.from_deg.unwrap_or_default(), true, "")?.to_radians()))
    };
    let speed = || non_negative("wind.speed_mps", w.speed_mps.unwrap_or_default());
    Ok(match w.kind {
        WindKind::None => MeanWind::None,
        WindKind::Constant => {
            let (s, d) = (speed()?, dir()?);
            MeanWind::Constant { vel_ned_mps: [s * d[0], s * d[1], 0.0] }
        }
        WindKind::PowerLaw => MeanWind::PowerLaw {
            dir_to_ned: dir()?,
            speed_mps: speed()?,
            ref_height_m: positive("wind.ref_height_m", w.ref_height_m.unwrap_or_default())?,
            exponent: non_negative("wind.exponent", w.exponent.unwrap_or_default())?,
            cap_height_m: match w.cap_height_m {
                Some(c) => positive("wind.cap_height_m", c)?,
                None => f64::INFINITY,
            },
        },
        WindKind::LogLaw => {
            let roughness_m = positive("wind.roughness_m", w.roughness_m.unwrap_or_default())?;
            let ref_height_m = positive("wind.ref_height_m", w.ref_height_m.unwrap_or_default())?;
            if ref_height_m <= roughness_m {
                return bad(
                    "wind.ref_height_m",
                    format!("must be above roughness_m ({ref_height_m} <= {roughness_m})"),
                );
            }
            MeanWind::LogLaw { dir_to_ned: dir()?, speed_mps: speed()?, ref_height_m, roughness_m }
        }
        WindKind::MilShear => {
            let roughness_m = positive("wind.roughness_m", w.roughness_m.unwrap_or(0.04572))?;
            if roughness_m >= 0.9144 {
                return bad("wind.roughness_m", format!("must be below 3 ft = 0.9144 m (got {roughness_m})"));
            }
            MeanWind::MilShear { dir_to_ned: dir()?, w20_mps: speed()?, roughness_m }
        }
        WindKind::Table => {
            let p = w.profile.as_ref().expect("required above");
            let scale = non_negative("wind.speed_scale", w.speed_scale.unwrap_or(1.0))?;
            let rot = check("wind.from_offset_deg", w.from_offset_deg.unwrap_or(0.0), true, "")?.to_radians();
            let (s, c) = rot.sin_cos();
            let n = p.north_mps.len();
            if p.east_mps.len() != n || p.down_mps.len() != n {
                return bad("wind.profile", "north_mps, east_mps and down_mps must have the same length");
            }
            // Turning the "from" direction clockwise turns the velocity clockwise too.
            let north: Vec<f64> = (0..n).map(|i| scale * (c * p.north_mps[i] - s * p.east_mps[i])).collect();
            let east: Vec<f64> = (0..n).map(|i| scale * (s * p.north_mps[i] + c * p.east_mps[i])).collect();
            let down: Vec<f64> = p.down_mps.iter().map(|d| scale * d).collect();
            MeanWind::Table {
                msl: p.height_ref == HeightRef::Msl,
                north_mps: table("wind.profile", &p.height_m, &north, "height_m")?,
                east_mps: table("wind.profile", &p.height_m, &east, "height_m")?,
                down_mps: table("wind.profile", &p.height_m, &down, "height_m")?,
            }
        }
    })
}
