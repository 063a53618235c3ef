//! Loading a campaign file: parse, inline the vehicle file, apply `--set` overrides.
//!
//! `vehicle_file` is resolved relative to the directory of the campaign file. Its contents
//! are inlined into the resolved spec (and `vehicle_file` cleared), so the spec hash covers
//! the vehicle data, not its location. Overrides of `vehicle.*` are applied after inlining, so
//! `--set vehicle.dry_mass_kg=30` works for a vehicle given by file; all others before, so
//! `--set vehicle_file=...` picks another vehicle file.

use super::{IoError, file_err};
use crate::plan::Plan;
use crate::spec::{self, CampaignSpec};
use std::path::Path;

/// A loaded campaign.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The campaign file text as given.
    pub source: String,
    /// The validated plan of the resolved spec.
    pub plan: Plan,
}

/// Reads, resolves and validates a campaign file.
pub fn load_campaign(path: &Path, overrides: &[(String, String)]) -> Result<Loaded, IoError> {
    let origin = path.display().to_string();
    let source = std::fs::read_to_string(path).map_err(file_err(path))?;
    let mut spec: CampaignSpec = spec::parse(&source, &origin)?;
    let is_vehicle = |k: &str| k == "vehicle" || k.starts_with("vehicle.") || k.starts_with("vehicle[");
    for (k, v) in overrides.iter().filter(|(k, _)| !is_vehicle(k)) {
        spec = spec::apply_override(&spec, k, v)?;
    }
    if let Some(rel) = spec.vehicle_file.clone().filter(|_| spec.vehicle.is_none()) {
        let vpath = path.parent().unwrap_or(Path::new(".")).join(&rel);
        let vsrc = std::fs::read_to_string(&vpath).map_err(file_err(&vpath))?;
        spec.vehicle = Some(spec::parse_vehicle(&vsrc, &vpath.display().to_string())?);
        spec.vehicle_file = None;
    }
    for (k, v) in overrides.iter().filter(|(k, _)| is_vehicle(k)) {
        spec = spec::apply_override(&spec, k, v)?;
    }
    let plan = Plan::new(spec).map_err(|error| IoError::Plan { origin, error })?;
    Ok(Loaded { source, plan })
}

/// Splits `KEY=VALUE`.
pub fn parse_override(s: &str) -> Result<(String, String), String> {
    match s.split_once('=') {
        Some((k, v)) if !k.trim().is_empty() => Ok((k.trim().to_string(), v.trim().to_string())),
        _ => Err(format!("expected KEY=VALUE, got `{s}`")),
    }
}
