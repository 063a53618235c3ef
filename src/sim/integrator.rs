//! Fixed-step classical Runge-Kutta (RK4) and cubic Hermite dense output for event location.
//!
//! RK4: Butcher tableau of Kutta (1901), c = (0, 1/2, 1/2, 1), b = (1/6, 1/3, 1/3, 1/6). It is
//! exact for ODEs whose solution is a polynomial of degree <= 4 in time, so a vacuum
//! trajectory under constant gravity is integrated exactly up to rounding.
//!
//! Dense output: between step ends (t0, y0, f0) and (t1, y1, f1) each component is the cubic
//! Hermite interpolant of the values and derivatives. It is exact for quadratic motion, and
//! third-order accurate in general, which locates events inside a step to well below the
//! step-boundary error of O(dt).

/// State dimension of the point-mass model: position NED (m), velocity NED (m/s), distance
/// flown through the air (m).
pub const N: usize = 7;

/// A state vector.
pub type State = [f64; N];

/// One RK4 step of `f` from (t, y) over `h`. `k1` is f(t, y), passed in so callers that already
/// have it (from the previous step's end) need not recompute it.
pub fn rk4_step(f: &mut impl FnMut(f64, &State) -> State, t: f64, y: &State, k1: &State, h: f64) -> State {
    let add = |a: &State, k: &State, s: f64| {
        let mut out = *a;
        for i in 0..N {
            out[i] += s * k[i];
        }
        out
    };
    let k2 = f(t + 0.5 * h, &add(y, k1, 0.5 * h));
    let k3 = f(t + 0.5 * h, &add(y, &k2, 0.5 * h));
    let k4 = f(t + h, &add(y, &k3, h));
    let mut out = *y;
    for i in 0..N {
        out[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    out
}

/// The end points of one step, with derivatives: the data of the Hermite interpolant.
#[derive(Debug, Clone, Copy)]
pub struct StepSpan {
    /// Start time.
    pub t0: f64,
    /// End time.
    pub t1: f64,
    /// State at `t0`.
    pub y0: State,
    /// State at `t1`.
    pub y1: State,
    /// Derivative at `t0`.
    pub f0: State,
    /// Derivative at `t1`.
    pub f1: State,
}

impl StepSpan {
    /// Interpolated state at time `t` in [t0, t1].
    #[must_use]
    pub fn state_at(&self, t: f64) -> State {
        let h = self.t1 - self.t0;
        if h <= 0.0 {
            return self.y1;
        }
        let s = ((t - self.t0) / h).clamp(0.0, 1.0);
        let s2 = s * s;
        let s3 = s2 * s;
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        std::array::from_fn(|i| {
            h00 * self.y0[i] + h10 * h * self.f0[i] + h01 * self.y1[i] + h11 * h * self.f1[i]
        })
    }

    /// Time in [t0, t1] at which `g(state)` crosses zero, given g(y0) and g(y1) of opposite
    /// signs (or g(y1) == 0). Bisection on the interpolant, to the resolution of f64.
    #[must_use]
    pub fn locate(&self, g: impl Fn(&State) -> f64) -> f64 {
        let (mut a, mut b) = (self.t0, self.t1);
        let ga = g(&self.y0);
        if ga == 0.0 {
            return a;
        }
        let sa = ga.signum();
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if m <= a || m >= b {
                break;
            }
            let gm = g(&self.state_at(m));
            if gm == 0.0 || gm.signum() != sa {
                b = m;
            } else {
                a = m;
            }
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rk4_has_fourth_order_convergence() {
        // y' = -y on one of the components; the others stay zero.
        let mut f = |_t: f64, y: &State| {
            let mut d = [0.0; N];
            d[0] = -y[0];
            d
        };
        let mut err = |h: f64| {
            let mut y = [0.0; N];
            y[0] = 1.0;
            let n = (1.0 / h).round() as usize;
            let mut t = 0.0;
            for _ in 0..n {
                let k1 = f(t, &y);
                y = rk4_step(&mut f, t, &y, &k1, h);
                t += h;
            }
            (y[0] - (-1.0f64).exp()).abs()
        };
        let (e1, e2) = (err(0.1), err(0.05));
        let ratio = e1 / e2;
        assert!((ratio - 16.0).abs() < 1.0, "error ratio {ratio}");
    }

    #[test]
    fn hermite_is_exact_for_quadratics_and_locates_roots() {
        // x(t) = 3 + 2 t - 4.9 t^2, v = 2 - 9.8 t.
        let x = |t: f64| 3.0 + 2.0 * t - 4.9 * t * t;
        let v = |t: f64| 2.0 - 9.8 * t;
        let mk = |t: f64| {
            let mut s = [0.0; N];
            s[0] = x(t);
            s[1] = v(t);
            s
        };
        let dk = |t: f64| {
            let mut s = [0.0; N];
            s[0] = v(t);
            s[1] = -9.8;
            s
        };
        let span = StepSpan { t0: 0.0, t1: 1.5, y0: mk(0.0), y1: mk(1.5), f0: dk(0.0), f1: dk(1.5) };
        let y = span.state_at(0.7);
        assert!((y[0] - x(0.7)).abs() < 1e-14);
        let root = span.locate(|s| s[0]);
        let exact = (2.0 + (4.0f64 + 4.0 * 4.9 * 3.0).sqrt()) / 9.8;
        assert!((root - exact).abs() < 1e-14, "{root} vs {exact}");
    }
}
