//! 2-D dispersion of point pairs (impact points, or any two position metrics in m): mean
//! point, covariance, sigma and probability ellipses, standard deviations along and across a
//! direction, CEP and R90/R95/R99 (empirical and from the covariance).
//!
//! Coordinates are a pair (x, y) of any two orthogonal axes: (north, east), (east, north) or
//! (downrange, crossrange). **Angles are measured from the x axis towards the y axis**, in
//! radians, and an axis orientation is reported in (−π/2, π/2]. So with (x, y) = (north, east)
//! an angle is an azimuth (clockwise from north), with (east, north) it is the mathematical angle
//! (counter-clockwise from east), and with (downrange, crossrange) it is measured from
//! downrange.
//!
//! Formulas:
//! - mean and covariance with divisor n − 1, by the corrected two-pass algorithm (Chan, Golub
//!   and LeVeque 1983) on compensated sums; pairs with a NaN coordinate are excluded and counted.
//! - principal axes of the symmetric 2 × 2 covariance [[a, b], [b, c]] in closed form:
//!   λ₁ = (a + c)/2 + √(((a − c)/2)² + b²), λ₂ = (ac − b²)/λ₁, major axis at ½ atan2(2b, a − c)
//!   (0 when the covariance is exactly circular; the axis is ill-conditioned near that case).
//! - the k-sigma ellipse has semi-axes k√λ₁, k√λ₂ and holds probability 1 − exp(−k²/2) of a
//!   bivariate normal (39.3 %, 86.5 %, 98.9 % for k = 1, 2, 3); the ellipse holding probability
//!   p has k = √(−2 ln(1 − p)) (the squared Mahalanobis radius is χ² with 2 degrees of freedom).
//! - CEP from the covariance ("normal CEP"): the radius r about the mean point with
//!   P(|Z − μ| ≤ r) = p for Z ~ N(μ, Σ), computed exactly (not by the RAND/Grubbs
//!   approximations). With Z − μ = ρ (√λ₁ cos θ, √λ₂ sin θ), ρ Rayleigh and θ uniform,
//!   P(r) = 1 − (1/π) ∫₀^π exp(−r² / (2 (λ₁ cos² θ + λ₂ sin² θ))) dθ, a smooth periodic
//!   integrand, integrated by the trapezoidal rule (exponentially convergent for periodic
//!   analytic integrands: Trefethen and Weideman 2014, "The exponentially convergent
//!   trapezoidal rule", SIAM Review 56(3)) with the node count doubled until the result changes
//!   by less than 1e-15; r is then found by bisection. For a circular covariance this is the
//!   Rayleigh result CEP = σ √(2 ln 2) = 1.1774 σ; in the degenerate limit λ₂ = 0 it is
//!   0.6745 √λ₁.
//! - empirical CEP50, R90, R95, R99: type-7 percentiles (see [`super::descriptive`]) of the
//!   radial distances, both from the sample mean point ([`Dispersion2::about_mean`], the
//!   precision of the dispersion) and from a given aim point such as the launch-relative target
//!   or the origin ([`Dispersion2::about_aim`], which includes the bias of the mean point).

use super::descriptive::{compensated_sum, quantile_sorted};
use super::{StatsError, check_open_unit};
use std::f64::consts::{FRAC_PI_2, PI};

/// Probability content of the k-sigma ellipse of a bivariate normal, 1 − exp(−k²/2).
#[must_use]
pub fn sigma_probability(k_sigma: f64) -> f64 {
    -(-0.5 * k_sigma * k_sigma).exp_m1()
}

/// The k of the ellipse holding probability `p` of a bivariate normal, √(−2 ln(1 − p)).
///
/// # Errors
/// [`StatsError::InvalidParam`] unless 0 < p < 1.
pub fn probability_sigma(p: f64) -> Result<f64, StatsError> {
    check_open_unit("probability", p)?;
    Ok((-2.0 * (-p).ln_1p()).sqrt())
}

/// A 2 × 2 covariance of positions, m².
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Covariance2 {
    /// Variance of x, m².
    pub xx_m2: f64,
    /// Covariance of x and y, m².
    pub xy_m2: f64,
    /// Variance of y, m².
    pub yy_m2: f64,
}

/// Principal axes of a covariance.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PrincipalAxes {
    /// Variance along the major axis (larger eigenvalue), m².
    pub major_var_m2: f64,
    /// Variance along the minor axis (smaller eigenvalue, ≥ 0), m².
    pub minor_var_m2: f64,
    /// Direction of the major axis from x towards y, in (−π/2, π/2], rad.
    pub major_axis_rad: f64,
}

/// A dispersion ellipse centred on the mean point.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Ellipse {
    /// Scale k: the semi-axes are k standard deviations along the principal axes.
    pub k_sigma: f64,
    /// Probability content for a bivariate normal, 1 − exp(−k²/2).
    pub probability: f64,
    /// Semi-major axis, m.
    pub semi_major_m: f64,
    /// Semi-minor axis, m.
    pub semi_minor_m: f64,
    /// Direction of the major axis from x towards y, in (−π/2, π/2], rad.
    pub major_axis_rad: f64,
}

impl Covariance2 {
    /// Eigen-decomposition (closed form, see the module doc).
    #[must_use]
    pub fn principal(&self) -> PrincipalAxes {
        let (a, b, c) = (self.xx_m2, self.xy_m2, self.yy_m2);
        let major = 0.5 * (a + c) + (0.5 * (a - c)).hypot(b);
        let minor = if major > 0.0 { ((a * c - b * b) / major).max(0.0) } else { 0.0 };
        let mut angle = 0.5 * (2.0 * b).atan2(a - c);
        if angle <= -FRAC_PI_2 {
            angle += PI;
        }
        PrincipalAxes { major_var_m2: major, minor_var_m2: minor, major_axis_rad: angle }
    }

    /// The k-sigma ellipse.
    #[must_use]
    pub fn sigma_ellipse(&self, k_sigma: f64) -> Ellipse {
        let p = self.principal();
        Ellipse {
            k_sigma,
            probability: sigma_probability(k_sigma),
            semi_major_m: k_sigma * p.major_var_m2.sqrt(),
            semi_minor_m: k_sigma * p.minor_var_m2.sqrt(),
            major_axis_rad: p.major_axis_rad,
        }
    }

    /// The ellipse holding probability `p` of a bivariate normal with this covariance.
    ///
    /// # Errors
    /// [`StatsError::InvalidParam`] unless 0 < p < 1.
    pub fn probability_ellipse(&self, p: f64) -> Result<Ellipse, StatsError> {
        let k = probability_sigma(p)?;
        Ok(Ellipse { probability: p, ..self.sigma_ellipse(k) })
    }

    /// Standard deviations (along, across) a direction at `direction_rad` from x towards y, m.
    /// With (x, y) = (north, east) and the flight azimuth, these are the downrange and
    /// crossrange standard deviations.
    #[must_use]
    pub fn std_along_across_m(&self, direction_rad: f64) -> (f64, f64) {
        let (s, c) = direction_rad.sin_cos();
        let (a, b, d) = (self.xx_m2, self.xy_m2, self.yy_m2);
        let along = a * c * c + 2.0 * b * s * c + d * s * s;
        let across = a * s * s - 2.0 * b * s * c + d * c * c;
        (along.max(0.0).sqrt(), across.max(0.0).sqrt())
    }

    /// P(|Z − μ| ≤ r) for Z ~ N(μ, Σ): the probability of the disk of radius `r_m` about the
    /// mean point (module doc).
    #[must_use]
    pub fn disk_probability(&self, r_m: f64) -> f64 {
        let p = self.principal();
        disk_probability(p.major_var_m2, p.minor_var_m2, r_m)
    }

    /// The radius about the mean point holding probability `p` of N(μ, Σ), m.
    ///
    /// # Errors
    /// [`StatsError::InvalidParam`] unless 0 < p < 1.
    pub fn radius_containing_m(&self, p: f64) -> Result<f64, StatsError> {
        check_open_unit("probability", p)?;
        let axes = self.principal();
        let (l1, l2) = (axes.major_var_m2, axes.minor_var_m2);
        if l1 <= 0.0 {
            return Ok(0.0);
        }
        // Markov's inequality on |Z − μ|², whose mean is λ₁ + λ₂, brackets the root.
        let (mut lo, mut hi) = (0.0, ((l1 + l2) / (1.0 - p)).sqrt());
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if disk_probability(l1, l2, mid) < p {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(0.5 * (lo + hi))
    }

    /// The CEP (radius about the mean point holding half the probability) of N(μ, Σ), m.
    #[must_use]
    pub fn cep50_m(&self) -> f64 {
        self.radius_containing_m(0.5).expect("0.5 is a valid probability")
    }
}

/// P(λ₁ X² + λ₂ Y² ≤ r²) for independent standard normals X, Y, λ₁ ≥ λ₂ ≥ 0.
fn disk_probability(l1: f64, l2: f64, r: f64) -> f64 {
    if r <= 0.0 || r.is_nan() {
        return 0.0;
    }
    if l1 <= 0.0 {
        return 1.0;
    }
    let r2 = r * r;
    let f = |theta: f64| {
        let (s, c) = theta.sin_cos();
        (-0.5 * r2 / (l1 * c * c + l2 * s * s)).exp()
    };
    // Trapezoidal rule over one period [0, π), nodes doubled (previous nodes reused).
    let mut n = 32usize;
    let mut sum: f64 = (0..n).map(|j| f(PI * j as f64 / n as f64)).sum();
    let mut prev = 1.0 - sum / n as f64;
    while n < 1 << 22 {
        sum += (0..n).map(|j| f(PI * (j as f64 + 0.5) / n as f64)).sum::<f64>();
        n *= 2;
        let p = 1.0 - sum / n as f64;
        if n >= 128 && (p - prev).abs() <= 1e-15 {
            return p.clamp(0.0, 1.0);
        }
        prev = p;
    }
    prev.clamp(0.0, 1.0)
}

/// Empirical radial statistics about a centre point.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Radial {
    /// The centre, (x, y), m.
    pub center_m: [f64; 2],
    /// Median radial distance (CEP50), m.
    pub cep50_m: f64,
    /// 90th percentile radial distance, m.
    pub r90_m: f64,
    /// 95th percentile radial distance, m.
    pub r95_m: f64,
    /// 99th percentile radial distance, m.
    pub r99_m: f64,
}

impl Radial {
    fn new(x: &[f64], y: &[f64], center_m: [f64; 2]) -> Radial {
        let mut r: Vec<f64> =
            x.iter().zip(y).map(|(x, y)| (x - center_m[0]).hypot(y - center_m[1])).collect();
        r.sort_unstable_by(f64::total_cmp);
        Radial {
            center_m,
            cep50_m: quantile_sorted(&r, 0.5),
            r90_m: quantile_sorted(&r, 0.9),
            r95_m: quantile_sorted(&r, 0.95),
            r99_m: quantile_sorted(&r, 0.99),
        }
    }
}

/// The 2-D dispersion of a set of points.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Dispersion2 {
    /// Number of points used.
    pub count: usize,
    /// Number of pairs excluded for a NaN coordinate.
    pub missing: usize,
    /// Mean point (x, y), m.
    pub mean_m: [f64; 2],
    /// Sample covariance (divisor n − 1), m².
    pub cov: Covariance2,
    /// Standard deviations of x and y (downrange and crossrange when those are the axes), m.
    pub std_m: [f64; 2],
    /// Correlation of x and y; `None` if either variance is 0.
    pub correlation: Option<f64>,
    /// Principal axes of the covariance.
    pub axes: PrincipalAxes,
    /// The 1-, 2- and 3-sigma ellipses about the mean point.
    pub sigma_ellipses: [Ellipse; 3],
    /// CEP50 about the mean point from the covariance (bivariate normal, exact), m.
    pub cep50_normal_m: f64,
    /// Empirical radial statistics about the mean point.
    pub about_mean: Radial,
    /// Empirical radial statistics about the aim point.
    pub about_aim: Radial,
}

/// The 2-D dispersion of the points (`x_m[i]`, `y_m[i]`); radial statistics are computed about
/// the mean point and about `aim_m`.
///
/// # Errors
/// [`StatsError::LengthMismatch`] for slices of different length, [`StatsError::Infinite`]
/// for an infinite coordinate (index of the pair), [`StatsError::TooFew`] below 2 valid pairs.
pub fn dispersion(x_m: &[f64], y_m: &[f64], aim_m: [f64; 2]) -> Result<Dispersion2, StatsError> {
    if x_m.len() != y_m.len() {
        return Err(StatsError::LengthMismatch { first: x_m.len(), second: y_m.len() });
    }
    let (mut x, mut y) = (Vec::with_capacity(x_m.len()), Vec::with_capacity(y_m.len()));
    for (index, (&a, &b)) in x_m.iter().zip(y_m).enumerate() {
        for v in [a, b] {
            if v.is_infinite() {
                return Err(StatsError::Infinite { index, value: v });
            }
        }
        if !(a.is_nan() || b.is_nan()) {
            x.push(a);
            y.push(b);
        }
    }
    let n = x.len();
    if n < 2 {
        return Err(StatsError::TooFew { needed: 2, got: n });
    }
    let nf = n as f64;
    let mx = compensated_sum(x.iter().copied()) / nf;
    let my = compensated_sum(y.iter().copied()) / nf;
    let dx: Vec<f64> = x.iter().map(|v| v - mx).collect();
    let dy: Vec<f64> = y.iter().map(|v| v - my).collect();
    let (sx, sy) = (compensated_sum(dx.iter().copied()), compensated_sum(dy.iter().copied()));
    let co = |a: &[f64], b: &[f64], sa: f64, sb: f64| {
        (compensated_sum(a.iter().zip(b).map(|(u, v)| u * v)) - sa * sb / nf) / (nf - 1.0)
    };
    let cov = Covariance2 {
        xx_m2: co(&dx, &dx, sx, sx).max(0.0),
        xy_m2: co(&dx, &dy, sx, sy),
        yy_m2: co(&dy, &dy, sy, sy).max(0.0),
    };
    let correlation = (cov.xx_m2 > 0.0 && cov.yy_m2 > 0.0)
        .then(|| (cov.xy_m2 / (cov.xx_m2 * cov.yy_m2).sqrt()).clamp(-1.0, 1.0));
    Ok(Dispersion2 {
        count: n,
        missing: x_m.len() - n,
        mean_m: [mx, my],
        cov,
        std_m: [cov.xx_m2.sqrt(), cov.yy_m2.sqrt()],
        correlation,
        axes: cov.principal(),
        sigma_ellipses: [1.0, 2.0, 3.0].map(|k| cov.sigma_ellipse(k)),
        cep50_normal_m: cov.cep50_m(),
        about_mean: Radial::new(&x, &y, [mx, my]),
        about_aim: Radial::new(&x, &y, aim_m),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::stream;
    use crate::stats::special::{erf, normal_quantile};
    use rand_distr::{Distribution, StandardNormal};

    /// diag(s1², s2²) rotated by `angle` from x towards y.
    fn rotated(s1: f64, s2: f64, angle: f64) -> Covariance2 {
        let (s, c) = angle.sin_cos();
        let (v1, v2) = (s1 * s1, s2 * s2);
        Covariance2 {
            xx_m2: v1 * c * c + v2 * s * s,
            xy_m2: (v1 - v2) * s * c,
            yy_m2: v1 * s * s + v2 * c * c,
        }
    }

    /// n points of N(mean, rotated(s1, s2, angle)).
    fn points(seed: u64, n: u64, mean: [f64; 2], s1: f64, s2: f64, angle: f64) -> (Vec<f64>, Vec<f64>) {
        let (s, c) = angle.sin_cos();
        let mut rng = stream(seed, 0, "synthetic");
        (0..n)
            .map(|_| {
                let u = s1 * Distribution::<f64>::sample(&StandardNormal, &mut rng);
                let v = s2 * Distribution::<f64>::sample(&StandardNormal, &mut rng);
                (mean[0] + c * u - s * v, mean[1] + s * u + c * v)
            })
            .unzip()
    }

    #[test]
    fn ellipse_axes_and_angle_of_a_rotated_covariance() {
        for deg in [0.0, 30.0, -60.0, 89.0, 90.0, -90.0, 135.0] {
            let angle = f64::to_radians(deg);
            let cov = rotated(5.0, 2.0, angle);
            let p = cov.principal();
            assert!((p.major_var_m2 - 25.0).abs() < 1e-12 && (p.minor_var_m2 - 4.0).abs() < 1e-12, "{deg}");
            // The same axis (modulo π), reported in (−π/2, π/2].
            let got = p.major_axis_rad;
            let diff = got - angle;
            assert!((diff - PI * (diff / PI).round()).abs() < 1e-12, "{deg}: {got}");
            assert!(got > -FRAC_PI_2 && got <= FRAC_PI_2, "{deg}: {got}");
            for (k, prob) in [
                (1.0, 0.393_469_340_287_366_6),
                (2.0, 0.864_664_716_763_387_3),
                (3.0, 0.988_891_003_461_758_6),
            ] {
                let e = cov.sigma_ellipse(k);
                assert!((e.semi_major_m - 5.0 * k).abs() < 1e-12 && (e.semi_minor_m - 2.0 * k).abs() < 1e-12);
                assert!((e.probability - prob).abs() < 1e-15);
            }
            // Along and across the major axis: the principal standard deviations.
            let (along, across) = cov.std_along_across_m(angle);
            assert!((along - 5.0).abs() < 1e-12 && (across - 2.0).abs() < 1e-12);
        }
        // The 95 % ellipse: k = √(−2 ln 0.05) = 2.447746830680816.
        let e = rotated(5.0, 2.0, 0.3).probability_ellipse(0.95).unwrap();
        assert!((e.k_sigma - 2.447_746_830_680_816).abs() < 1e-14 && e.probability == 0.95);
        assert!((probability_sigma(sigma_probability(2.0)).unwrap() - 2.0).abs() < 1e-14);
        // An exactly circular covariance: axis angle 0 by convention.
        assert_eq!(rotated(3.0, 3.0, 0.0).principal().major_axis_rad, 0.0);
    }

    #[test]
    fn normal_cep_is_exact_in_the_circular_and_degenerate_cases() {
        for sigma in [0.5, 3.0, 1000.0] {
            let cov = rotated(sigma, sigma, 0.0);
            let want = sigma * (2.0 * 2f64.ln()).sqrt();
            assert!((cov.cep50_m() - want).abs() < 1e-13 * want);
            assert!((want / sigma - 1.177_410_022_515_474_7).abs() < 1e-15);
            // Any probability: r = σ √(−2 ln(1 − p)).
            let r99 = cov.radius_containing_m(0.99).unwrap();
            assert!((r99 - sigma * probability_sigma(0.99).unwrap()).abs() < 1e-12 * sigma);
        }
        // λ₂ = 0: R = √λ₁ |X|, median √λ₁ Φ⁻¹(3/4) = 0.6744897501960817 √λ₁; a nearly
        // degenerate one converges to it.
        let want = 4.0 * normal_quantile(0.75);
        for s2 in [0.0, 1e-8, 1e-4] {
            let cep = rotated(4.0, s2, 0.4).cep50_m();
            assert!((cep - want).abs() < 1e-7 * want + s2, "s2 = {s2}: {cep} vs {want}");
        }
        assert_eq!(rotated(0.0, 0.0, 0.0).cep50_m(), 0.0);
    }

    // The polar integral against an independent Cartesian one:
    // P(r) = ∫_{−r}^{r} φ(x/σ₁)/σ₁ erf(√(r² − x²) / (σ₂ √2)) dx, by composite Simpson in
    // x = r sin t (which removes the square-root end points).
    #[test]
    fn normal_cep_of_an_ellipse_matches_cartesian_integration() {
        for (s1, s2) in [(2.0, 1.0), (10.0, 1.0), (1.0, 0.9)] {
            let cov = rotated(s1, s2, 1.1);
            let cep = cov.cep50_m();
            let m = 20_000;
            let h = PI / m as f64;
            let f = |t: f64| {
                let (s, c) = t.sin_cos();
                let x = cep * s;
                let phi = (-0.5 * (x / s1).powi(2)).exp() / (s1 * (2.0 * PI).sqrt());
                phi * erf(cep * c / (s2 * std::f64::consts::SQRT_2)) * cep * c
            };
            let mut sum = f(-FRAC_PI_2) + f(FRAC_PI_2);
            for i in 1..m {
                sum += f(-FRAC_PI_2 + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
            }
            let p = sum * h / 3.0;
            assert!((p - 0.5).abs() < 1e-9, "({s1}, {s2}): P(CEP) = {p}");
        }
    }

    // 20 000 points of a circular normal, σ = 3 m, centred at (100, −50) m. The sample
    // quantile ξ_p of the Rayleigh radius has standard error √(p(1 − p)/n) / f(ξ_p) with
    // f(r) = r/σ² exp(−r²/(2σ²)); each tolerance is 4 standard errors (about 0.024 σ for
    // the CEP), the effect of estimating the mean point is far smaller.
    #[test]
    fn empirical_cep_and_radii_of_a_circular_normal() {
        let sigma = 3.0;
        let n = 20_000;
        let (x, y) = points(21, n, [100.0, -50.0], sigma, sigma, 0.0);
        let d = dispersion(&x, &y, [100.0, -50.0]).unwrap();
        for (p, got) in [
            (0.5, d.about_mean.cep50_m),
            (0.9, d.about_mean.r90_m),
            (0.95, d.about_mean.r95_m),
            (0.99, d.about_mean.r99_m),
        ] {
            let xi = sigma * probability_sigma(p).unwrap();
            let f = xi / (sigma * sigma) * (-0.5 * (xi / sigma).powi(2)).exp();
            let se = (p * (1.0 - p) / n as f64).sqrt() / f;
            assert!((got - xi).abs() < 4.0 * se, "p = {p}: {got} vs {xi} (se {se})");
        }
        assert!((d.about_mean.cep50_m / sigma - 1.1774).abs() < 0.024);
        // The normal CEP from the sample covariance: the same within its (smaller) error.
        assert!((d.cep50_normal_m / sigma - 1.1774).abs() < 0.02);
        assert!((d.mean_m[0] - 100.0).abs() < 0.1 && (d.mean_m[1] + 50.0).abs() < 0.1);
        // Aim at the true centre: nearly the same radii.
        assert!((d.about_aim.cep50_m - d.about_mean.cep50_m).abs() < 0.02);
    }

    // An elongated, rotated normal: the sample ellipse recovers the axes and angle, the
    // 2-sigma ellipse holds 86.5 % of the points, and the normal CEP agrees with the empirical
    // one. Standard errors (n = 20 000): axis lengths 0.5 %, angle about 0.003 rad, fraction
    // 0.0024; tolerances are 4 of them or more.
    #[test]
    fn sample_ellipse_of_an_elongated_normal() {
        let angle = 0.6;
        let (x, y) = points(22, 20_000, [0.0, 0.0], 40.0, 10.0, angle);
        let d = dispersion(&x, &y, [0.0, 0.0]).unwrap();
        let e = d.sigma_ellipses[1];
        assert!((e.semi_major_m / 80.0 - 1.0).abs() < 0.02 && (e.semi_minor_m / 20.0 - 1.0).abs() < 0.02);
        assert!((e.major_axis_rad - angle).abs() < 0.015, "{}", e.major_axis_rad);
        // Inside the 2-sigma ellipse: Mahalanobis radius below 2.
        let (s, c) = e.major_axis_rad.sin_cos();
        let inside = x
            .iter()
            .zip(&y)
            .filter(|(x, y)| {
                let (u, v) = (*x - d.mean_m[0], *y - d.mean_m[1]);
                let (a, b) = (c * u + s * v, -s * u + c * v);
                (a / e.semi_major_m).powi(2) + (b / e.semi_minor_m).powi(2) <= 1.0
            })
            .count() as f64
            / x.len() as f64;
        assert!((inside - sigma_probability(2.0)).abs() < 0.01, "{inside}");
        assert!((d.cep50_normal_m / d.about_mean.cep50_m - 1.0).abs() < 0.03);
        let (along, across) = d.cov.std_along_across_m(angle);
        assert!((along / 40.0 - 1.0).abs() < 0.02 && (across / 10.0 - 1.0).abs() < 0.02);
        assert!((d.correlation.unwrap() - d.cov.xy_m2 / (d.std_m[0] * d.std_m[1])).abs() < 1e-12);
    }

    #[test]
    fn radial_statistics_by_hand_and_input_checks() {
        // A square: every point √2 from the mean (1, 1); from the origin 0, 2, 2, 2√2.
        let x = [0.0, 2.0, 0.0, 2.0, f64::NAN];
        let y = [0.0, 0.0, 2.0, 2.0, 1.0];
        let d = dispersion(&x, &y, [0.0, 0.0]).unwrap();
        assert_eq!((d.count, d.missing, d.mean_m), (4, 1, [1.0, 1.0]));
        assert!((d.about_mean.cep50_m - 2f64.sqrt()).abs() < 1e-15);
        assert!((d.about_mean.r99_m - 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(d.about_aim.cep50_m, 2.0);
        // R90: h = 3 · 0.9 = 2.7 → 2 + 0.7 (2√2 − 2).
        assert!((d.about_aim.r90_m - (2.0 + 0.7 * (8f64.sqrt() - 2.0))).abs() < 1e-12);
        // Covariance of the square: 4/3 on the diagonal, 0 off it.
        assert!((d.cov.xx_m2 - 4.0 / 3.0).abs() < 1e-15 && d.cov.xy_m2.abs() < 1e-15);
        assert!(matches!(dispersion(&[1.0], &[1.0, 2.0], [0.0; 2]), Err(StatsError::LengthMismatch { .. })));
        assert!(matches!(
            dispersion(&[1.0, 2.0], &[1.0, f64::NAN], [0.0; 2]),
            Err(StatsError::TooFew { .. })
        ));
        assert!(matches!(
            dispersion(&[1.0, f64::INFINITY], &[1.0, 2.0], [0.0; 2]),
            Err(StatsError::Infinite { .. })
        ));
    }
}
