//! Campaign statistics: the computations behind `sortie summarize` and `sortie report`.
//!
//! - [`descriptive`]: count, mean, standard deviation, extremes and percentiles of one metric
//!   (percentiles by the linear interpolation of Hyndman and Fan's type 7, numpy's and
//!   polars' default).
//! - [`bootstrap`]: percentile-method bootstrap confidence intervals of the mean and of any
//!   percentile, reproducible from keyed random streams.
//! - [`dispersion`]: 2-D dispersion of point pairs (impact points): mean point, covariance,
//!   sigma and probability ellipses, CEP and R90/R95/R99, empirical and from the covariance.
//! - [`reliability`]: requirement checks by order statistics (Hanson and Beard, NASA
//!   TP-2010-216447): demonstrated reliability, runs needed, failures allowed.
//! - [`convergence`]: running mean and percentiles with confidence bands versus run count.
//! - [`campaign`]: all of the above per group of a campaign's runs (`sortie summarize`).
//! - [`special`]: the special functions these rest on (incomplete beta, error function,
//!   normal quantile).
//!
//! Every function here is pure: no files, clocks, printing or globals. Values are plain `f64`
//! in the unit of the metric they summarise; missing values (NaN, or `None` where an API takes
//! options) are excluded by these functions and counted, infinite values are rejected.

pub mod bootstrap;
pub mod campaign;
pub mod convergence;
pub mod descriptive;
pub mod dispersion;
pub mod reliability;
pub mod special;

pub use descriptive::{Sample, Summary};

/// Why a statistic could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StatsError {
    /// Not enough (non-missing) values.
    #[error("needs at least {needed} values, got {got}")]
    TooFew {
        /// Minimum count.
        needed: usize,
        /// Count given (after excluding missing values).
        got: usize,
    },
    /// An input value is infinite.
    #[error("value {index} is infinite ({value})")]
    Infinite {
        /// Position in the input.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A parameter is out of range.
    #[error("`{name}` must be {requirement}, got {value}")]
    InvalidParam {
        /// Parameter name.
        name: &'static str,
        /// What it must be.
        requirement: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// Two coordinate slices differ in length.
    #[error("coordinate slices differ in length ({first} and {second})")]
    LengthMismatch {
        /// Length of the first slice.
        first: usize,
        /// Length of the second slice.
        second: usize,
    },
    /// More failures than runs.
    #[error("{failures} failures out of {runs} runs")]
    FailuresExceedRuns {
        /// Failures given.
        failures: u64,
        /// Runs given.
        runs: u64,
    },
    /// The number of runs needed does not fit the search range (reliability too close to 1).
    #[error("more than {limit} runs would be needed")]
    TooManyRunsNeeded {
        /// The search limit.
        limit: u64,
    },
}

/// Checks that a probability-like parameter lies strictly between 0 and 1.
pub(crate) fn check_open_unit(name: &'static str, v: f64) -> Result<(), StatsError> {
    if v > 0.0 && v < 1.0 {
        Ok(())
    } else {
        Err(StatsError::InvalidParam { name, requirement: "strictly between 0 and 1", value: v })
    }
}

/// Checks that a percentile lies in [0, 100].
pub(crate) fn check_percent(v: f64) -> Result<(), StatsError> {
    if (0.0..=100.0).contains(&v) {
        Ok(())
    } else {
        Err(StatsError::InvalidParam { name: "percentile", requirement: "in [0, 100]", value: v })
    }
}
