//! Generic ODE steppers (placeholder while being written).
