//! Requirement checks by order statistics: what reliability a campaign demonstrates, whether
//! it demonstrates a requirement, and how many runs a requirement needs.
//!
//! Source: Hanson and Beard (2010), "Applying Monte Carlo Simulation to Launch Vehicle Design
//! and Requirements Analysis", NASA/TP-2010-216447, the binomial (order-statistic) method. Each
//! run passes or fails the requirement (e.g. `impact_range_m < 45000`); with n runs of which k
//! fail, the campaign demonstrates reliability p (probability of success) at confidence c when
//!
//! ```text
//! P(at most k failures | reliability p) = Σ_{i=0}^{k} C(n, i) (1 − p)^i p^(n−i)  ≤  1 − c,
//! ```
//!
//! that is, a system only p reliable would show so few failures with probability at most
//! 1 − c. The left side equals I_p(n − k, k + 1), the regularised incomplete beta function
//! (see [`super::special`]); it increases with p, so the largest demonstrated reliability is
//! the root of I_p(n − k, k + 1) = 1 − c, the one-sided Clopper–Pearson (1934) lower
//! confidence bound of the success probability. For k = 0 it is (1 − c)^(1/n), and the runs
//! needed are ⌈ln(1 − c) / ln p⌉ (852 for p = 0.9973, c = 0.90). The runs needed with k
//! failures allowed are the smallest n satisfying the inequality, which is monotone in n.
//!
//! The check is distribution-free: it assumes only independent runs, not a normal metric.

use super::special::binomial_cdf_xy;
use super::{StatsError, check_open_unit};

/// Largest n searched by [`runs_needed`].
pub const MAX_RUNS: u64 = 1 << 53;

/// P(at most `failures` failures in `runs` runs | reliability `p`).
fn pass_probability(runs: u64, failures: u64, p: f64) -> f64 {
    binomial_cdf_xy(failures, runs, p, 1.0 - p)
}

fn check_counts(runs: u64, failures: u64) -> Result<(), StatsError> {
    if runs == 0 {
        return Err(StatsError::TooFew { needed: 1, got: 0 });
    }
    if failures > runs {
        return Err(StatsError::FailuresExceedRuns { failures, runs });
    }
    Ok(())
}

/// The reliability demonstrated at confidence `confidence` by `runs` runs with `failures`
/// failures: the one-sided Clopper–Pearson lower bound (0 when every run failed).
///
/// # Errors
/// [`StatsError::TooFew`] for 0 runs, [`StatsError::FailuresExceedRuns`], and
/// [`StatsError::InvalidParam`] unless 0 < confidence < 1.
pub fn demonstrated_reliability(runs: u64, failures: u64, confidence: f64) -> Result<f64, StatsError> {
    check_counts(runs, failures)?;
    check_open_unit("confidence", confidence)?;
    if failures == runs {
        return Ok(0.0);
    }
    let target = 1.0 - confidence;
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    for _ in 0..2000 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if pass_probability(runs, failures, mid) <= target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(lo)
}

/// Whether `runs` runs with `failures` failures demonstrate `reliability` at `confidence`.
///
/// # Errors
/// As [`demonstrated_reliability`], and [`StatsError::InvalidParam`] unless
/// 0 < reliability < 1.
pub fn is_demonstrated(
    runs: u64,
    failures: u64,
    reliability: f64,
    confidence: f64,
) -> Result<bool, StatsError> {
    check_counts(runs, failures)?;
    check_open_unit("reliability", reliability)?;
    check_open_unit("confidence", confidence)?;
    Ok(pass_probability(runs, failures, reliability) <= 1.0 - confidence)
}

/// The smallest number of runs that demonstrates `reliability` at `confidence` if at most
/// `failures_allowed` of them fail.
///
/// # Errors
/// [`StatsError::InvalidParam`] unless 0 < reliability, confidence < 1;
/// [`StatsError::TooManyRunsNeeded`] beyond [`MAX_RUNS`].
pub fn runs_needed(reliability: f64, confidence: f64, failures_allowed: u64) -> Result<u64, StatsError> {
    check_open_unit("reliability", reliability)?;
    check_open_unit("confidence", confidence)?;
    let target = 1.0 - confidence;
    let ok = |n: u64| pass_probability(n, failures_allowed, reliability) <= target;
    // `lo` fails (n = k runs always show at most k failures); find a passing `hi`.
    let mut lo = failures_allowed;
    let mut hi = failures_allowed.saturating_add(1).max(2);
    while !ok(hi) {
        lo = hi;
        if hi >= MAX_RUNS {
            return Err(StatsError::TooManyRunsNeeded { limit: MAX_RUNS });
        }
        hi = hi.saturating_mul(2).min(MAX_RUNS);
    }
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if ok(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(hi)
}

/// The largest number of failures among `runs` runs that still demonstrates `reliability` at
/// `confidence`; `None` if even 0 failures do not.
///
/// # Errors
/// As [`is_demonstrated`].
pub fn failures_allowed(runs: u64, reliability: f64, confidence: f64) -> Result<Option<u64>, StatsError> {
    if !is_demonstrated(runs, 0, reliability, confidence)? {
        return Ok(None);
    }
    let ok = |k: u64| pass_probability(runs, k, reliability) <= 1.0 - confidence;
    // ok(lo) holds; ok(runs) fails (P = 1).
    let (mut lo, mut hi) = (0, runs);
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if ok(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(Some(lo))
}

/// A requirement check of one metric: the campaign's counts and the order-statistic verdict.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RequirementCheck {
    /// Runs evaluated.
    pub runs: u64,
    /// Runs failing the requirement.
    pub failures: u64,
    /// Required reliability p.
    pub reliability: f64,
    /// Required confidence c.
    pub confidence: f64,
    /// Reliability demonstrated at confidence c.
    pub demonstrated_reliability: f64,
    /// Whether p is demonstrated at c.
    pub demonstrated: bool,
    /// Failures the same number of runs could have had and still demonstrated p at c.
    pub failures_allowed: Option<u64>,
    /// The failures allowed in the planning figure [`RequirementCheck::runs_needed`].
    pub planned_failures: u64,
    /// Runs needed to demonstrate p at c with at most `planned_failures` failures.
    pub runs_needed: u64,
}

/// Checks a requirement at reliability `reliability` and confidence `confidence` against
/// `failures` failures in `runs` runs, and the runs needed with `planned_failures` failures.
///
/// # Errors
/// As [`demonstrated_reliability`], [`is_demonstrated`] and [`runs_needed`].
pub fn check_requirement(
    runs: u64,
    failures: u64,
    reliability: f64,
    confidence: f64,
    planned_failures: u64,
) -> Result<RequirementCheck, StatsError> {
    Ok(RequirementCheck {
        runs,
        failures,
        reliability,
        confidence,
        demonstrated_reliability: demonstrated_reliability(runs, failures, confidence)?,
        demonstrated: is_demonstrated(runs, failures, reliability, confidence)?,
        failures_allowed: failures_allowed(runs, reliability, confidence)?,
        planned_failures,
        runs_needed: runs_needed(reliability, confidence, planned_failures)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Σ_{i ≤ k} C(n, i) q^i p^(n−i), term by term.
    fn brute_pass(n: u64, k: u64, p: f64) -> f64 {
        let q = 1.0 - p;
        let mut term = p.powi(n as i32);
        let mut sum = 0.0;
        for i in 0..=k.min(n) {
            sum += term;
            term *= (n - i) as f64 / (i + 1) as f64 * q / p;
        }
        sum
    }

    /// The first n with brute_pass(n, k, p) ≤ 1 − c, counting up from k + 1.
    fn brute_runs_needed(p: f64, c: f64, k: u64) -> u64 {
        (k + 1..).find(|&n| brute_pass(n, k, p) <= 1.0 - c).unwrap()
    }

    #[test]
    fn runs_needed_match_the_published_and_brute_force_values() {
        // Hanson and Beard: 0 failures, 0.9973 at 90 % needs 852 runs; the usual
        // "rule of three" table: 0.99 at 95 % needs 299 runs with 0 failures, 473 with 1.
        assert_eq!(runs_needed(0.9973, 0.90, 0).unwrap(), 852);
        assert_eq!(runs_needed(0.99, 0.95, 0).unwrap(), 299);
        assert_eq!(runs_needed(0.99, 0.95, 1).unwrap(), 473);
        for &(p, c) in &[(0.9973, 0.90), (0.9973, 0.95), (0.99, 0.95), (0.999, 0.99), (0.9, 0.5), (0.95, 0.9)]
        {
            for k in 0..6 {
                assert_eq!(runs_needed(p, c, k).unwrap(), brute_runs_needed(p, c, k), "p={p} c={c} k={k}");
            }
        }
        // k = 0 in closed form: ⌈ln(1 − c) / ln p⌉.
        for (p, c) in [(0.999_99_f64, 0.9_f64), (0.999_999, 0.99)] {
            let want = ((1.0 - c).ln() / p.ln()).ceil() as u64;
            assert_eq!(runs_needed(p, c, 0).unwrap(), want);
        }
        assert!(runs_needed(1.0, 0.9, 0).is_err() && runs_needed(0.9, 0.0, 0).is_err());
    }

    #[test]
    fn demonstrated_reliability_is_the_clopper_pearson_bound() {
        // 0 failures: (1 − c)^(1/n); 852 runs demonstrate 0.9973 at 90 %, 851 do not.
        for n in [1u64, 10, 851, 852, 100_000] {
            let want = 0.1f64.powf(1.0 / n as f64);
            let got = demonstrated_reliability(n, 0, 0.9).unwrap();
            assert!((got - want).abs() < 1e-14, "n = {n}: {got} vs {want}");
        }
        assert!(demonstrated_reliability(852, 0, 0.9).unwrap() >= 0.9973);
        assert!(demonstrated_reliability(851, 0, 0.9).unwrap() < 0.9973);
        assert!(
            is_demonstrated(852, 0, 0.9973, 0.9).unwrap() && !is_demonstrated(851, 0, 0.9973, 0.9).unwrap()
        );
        // With failures: the bound solves the brute-force sum = 1 − c.
        for &(n, k, c) in &[(473u64, 1u64, 0.95), (1000, 7, 0.9), (50, 10, 0.99), (20, 19, 0.5)] {
            let p = demonstrated_reliability(n, k, c).unwrap();
            assert!((brute_pass(n, k, p) - (1.0 - c)).abs() < 1e-10, "n={n} k={k}: p={p}");
        }
        assert_eq!(demonstrated_reliability(5, 5, 0.9).unwrap(), 0.0);
        assert!(demonstrated_reliability(5, 6, 0.9).is_err() && demonstrated_reliability(0, 0, 0.9).is_err());
    }

    #[test]
    fn failures_allowed_and_the_combined_check_agree() {
        // 473 runs demonstrate 0.99 at 95 % with at most 1 failure; 298 runs not even with 0.
        assert_eq!(failures_allowed(473, 0.99, 0.95).unwrap(), Some(1));
        assert_eq!(failures_allowed(298, 0.99, 0.95).unwrap(), None);
        for n in [300u64, 1000, 5000] {
            let k = failures_allowed(n, 0.99, 0.95).unwrap().unwrap();
            assert!(brute_pass(n, k, 0.99) <= 0.05 && brute_pass(n, k + 1, 0.99) > 0.05, "n = {n}");
        }
        let chk = check_requirement(1000, 3, 0.99, 0.95, 2).unwrap();
        assert!(chk.demonstrated && chk.demonstrated_reliability > 0.99);
        assert_eq!(chk.runs_needed, runs_needed(0.99, 0.95, 2).unwrap());
        assert!(chk.failures_allowed.unwrap() >= 3);
    }
}
