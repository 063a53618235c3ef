//! One-dimensional lookup tables with linear interpolation.
//!
//! Used for drag coefficient against Mach number and thrust against time; the abscissa itself
//! ([`Grid`]) also serves the axisymmetric model's Mach table of eleven coefficients. The
//! abscissa must be strictly increasing and every value finite; this is checked when the table
//! is built.
//!
//! Out-of-range policy: [`Table1::eval`] clamps to the first or last ordinate (the usual
//! convention for aerodynamic tables, and what the seed-003 projectile data needs below M 0.2).

use thiserror::Error;

/// Why a table could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TableError {
    #[error("the table needs at least 2 points, it has {0}")]
    TooShort(usize),
    #[error("abscissa and ordinate lengths differ ({0} and {1})")]
    LengthMismatch(usize, usize),
    #[error("abscissa is not strictly increasing at index {0} ({1} then {2})")]
    NotIncreasing(usize, f64, f64),
    #[error("value at index {0} is not finite")]
    NotFinite(usize),
}

/// A strictly increasing abscissa (at least 2 finite values) with what its lookups need: the
/// reciprocal spacing when it is evenly spaced (an O(1) segment search) and the reciprocal of
/// every segment's width, so that the interpolation fraction of a lookup is a product, not a
/// division (the lookups of the aerodynamic tables lie on the dependency chain of every
/// derivative evaluation).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    x: Vec<f64>,
    /// Reciprocal spacing of an evenly spaced abscissa.
    uniform: Option<f64>,
    /// 1 / (x[i + 1] - x[i]) for every segment i.
    inv_width: Vec<f64>,
}

/// Where a value lies on a [`Grid`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GridPoint {
    /// At or below the first abscissa.
    Below,
    /// At or above the last abscissa.
    Above,
    /// In segment `i` at fraction `f` of its width: (v - x[i]) / (x[i + 1] - x[i]), taken as
    /// (v - x[i]) times the reciprocal width (within an ulp of the quotient). NaN lies here,
    /// with a NaN fraction.
    Inside(usize, f64),
}

impl Grid {
    /// Checks the abscissa: at least 2 values, all finite, strictly increasing.
    pub fn new(x: Vec<f64>) -> Result<Self, TableError> {
        if x.len() < 2 {
            return Err(TableError::TooShort(x.len()));
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(TableError::NotFinite(i));
        }
        for i in 1..x.len() {
            if x[i] <= x[i - 1] {
                return Err(TableError::NotIncreasing(i, x[i - 1], x[i]));
            }
        }
        let uniform = uniform_spacing(&x);
        let inv_width = x.windows(2).map(|w| 1.0 / (w[1] - w[0])).collect();
        Ok(Self { x, uniform, inv_width })
    }

    /// The abscissa values.
    #[must_use]
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// Index `i` of the segment `[x[i], x[i+1]]` that holds `v` (clamped to the end segments).
    #[inline(always)]
    fn segment(&self, v: f64) -> usize {
        segment_of(&self.x, self.uniform, v)
    }

    /// Where `v` lies. (Always inlined: the callers' interpolations then use the fraction
    /// from registers.)
    #[inline(always)]
    #[must_use]
    pub fn locate(&self, v: f64) -> GridPoint {
        let n = self.x.len();
        if v <= self.x[0] {
            return GridPoint::Below;
        }
        if v >= self.x[n - 1] {
            return GridPoint::Above;
        }
        let i = self.segment(v);
        GridPoint::Inside(i, (v - self.x[i]) * self.inv_width[i])
    }
}

/// A piecewise-linear table y(x).
#[derive(Debug, Clone, PartialEq)]
pub struct Table1 {
    grid: Grid,
    y: Vec<f64>,
    /// Integral of the interpolant from x[0] to x[i].
    cumulative: Vec<f64>,
}

/// Reciprocal of the spacing when the abscissa `x` (strictly increasing, at least 2 values) is
/// evenly spaced to 1e-9 relative, else None.
#[must_use]
pub fn uniform_spacing(x: &[f64]) -> Option<f64> {
    let n = x.len();
    let dx = (x[n - 1] - x[0]) / (n - 1) as f64;
    let even = x.windows(2).all(|w| ((w[1] - w[0]) - dx).abs() <= 1e-9 * dx);
    (even && dx > 0.0).then(|| 1.0 / dx)
}

/// Index `i` of the segment `[x[i], x[i+1]]` that holds `v`, clamped to the end segments: the
/// first index whose abscissa is > v, minus one. With an evenly spaced abscissa
/// (`uniform` = 1 / spacing) the index is computed and corrected by at most one step, so the
/// result is the same as the binary search's. (Always inlined: the even-grid search is a few
/// operations, fewer than the call.)
#[inline(always)]
#[must_use]
fn segment_of(x: &[f64], uniform: Option<f64>, v: f64) -> usize {
    let n = x.len();
    match uniform {
        Some(inv_dx) if v.is_finite() => {
            // Through u32: a cheaper saturating conversion than to usize, the same index for
            // any table shorter than 2³² points.
            let mut i = (((v - x[0]) * inv_dx).max(0.0) as u32 as usize).min(n - 2);
            if i > 0 && x[i] > v {
                i -= 1;
            } else if i + 2 < n && x[i + 1] <= v {
                i += 1;
            }
            i
        }
        _ => x.partition_point(|&xi| xi <= v).clamp(1, n - 1) - 1,
    }
}

impl Table1 {
    /// Builds a table, checking lengths, finiteness and strictly increasing abscissa.
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Result<Self, TableError> {
        if x.len() != y.len() {
            return Err(TableError::LengthMismatch(x.len(), y.len()));
        }
        let grid = Grid::new(x)?;
        if let Some(i) = y.iter().position(|v| !v.is_finite()) {
            return Err(TableError::NotFinite(i));
        }
        let x = grid.x();
        let mut cumulative = vec![0.0; x.len()];
        for i in 1..x.len() {
            cumulative[i] = cumulative[i - 1] + 0.5 * (y[i - 1] + y[i]) * (x[i] - x[i - 1]);
        }
        Ok(Self { grid, y, cumulative })
    }

    /// Abscissa values.
    #[must_use]
    pub fn x(&self) -> &[f64] {
        self.grid.x()
    }

    /// Ordinate values.
    #[must_use]
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// Linear interpolation, clamped to the end values outside the abscissa range.
    #[must_use]
    pub fn eval(&self, x: f64) -> f64 {
        match self.grid.locate(x) {
            GridPoint::Below => self.y[0],
            GridPoint::Above => self.y[self.y.len() - 1],
            GridPoint::Inside(i, f) => self.y[i] + f * (self.y[i + 1] - self.y[i]),
        }
    }

    /// Integral of the interpolant from `x[0]` to `x` (exact for the piecewise-linear function;
    /// zero before the first abscissa, and the interpolant is taken as zero after the last).
    #[must_use]
    pub fn integral_to(&self, x: f64) -> f64 {
        match self.grid.locate(x) {
            GridPoint::Below => 0.0,
            GridPoint::Above => self.cumulative[self.cumulative.len() - 1],
            GridPoint::Inside(i, f) => {
                let x0 = self.grid.x()[i];
                let yx = self.y[i] + f * (self.y[i + 1] - self.y[i]);
                self.cumulative[i] + 0.5 * (self.y[i] + yx) * (x - x0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_clamps() {
        let t = Table1::new(vec![0.0, 1.0, 3.0], vec![1.0, 3.0, -1.0]).unwrap();
        assert_eq!(t.eval(-5.0), 1.0);
        assert_eq!(t.eval(0.5), 2.0);
        assert_eq!(t.eval(1.0), 3.0);
        assert_eq!(t.eval(2.0), 1.0);
        assert_eq!(t.eval(9.0), -1.0);
    }

    #[test]
    fn integral_is_exact_for_piecewise_linear() {
        let t = Table1::new(vec![0.0, 1.0, 3.0], vec![0.0, 2.0, 2.0]).unwrap();
        assert_eq!(t.integral_to(0.5), 0.25);
        assert_eq!(t.integral_to(1.0), 1.0);
        assert_eq!(t.integral_to(3.0), 5.0);
        assert_eq!(t.integral_to(10.0), 5.0);
    }

    #[test]
    fn the_even_grid_search_agrees_with_the_binary_search() {
        let x: Vec<f64> = (1..=20).map(|i| f64::from(i) * 0.2).collect();
        let inv = uniform_spacing(&x).expect("0.2 steps are even to 1e-9");
        let mut probes: Vec<f64> = x.clone();
        probes.extend(x.iter().map(|v| v + 1e-13));
        probes.extend(x.iter().map(|v| v - 1e-13));
        probes.extend((0..=500).map(|k| f64::from(k) * 0.0091));
        for v in probes {
            let want = x.partition_point(|&xi| xi <= v).clamp(1, x.len() - 1) - 1;
            assert_eq!(segment_of(&x, Some(inv), v), want, "at {v}");
        }
        assert!(uniform_spacing(&[0.0, 1.0, 3.0]).is_none());
    }

    #[test]
    fn the_grid_locates_with_fractions_within_an_ulp_of_the_quotient() {
        let x = vec![0.2, 0.45, 0.7, 1.3, 4.0];
        let g = Grid::new(x.clone()).unwrap();
        assert_eq!(g.locate(0.2), GridPoint::Below);
        assert_eq!(g.locate(-3.0), GridPoint::Below);
        assert_eq!(g.locate(4.0), GridPoint::Above);
        assert_eq!(g.locate(0.45), GridPoint::Inside(1, 0.0));
        assert!(matches!(g.locate(f64::NAN), GridPoint::Inside(_, f) if f.is_nan()));
        for k in 1..1000 {
            let v = 0.2 + 3.8 * f64::from(k) / 1000.0;
            let GridPoint::Inside(i, f) = g.locate(v) else { panic!("{v} inside") };
            assert!(x[i] <= v && v < x[i + 1], "{v} in segment {i}");
            let want = (v - x[i]) / (x[i + 1] - x[i]);
            assert!((f - want).abs() <= f64::EPSILON * want, "{v}: {f} vs {want}");
        }
        assert_eq!(Grid::new(vec![0.0, f64::INFINITY]), Err(TableError::NotFinite(1)));
    }

    #[test]
    fn rejects_bad_tables() {
        assert_eq!(Table1::new(vec![0.0], vec![1.0]), Err(TableError::TooShort(1)));
        assert!(matches!(
            Table1::new(vec![0.0, 0.0], vec![1.0, 2.0]),
            Err(TableError::NotIncreasing(1, _, _))
        ));
        assert!(matches!(Table1::new(vec![0.0, 1.0], vec![1.0]), Err(TableError::LengthMismatch(2, 1))));
        assert!(matches!(Table1::new(vec![0.0, 1.0], vec![f64::NAN, 1.0]), Err(TableError::NotFinite(0))));
    }
}
