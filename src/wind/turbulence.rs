//! Continuous turbulence (in progress: not yet part of any model).
