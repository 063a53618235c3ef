//! Dispersion statistics (in progress: not yet used).
