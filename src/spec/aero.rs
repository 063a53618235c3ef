//! Aerodynamic model specs (placeholder while being written).
