//! Aerodynamic models (placeholder while being written).
