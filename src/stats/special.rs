//! Special functions behind the statistics: the log-gamma function, the regularised incomplete
//! beta function (binomial tail probabilities), the error function, and the standard normal
//! distribution function and quantile.
//!
//! Sources:
//! - log-gamma: Stirling's series with Bernoulli-number coefficients (Abramowitz and Stegun
//!   1964, 6.1.40) for arguments of at least 10, and the recurrence Γ(z + 1) = z Γ(z) below.
//! - regularised incomplete beta I_x(a, b): the continued fraction of Abramowitz and Stegun
//!   26.5.8, evaluated by the modified Lentz method (Press et al., *Numerical Recipes*, 3rd ed.,
//!   §6.4), on the side x < (a + 1)/(a + b + 2) where it converges, with the symmetry
//!   I_x(a, b) = 1 − I_{1−x}(b, a) on the other side. Its prefactor x^a (1 − x)^b / B(a, b) is
//!   computed in the saddle-point form of Loader (2000, "Fast and accurate computation of
//!   binomial probabilities"): deviance terms `bd0` and Stirling corrections, so it stays
//!   accurate to about 1e-14 relative for a, b up to 10^9 and more, where differencing
//!   log-gamma values would lose up to 8 digits.
//! - binomial distribution: P(X ≤ k) = I_{1−q}(n − k, k + 1) for X ~ Bin(n, q) (Abramowitz and
//!   Stegun 26.5.24).
//! - error function: erf x = P(1/2, x²) and erfc x = Q(1/2, x²), the regularised incomplete
//!   gamma functions, by their power series and Lentz continued fraction (Numerical Recipes
//!   §6.2); relative accuracy about 1e-15, including the far tail of erfc.
//! - normal quantile: the starting value of Abramowitz and Stegun 26.2.23 (error below 4.5e-4)
//!   refined by Halley steps on the accurate distribution function, to about 1e-15.

use std::f64::consts::PI;

/// ½ ln(2π).
const HALF_LN_2PI: f64 = 0.918_938_533_204_672_8;

/// Below this magnitude a Lentz denominator is replaced (Numerical Recipes' FPMIN).
const TINY: f64 = 1e-300;

/// Relative convergence threshold of the series and continued fractions.
const EPS: f64 = 1e-16;

/// Stirling's correction ω(z) = ln Γ(z) − [(z − ½) ln z − z + ½ ln 2π] for z ≥ 10, by its
/// asymptotic series through the B14 term (the first omitted term is below 1e-19 there).
fn stirling_series(z: f64) -> f64 {
    let r2 = 1.0 / (z * z);
    (1.0 / 12.0
        - r2 * (1.0 / 360.0
            - r2 * (1.0 / 1260.0
                - r2 * (1.0 / 1680.0 - r2 * (1.0 / 1188.0 - r2 * (691.0 / 360_360.0 - r2 / 156.0))))))
        / z
}

/// ln Γ(z) for z > 0 (NaN otherwise).
#[must_use]
pub fn ln_gamma(z: f64) -> f64 {
    if z.is_nan() || z <= 0.0 {
        return f64::NAN;
    }
    if z.is_infinite() {
        return f64::INFINITY;
    }
    if z >= 10.0 {
        return (z - 0.5) * z.ln() - z + HALF_LN_2PI + stirling_series(z);
    }
    // Γ(z) = Γ(z + m) / (z (z + 1) ... (z + m − 1)) with z + m ≥ 10.
    let mut prod = 1.0;
    let mut w = z;
    while w < 10.0 {
        prod *= w;
        w += 1.0;
    }
    ln_gamma(w) - prod.ln()
}

/// ω(z) = ln Γ(z) − [(z − ½) ln z − z + ½ ln 2π], z > 0.
fn stirling_correction(z: f64) -> f64 {
    if z >= 10.0 { stirling_series(z) } else { ln_gamma(z) - ((z - 0.5) * z.ln() - z + HALF_LN_2PI) }
}

/// Loader's deviance term k ln(k/m) + m − k, for k ≥ 0 and m > 0, accurate when k ≈ m.
fn bd0(k: f64, m: f64) -> f64 {
    if k == 0.0 {
        return m;
    }
    if (k - m).abs() < 0.1 * (k + m) {
        let v = (k - m) / (k + m);
        let v2 = v * v;
        let mut s = (k - m) * v;
        let mut ej = 2.0 * k * v;
        let mut j = 1.0;
        loop {
            ej *= v2;
            let s1 = s + ej / (2.0 * j + 1.0);
            if s1 == s {
                return s1;
            }
            s = s1;
            j += 1.0;
        }
    }
    k * (k / m).ln() + m - k
}

/// ln[x^a y^b / B(a, b)] with y = 1 − x, in the saddle-point form (see the module doc).
fn ln_beta_front(a: f64, b: f64, x: f64, y: f64) -> f64 {
    let s = a + b;
    -bd0(a, s * x) - bd0(b, s * y) + 0.5 * (a / s * b).ln()
        - HALF_LN_2PI
        - stirling_correction(a)
        - stirling_correction(b)
        + stirling_correction(s)
}

/// The continued fraction of I_x(a, b) (Numerical Recipes `betacf`), without the prefactor.
fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    let fix = |v: f64| if v.abs() < TINY { TINY } else { v };
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 / fix(1.0 - qab * x / qap);
    let mut h = d;
    // Converges in O(sqrt(max(a, b))) steps on this side of the mean.
    let max_iter = 1000 + (20.0 * a.max(b).sqrt()) as u64;
    for m in 1..=max_iter {
        let m = m as f64;
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 / fix(1.0 + aa * d);
        c = fix(1.0 + aa / c);
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 / fix(1.0 + aa * d);
        c = fix(1.0 + aa / c);
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() <= 4.0 * EPS {
            break;
        }
    }
    h
}

/// The regularised incomplete beta function and its complement, (I_x(a, b), 1 − I_x(a, b)),
/// with y = 1 − x given separately so that a small y keeps its precision. NaN outside
/// a, b > 0 and 0 ≤ x, y.
#[must_use]
pub fn reg_inc_beta_pair(a: f64, b: f64, x: f64, y: f64) -> (f64, f64) {
    if !(a > 0.0 && b > 0.0 && x >= 0.0 && y >= 0.0) {
        return (f64::NAN, f64::NAN);
    }
    if x == 0.0 {
        return (0.0, 1.0);
    }
    if y == 0.0 {
        return (1.0, 0.0);
    }
    let front = ln_beta_front(a, b, x, y).exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        let i = (front * beta_cf(a, b, x) / a).min(1.0);
        (i, 1.0 - i)
    } else {
        let ic = (front * beta_cf(b, a, y) / b).min(1.0);
        (1.0 - ic, ic)
    }
}

/// The regularised incomplete beta function I_x(a, b) for a, b > 0 and 0 ≤ x ≤ 1.
#[must_use]
pub fn reg_inc_beta(a: f64, b: f64, x: f64) -> f64 {
    reg_inc_beta_pair(a, b, x, 1.0 - x).0
}

/// P(X ≤ k) for X ~ Binomial(n, prob), 0 ≤ prob ≤ 1 (NaN outside).
#[must_use]
pub fn binomial_cdf(k: u64, n: u64, prob: f64) -> f64 {
    binomial_cdf_xy(k, n, 1.0 - prob, prob)
}

/// P(X ≤ k) for X ~ Binomial(n, q) given p = 1 − q and q separately.
pub(crate) fn binomial_cdf_xy(k: u64, n: u64, p: f64, q: f64) -> f64 {
    if !(p >= 0.0 && q >= 0.0) {
        return f64::NAN;
    }
    if k >= n {
        return 1.0;
    }
    reg_inc_beta_pair((n - k) as f64, k as f64 + 1.0, p, q).0
}

/// (P(½, x), Q(½, x)), the regularised incomplete gamma functions at a = ½, x ≥ 0.
fn gamma_half_pq(x: f64) -> (f64, f64) {
    const A: f64 = 0.5;
    if x == 0.0 {
        return (0.0, 1.0);
    }
    // e^{-x} x^a / Γ(a), Γ(½) = √π.
    let front = (-x + A * x.ln() - 0.5 * PI.ln()).exp();
    if x < A + 1.0 {
        let (mut ap, mut del) = (A, 1.0 / A);
        let mut sum = del;
        for _ in 0..200 {
            ap += 1.0;
            del *= x / ap;
            sum += del;
            if del.abs() < sum.abs() * EPS {
                break;
            }
        }
        let p = sum * front;
        (p, 1.0 - p)
    } else {
        let mut b = x + 1.0 - A;
        let mut c = 1.0 / TINY;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..500 {
            let an = -(i as f64) * (i as f64 - A);
            b += 2.0;
            d = an * d + b;
            if d.abs() < TINY {
                d = TINY;
            }
            c = b + an / c;
            if c.abs() < TINY {
                c = TINY;
            }
            d = 1.0 / d;
            let del = d * c;
            h *= del;
            if (del - 1.0).abs() <= 4.0 * EPS {
                break;
            }
        }
        let q = front * h;
        (1.0 - q, q)
    }
}

/// The error function.
#[must_use]
pub fn erf(x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    let p = gamma_half_pq(x * x).0;
    if x < 0.0 { -p } else { p }
}

/// The complementary error function 1 − erf x, accurate in the far right tail.
#[must_use]
pub fn erfc(x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    let q = gamma_half_pq(x * x).1;
    if x < 0.0 { 2.0 - q } else { q }
}

/// The standard normal distribution function Φ(z), accurate in relative terms in the left tail.
#[must_use]
pub fn normal_cdf(z: f64) -> f64 {
    0.5 * erfc(-z / std::f64::consts::SQRT_2)
}

/// The standard normal quantile Φ⁻¹(p) for 0 < p < 1 (−∞ at 0, +∞ at 1, NaN outside).
#[must_use]
pub fn normal_quantile(p: f64) -> f64 {
    if p.is_nan() || !(0.0..=1.0).contains(&p) {
        return f64::NAN;
    }
    if p == 0.0 {
        return f64::NEG_INFINITY;
    }
    if p == 1.0 {
        return f64::INFINITY;
    }
    if p > 0.5 {
        // 1 − p is exact for p in (0.5, 1).
        return -normal_quantile(1.0 - p);
    }
    if p == 0.5 {
        return 0.0;
    }
    // Abramowitz and Stegun 26.2.23, then Halley's method on Φ(x) − p.
    let t = (-2.0 * p.ln()).sqrt();
    let mut x = -(t
        - (2.515_517 + 0.802_853 * t + 0.010_328 * t * t)
            / (1.0 + 1.432_788 * t + 0.189_269 * t * t + 0.001_308 * t * t * t));
    for _ in 0..8 {
        let e = normal_cdf(x) - p;
        let u = e * (2.0 * PI).sqrt() * (0.5 * x * x).exp();
        let dx = u / (1.0 + 0.5 * x * u);
        x -= dx;
        if dx.abs() <= 1e-15 * x.abs().max(1.0) {
            break;
        }
    }
    x
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    #[test]
    fn log_gamma_matches_factorials_and_half_integers() {
        // ln Γ(n) = ln (n − 1)! summed directly.
        let mut ln_fact = 0.0;
        for n in 1..200u32 {
            assert!((ln_gamma(f64::from(n)) - ln_fact).abs() < 1e-13 * ln_fact.max(1.0), "n = {n}");
            ln_fact += f64::from(n).ln();
        }
        // Γ(½) = √π, Γ(3/2) = √π / 2, Γ(0.1) = 9.513507698668732.
        // Below 10 the recurrence costs about one ulp of ln Γ(z + m) ≈ 14, 2e-15.
        assert!((ln_gamma(0.5) - 0.5 * PI.ln()).abs() < 4e-15);
        assert!((ln_gamma(1.5) - (0.5 * PI.sqrt()).ln()).abs() < 4e-15);
        assert!(rel(ln_gamma(0.1), 9.513_507_698_668_732_f64.ln()) < 1e-14);
    }

    #[test]
    fn error_function_reference_values() {
        // Standard 16-digit reference values of erf 1, erf 0.1, erfc 2, erfc 5, Φ(1), Φ(−10).
        assert!(rel(erf(1.0), 0.842_700_792_949_714_9) < 1e-15);
        assert!(rel(erf(0.1), 0.112_462_916_018_284_9) < 1e-14);
        assert!(rel(erfc(2.0), 0.004_677_734_981_047_266) < 1e-14);
        assert!(rel(erfc(5.0), 1.537_459_794_428_034_8e-12) < 1e-13);
        assert!(rel(normal_cdf(1.0), 0.841_344_746_068_542_9) < 1e-15);
        assert!(rel(normal_cdf(-10.0), 7.619_853_024_160_527e-24) < 1e-13);
        assert_eq!(erf(-1.0), -erf(1.0));
        assert!((erf(0.7) + erfc(0.7) - 1.0).abs() < 1e-16);
    }

    #[test]
    fn normal_quantile_reference_values_and_round_trip() {
        assert!(rel(normal_quantile(0.975), 1.959_963_984_540_054) < 1e-15);
        assert!(rel(normal_quantile(0.95), 1.644_853_626_951_472_2) < 1e-15);
        assert!(rel(normal_quantile(0.995), 2.575_829_303_548_900_4) < 1e-15);
        assert!(rel(normal_quantile(0.841_344_746_068_542_9), 1.0) < 1e-14);
        // Φ(x) can match p only to about x · ulp(x) relative (d ln Φ / dx ≈ |x| in the tail).
        for p in [1e-300, 1e-20, 1e-8, 0.001, 0.1, 0.3, 0.499, 0.5, 0.7, 0.999_999] {
            let x = normal_quantile(p);
            assert!(rel(normal_cdf(x), p) < 1e-15 * (1.0 + x * x), "p = {p}, x = {x}");
        }
    }

    /// P(X ≤ k) by direct summation of the terms C(n, i) q^i (1 − q)^(n−i), each formed in log
    /// space (ln C(n, i) accumulated, the powers computed per term). Good to about 1e-12 while
    /// ln C(n, k) stays below a few thousand.
    pub(crate) fn brute_binomial_cdf(k: u64, n: u64, q: f64) -> f64 {
        let (lq, lp) = (q.ln(), (-q).ln_1p());
        let mut ln_choose = 0.0;
        let mut sum = 0.0;
        for i in 0..=k {
            sum += (ln_choose + i as f64 * lq + (n - i) as f64 * lp).exp();
            ln_choose += ((n - i) as f64 / (i + 1) as f64).ln();
        }
        sum
    }

    #[test]
    fn binomial_cdf_matches_direct_summation() {
        for &(k, n, q) in &[
            (0u64, 852u64, 0.0027),
            (1, 473, 0.01),
            (3, 20, 0.3),
            (10, 20, 0.5),
            (15, 20, 0.5),
            (1000, 1_000_000, 0.001),
            (950, 1_000_000, 0.001),
            (40, 1_000, 0.05),
            (938, 1_000, 0.95),
        ] {
            let want = brute_binomial_cdf(k, n, q);
            let got = binomial_cdf(k, n, q);
            assert!(rel(got, want) < 1e-10, "k={k} n={n} q={q}: {got} vs {want}");
        }
        // Closed forms: P(X ≤ 0) = (1 − q)^n; P(X ≤ m) for n = 2m, q = ½ is
        // (1 + C(2m, m) 4^−m) / 2 with C(2m, m) 4^−m = Π_{i=1}^{m} (2i − 1)/(2i).
        assert!(rel(binomial_cdf(0, 5000, 1e-4), (1.0f64 - 1e-4).powi(5000)) < 1e-13);
        let m = 500_000u64;
        let central: f64 = (1..=m).map(|i| (2 * i - 1) as f64 / (2 * i) as f64).product();
        assert!(rel(binomial_cdf(m, 2 * m, 0.5), 0.5 * (1.0 + central)) < 1e-12);
        assert_eq!(binomial_cdf(7, 7, 0.3), 1.0);
        assert_eq!(binomial_cdf(2, 7, 0.0), 1.0);
        assert_eq!(binomial_cdf(2, 7, 1.0), 0.0);
        // A huge n, where log-gamma differences would lose precision: P(X ≤ 0) = p^n.
        let n = 2_000_000_000u64;
        let q = 1e-9;
        assert!(rel(binomial_cdf(0, n, q), (n as f64 * (-q).ln_1p()).exp()) < 1e-12);
    }

    #[test]
    fn incomplete_beta_symmetry_and_simple_cases() {
        // I_x(1, 1) = x; I_x(a, 1) = x^a; I_x(a, b) = 1 − I_{1−x}(b, a).
        assert!(rel(reg_inc_beta(1.0, 1.0, 0.3), 0.3) < 1e-14);
        assert!(rel(reg_inc_beta(2.5, 1.0, 0.6), 0.6f64.powf(2.5)) < 1e-14);
        let (a, b, x) = (3.7, 12.2, 0.31);
        assert!((reg_inc_beta(a, b, x) + reg_inc_beta(b, a, 1.0 - x) - 1.0).abs() < 1e-15);
    }
}
