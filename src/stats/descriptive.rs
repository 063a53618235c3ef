//! Descriptive statistics of one scalar metric: count, mean, standard deviation (divisor
//! n − 1), minimum, maximum and percentiles.
//!
//! Missing values (NaN, or `None` in [`Sample::from_options`]) are excluded here and counted
//! in [`Sample::missing`]; infinite values are rejected with [`StatsError::Infinite`], since
//! they would make the mean and standard deviation meaningless.
//!
//! Percentiles follow definition 7 of Hyndman and Fan (1996, "Sample quantiles in statistical
//! packages", The American Statistician 50(4)), the default of numpy (`method="linear"`), polars
//! (`interpolation="linear"`) and R: for the q-th quantile (q = percent / 100) of the sorted
//! values x₀ ≤ … ≤ x_{n−1}, h = (n − 1) q, j = ⌊h⌋ and the result is
//! x_j + (h − j)(x_{j+1} − x_j).
//!
//! The mean is a compensated (Neumaier) sum divided by n; the variance uses the corrected
//! two-pass algorithm of Chan, Golub and LeVeque (1983, "Algorithms for computing the sample
//! variance", The American Statistician 37(3)), so both agree with numpy to about 1e-15
//! relative even for 10^6 values with a large common offset.

use super::{StatsError, check_percent};

/// The percentiles reported by default.
pub const DEFAULT_PERCENTILES: [f64; 5] = [1.0, 5.0, 50.0, 95.0, 99.0];

/// The type-7 quantile of ascending `sorted` values at fraction `q` (see the module doc).
///
/// `q` is clamped to [0, 1]; the result is NaN for an empty slice or a NaN `q`. The slice must
/// be sorted ascending and free of NaN (not checked).
#[must_use]
pub fn quantile_sorted(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() || q.is_nan() {
        return f64::NAN;
    }
    let h = (sorted.len() - 1) as f64 * q.clamp(0.0, 1.0);
    let j = h.floor() as usize;
    let frac = h - j as f64;
    if j + 1 >= sorted.len() || frac == 0.0 {
        return sorted[j.min(sorted.len() - 1)];
    }
    let (lo, hi) = (sorted[j], sorted[j + 1]);
    lo + frac * (hi - lo)
}

/// Neumaier's compensated sum.
pub(crate) fn compensated_sum(values: impl IntoIterator<Item = f64>) -> f64 {
    let (mut sum, mut comp) = (0.0_f64, 0.0_f64);
    for v in values {
        let t = sum + v;
        if sum.abs() >= v.abs() {
            comp += (sum - t) + v;
        } else {
            comp += (v - t) + sum;
        }
        sum = t;
    }
    sum + comp
}

/// Mean and sample standard deviation (divisor n − 1; `None` below 2 values) of `values`.
pub(crate) fn mean_std(values: &[f64]) -> (f64, Option<f64>) {
    let n = values.len() as f64;
    let mean = compensated_sum(values.iter().copied()) / n;
    if values.len() < 2 {
        return (mean, None);
    }
    let ss = compensated_sum(values.iter().map(|v| (v - mean) * (v - mean)));
    let s = compensated_sum(values.iter().map(|v| v - mean));
    let var = ((ss - s * s / n) / (n - 1.0)).max(0.0);
    (mean, Some(var.sqrt()))
}

/// The non-missing values of one metric, in their original (run) order and sorted.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    values: Vec<f64>,
    sorted: Vec<f64>,
    missing: usize,
}

impl Sample {
    /// A sample of `values`; NaN values are excluded and counted as missing.
    ///
    /// # Errors
    /// [`StatsError::Infinite`] for an infinite value, [`StatsError::TooFew`] if no value is
    /// left.
    pub fn new(values: &[f64]) -> Result<Sample, StatsError> {
        Sample::from_options(values.iter().map(|v| Some(*v)))
    }

    /// A sample of optional values (nullable columns); `None` and NaN are excluded and counted
    /// as missing.
    ///
    /// # Errors
    /// As [`Sample::new`]; the index of an infinite value counts every input item.
    pub fn from_options(values: impl IntoIterator<Item = Option<f64>>) -> Result<Sample, StatsError> {
        let mut kept = Vec::new();
        let mut missing = 0;
        for (index, v) in values.into_iter().enumerate() {
            match v {
                Some(v) if v.is_infinite() => return Err(StatsError::Infinite { index, value: v }),
                Some(v) if !v.is_nan() => kept.push(v),
                _ => missing += 1,
            }
        }
        if kept.is_empty() {
            return Err(StatsError::TooFew { needed: 1, got: 0 });
        }
        let mut sorted = kept.clone();
        sorted.sort_unstable_by(f64::total_cmp);
        Ok(Sample { values: kept, sorted, missing })
    }

    /// Number of values (never 0).
    #[must_use]
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// Always false: a sample holds at least one value.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Number of excluded (missing) inputs.
    #[must_use]
    pub fn missing(&self) -> usize {
        self.missing
    }

    /// The values in input order.
    #[must_use]
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The values in ascending order.
    #[must_use]
    pub fn sorted(&self) -> &[f64] {
        &self.sorted
    }

    /// The arithmetic mean.
    #[must_use]
    pub fn mean(&self) -> f64 {
        mean_std(&self.values).0
    }

    /// The sample standard deviation (divisor n − 1); `None` for a single value.
    #[must_use]
    pub fn std(&self) -> Option<f64> {
        mean_std(&self.values).1
    }

    /// The smallest value.
    #[must_use]
    pub fn min(&self) -> f64 {
        self.sorted[0]
    }

    /// The largest value.
    #[must_use]
    pub fn max(&self) -> f64 {
        self.sorted[self.sorted.len() - 1]
    }

    /// The type-7 percentile, `percent` in [0, 100].
    ///
    /// # Errors
    /// [`StatsError::InvalidParam`] for a percent outside [0, 100].
    pub fn percentile(&self, percent: f64) -> Result<f64, StatsError> {
        check_percent(percent)?;
        Ok(quantile_sorted(&self.sorted, percent / 100.0))
    }

    /// The full summary, with the given percentiles (e.g. [`DEFAULT_PERCENTILES`]).
    ///
    /// # Errors
    /// [`StatsError::InvalidParam`] for a percent outside [0, 100].
    pub fn summary(&self, percents: &[f64]) -> Result<Summary, StatsError> {
        let (mean, std) = mean_std(&self.values);
        let percentiles = percents
            .iter()
            .map(|&percent| Ok(Percentile { percent, value: self.percentile(percent)? }))
            .collect::<Result<_, StatsError>>()?;
        Ok(Summary {
            count: self.len(),
            missing: self.missing,
            mean,
            std,
            min: self.min(),
            max: self.max(),
            percentiles,
        })
    }
}

/// One percentile of a summary.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Percentile {
    /// The percent, in [0, 100].
    pub percent: f64,
    /// The type-7 sample percentile.
    pub value: f64,
}

/// Descriptive statistics of one metric.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    /// Number of values used.
    pub count: usize,
    /// Number of missing inputs excluded.
    pub missing: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (divisor n − 1); `None` for a single value.
    pub std: Option<f64>,
    /// Minimum.
    pub min: f64,
    /// Maximum.
    pub max: f64,
    /// The requested percentiles, in the order requested.
    pub percentiles: Vec<Percentile>,
}

/// The summary of `values` (NaN excluded) with the given percentiles.
///
/// # Errors
/// As [`Sample::new`] and [`Sample::summary`].
pub fn summarize(values: &[f64], percents: &[f64]) -> Result<Summary, StatsError> {
    Sample::new(values)?.summary(percents)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn type7_percentiles_match_hand_computation() {
        // Sorted: 1 2 3 4 10 (n = 5). h = 4 q.
        let s = Sample::new(&[4.0, 1.0, 10.0, 3.0, 2.0]).unwrap();
        let p = |x| s.percentile(x).unwrap();
        assert_eq!(p(0.0), 1.0);
        assert_eq!(p(100.0), 10.0);
        assert_eq!(p(50.0), 3.0); // h = 2
        assert!((p(90.0) - 7.6).abs() < 1e-12); // h = 3.6: 4 + 0.6 (10 − 4)
        assert!((p(10.0) - 1.4).abs() < 1e-12); // h = 0.4: 1 + 0.4 (2 − 1)
        assert!((p(99.0) - 9.76).abs() < 1e-12); // h = 3.96: 4 + 0.96 · 6
        assert!((p(1.0) - 1.04).abs() < 1e-12); // h = 0.04
        assert!((p(37.5) - 2.5).abs() < 1e-12); // h = 1.5
        // n = 4: 0 10 20 30, 5th percentile h = 0.15 → 1.5 (numpy.percentile gives 1.5).
        let s = Sample::new(&[30.0, 0.0, 20.0, 10.0]).unwrap();
        assert!((s.percentile(5.0).unwrap() - 1.5).abs() < 1e-12);
        assert!((s.percentile(95.0).unwrap() - 28.5).abs() < 1e-12);
        // A single value is every percentile.
        let s = Sample::new(&[7.0]).unwrap();
        assert_eq!(s.percentile(33.0).unwrap(), 7.0);
        assert_eq!(s.std(), None);
        assert!(s.percentile(101.0).is_err() && s.percentile(f64::NAN).is_err());
    }

    #[test]
    fn summary_excludes_missing_and_rejects_infinite() {
        let sum =
            summarize(&[2.0, f64::NAN, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0], &DEFAULT_PERCENTILES).unwrap();
        assert_eq!((sum.count, sum.missing), (8, 1));
        assert_eq!((sum.mean, sum.min, sum.max), (5.0, 2.0, 9.0));
        // Σ (x − 5)² = 32, divided by n − 1 = 7.
        assert!((sum.std.unwrap() - (32.0f64 / 7.0).sqrt()).abs() < 1e-15);
        assert_eq!(sum.percentiles.len(), 5);
        assert_eq!(sum.percentiles[2], Percentile { percent: 50.0, value: 4.5 });
        let s = Sample::from_options([Some(1.0), None, Some(3.0)]).unwrap();
        assert_eq!((s.len(), s.missing(), s.values()), (2, 1, &[1.0, 3.0][..]));
        assert!(matches!(Sample::new(&[1.0, f64::INFINITY]), Err(StatsError::Infinite { index: 1, .. })));
        assert!(matches!(Sample::new(&[f64::NAN]), Err(StatsError::TooFew { .. })));
    }

    #[test]
    fn mean_and_std_survive_a_large_offset() {
        // 1e6 + {0.1, 0.2, ..., 1.0}: mean 1e6 + 0.55, std of 0.1 .. 1.0 = sqrt(55/6)/10. The
        // inputs carry representation errors below 6e-11; the one-pass formula
        // (Σx² − n mean²) would be off by about 1e-3 here.
        let xs: Vec<f64> = (1..=10).map(|i| 1e6 + f64::from(i) / 10.0).collect();
        let s = Sample::new(&xs).unwrap();
        assert!((s.mean() - (1e6 + 0.55)).abs() < 1e-9);
        assert!((s.std().unwrap() - (55.0f64 / 6.0).sqrt() / 10.0).abs() < 1e-9);
    }
}
