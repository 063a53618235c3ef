//! Generic explicit Runge–Kutta steppers for `y' = f(t, y)`, `y` in R^N, with dense output
//! and event location.
//!
//! A [`Stepper`] takes one accepted step at a time and returns it as a [`Span`]: the end
//! points (t, y, y') and an interpolant of the solution between them, on which
//! [`Span::locate`] finds where an event function changes sign. The right-hand side also
//! returns an auxiliary value (for example Mach number and dynamic pressure) that the caller
//! gets back for the end of each step, so the derivative there is never evaluated twice.
//!
//! # Methods and sources
//!
//! - [`Method::Rk4`]: the classical fourth-order Runge–Kutta method (Kutta 1901;
//!   Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I*, 2nd ed., 1993,
//!   "HNW I", §II.1): c = (0, 1/2, 1/2, 1), a21 = a32 = 1/2, a43 = 1,
//!   b = (1/6, 1/3, 1/3, 1/6). Steps lie on the grid k dt_s and are shortened to land on
//!   `t_stop`. It is exact up to rounding when y' depends on t alone through a polynomial of
//!   degree <= 3, and for linear constant-coefficient systems whose solutions are polynomials
//!   of degree <= 4 (a vacuum trajectory under constant gravity). Dense output: the cubic
//!   Hermite interpolant of (y0, f0, y1, f1) (HNW I §II.6), third-order accurate, exact for
//!   quadratic motion.
//! - [`Method::Dopri5`]: the Dormand–Prince 5(4) embedded pair, RK5(4)7M (J. R. Dormand and
//!   P. J. Prince, "A family of embedded Runge-Kutta formulae", J. Comp. Appl. Math. 6 (1980)
//!   19–26; tableau as in HNW I §II.5). It advances with the fifth-order solution
//!   (local extrapolation) and is FSAL: the seventh stage is f(t1, y1), the next step's first.
//!   Step-size control as in Hairer's `dopri5.f` (HNW I §II.4): the error of the embedded
//!   fourth-order solution in the norm
//!   `err = sqrt(mean_i((e_i / (atol + rtol * max(|y0_i|, |y1_i|)))^2))`, the step accepted
//!   when err <= 1, and the "stabilised" PI controller
//!   `h_new = h / clamp(err^(0.2 - 0.75 beta) / err_prev^beta / 0.9, 1/10, 5)`, beta = 0.04
//!   (K. Gustafsson, M. Lundh and G. Söderlind, BIT 28 (1988) 270–287; HNW II §IV.2), so h
//!   grows at most tenfold and shrinks at most fivefold per step, never grows right after a
//!   rejection, and is limited to `h_max_s`; a rejected step is retried with
//!   `h / min(5, err^(0.2 - 0.75 beta) / 0.9)`, one with a non-finite trial state with h / 5.
//!   The initial step, unless given, follows HNW I §II.4 ("Starting step
//!   size", `hinit` of `dopri5.f`), at the cost of one evaluation. Dense output: the
//!   fourth-order continuous extension of L. F. Shampine ("Some practical Runge-Kutta
//!   formulas", Math. Comp. 46 (1986) 135–150) in the form of Hairer's `contd5`
//!   (HNW I §II.6): with θ = (t - t0) / h,
//!   `y(θ) = r1 + θ (r2 + (1 - θ) (r3 + θ (r4 + (1 - θ) r5)))`, `r1 = y0`, `r2 = y1 - y0`,
//!   `r3 = h f0 - r2`, `r4 = r2 - h f1 - r3`, `r5 = h Σ d_j k_j`. With r5 = 0 this is the
//!   cubic Hermite interpolant, which is how the RK4 spans store theirs.
//!
//! Event location ([`Span::locate`]) is the Illinois variant of regula falsi (M. Dowell and
//! P. Jarratt, BIT 11 (1971) 168–174) on the interpolant, safeguarded by bisection, to the
//! resolution of f64.
//!
//! The optional `project` hook of [`Stepper::step`] maps the new step-end state onto a
//! constraint manifold (for example renormalising a quaternion) before its derivative is
//! evaluated; stage states are not projected.

/// Integration method and its parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Classical RK4 on the fixed grid k * dt_s (steps shortened to land on t_stop).
    Rk4 {
        /// Grid spacing, s (> 0).
        dt_s: f64,
    },
    /// Dormand–Prince 5(4), FSAL, adaptive with the standard error norm
    /// err = sqrt(mean_i((e_i / (atol + rtol * max(|y0_i|, |y1_i|)))^2)), Hairer's PI controller
    /// (safety 0.9, step ratio in [0.2, 10]), h limited to h_max_s.
    Dopri5 {
        /// Relative tolerance (>= 0).
        rtol: f64,
        /// Absolute tolerance (>= 0; atol and rtol not both 0).
        atol: f64,
        /// Largest step, s (> 0, may be infinite).
        h_max_s: f64,
        /// First step, s; <= 0 selects it automatically (HNW I §II.4).
        h_init_s: f64,
    },
}

/// Work counters of a [`Stepper`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    /// Accepted steps.
    pub accepted_steps: u64,
    /// Rejected step attempts (error too large or non-finite trial state).
    pub rejected_steps: u64,
    /// Evaluations of the right-hand side.
    pub evaluations: u64,
}

/// Why a step could not be taken.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum OdeError {
    /// The error control asked for a step below 1e-12 max(1, |t|), or rejected too many
    /// attempts in a row.
    #[error("step size {h_s:e} s too small at t = {t_s} s (error tolerance cannot be met)")]
    StepTooSmall {
        /// Start of the step that failed, s.
        t_s: f64,
        /// The step size last asked for, s.
        h_s: f64,
    },
    /// The state or its derivative became non-finite, and (DOPRI5) shrinking the step did not
    /// help.
    #[error("non-finite state or derivative in the step from t = {t_s} s")]
    NonFinite {
        /// Start of the step that failed (the last finite state), s.
        t_s: f64,
    },
}

/// One accepted step: its end points and the dense output between them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span<const N: usize> {
    /// Start time, s.
    pub t0: f64,
    /// End time, s.
    pub t1: f64,
    /// State at `t0`.
    pub y0: [f64; N],
    /// State at `t1` (after projection).
    pub y1: [f64; N],
    /// Derivative at `t0`.
    pub f0: [f64; N],
    /// Derivative at `t1`.
    pub f1: [f64; N],
    /// Coefficient r5 of the `contd5` form (see the module documentation); None for a cubic
    /// Hermite interpolant (r5 = 0). r1..r4 follow from the end values and derivatives and
    /// are formed where the interpolant is evaluated (a span is copied every step; few are
    /// ever interpolated).
    r5: Option<[f64; N]>,
}

impl<const N: usize> Span<N> {
    /// The span with the cubic Hermite interpolant of the end values and derivatives (the
    /// dense output of RK4, also usable for steps taken elsewhere).
    #[must_use]
    pub fn hermite(t0: f64, t1: f64, y0: [f64; N], y1: [f64; N], f0: [f64; N], f1: [f64; N]) -> Self {
        Self { t0, t1, y0, y1, f0, f1, r5: None }
    }

    /// A span of zero length at (t, y) with derivative `f`: the start of an integration, or
    /// of its restart from a located event.
    #[must_use]
    pub fn at(t: f64, y: [f64; N], f: [f64; N]) -> Self {
        Self::hermite(t, t, y, y, f, f)
    }

    fn with_r5(
        t0: f64,
        t1: f64,
        y0: [f64; N],
        y1: [f64; N],
        f0: [f64; N],
        f1: [f64; N],
        r5: [f64; N],
    ) -> Self {
        Self { t0, t1, y0, y1, f0, f1, r5: Some(r5) }
    }

    /// Interpolated state at time `t`, clamped to [t0, t1] (the end states exactly at and
    /// beyond the ends).
    #[must_use]
    pub fn state_at(&self, t: f64) -> [f64; N] {
        if t <= self.t0 {
            return self.y0;
        }
        if t >= self.t1 {
            return self.y1;
        }
        let h = self.t1 - self.t0;
        let s = (t - self.t0) / h;
        let s1 = 1.0 - s;
        let (y0, y1, f0, f1) = (&self.y0, &self.y1, &self.f0, &self.f1);
        std::array::from_fn(|i| {
            let r2 = y1[i] - y0[i];
            let r3 = h * f0[i] - r2;
            let r4 = r2 - h * f1[i] - r3;
            // r5 = 0 is multiplied out as well, so both forms round alike.
            let r5 = self.r5.map_or(0.0, |r5| r5[i]);
            y0[i] + s * (r2 + s1 * (r3 + s * (r4 + s1 * r5)))
        })
    }

    /// Time in [t0, t1] where g(t, y(t)) crosses zero, given g at t0 and t1 of opposite sign
    /// or g(t1) == 0. Illinois regula falsi on the dense output, safeguarded by bisection, to
    /// the resolution of f64.
    ///
    /// The result is the end of the final bracket on the t1 side: g there is zero or has the
    /// sign of g(t1), so the event has happened at the returned time. Returns t0 when
    /// g(t0) == 0, and t1 when g(t0) and g(t1) have the same sign (no bracket).
    #[must_use]
    pub fn locate(&self, mut g: impl FnMut(f64, &[f64; N]) -> f64) -> f64 {
        let (mut a, mut b) = (self.t0, self.t1);
        let mut ga = g(a, &self.y0);
        if ga == 0.0 {
            return a;
        }
        let mut gb = g(b, &self.y1);
        if gb != 0.0 && gb.signum() == ga.signum() {
            return b;
        }
        let sa = ga.signum();
        // Which end moved last (-1: b, +1: a), for the Illinois halving of the other's value.
        let mut last = 0;
        // Bracket width two iterations ago: bisect when it has not halved since.
        let mut width_ref = b - a;
        let mut bisect = false;
        for iter in 0..400 {
            let mid = 0.5 * (a + b);
            if mid <= a || mid >= b {
                break;
            }
            if iter % 2 == 0 {
                bisect = iter > 0 && b - a > 0.5 * width_ref;
                width_ref = b - a;
            }
            let secant = (a * gb - b * ga) / (gb - ga);
            let inside = secant > a && secant < b;
            let m = if bisect || gb == 0.0 || !inside { mid } else { secant };
            let gm = g(m, &self.state_at(m));
            if gm == 0.0 {
                return m;
            }
            if gm.signum() == sa {
                a = m;
                ga = gm;
                if last == 1 {
                    gb *= 0.5;
                }
                last = 1;
            } else {
                b = m;
                gb = gm;
                if last == -1 {
                    ga *= 0.5;
                }
                last = -1;
            }
        }
        b
    }
}

/// Steps an ODE with one [`Method`], keeping the step-size controller's state and counters.
#[derive(Debug, Clone, PartialEq)]
pub struct Stepper<const N: usize> {
    method: Method,
    /// Proposed size of the next DOPRI5 step, s (0 until chosen).
    h_next_s: f64,
    /// Error norm of the previous accepted DOPRI5 step (PI controller memory).
    err_prev: f64,
    stats: Stats,
}

/// Butcher tableau of Dormand & Prince (1980), RK5(4)7M.
const DP_C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const DP_A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    // The fifth-order weights b (FSAL: the last stage is evaluated at y1).
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
/// b - b̂: fifth- minus fourth-order weights, the local error estimate.
const DP_E: [f64; 7] =
    [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];
/// Dense-output weights of Shampine (1986) as in Hairer's `dopri5.f` (r5 = h Σ d_j k_j).
const DP_D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// Controller constants of `dopri5.f`.
const SAFETY: f64 = 0.9;
const BETA: f64 = 0.04;
const EXPO1: f64 = 0.2 - 0.75 * BETA;
/// Bounds of h / h_new: the step grows at most 10-fold and shrinks at most 5-fold.
const FAC_GROW_INV: f64 = 0.1;
const FAC_SHRINK_INV: f64 = 5.0;
/// Consecutive rejections within one call before giving up.
const MAX_REJECTIONS: u32 = 100;

/// Whether every component is finite, branch-free: 0 x is 0 for a finite x and NaN for an
/// infinite or NaN one, and a NaN survives the sums (four of them, in independent lanes).
#[inline]
fn all_finite<const N: usize>(v: &[f64; N]) -> bool {
    let mut acc = [0.0f64; 4];
    for (i, x) in v.iter().enumerate() {
        acc[i % 4] += x * 0.0;
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) == 0.0
}

/// `x.floor()` for `x >= 0` (or -0, NaN), without the library call `floor` is on baseline
/// x86-64: below 2^52 the truncation of a non-negative value is its floor (and converts back
/// exactly); from 2^52 on, and for infinity and NaN, floor(x) = x. (-0 gives +0 where floor
/// gives -0: equal, and the same after any addition of a non-zero value.)
#[inline]
fn floor_nonnegative(x: f64) -> f64 {
    const TWO_52: f64 = 4_503_599_627_370_496.0;
    if x < TWO_52 { (x as u64) as f64 } else { x }
}

/// Smallest step the error control may ask for at time `t_s`, s.
fn h_min_s(t_s: f64) -> f64 {
    1e-12 * t_s.abs().max(1.0)
}

/// RMS norm of `v / sk`.
fn rms<const N: usize>(v: impl Fn(usize) -> f64, sk: &[f64; N]) -> f64 {
    if N == 0 {
        return 0.0;
    }
    ((0..N).map(|i| (v(i) / sk[i]).powi(2)).sum::<f64>() / N as f64).sqrt()
}

/// The stages of one DOPRI5 attempt.
struct Dp5Trial<const N: usize, A> {
    /// k1..k7 (k1 = f0, k7 = f(t1, y1)).
    k: [[f64; N]; 7],
    y1: [f64; N],
    aux: A,
}

/// One DOPRI5 attempt from (t, y), f0 = f(t, y), to t1. None when a stage state, y1 or f(t1, y1)
/// is not finite (f is never evaluated at a non-finite state).
fn dopri5_trial<const N: usize, A: Default>(
    f: &mut impl FnMut(f64, &[f64; N], Option<&mut A>) -> [f64; N],
    t: f64,
    t1: f64,
    y: &[f64; N],
    f0: &[f64; N],
    project: &impl Fn(&mut [f64; N]),
    evaluations: &mut u64,
) -> Option<Dp5Trial<N, A>> {
    let h = t1 - t;
    let mut k = [[0.0; N]; 7];
    k[0] = *f0;
    for s in 1..6 {
        let a = &DP_A[s];
        let ys: [f64; N] = std::array::from_fn(|i| y[i] + h * (0..s).map(|j| a[j] * k[j][i]).sum::<f64>());
        if !all_finite(&ys) {
            return None;
        }
        *evaluations += 1;
        k[s] = f(t + DP_C[s] * h, &ys, None);
    }
    let b = &DP_A[6];
    let mut y1: [f64; N] = std::array::from_fn(|i| y[i] + h * (0..6).map(|j| b[j] * k[j][i]).sum::<f64>());
    project(&mut y1);
    if !all_finite(&y1) {
        return None;
    }
    *evaluations += 1;
    let mut aux = A::default();
    let f1 = f(t1, &y1, Some(&mut aux));
    if !all_finite(&f1) {
        return None;
    }
    k[6] = f1;
    Some(Dp5Trial { k, y1, aux })
}

/// The error norm of a DOPRI5 attempt (HNW I §II.4).
fn dopri5_error<const N: usize, A>(tr: &Dp5Trial<N, A>, y0: &[f64; N], h: f64, rtol: f64, atol: f64) -> f64 {
    let sk: [f64; N] = std::array::from_fn(|i| atol + rtol * y0[i].abs().max(tr.y1[i].abs()));
    rms(|i| h * (0..7).map(|j| DP_E[j] * tr.k[j][i]).sum::<f64>(), &sk)
}

/// The span of an accepted DOPRI5 attempt, with Shampine's dense output.
fn dopri5_span<const N: usize, A>(t0: f64, t1: f64, y0: &[f64; N], tr: &Dp5Trial<N, A>) -> Span<N> {
    let h = t1 - t0;
    let r5 = std::array::from_fn(|i| h * (0..7).map(|j| DP_D[j] * tr.k[j][i]).sum::<f64>());
    Span::with_r5(t0, t1, *y0, tr.y1, tr.k[0], tr.k[6], r5)
}

impl<const N: usize> Stepper<N> {
    /// A stepper for `method`.
    ///
    /// # Panics
    ///
    /// If the method's parameters are invalid: dt_s not positive and finite; rtol or atol
    /// negative or not finite, or both zero; h_max_s not positive.
    #[must_use]
    pub fn new(method: Method) -> Self {
        match method {
            Method::Rk4 { dt_s } => assert!(dt_s > 0.0 && dt_s.is_finite(), "RK4 needs dt_s > 0, got {dt_s}"),
            Method::Dopri5 { rtol, atol, h_max_s, .. } => {
                assert!(
                    rtol >= 0.0 && atol >= 0.0 && rtol.is_finite() && atol.is_finite() && rtol + atol > 0.0,
                    "DOPRI5 needs rtol, atol >= 0, not both 0 (got {rtol}, {atol})"
                );
                assert!(h_max_s > 0.0, "DOPRI5 needs h_max_s > 0, got {h_max_s}");
            }
        }
        Self { method, h_next_s: 0.0, err_prev: 1e-4, stats: Stats::default() }
    }

    /// Work done so far.
    #[must_use]
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// One accepted step from the end of `span` (t = span.t1, y = span.y1, f0 = span.f1 =
    /// f(t, y)), ending at or before t_stop (> t): `span` becomes the span of the step, whose
    /// start is the old end (written in place: a span is not copied out of the stepper).
    /// `f(t, y, aux)` is the right-hand side; it fills `aux` when given one, which the stepper
    /// asks for at the step end only (not at the inner stages), and returns that value.
    /// `project` is applied to the new state before its derivative is evaluated (e.g.
    /// renormalise a quaternion).
    ///
    /// RK4: 4 evaluations (k2, k3, k4 and f(t1, y1), which is the next step's f0); the step
    /// ends at the next grid point k dt_s after t, or at t_stop if that comes first or the grid
    /// point falls short of it by less than 1e-12 relative. DOPRI5: 6 evaluations per attempt (FSAL: k7 =
    /// f(t1, y1)), plus 1 on the first call when the initial step is chosen automatically;
    /// t_stop is taken when it lies within 1.01 h (and h_max_s), and a step shortened to t_stop
    /// does not shorten the next one.
    ///
    /// # Errors
    ///
    /// [`OdeError::NonFinite`] if y or f0 is not finite, or a trial state or derivative is not
    /// finite (RK4 at once; DOPRI5 after shrinking the step below the minimum);
    /// [`OdeError::StepTooSmall`] if DOPRI5's error control asks for a step below
    /// 1e-12 max(1, |t|) s or rejects 100 attempts in a row. After an error `span` is the
    /// span of zero length at the old end ([`Span::at`]).
    ///
    /// # Panics
    ///
    /// If t_stop <= t (or either is NaN).
    pub fn step<A: Default>(
        &mut self,
        f: &mut impl FnMut(f64, &[f64; N], Option<&mut A>) -> [f64; N],
        span: &mut Span<N>,
        t_stop: f64,
        project: impl Fn(&mut [f64; N]),
    ) -> Result<A, OdeError> {
        let t = span.t1;
        assert!(t_stop > t, "step needs t_stop > t (t = {t}, t_stop = {t_stop})");
        // The new span starts where the old one ended.
        (span.t0, span.y0, span.f0, span.r5) = (t, span.y1, span.f1, None);
        match self.method {
            // RK4 checks its first stage state y + h/2 f0 before any evaluation, which is not
            // finite when y or f0 is not (h > 0): the same error at no extra cost.
            Method::Rk4 { .. } => self.step_rk4(f, span, t_stop, &project),
            Method::Dopri5 { .. } => {
                if !all_finite(&span.y0) || !all_finite(&span.f0) {
                    return Err(OdeError::NonFinite { t_s: t });
                }
                self.step_dopri5(f, span, t_stop, &project)
            }
        }
    }

    /// The RK4 step from (span.t0, span.y0, span.f0), which [`Stepper::step`] has set, to the
    /// end it writes into `span`.
    fn step_rk4<A: Default>(
        &mut self,
        f: &mut impl FnMut(f64, &[f64; N], Option<&mut A>) -> [f64; N],
        span: &mut Span<N>,
        t_stop: f64,
        project: &impl Fn(&mut [f64; N]),
    ) -> Result<A, OdeError> {
        let Method::Rk4 { dt_s } = self.method else { unreachable!("step_rk4 with another method") };
        let (t, y, k1) = (span.t0, &span.y0, &span.f0);
        // Next grid point strictly after t (a t within 1e-12 relative below a grid point counts
        // as on it).
        let x = t / dt_s;
        let x = if x >= 0.0 { floor_nonnegative(x * (1.0 + 1e-12)) } else { (x * (1.0 - 1e-12)).floor() };
        let mut t1 = (x + 1.0) * dt_s;
        if t1 <= t {
            t1 = t + dt_s;
        }
        if t1 >= t_stop || t_stop - t1 <= 1e-12 * t_stop.abs().max(dt_s) {
            t1 = t_stop;
        }
        let h = t1 - t;
        let nonfinite = || Err(OdeError::NonFinite { t_s: t });
        let stage = |k: &[f64; N], s: f64| -> [f64; N] { std::array::from_fn(|i| y[i] + s * k[i]) };
        let y2 = stage(k1, 0.5 * h);
        if !all_finite(&y2) {
            return nonfinite();
        }
        self.stats.evaluations += 1;
        let k2 = f(t + 0.5 * h, &y2, None);
        let y3 = stage(&k2, 0.5 * h);
        if !all_finite(&y3) {
            return nonfinite();
        }
        self.stats.evaluations += 1;
        let k3 = f(t + 0.5 * h, &y3, None);
        let y4 = stage(&k3, h);
        if !all_finite(&y4) {
            return nonfinite();
        }
        self.stats.evaluations += 1;
        let k4 = f(t1, &y4, None);
        let mut y1: [f64; N] =
            std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        project(&mut y1);
        if !all_finite(&y1) {
            return nonfinite();
        }
        let mut aux = A::default();
        self.stats.evaluations += 1;
        let f1 = f(t1, &y1, Some(&mut aux));
        if !all_finite(&f1) {
            return nonfinite();
        }
        self.stats.accepted_steps += 1;
        (span.t1, span.y1, span.f1) = (t1, y1, f1);
        Ok(aux)
    }

    /// Initial step of HNW I §II.4 (`hinit` of `dopri5.f`, order 5): one explicit Euler trial.
    fn initial_step<A>(
        &mut self,
        f: &mut impl FnMut(f64, &[f64; N], Option<&mut A>) -> [f64; N],
        (t, y, f0): (f64, &[f64; N], &[f64; N]),
        t_stop: f64,
        project: &impl Fn(&mut [f64; N]),
        (rtol, atol, h_max_s): (f64, f64, f64),
    ) -> f64 {
        let sk: [f64; N] = std::array::from_fn(|i| atol + rtol * y[i].abs());
        let d0 = rms(|i| y[i], &sk);
        let d1 = rms(|i| f0[i], &sk);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
        let h0 = h0.min(h_max_s).min(t_stop - t);
        let mut y1: [f64; N] = std::array::from_fn(|i| y[i] + h0 * f0[i]);
        project(&mut y1);
        if !all_finite(&y1) {
            return h0;
        }
        self.stats.evaluations += 1;
        let f1 = f(t + h0, &y1, None);
        let d2 = rms(|i| f1[i] - f0[i], &sk) / h0;
        if !d2.is_finite() {
            return h0;
        }
        let h1 = if d1.max(d2) <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / d1.max(d2)).powf(0.2) };
        (100.0 * h0).min(h1).min(h_max_s)
    }

    /// The DOPRI5 step from (span.t0, span.y0, span.f0), which [`Stepper::step`] has set: on
    /// success `span` becomes the accepted step's.
    fn step_dopri5<A: Default>(
        &mut self,
        f: &mut impl FnMut(f64, &[f64; N], Option<&mut A>) -> [f64; N],
        span: &mut Span<N>,
        t_stop: f64,
        project: &impl Fn(&mut [f64; N]),
    ) -> Result<A, OdeError> {
        let (t, y, f0) = (span.t0, span.y0, span.f0);
        let (y, f0) = (&y, &f0);
        let Method::Dopri5 { rtol, atol, h_max_s, h_init_s } = self.method else {
            unreachable!("step_dopri5 with another method")
        };
        if self.h_next_s <= 0.0 {
            self.h_next_s = if h_init_s > 0.0 {
                h_init_s.min(h_max_s)
            } else {
                self.initial_step(f, (t, y, f0), t_stop, project, (rtol, atol, h_max_s))
            };
        }
        let mut h = self.h_next_s;
        let mut rejections = 0;
        let mut last_nonfinite = false;
        loop {
            let remaining = t_stop - t;
            if (h < remaining && h < h_min_s(t)) || rejections >= MAX_REJECTIONS {
                return Err(if last_nonfinite {
                    OdeError::NonFinite { t_s: t }
                } else {
                    OdeError::StepTooSmall { t_s: t, h_s: h }
                });
            }
            let to_stop = remaining <= h || (remaining <= 1.01 * h && remaining <= h_max_s);
            let t1 = if to_stop { t_stop } else { t + h };
            let shortened = remaining < h;
            let h_step = t1 - t;
            let Some(trial) = dopri5_trial(f, t, t1, y, f0, project, &mut self.stats.evaluations) else {
                self.stats.rejected_steps += 1;
                rejections += 1;
                last_nonfinite = true;
                h = h_step / FAC_SHRINK_INV;
                continue;
            };
            let err = dopri5_error(&trial, y, h_step, rtol, atol);
            let fac11 = err.powf(EXPO1);
            if err <= 1.0 {
                let fac = (fac11 / self.err_prev.powf(BETA) / SAFETY).clamp(FAC_GROW_INV, FAC_SHRINK_INV);
                let mut h_new = (h_step / fac).min(h_max_s);
                if rejections > 0 {
                    h_new = h_new.min(h_step);
                }
                if shortened {
                    h_new = h_new.max(h);
                }
                self.err_prev = err.max(1e-4);
                self.h_next_s = h_new;
                self.stats.accepted_steps += 1;
                *span = dopri5_span(t, t1, y, &trial);
                return Ok(trial.aux);
            }
            self.stats.rejected_steps += 1;
            rejections += 1;
            last_nonfinite = !err.is_finite();
            h = if err.is_finite() {
                h_step / (fac11 / SAFETY).min(FAC_SHRINK_INV)
            } else {
                h_step / FAC_SHRINK_INV
            };
        }
    }
}

#[cfg(test)]
impl<const N: usize> Stepper<N> {
    /// [`Stepper::step`] from (t, y, f0 = f(t, y)) with a right-hand side that always returns
    /// its auxiliary value, returning the span: the form the tests are written in.
    fn step_from<A: Default>(
        &mut self,
        f: &mut impl FnMut(f64, &[f64; N]) -> ([f64; N], A),
        t: f64,
        y: &[f64; N],
        f0: &[f64; N],
        t_stop: f64,
        project: impl Fn(&mut [f64; N]),
    ) -> Result<(Span<N>, A), OdeError> {
        let mut span = Span::at(t, *y, *f0);
        let mut g = |tt: f64, yy: &[f64; N], aux: Option<&mut A>| {
            let (d, a) = f(tt, yy);
            if let Some(aux) = aux {
                *aux = a;
            }
            d
        };
        let aux = self.step(&mut g, &mut span, t_stop, project)?;
        Ok((span, aux))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const NO_PROJECT: fn(&mut [f64; 2]) = |_| {};

    /// Integrates from (t0, y0) to t_end, returning every span.
    fn integrate<const N: usize>(
        stepper: &mut Stepper<N>,
        f: &mut impl FnMut(f64, &[f64; N]) -> ([f64; N], ()),
        t0: f64,
        y0: [f64; N],
        t_end: f64,
    ) -> Vec<Span<N>> {
        let (mut t, mut y) = (t0, y0);
        let mut f0 = f(t, &y).0;
        let mut spans = Vec::new();
        while t < t_end {
            let (span, ()) = stepper.step_from(f, t, &y, &f0, t_end, |_| {}).expect("step");
            (t, y, f0) = (span.t1, span.y1, span.f1);
            spans.push(span);
        }
        spans
    }

    /// Fixed-step DOPRI5 (no error control), for order checks.
    fn dopri5_fixed<const N: usize>(
        f: &mut impl FnMut(f64, &[f64; N]) -> ([f64; N], ()),
        t: f64,
        y: &[f64; N],
        h: f64,
    ) -> (Span<N>, f64) {
        let f0 = f(t, y).0;
        let mut evals = 0;
        let mut g = |tt: f64, yy: &[f64; N], _: Option<&mut ()>| f(tt, yy).0;
        let tr = dopri5_trial(&mut g, t, t + h, y, &f0, &|_: &mut [f64; N]| {}, &mut evals).expect("finite");
        assert_eq!(evals, 6);
        // Embedded error estimate, unscaled (atol = 1, rtol = 0).
        let est = dopri5_error(&tr, y, h, 0.0, 1.0);
        (dopri5_span(t, t + h, y, &tr), est)
    }

    fn decay(_t: f64, y: &[f64; 1]) -> ([f64; 1], ()) {
        ([-y[0]], ())
    }

    fn oscillator(_t: f64, y: &[f64; 2]) -> ([f64; 2], ()) {
        ([y[1], -y[0]], ())
    }

    fn kepler(_t: f64, y: &[f64; 4]) -> ([f64; 4], ()) {
        let r2 = y[0] * y[0] + y[1] * y[1];
        let r3 = r2 * r2.sqrt();
        ([y[2], y[3], -y[0] / r3, -y[1] / r3], ())
    }

    const G_MPS2: f64 = 9.81;

    /// Projectile y'' = -g: state (height, vertical velocity).
    fn projectile(_t: f64, y: &[f64; 2]) -> ([f64; 2], ()) {
        ([y[1], -G_MPS2], ())
    }

    fn dopri5(rtol: f64, h_max_s: f64, h_init_s: f64) -> Method {
        Method::Dopri5 { rtol, atol: rtol, h_max_s, h_init_s }
    }

    #[test]
    fn rk4_is_exact_on_a_quartic_in_time_and_lands_on_the_grid_and_t_stop() {
        // x'''' = 24 as a chain, x = t^4 - 2t^3 + t^2/2 - 3t + 1; z' = 4t^3 - 3t^2 + 2.
        let x = |t: f64| t.powi(4) - 2.0 * t.powi(3) + 0.5 * t * t - 3.0 * t + 1.0;
        let z = |t: f64| t.powi(4) - t.powi(3) + 2.0 * t + 0.5;
        let mut f =
            |t: f64, y: &[f64; 5]| ([y[1], y[2], y[3], 24.0, 4.0 * t.powi(3) - 3.0 * t * t + 2.0], ());
        let y0 = [x(0.0), -3.0, 1.0, -12.0, z(0.0)];
        let dt = 0.25;
        let mut st = Stepper::new(Method::Rk4 { dt_s: dt });
        let spans = integrate(&mut st, &mut f, 0.0, y0, 2.35);
        assert_eq!(spans.len(), 10);
        for (k, s) in spans.iter().enumerate() {
            let t1 = if k < 9 { (k as f64 + 1.0) * dt } else { 2.35 };
            assert_eq!(s.t1, t1, "step {k}");
            assert!((s.y1[0] - x(t1)).abs() < 1e-13 * x(t1).abs().max(1.0), "x({t1}) = {}", s.y1[0]);
            assert!((s.y1[4] - z(t1)).abs() < 1e-13 * z(t1).abs().max(1.0), "z({t1}) = {}", s.y1[4]);
        }
        let stats = st.stats();
        assert_eq!(stats, Stats { accepted_steps: 10, rejected_steps: 0, evaluations: 40 });
    }

    #[test]
    fn all_finite_finds_any_infinity_or_nan() {
        let mut v = [f64::MAX, -f64::MAX, f64::MIN_POSITIVE, -0.0, 1.0, 5e-324, 3.0];
        assert!(all_finite(&v));
        for i in 0..v.len() {
            for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
                let keep = v[i];
                v[i] = bad;
                assert!(!all_finite(&v), "{bad} at {i}");
                v[i] = keep;
            }
        }
    }

    #[test]
    fn rk4_resumes_on_the_grid_after_a_breakpoint() {
        let mut st = Stepper::new(Method::Rk4 { dt_s: 0.1 });
        let y = [1.0, 0.0];
        let f0 = oscillator(0.0, &y).0;
        let mut f = oscillator;
        let (s, ()) = st.step_from(&mut f, 0.3, &y, &f0, 0.37, NO_PROJECT).unwrap();
        assert_eq!(s.t1, 0.37);
        let (s, ()) = st.step_from(&mut f, 0.37, &s.y1, &s.f1, 10.0, NO_PROJECT).unwrap();
        assert_eq!(s.t1, 4.0 * 0.1);
        // A start a hair below a grid point skips it ...
        let (s, ()) = st.step_from(&mut f, 0.4 - 1e-15, &y, &f0, 10.0, NO_PROJECT).unwrap();
        assert_eq!(s.t1, 5.0 * 0.1);
        // ... and a grid point a hair below t_stop is not left as a sliver step.
        let (s, ()) = st.step_from(&mut f, 0.4, &y, &f0, 0.5 + 1e-15, NO_PROJECT).unwrap();
        assert_eq!(s.t1, 0.5 + 1e-15);
        // A tiny remainder to t_stop is simply taken.
        let (s, ()) = st.step_from(&mut f, 0.5, &y, &f0, 0.5 + 1e-14, NO_PROJECT).unwrap();
        assert_eq!(s.t1, 0.5 + 1e-14);
        assert_eq!(st.stats().accepted_steps, 5);
    }

    #[test]
    fn rk4_is_fourth_order() {
        let err = |dt: f64| {
            let mut st = Stepper::new(Method::Rk4 { dt_s: dt });
            let spans = integrate(&mut st, &mut decay, 0.0, [1.0], 1.0);
            (spans.last().unwrap().y1[0] - (-1.0f64).exp()).abs()
        };
        let ratio = err(0.1) / err(0.05);
        assert!((ratio - 16.0).abs() < 1.0, "error ratio {ratio}");
    }

    #[test]
    fn dopri5_fixed_step_is_fifth_order_with_a_fourth_order_error_estimate() {
        // Global error over [0, 1] on y' = -y.
        let run = |n: usize| {
            let h = 1.0 / n as f64;
            let mut y = [1.0];
            for k in 0..n {
                y = dopri5_fixed(&mut decay, k as f64 * h, &y, h).0.y1;
            }
            (y[0] - (-1.0f64).exp()).abs()
        };
        let global = run(20) / run(40);
        assert!((global - 32.0).abs() < 3.0, "global error ratio {global}");
        // Local error O(h^6); the embedded estimate is the local error of the fourth-order
        // solution, O(h^5).
        let local = |h: f64| dopri5_fixed(&mut decay, 0.0, &[1.0], h);
        let ((s1, e1), (s2, e2)) = (local(0.1), local(0.05));
        let local_ratio = (s1.y1[0] - (-0.1f64).exp()).abs() / (s2.y1[0] - (-0.05f64).exp()).abs();
        assert!((local_ratio - 64.0).abs() < 6.0, "local error ratio {local_ratio}");
        let est_ratio = e1 / e2;
        assert!((est_ratio - 32.0).abs() < 3.0, "error estimate ratio {est_ratio}");
    }

    #[test]
    fn dopri5_fixed_step_is_fifth_order_on_a_nonlinear_problem() {
        // y' = -y only checks the linear order conditions; Kepler (e = 0.5, one orbit) checks
        // them all.
        let e: f64 = 0.5;
        let y0 = [1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt()];
        let period = 2.0 * std::f64::consts::PI;
        let run = |n: usize| {
            let h = period / n as f64;
            let mut y = y0;
            for k in 0..n {
                y = dopri5_fixed(&mut kepler, k as f64 * h, &y, h).0.y1;
            }
            (0..4).map(|i| (y[i] - y0[i]).abs()).fold(0.0, f64::max)
        };
        let ratio = run(400) / run(800);
        assert!(ratio > 28.0 && ratio < 40.0, "global error ratio {ratio}");
    }

    #[test]
    fn dopri5_adaptive_global_error_follows_the_tolerance() {
        let t_end = 10.0;
        let mut steps_prev = 0;
        for rtol in [1e-11, 1e-10, 1e-9, 1e-8] {
            let mut st = Stepper::new(dopri5(rtol, f64::INFINITY, 0.0));
            let spans = integrate(&mut st, &mut oscillator, 0.0, [1.0, 0.0], t_end);
            let y = spans.last().unwrap().y1;
            assert_eq!(spans.last().unwrap().t1, t_end);
            let err = (y[0] - t_end.cos()).abs().max((y[1] + t_end.sin()).abs());
            assert!(err < 10.0 * rtol, "rtol {rtol}: global error {err}");
            assert!(err > 1e-3 * rtol, "rtol {rtol}: global error {err} suspiciously small");
            let s = st.stats();
            assert_eq!(s.evaluations, 6 * (s.accepted_steps + s.rejected_steps) + 1);
            if steps_prev > 0 {
                assert!(s.accepted_steps < steps_prev, "rtol {rtol}: {} steps", s.accepted_steps);
            }
            steps_prev = s.accepted_steps;
        }
    }

    #[test]
    fn dopri5_kepler_orbit_closes() {
        let e: f64 = 0.5;
        let y0 = [1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt()];
        let period = 2.0 * std::f64::consts::PI;
        let mut steps_prev = 0;
        let mut err_prev = 0.0;
        for rtol in [1e-11, 1e-10, 1e-9, 1e-8] {
            let mut st = Stepper::new(dopri5(rtol, f64::INFINITY, 0.0));
            let spans = integrate(&mut st, &mut kepler, 0.0, y0, period);
            let y = spans.last().unwrap().y1;
            let err = (0..4).map(|i| (y[i] - y0[i]).abs()).fold(0.0, f64::max);
            // The orbit's along-track error is amplified through periapsis: DOPRI5 ends
            // about 100-200 rtol away after one orbit (atol = rtol), roughly proportionally.
            assert!(err < 300.0 * rtol, "rtol {rtol}: orbit error {err}");
            assert!(err > err_prev, "rtol {rtol}: orbit error {err} not above {err_prev}");
            err_prev = err;
            let s = st.stats();
            if steps_prev > 0 {
                assert!(s.accepted_steps < steps_prev, "rtol {rtol}: {} steps", s.accepted_steps);
            }
            steps_prev = s.accepted_steps;
        }
    }

    #[test]
    fn dopri5_automatic_initial_step_is_safe_but_not_tiny() {
        for rtol in [1e-4, 1e-8, 1e-12] {
            let mut st = Stepper::new(dopri5(rtol, f64::INFINITY, 0.0));
            let spans = integrate(&mut st, &mut oscillator, 0.0, [1.0, 0.0], 10.0);
            let (first, tenth) = (spans[0].t1 - spans[0].t0, spans[9].t1 - spans[9].t0);
            assert!(first > 0.03 * tenth && first < tenth, "rtol {rtol}: first step {first}, tenth {tenth}");
            assert_eq!(st.stats().rejected_steps, 0, "rtol {rtol}");
        }
    }

    #[test]
    fn dopri5_respects_h_max_and_given_initial_step() {
        let mut st = Stepper::new(dopri5(1e-3, 0.3, 0.05));
        let spans = integrate(&mut st, &mut oscillator, 0.0, [1.0, 0.0], 5.0);
        assert_eq!(spans[0].t1, 0.05);
        assert!(spans.iter().all(|s| s.t1 - s.t0 <= 0.3 * (1.0 + 1e-12)), "a step exceeds h_max");
        assert!(spans.iter().any(|s| s.t1 - s.t0 >= 0.3 * (1.0 - 1e-12)), "h_max never reached");
        let s = st.stats();
        assert_eq!(s.evaluations, 6 * (s.accepted_steps + s.rejected_steps));
    }

    #[test]
    fn dopri5_dense_output_is_fourth_order_not_hermite() {
        // Midpoint of one large step on the oscillator.
        let mid_err = |h: f64| {
            let (span, _) = dopri5_fixed(&mut oscillator, 0.0, &[1.0, 0.0], h);
            let herm = Span::hermite(span.t0, span.t1, span.y0, span.y1, span.f0, span.f1);
            let tm = 0.5 * h;
            let exact = [tm.cos(), -tm.sin()];
            let e = |y: [f64; 2]| (y[0] - exact[0]).abs().max((y[1] - exact[1]).abs());
            (e(span.state_at(tm)), e(herm.state_at(tm)))
        };
        let (d1, h1) = mid_err(0.4);
        let (d2, h2) = mid_err(0.2);
        assert!(d1 < 0.1 * h1, "dense {d1} vs Hermite {h1}");
        let dense_ratio = d1 / d2;
        assert!(dense_ratio > 26.0 && dense_ratio < 40.0, "dense midpoint error ratio {dense_ratio}");
        let herm_ratio = h1 / h2;
        assert!(herm_ratio > 12.0 && herm_ratio < 20.0, "Hermite midpoint error ratio {herm_ratio}");
        // The dense output reproduces the end points exactly.
        let (span, _) = dopri5_fixed(&mut oscillator, 0.0, &[1.0, 0.0], 0.8);
        assert_eq!(span.state_at(0.8), span.y1);
        assert_eq!(span.state_at(-1.0), span.y0);
        let near_end = span.state_at(0.8 * (1.0 - 1e-15));
        assert!((near_end[0] - span.y1[0]).abs() < 1e-14);
    }

    #[test]
    fn hermite_is_exact_for_quadratics_and_locates_roots() {
        // x(t) = 3 + 2 t - 4.9 t^2, v = 2 - 9.8 t.
        let x = |t: f64| 3.0 + 2.0 * t - 4.9 * t * t;
        let v = |t: f64| 2.0 - 9.8 * t;
        let mk = |t: f64| [x(t), v(t)];
        let dk = |t: f64| [v(t), -9.8];
        let span = Span::hermite(0.0, 1.5, mk(0.0), mk(1.5), dk(0.0), dk(1.5));
        for t in [0.1, 0.7, 1.3] {
            let y = span.state_at(t);
            assert!((y[0] - x(t)).abs() < 1e-14 && (y[1] - v(t)).abs() < 1e-14, "t = {t}: {y:?}");
        }
        let root = span.locate(|_, s| s[0]);
        let exact = (2.0 + (4.0f64 + 4.0 * 4.9 * 3.0).sqrt()) / 9.8;
        assert!((root - exact).abs() < 1e-14, "{root} vs {exact}");
    }

    /// Height 10 m, 20 m/s up: lands at t = (20 + sqrt(400 + 2 g 10)) / g, about 4.5 s.
    fn projectile_landing_s() -> f64 {
        (20.0 + (400.0 + 2.0 * G_MPS2 * 10.0f64).sqrt()) / G_MPS2
    }

    #[test]
    fn projectile_landing_is_located_inside_one_large_step() {
        let y0 = [10.0, 20.0];
        let f0 = projectile(0.0, &y0).0;
        let exact = projectile_landing_s();
        for method in [Method::Rk4 { dt_s: 10.0 }, dopri5(1e-6, 10.0, 10.0)] {
            let mut st = Stepper::new(method);
            let (span, ()) = st.step_from(&mut projectile, 0.0, &y0, &f0, 10.0, NO_PROJECT).unwrap();
            assert_eq!((span.t0, span.t1), (0.0, 10.0), "{method:?}");
            assert!(span.y1[0] < 0.0);
            let mut calls = 0;
            let te = span.locate(|_, y| {
                calls += 1;
                y[0]
            });
            assert!((te - exact).abs() < 1e-12, "{method:?}: {te} vs {exact}");
            // Illinois converges superlinearly: bisection would need about 55 evaluations.
            assert!(calls < 25, "{method:?}: {calls} evaluations of g");
            assert!(span.state_at(te)[0] <= 0.0, "the event has happened at the located time");
        }
    }

    #[test]
    fn locate_handles_time_dependent_functions_and_end_roots() {
        // Height meets the falling threshold 5 - 2t: 10 + 20t - g/2 t^2 = 5 - 2t.
        let (a, b, c) = (0.5 * G_MPS2, -22.0, -5.0);
        let exact = (-b + (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
        let y0 = [10.0, 20.0];
        let f0 = projectile(0.0, &y0).0;
        for method in [Method::Rk4 { dt_s: 10.0 }, dopri5(1e-6, 10.0, 10.0)] {
            let mut st = Stepper::new(method);
            let (span, ()) = st.step_from(&mut projectile, 0.0, &y0, &f0, 10.0, NO_PROJECT).unwrap();
            let te = span.locate(|t, y| y[0] - (5.0 - 2.0 * t));
            assert!((te - exact).abs() < 1e-12, "{method:?}: {te} vs {exact}");
            // Ignoring t would find the y = 5 crossing instead, well away from it.
            let wrong = span.locate(|_, y| y[0] - 5.0);
            assert!((wrong - exact).abs() > 0.1);
            // A root exactly at an end.
            assert_eq!(span.locate(|t, _| t - 10.0), 10.0);
            assert_eq!(span.locate(|t, _| t), 0.0);
            // A time-only crossing is found to the resolution of f64.
            let tc = span.locate(|t, _| (t - 3.3) * (1.0 + t * t));
            assert!((tc - 3.3).abs() <= 4.0 * f64::EPSILON * 3.3, "{tc}");
        }
    }

    #[test]
    fn project_is_applied_before_the_end_derivative() {
        let normalise = |y: &mut [f64; 2]| {
            let r = y[0].hypot(y[1]);
            y[0] /= r;
            y[1] /= r;
        };
        fn rot(_t: f64, y: &[f64; 2]) -> ([f64; 2], ()) {
            ([-y[1], y[0]], ())
        }
        for method in [Method::Rk4 { dt_s: 0.5 }, dopri5(1e-3, f64::INFINITY, 0.5)] {
            let drift = |project: &dyn Fn(&mut [f64; 2])| {
                let mut st = Stepper::new(method);
                let (mut t, mut y) = (0.0, [1.0, 0.0]);
                let mut f0 = rot(t, &y).0;
                let mut worst: f64 = 0.0;
                while t < 20.0 {
                    let (s, ()) = st.step_from(&mut rot, t, &y, &f0, 20.0, project).unwrap();
                    // f1 is the derivative at the (projected) end state.
                    assert_eq!(s.f1, rot(s.t1, &s.y1).0);
                    worst = worst.max((s.y1[0].hypot(s.y1[1]) - 1.0).abs());
                    (t, y, f0) = (s.t1, s.y1, s.f1);
                }
                worst
            };
            let free = drift(&|_| {});
            let projected = drift(&normalise);
            assert!(free > 1e-6, "{method:?}: unprojected drift {free} too small for the test");
            assert!(projected < 1e-15, "{method:?}: projected drift {projected}");
        }
    }

    #[test]
    fn auxiliary_value_is_that_of_the_final_evaluation() {
        for method in [Method::Rk4 { dt_s: 0.3 }, dopri5(1e-10, f64::INFINITY, 2.0)] {
            let mut calls = 0u64;
            let mut f = |t: f64, y: &[f64; 1]| {
                calls += 1;
                ([-y[0]], (t, y[0], calls))
            };
            let mut st = Stepper::new(method);
            let (mut t, mut y) = (0.0, [1.0]);
            let mut f0 = f(t, &y).0;
            while t < 3.0 {
                let (s, aux) = st.step_from(&mut f, t, &y, &f0, 3.0, |_| {}).unwrap();
                assert_eq!((aux.0, aux.1), (s.t1, s.y1[0]), "{method:?}");
                assert_eq!(aux.2, 1 + st.stats().evaluations, "{method:?}: not the last call");
                (t, y, f0) = (s.t1, s.y1, s.f1);
            }
            let s = st.stats();
            match method {
                Method::Rk4 { .. } => assert_eq!(s.evaluations, 4 * s.accepted_steps),
                Method::Dopri5 { .. } => {
                    // The 2 s first step is far too large for 1e-10: rejections happen.
                    assert!(s.rejected_steps > 0);
                    assert_eq!(s.evaluations, 6 * (s.accepted_steps + s.rejected_steps));
                }
            }
        }
    }

    #[test]
    fn dopri5_hits_t_stop_exactly_and_resumes_with_the_controller_step() {
        let mut st = Stepper::new(dopri5(1e-8, f64::INFINITY, 0.0));
        let mut f = oscillator;
        let (mut t, mut y) = (0.0, [1.0, 0.0]);
        let mut f0 = f(t, &y).0;
        for _ in 0..20 {
            let (s, ()) = st.step_from(&mut f, t, &y, &f0, 100.0, NO_PROJECT).unwrap();
            (t, y, f0) = (s.t1, s.y1, s.f1);
        }
        let h_settled = st.h_next_s;
        let t_stop = t + 1e-3 * h_settled;
        let (s, ()) = st.step_from(&mut f, t, &y, &f0, t_stop, NO_PROJECT).unwrap();
        assert_eq!(s.t1, t_stop);
        (t, y, f0) = (s.t1, s.y1, s.f1);
        let (s, ()) = st.step_from(&mut f, t, &y, &f0, 100.0, NO_PROJECT).unwrap();
        assert!(s.t1 - s.t0 >= 0.5 * h_settled, "resumed with {} after {h_settled}", s.t1 - s.t0);
        // An awkward t_stop is hit bit-exactly.
        let spans = integrate(&mut Stepper::new(dopri5(1e-9, 0.7, 0.0)), &mut f, 0.1, [1.0, 0.0], 1.0 / 3.0);
        assert_eq!(spans.last().unwrap().t1, 1.0 / 3.0);
    }

    #[test]
    fn dopri5_gives_up_on_a_blow_up_with_step_too_small() {
        // y' = y^2, y(0) = 1: y = 1 / (1 - t) blows up at t = 1.
        let mut f = |_t: f64, y: &[f64; 1]| ([y[0] * y[0]], ());
        let mut st = Stepper::new(dopri5(1e-8, f64::INFINITY, 0.0));
        let (mut t, mut y) = (0.0, [1.0]);
        let mut f0 = f(t, &y).0;
        let err = loop {
            match st.step_from(&mut f, t, &y, &f0, 2.0, |_| {}) {
                Ok((s, ())) => (t, y, f0) = (s.t1, s.y1, s.f1),
                Err(e) => break e,
            }
        };
        let OdeError::StepTooSmall { t_s, h_s } = err else { panic!("{err:?}") };
        // (The numerical pole lies within the global error of t = 1, on either side.)
        assert!((t_s - 1.0).abs() < 1e-6, "gave up at {t_s}");
        assert!(h_s < h_min_s(t_s));
        assert!(!err.to_string().is_empty());
    }

    #[test]
    fn non_finite_states_are_reported() {
        // The right-hand side is NaN beyond t = 1.
        let mut f = |t: f64, y: &[f64; 1]| ([if t > 1.0 { f64::NAN } else { -y[0] }], ());
        // RK4 fails in the first step that crosses it.
        let mut st = Stepper::new(Method::Rk4 { dt_s: 0.3 });
        let (mut t, mut y) = (0.0, [1.0]);
        let mut f0 = f(t, &y).0;
        let err = loop {
            match st.step_from(&mut f, t, &y, &f0, 2.0, |_| {}) {
                Ok((s, ())) => (t, y, f0) = (s.t1, s.y1, s.f1),
                Err(e) => break e,
            }
        };
        assert_eq!(err, OdeError::NonFinite { t_s: 3.0 * 0.3 });
        // DOPRI5 shrinks its steps towards t = 1, then gives up there.
        let mut st = Stepper::new(dopri5(1e-8, f64::INFINITY, 0.0));
        let (mut t, mut y) = (0.0, [1.0]);
        let mut f0 = f(t, &y).0;
        let err = loop {
            match st.step_from(&mut f, t, &y, &f0, 2.0, |_| {}) {
                Ok((s, ())) => (t, y, f0) = (s.t1, s.y1, s.f1),
                Err(e) => break e,
            }
        };
        let OdeError::NonFinite { t_s } = err else { panic!("{err:?}") };
        assert!(t_s <= 1.0 && 1.0 - t_s < 1e-11, "gave up at {t_s}");
        assert!((y[0] - (-t_s).exp()).abs() < 1e-7, "state {y:?} at {t_s}");
        // A non-finite input state fails at once.
        let mut st = Stepper::new(dopri5(1e-8, f64::INFINITY, 0.0));
        let r = st.step_from(&mut f, 0.0, &[f64::INFINITY], &[0.0], 1.0, |_| {});
        assert_eq!(r.unwrap_err(), OdeError::NonFinite { t_s: 0.0 });
        assert_eq!(st.stats().evaluations, 0);
    }
}
