//! Loading a campaign file: parse, inline the vehicle file, apply `--set` overrides.
//!
//! `vehicle_file` is resolved relative to the directory of the campaign file. Its contents
//! are inlined into the resolved spec (and `vehicle_file` cleared), so the spec hash covers
//! the vehicle data, not its location. Overrides are applied after inlining, so
//! `--set vehicle.dry_mass_kg=30` works for a vehicle given by file.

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
    if let Some(rel) = spec.vehicle_file.clone().filter(|_| spec.vehicle.is_none()) {
        let vpath = path.parent().unwrap_or(Path::new(".")).join(&rel);
        let vsrc = std::fs::read_to_string(&vpath).map_err(file_err(&vpath))?;
        spec.vehicle = Some(spec::parse_vehicle(&vsrc, &vpath.display().to_string())?);
        spec.vehicle_file = None;
    }
    for (k, v) in overrides {
        spec = spec::apply_override(&spec, k, v)?;
    }
    let plan = Plan::new(spec).map_err(|source| IoError::Plan { origin, source })?;
    Ok(Loaded { source, plan })
}

/// Splits `KEY=VALUE`.
pub fn parse_override(s: &str) -> Result<(String, String), String> {
    match s.split_once('=') {
        Some((k, v)) if !k.trim().is_empty() => Ok((k.trim().to_string(), v.trim().to_string())),
        _ => Err(format!("expected KEY=VALUE, got `{s}`")),
    }
}
