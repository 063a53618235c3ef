//! Bootstrap confidence intervals of the mean and of any percentile, by the percentile method.
//!
//! Method (Efron and Tibshirani 1993, *An Introduction to the Bootstrap*, ch. 13): draw B
//! bootstrap replicates of the statistic, each the statistic of a resample of n values drawn
//! with replacement; the interval at confidence c is the pair of type-7 quantiles at (1 − c)/2
//! and (1 + c)/2 of the replicates.
//!
//! Random draws come from [`crate::rng::stream`]`(seed, group_index, "bootstrap")`: `seed` is
//! the campaign seed and `group_index` the position of the summary group (0 when the campaign
//! is not grouped). Every interval starts from a fresh copy of that stream, so an interval is a
//! pure function of (values, statistic, resamples, confidence, seed, group index) and does not
//! depend on which other intervals are computed or in which order.
//!
//! Replicates of the mean resample indices uniformly (`random_range(0..n)`). This costs
//! O(B n): about 0.5 s per 50 resamples of 10^6 values in the dev profile, so 2000 resamples
//! of 10^6 runs take many seconds; callers summarising very large campaigns may lower B for the
//! mean (the normal-theory band of [`super::convergence`] is then a close substitute).
//!
//! Replicates of a percentile use the exact distribution of the order statistics of a
//! resample instead of resampling, so they cost O(B) after the sort (Maritz and Jarrett 1978,
//! "A note on estimating the variance of the sample median", JASA 73): a resample is
//! x_(⌊n Uᵢ⌋) for n uniforms Uᵢ on [0, 1) and the sorted sample x_(0) ≤ … ≤ x_(n−1); the map
//! u ↦ x_(⌊n u⌋) is non-decreasing, so the resample's r-th smallest value is x_(⌊n U_(r)⌋)
//! with U_(r) the r-th order statistic of the uniforms, distributed Beta(r, n − r + 1). The
//! next one, U_(r+1), is U_(r) plus (1 − U_(r)) times the minimum of n − r further uniforms,
//! 1 − V^{1/(n−r)}. The type-7 percentile of the resample interpolates between those two,
//! exactly as if the resample had been drawn and sorted (a test checks this against the full
//! enumeration of all resamples of a small sample).

use super::descriptive::{Sample, quantile_sorted};
use super::{StatsError, check_open_unit, check_percent};
use crate::rng::{StreamRng, stream};
use rand::RngExt;
use rand_distr::{Beta, Distribution};

/// The stream name of the bootstrap draws.
pub const BOOTSTRAP_STREAM: &str = "bootstrap";

/// Default number of bootstrap resamples.
pub const DEFAULT_RESAMPLES: usize = 2000;

/// Default confidence level of the intervals.
pub const DEFAULT_CONFIDENCE: f64 = 0.95;

/// Settings of a bootstrap interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BootstrapConfig {
    /// Number of resamples B (at least 1).
    pub resamples: usize,
    /// Two-sided confidence level, in (0, 1).
    pub confidence: f64,
    /// Campaign seed, the first key of the random stream.
    pub seed: u64,
    /// Index of the summary group (0 if ungrouped), the second key of the random stream.
    pub group_index: u64,
}

impl BootstrapConfig {
    /// [`DEFAULT_RESAMPLES`] resamples at [`DEFAULT_CONFIDENCE`] for the given stream key.
    #[must_use]
    pub fn new(seed: u64, group_index: u64) -> BootstrapConfig {
        BootstrapConfig { resamples: DEFAULT_RESAMPLES, confidence: DEFAULT_CONFIDENCE, seed, group_index }
    }

    fn check(&self) -> Result<(), StatsError> {
        check_open_unit("confidence", self.confidence)?;
        if self.resamples == 0 {
            return Err(StatsError::InvalidParam {
                name: "resamples",
                requirement: "at least 1",
                value: 0.0,
            });
        }
        Ok(())
    }

    fn rng(&self) -> StreamRng {
        stream(self.seed, self.group_index, BOOTSTRAP_STREAM)
    }
}

/// A confidence interval [lo, hi].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Interval {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

impl Interval {
    /// Whether `v` lies in [lo, hi].
    #[must_use]
    pub fn contains(&self, v: f64) -> bool {
        self.lo <= v && v <= self.hi
    }
}

/// The percentile interval of the replicates.
fn percentile_interval(mut replicates: Vec<f64>, confidence: f64) -> Interval {
    replicates.sort_unstable_by(f64::total_cmp);
    let tail = 0.5 * (1.0 - confidence);
    Interval { lo: quantile_sorted(&replicates, tail), hi: quantile_sorted(&replicates, 1.0 - tail) }
}

/// B replicates of the mean by index resampling.
fn mean_replicates(values: &[f64], resamples: usize, rng: &mut StreamRng) -> Vec<f64> {
    let n = values.len();
    (0..resamples).map(|_| (0..n).map(|_| values[rng.random_range(0..n)]).sum::<f64>() / n as f64).collect()
}

/// B replicates of the type-7 quantile at fraction `q` from order-statistic draws (module doc).
fn quantile_replicates(sorted: &[f64], q: f64, resamples: usize, rng: &mut StreamRng) -> Vec<f64> {
    let n = sorted.len();
    if n == 1 {
        return vec![sorted[0]; resamples];
    }
    let h = (n - 1) as f64 * q;
    let j = h.floor() as usize;
    let frac = h - j as f64;
    // 1-based rank of the lower order statistic.
    let r = j + 1;
    let beta = Beta::new(r as f64, (n - r + 1) as f64).expect("both shape parameters are at least 1");
    let at = |u: f64| sorted[((n as f64 * u) as usize).min(n - 1)];
    (0..resamples)
        .map(|_| {
            let u = beta.sample(rng);
            let lo = at(u);
            if frac == 0.0 || r == n {
                return lo;
            }
            // Minimum of n − r uniforms: 1 − V^{1/(n−r)}, V = 1 − random in (0, 1].
            let v = 1.0 - rng.random::<f64>();
            let min = -(v.ln() / (n - r) as f64).exp_m1();
            let hi = at(u + (1.0 - u) * min);
            lo + frac * (hi - lo)
        })
        .collect()
}

/// Percentile-method bootstrap interval of the mean.
///
/// # Errors
/// [`StatsError::InvalidParam`] for a confidence outside (0, 1) or zero resamples.
pub fn mean_ci(sample: &Sample, cfg: &BootstrapConfig) -> Result<Interval, StatsError> {
    cfg.check()?;
    let reps = mean_replicates(sample.values(), cfg.resamples, &mut cfg.rng());
    Ok(percentile_interval(reps, cfg.confidence))
}

/// Percentile-method bootstrap interval of the type-7 percentile `percent` (in [0, 100]).
///
/// # Errors
/// [`StatsError::InvalidParam`] for a bad percent, confidence or resample count.
pub fn percentile_ci(sample: &Sample, percent: f64, cfg: &BootstrapConfig) -> Result<Interval, StatsError> {
    cfg.check()?;
    check_percent(percent)?;
    let reps = quantile_replicates(sample.sorted(), percent / 100.0, cfg.resamples, &mut cfg.rng());
    Ok(percentile_interval(reps, cfg.confidence))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_distr::StandardNormal;

    fn normal_data(seed: u64, index: u64, n: usize) -> Vec<f64> {
        let mut rng = stream(seed, index, "synthetic");
        (0..n).map(|_| StandardNormal.sample(&mut rng)).collect()
    }

    /// Every resample of `xs` (n^n index tuples, equally likely), mapped by `stat`.
    fn exact_bootstrap(xs: &[f64], stat: impl Fn(&mut Vec<f64>) -> f64) -> Vec<f64> {
        let n = xs.len();
        let total = n.pow(n as u32);
        let mut out = Vec::with_capacity(total);
        let mut buf = vec![0.0; n];
        for code in 0..total {
            let mut c = code;
            for slot in buf.iter_mut() {
                *slot = xs[c % n];
                c /= n;
            }
            out.push(stat(&mut buf));
        }
        out
    }

    /// Largest difference of the empirical distribution functions of two samples.
    fn ks_distance(a: &[f64], b: &[f64]) -> f64 {
        let (mut a, mut b) = (a.to_vec(), b.to_vec());
        a.sort_unstable_by(f64::total_cmp);
        b.sort_unstable_by(f64::total_cmp);
        let mut worst: f64 = 0.0;
        for &x in a.iter().chain(&b) {
            let fa = a.partition_point(|v| *v <= x) as f64 / a.len() as f64;
            let fb = b.partition_point(|v| *v <= x) as f64 / b.len() as f64;
            worst = worst.max((fa - fb).abs());
        }
        worst
    }

    // The replicate generators against the exact bootstrap distribution of a 6-value sample
    // (all 46 656 resamples). With 100 000 replicates the Kolmogorov distance of a correct
    // generator stays below 0.0062 with probability 0.999; the bound is 0.008.
    #[test]
    fn replicates_follow_the_exact_bootstrap_distribution() {
        let xs = [0.0, 1.0, 3.0, 7.0, 15.0, 31.0];
        let mut sorted = xs.to_vec();
        sorted.sort_unstable_by(f64::total_cmp);
        for q in [0.3, 0.5, 0.73, 0.8, 0.0, 1.0] {
            let exact = exact_bootstrap(&xs, |b| {
                b.sort_unstable_by(f64::total_cmp);
                quantile_sorted(b, q)
            });
            let mc = quantile_replicates(&sorted, q, 100_000, &mut stream(3, 0, BOOTSTRAP_STREAM));
            let d = ks_distance(&exact, &mc);
            assert!(d < 0.008, "q = {q}: distance {d}");
        }
        let exact = exact_bootstrap(&xs, |b| b.iter().sum::<f64>() / 6.0);
        let mc = mean_replicates(&xs, 100_000, &mut stream(3, 0, BOOTSTRAP_STREAM));
        let d = ks_distance(&exact, &mc);
        assert!(d < 0.008, "mean: distance {d}");
    }

    // 400 synthetic standard-normal data sets of 40 values, 90 % intervals. The percentile
    // interval of the mean is known to run slightly narrow at small n (expected coverage about
    // 0.888 here); the binomial standard error of the observed rate is 0.015, and the accepted
    // band [0.85, 0.95] is about ±3 of them around the nominal 0.90.
    #[test]
    fn intervals_cover_the_true_mean_and_median_at_the_nominal_rate() {
        let (sets, n) = (400, 40);
        let (mut mean_hits, mut median_hits) = (0, 0);
        for i in 0..sets {
            let s = Sample::new(&normal_data(11, i, n)).unwrap();
            let cfg = BootstrapConfig { resamples: 1000, confidence: 0.9, seed: 5, group_index: i };
            mean_hits += usize::from(mean_ci(&s, &cfg).unwrap().contains(0.0));
            median_hits += usize::from(percentile_ci(&s, 50.0, &cfg).unwrap().contains(0.0));
        }
        let (m, p) = (mean_hits as f64 / sets as f64, median_hits as f64 / sets as f64);
        assert!((0.85..=0.95).contains(&m), "mean coverage {m}");
        assert!((0.85..=0.95).contains(&p), "median coverage {p}");
    }

    #[test]
    fn intervals_are_reproducible_and_keyed() {
        let s = Sample::new(&normal_data(1, 0, 200)).unwrap();
        let cfg = BootstrapConfig::new(9, 2);
        let a = (mean_ci(&s, &cfg).unwrap(), percentile_ci(&s, 95.0, &cfg).unwrap());
        // Order of requests does not matter: each interval restarts the stream.
        let b95 = percentile_ci(&s, 95.0, &cfg).unwrap();
        let bmean = mean_ci(&s, &cfg).unwrap();
        assert_eq!(a, (bmean, b95));
        let other = mean_ci(&s, &BootstrapConfig::new(9, 3)).unwrap();
        assert_ne!(a.0, other);
        assert!(a.0.lo < s.mean() && s.mean() < a.0.hi);
        let p95 = s.percentile(95.0).unwrap();
        assert!(a.1.lo <= p95 && p95 <= a.1.hi);
        let bad = BootstrapConfig { confidence: 1.0, ..cfg };
        assert!(mean_ci(&s, &bad).is_err());
        assert!(percentile_ci(&s, -1.0, &cfg).is_err());
        // A single value: a degenerate interval.
        let one = Sample::new(&[4.0]).unwrap();
        assert_eq!(percentile_ci(&one, 50.0, &cfg).unwrap(), Interval { lo: 4.0, hi: 4.0 });
    }
}
