//! Convergence of Monte Carlo estimates: the running mean and running percentiles of a metric
//! over the first n runs, with confidence bands, at a chosen set of n (e.g. logarithmically
//! spaced, [`log_spaced_counts`]) so the output stays small.
//!
//! The values are taken in the order given, which should be run-index order, so the first n
//! values are the campaign as it stood after n runs.
//!
//! Bands at confidence c:
//! - mean: the normal-theory band mean ± z s/√n with z = Φ⁻¹((1 + c)/2) and s the sample
//!   standard deviation (divisor n − 1) of the first n values; none for n = 1.
//! - percentile q: the distribution-free order-statistic band [x_(l), x_(u)] (1-based ranks of
//!   the first n values sorted): with B ~ Binomial(n, q), P(x_(l) ≤ ξ_q < x_(u)) =
//!   P(l ≤ B ≤ u − 1) (Conover 1999, *Practical Nonparametric Statistics*, 3rd ed., §3.2;
//!   Hahn and Meeker 1991, *Statistical Intervals*, §5.2). We take l the largest rank with
//!   P(B ≤ l − 1) ≤ (1 − c)/2 and u the smallest with P(B ≤ u − 1) ≥ (1 + c)/2, an
//!   equal-tailed band whose coverage is at least c for a continuous metric. When no rank
//!   qualifies (too few runs for a tail percentile, e.g. fewer than 59 runs for the upper end of
//!   a 90 % band of the 95th percentile) that side of the band is `None`: unbounded.
//!
//! Cost: one sort of the first n values per requested n, O(Σ n log n), about 5 sorts of the
//! full sample with 10 logarithmically spaced counts per decade.

use super::descriptive::{Sample, quantile_sorted};
use super::special::{binomial_cdf, normal_quantile};
use super::{StatsError, check_open_unit, check_percent};

/// Running estimate of one percentile with its order-statistic band.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PercentileBand {
    /// The percent, in [0, 100].
    pub percent: f64,
    /// Type-7 percentile of the first n values.
    pub estimate: f64,
    /// Lower end of the band, `None` if unbounded.
    pub lo: Option<f64>,
    /// Upper end of the band, `None` if unbounded.
    pub hi: Option<f64>,
}

/// The estimates after the first n values.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ConvergencePoint {
    /// Number of values.
    pub n: usize,
    /// Mean of the first n values.
    pub mean: f64,
    /// Half-width z s/√n of the mean's band; `None` for n = 1.
    pub mean_half_width: Option<f64>,
    /// The requested percentiles, in the order requested.
    pub percentiles: Vec<PercentileBand>,
}

/// The 1-based order-statistic ranks (l, u) of the band of the `percent` percentile of n values
/// at `confidence` (module doc); `None` for a side no rank can bound.
///
/// # Errors
/// [`StatsError::InvalidParam`] for a percent outside [0, 100] or a confidence outside (0, 1).
pub fn percentile_rank_band(
    n: usize,
    percent: f64,
    confidence: f64,
) -> Result<(Option<usize>, Option<usize>), StatsError> {
    check_percent(percent)?;
    check_open_unit("confidence", confidence)?;
    if n == 0 {
        return Ok((None, None));
    }
    let q = percent / 100.0;
    let tail = 0.5 * (1.0 - confidence);
    let cdf = |k: usize| binomial_cdf(k as u64, n as u64, q);
    // l: largest in 1..=n with cdf(l − 1) ≤ tail (cdf increases with its argument).
    let lo = if cdf(0) > tail {
        None
    } else {
        let (mut good, mut bad) = (1usize, n + 1);
        while bad - good > 1 {
            let mid = good + (bad - good) / 2;
            if cdf(mid - 1) <= tail {
                good = mid;
            } else {
                bad = mid;
            }
        }
        Some(good)
    };
    // u: smallest in 1..=n with cdf(u − 1) ≥ 1 − tail.
    let hi = if cdf(n - 1) < 1.0 - tail {
        None
    } else {
        let (mut bad, mut good) = (0usize, n);
        while good - bad > 1 {
            let mid = bad + (good - bad) / 2;
            if cdf(mid - 1) >= 1.0 - tail {
                good = mid;
            } else {
                bad = mid;
            }
        }
        Some(good)
    };
    Ok((lo, hi))
}

/// Counts from `n_min` to `n_max` spaced evenly in log10, `per_decade` per decade (rounded,
/// deduplicated, ascending), always including `n_min` and `n_max`. Empty if
/// `n_max < n_min` or `n_max == 0`.
#[must_use]
pub fn log_spaced_counts(n_min: usize, n_max: usize, per_decade: usize) -> Vec<usize> {
    let n_min = n_min.max(1);
    if n_max < n_min {
        return Vec::new();
    }
    let per_decade = per_decade.max(1) as f64;
    let mut out = vec![n_min];
    for i in 0.. {
        let v = 10f64.powf(f64::from(i) / per_decade).round();
        if v >= n_max as f64 {
            break;
        }
        if v > n_min as f64 {
            out.push(v as usize);
        }
    }
    out.push(n_max);
    out.dedup();
    out
}

/// The running mean and percentiles of `sample` (in its input order) after each of the first
/// `counts` values, with bands at `confidence`. Counts are sorted and deduplicated; the result
/// is in ascending n.
///
/// # Errors
/// [`StatsError::InvalidParam`] for a count of 0 or above the sample size, a percent outside
/// [0, 100] or a confidence outside (0, 1).
pub fn convergence(
    sample: &Sample,
    counts: &[usize],
    percents: &[f64],
    confidence: f64,
) -> Result<Vec<ConvergencePoint>, StatsError> {
    check_open_unit("confidence", confidence)?;
    for &p in percents {
        check_percent(p)?;
    }
    let values = sample.values();
    let mut counts = counts.to_vec();
    counts.sort_unstable();
    counts.dedup();
    if let Some(&bad) = counts.iter().find(|&&n| n == 0 || n > values.len()) {
        return Err(StatsError::InvalidParam {
            name: "count",
            requirement: "between 1 and the number of values",
            value: bad as f64,
        });
    }
    let z = normal_quantile(0.5 * (1.0 + confidence));
    // Welford's running mean and sum of squared deviations.
    let (mut mean, mut m2, mut seen) = (0.0, 0.0, 0usize);
    let mut prefix = Vec::with_capacity(counts.last().copied().unwrap_or(0));
    let mut out = Vec::with_capacity(counts.len());
    for n in counts {
        for &x in &values[seen..n] {
            seen += 1;
            let d = x - mean;
            mean += d / seen as f64;
            m2 += d * (x - mean);
        }
        let mean_half_width = (n > 1).then(|| z * (m2.max(0.0) / (n - 1) as f64).sqrt() / (n as f64).sqrt());
        prefix.clear();
        prefix.extend_from_slice(&values[..n]);
        prefix.sort_unstable_by(f64::total_cmp);
        let percentiles = percents
            .iter()
            .map(|&percent| {
                let (l, u) = percentile_rank_band(n, percent, confidence)?;
                Ok(PercentileBand {
                    percent,
                    estimate: quantile_sorted(&prefix, percent / 100.0),
                    lo: l.map(|r| prefix[r - 1]),
                    hi: u.map(|r| prefix[r - 1]),
                })
            })
            .collect::<Result<_, StatsError>>()?;
        out.push(ConvergencePoint { n, mean, mean_half_width, percentiles });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::stream;
    use rand_distr::{Distribution, StandardNormal};

    /// P(B ≤ k), B ~ Bin(n, q), by direct summation.
    fn brute_cdf(k: usize, n: usize, q: f64) -> f64 {
        crate::stats::special::tests::brute_binomial_cdf(k as u64, n as u64, q)
    }

    #[test]
    fn rank_bands_are_the_tightest_equal_tailed_ones() {
        for &(n, percent, c) in
            &[(100usize, 50.0, 0.95), (1000, 95.0, 0.9), (58, 95.0, 0.9), (59, 95.0, 0.9), (300, 1.0, 0.95)]
        {
            let q = percent / 100.0;
            let tail = 0.5 * (1.0 - c);
            let (l, u) = percentile_rank_band(n, percent, c).unwrap();
            if let Some(l) = l {
                assert!(brute_cdf(l - 1, n, q) <= tail + 1e-12);
                assert!(l == n || brute_cdf(l, n, q) > tail - 1e-12, "n={n} p={percent}: l={l} not largest");
            } else {
                assert!((1.0 - q).powi(n as i32) > tail);
            }
            if let Some(u) = u {
                assert!(brute_cdf(u - 1, n, q) >= 1.0 - tail - 1e-12);
                assert!(
                    u == 1 || brute_cdf(u - 2, n, q) < 1.0 - tail + 1e-12,
                    "n={n} p={percent}: u={u} not smallest"
                );
            }
        }
        // The median of 100 at 95 %: ranks 40 and 61 (Conover's table A3 / the binomial).
        assert_eq!(percentile_rank_band(100, 50.0, 0.95).unwrap(), (Some(40), Some(61)));
        // At 90 %, the 95th percentile's upper end needs P(B ≤ n − 1) = 1 − 0.95^n ≥ 0.95,
        // n ≥ 59; so does the 5th percentile's lower end.
        assert_eq!(percentile_rank_band(58, 95.0, 0.9).unwrap(), (Some(52), None));
        assert_eq!(percentile_rank_band(59, 95.0, 0.9).unwrap().1, Some(59));
        assert_eq!(percentile_rank_band(58, 5.0, 0.9).unwrap().0, None);
        assert_eq!(percentile_rank_band(59, 5.0, 0.9).unwrap().0, Some(1));
    }

    #[test]
    fn log_spacing() {
        assert_eq!(log_spaced_counts(10, 1000, 2), vec![10, 32, 100, 316, 1000]);
        assert_eq!(log_spaced_counts(1, 5, 10), vec![1, 2, 3, 4, 5]);
        assert_eq!(log_spaced_counts(7, 7, 10), vec![7]);
        assert!(log_spaced_counts(8, 7, 10).is_empty());
        let c = log_spaced_counts(1, 1_000_000, 10);
        assert!(c.len() <= 61 && c.windows(2).all(|w| w[0] < w[1]) && *c.last().unwrap() == 1_000_000);
    }

    #[test]
    fn running_estimates_match_direct_computation() {
        let mut rng = stream(4, 0, "synthetic");
        let xs: Vec<f64> =
            (0..5000).map(|_| 10.0 + 2.0 * Distribution::<f64>::sample(&StandardNormal, &mut rng)).collect();
        let s = Sample::new(&xs).unwrap();
        let counts = log_spaced_counts(1, xs.len(), 5);
        let pts = convergence(&s, &counts, &[50.0, 99.0], 0.95).unwrap();
        assert_eq!(pts.len(), counts.len());
        assert_eq!(pts[0].mean_half_width, None);
        for pt in &pts {
            let head = Sample::new(&xs[..pt.n]).unwrap();
            assert!((pt.mean - head.mean()).abs() < 1e-12);
            if let Some(h) = pt.mean_half_width {
                let want = 1.959_963_984_540_054 * head.std().unwrap() / (pt.n as f64).sqrt();
                assert!((h - want).abs() < 1e-12 * want);
            }
            for b in &pt.percentiles {
                assert_eq!(b.estimate, head.percentile(b.percent).unwrap());
                if let (Some(lo), Some(hi)) = (b.lo, b.hi) {
                    assert!(lo <= b.estimate && b.estimate <= hi);
                }
            }
        }
        // After 5000 values the bands have the expected widths: 2 · 1.96 · 2/√5000 = 0.111 for
        // the mean, about 2 · 1.96 · 1.2533 · 2/√5000 = 0.139 for the median.
        let last = pts.last().unwrap();
        let h = last.mean_half_width.unwrap();
        assert!((2.0 * h - 0.111).abs() < 0.01 && (last.mean - 10.0).abs() < 2.0 * h);
        let med = last.percentiles[0];
        assert!((med.hi.unwrap() - med.lo.unwrap() - 0.139).abs() < 0.04);
        assert!(convergence(&s, &[0], &[50.0], 0.9).is_err());
        assert!(convergence(&s, &[5001], &[50.0], 0.9).is_err());
    }

    // Coverage of the order-statistic band of the 90th percentile of a standard normal
    // (ξ = 1.2815515655446004): 400 data sets of 200 values at 90 %; the band is conservative
    // (coverage ≥ 0.90), and the binomial standard error of the observed rate is 0.015.
    #[test]
    fn percentile_band_covers_at_the_nominal_rate() {
        let xi = 1.281_551_565_544_600_4;
        let mut hits = 0;
        for i in 0..400 {
            let mut rng = stream(8, i, "synthetic");
            let xs: Vec<f64> = (0..200).map(|_| StandardNormal.sample(&mut rng)).collect();
            let s = Sample::new(&xs).unwrap();
            let pt = &convergence(&s, &[200], &[90.0], 0.9).unwrap()[0];
            let b = pt.percentiles[0];
            hits += usize::from(b.lo.unwrap() <= xi && xi < b.hi.unwrap());
        }
        let rate = hits as f64 / 400.0;
        assert!((0.86..=0.97).contains(&rate), "coverage {rate}");
    }
}
