//! Aerodynamic model validation (placeholder while being written).
