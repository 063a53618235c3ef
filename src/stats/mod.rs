//! Dispersion statistics (in progress).
