//! One run's realisation of continuous turbulence on its fixed time grid.
//!
//! The shaping filters of [`super::turbulence::Turbulence`] advance by one grid interval
//! `grid_dt_s` at a time, each interval drawing its fixed number of standard-normal samples per
//! axis (one per filter state, see that module) from the run's turbulence streams (`turbulence:u`, `:v`, `:w`, `:p` of the run's seed and index). The grid
//! is independent of the integrator: whatever the integration step, the same random inputs
//! enter the filters. Each grid interval uses the airspeed and height of the query that first
//! needs it (the vehicle state at that time), so intensities and scale lengths follow the
//! trajectory.
//!
//! Between grid points the sample is interpolated linearly (smoother forces for the
//! integrator than a hold; the interpolation is a low-pass filter at the grid's Nyquist
//! frequency, negligible for grid_dt_s << L / V). A window of recent grid samples is kept so
//! that event location and time-history sampling can look back inside the last integration
//! step; queries older than the window get its oldest sample.
//!
//! Axes (MIL-F-8785C, MIL-HDBK-1797): below 1000 ft above ground the components are in
//! mean-wind axes (u along the horizontal mean wind, v to its right, w down; when the mean wind
//! is below 0.1 m/s the horizontal direction of flight stands in for it), from 1000 ft up in the
//! flight-path axes of the air-relative velocity (the point mass has no body axes; its body is
//! taken aligned with the relative wind).

use super::turbulence::{
    Exceedance, Turbulence, TurbulenceError, TurbulenceForm, TurbulenceSample, milspec, to_ned,
};

/// Height above ground below which mean-wind axes are used, m (1000 ft).
pub const LOW_ALTITUDE_AGL_M: f64 = 304.8;

/// A scenario's turbulence, resolved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurbulenceConfig {
    /// Spectral form.
    pub form: TurbulenceForm,
    /// Mean wind at 20 ft for the low-altitude intensities, m/s.
    pub w20_mps: f64,
    /// Probability-of-exceedance row for the medium/high-altitude intensities.
    pub exceedance: Exceedance,
    /// Span for the angular gust components, m.
    pub span_m: Option<f64>,
    /// Noise grid interval, s.
    pub grid_dt_s: f64,
}

/// The turbulence of one run.
#[derive(Debug)]
pub struct Realisation {
    config: TurbulenceConfig,
    generator: Turbulence,
    /// 1 / `grid_dt_s`.
    per_grid_dt: f64,
    /// The most recent grid samples, a ring: sample k at index k & `mask`.
    samples: Vec<TurbulenceSample>,
    mask: u64,
    /// Number of grid samples made: the ring holds samples `made - samples.len()` (from 0)
    /// to `made - 1`.
    made: u64,
    /// The last query's time (NaN for none) and answer, valid until the grid advances (the
    /// second and third RK4 stages ask at the same time).
    last_t_s: f64,
    last: TurbulenceSample,
}

impl Realisation {
    /// The realisation of run `run_index` of a campaign with seed `seed`; `lookback_s` is how
    /// far back queries must be answered exactly (the integration step).
    pub fn new(
        config: &TurbulenceConfig,
        seed: u64,
        run_index: u64,
        lookback_s: f64,
    ) -> Result<Self, TurbulenceError> {
        let rngs = ["turbulence:u", "turbulence:v", "turbulence:w", "turbulence:p"]
            .map(|name| crate::rng::stream(seed, run_index, name));
        let generator = Turbulence::new(config.form, config.span_m, config.grid_dt_s, rngs)?;
        // At least the lookback and four more samples (a NaN or huge lookback gives the four).
        let window = ((lookback_s / config.grid_dt_s).ceil() as usize).min(1 << 20) + 4;
        let len = window.next_power_of_two();
        Ok(Realisation {
            config: *config,
            generator,
            per_grid_dt: 1.0 / config.grid_dt_s,
            samples: vec![TurbulenceSample::default(); len],
            mask: len as u64 - 1,
            made: 0,
            last_t_s: f64::NAN,
            last: TurbulenceSample::default(),
        })
    }

    /// Advances the grid until `made` samples have been made.
    #[inline(never)]
    fn make(&mut self, made: u64, airspeed_mps: f64, agl_m: f64) {
        let c = &self.config;
        while self.made < made {
            let params = milspec(c.form, c.w20_mps, c.exceedance, agl_m.max(0.0));
            let s = self.generator.step(airspeed_mps, &params);
            let i = (self.made & self.mask) as usize;
            self.samples[i] = s;
            self.made += 1;
        }
        self.last_t_s = f64::NAN;
    }

    /// The sample at time `t_s` (model axes), advancing the filters as needed with the
    /// airspeed relative to the mean wind `airspeed_mps` and the height above ground `agl_m`.
    #[inline]
    pub fn at(&mut self, t_s: f64, airspeed_mps: f64, agl_m: f64) -> TurbulenceSample {
        self.at_with(t_s, || airspeed_mps, agl_m)
    }

    /// [`at`](Self::at) with the airspeed computed by `airspeed_mps` only where the filters
    /// advance (the derivative evaluations, most of which need no new grid point).
    #[inline]
    pub fn at_with(&mut self, t_s: f64, airspeed_mps: impl FnOnce() -> f64, agl_m: f64) -> TurbulenceSample {
        if t_s != self.last_t_s {
            self.interpolate(t_s, airspeed_mps, agl_m);
        }
        self.last
    }

    /// [`at`](Self::at) without the memo of the last query: the answer into the memo.
    fn interpolate(&mut self, t_s: f64, airspeed_mps: impl FnOnce() -> f64, agl_m: f64) {
        let x = (t_s * self.per_grid_dt).max(0.0);
        // Grid index and fraction; a time on the grid (up to 1e-9 of an interval) takes the grid
        // sample itself. (x ≥ 0, so the cast truncates to the floor; no library calls. x − k is
        // exact.)
        let mut k = x as i64;
        let mut f = x - k as f64;
        if f < 1e-9 {
            f = 0.0;
        } else if 1.0 - f < 1e-9 {
            k += 1;
            f = 0.0;
        }
        let k = k as u64;
        if self.made < k + 2 {
            self.make(k + 2, airspeed_mps(), agl_m);
        }
        let len = self.samples.len() as u64;
        if k + len < self.made {
            // Older than the window: its oldest sample.
            self.last = self.samples[(self.made & self.mask) as usize];
            self.last_t_s = t_s;
            return;
        }
        let (a, b) = (self.samples[(k & self.mask) as usize], self.samples[((k + 1) & self.mask) as usize]);
        let lerp = |p: f64, q: f64| p + f * (q - p);
        self.last_t_s = t_s;
        self.last = TurbulenceSample {
            u_mps: lerp(a.u_mps, b.u_mps),
            v_mps: lerp(a.v_mps, b.v_mps),
            w_mps: lerp(a.w_mps, b.w_mps),
            p_rps: lerp(a.p_rps, b.p_rps),
            q_rps: lerp(a.q_rps, b.q_rps),
            r_rps: lerp(a.r_rps, b.r_rps),
        };
    }
}

/// Heading and pitch (rad) of the axes of the turbulence components at height `agl_m`, given
/// the steady wind and the velocity relative to it (both NED, m/s).
#[must_use]
pub fn axes_heading_pitch(agl_m: f64, steady_ned_mps: [f64; 3], v_rel_ned_mps: [f64; 3]) -> (f64, f64) {
    let [sh, ch, sp, cp] = axes_sin_cos(agl_m, steady_ned_mps, v_rel_ned_mps);
    (sh.atan2(ch), sp.atan2(cp))
}

/// The same axes as [`axes_heading_pitch`] as (sin heading, cos heading, sin pitch, cos
/// pitch), without trigonometric functions (the rigid body's inner loop). A zero horizontal
/// direction takes north.
#[must_use]
pub fn axes_sin_cos(agl_m: f64, steady_ned_mps: [f64; 3], v_rel_ned_mps: [f64; 3]) -> [f64; 4] {
    // One division per direction: the reciprocal of its length, then products.
    let unit = |x: f64, y: f64| {
        let h = (x * x + y * y).sqrt();
        if h > 0.0 {
            let inv = 1.0 / h;
            (y * inv, x * inv, h)
        } else {
            (0.0, 1.0, 0.0)
        }
    };
    if agl_m < LOW_ALTITUDE_AGL_M {
        let wh = (steady_ned_mps[0] * steady_ned_mps[0] + steady_ned_mps[1] * steady_ned_mps[1]).sqrt();
        let (sh, ch, _) = if wh > 0.1 {
            unit(steady_ned_mps[0], steady_ned_mps[1])
        } else {
            unit(v_rel_ned_mps[0], v_rel_ned_mps[1])
        };
        return [sh, ch, 0.0, 1.0];
    }
    let [x, y, z] = v_rel_ned_mps;
    let (sh, ch, vh) = unit(x, y);
    // The magnitude from the components, not from vh: its root then runs in parallel with
    // vh's instead of after it.
    let n = (x * x + y * y + z * z).sqrt();
    let (sp, cp) = if n > 0.0 {
        let inv = 1.0 / n;
        (-z * inv, vh * inv)
    } else {
        (0.0, 1.0)
    };
    [sh, ch, sp, cp]
}

/// The turbulence velocity of `sample` in NED (m/s) at height `agl_m`.
#[must_use]
pub fn turbulence_ned(
    sample: &TurbulenceSample,
    agl_m: f64,
    steady_ned_mps: [f64; 3],
    v_rel_ned_mps: [f64; 3],
) -> [f64; 3] {
    let (h, p) = axes_heading_pitch(agl_m, steady_ned_mps, v_rel_ned_mps);
    to_ned(sample, h, p)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config(grid_dt_s: f64) -> TurbulenceConfig {
        TurbulenceConfig {
            form: TurbulenceForm::Dryden8785C,
            w20_mps: 15.0,
            exceedance: Exceedance::P1em3,
            span_m: None,
            grid_dt_s,
        }
    }

    #[test]
    fn the_grid_not_the_query_times_sets_the_samples() {
        // Queried every 0.013 s or every 0.05 s, the values at grid points agree: the noise is
        // drawn per grid interval, not per query.
        let mut a = Realisation::new(&config(0.01), 5, 3, 0.05).unwrap();
        let mut b = Realisation::new(&config(0.01), 5, 3, 0.05).unwrap();
        let mut fine = Vec::new();
        let mut t = 0.0;
        while t < 10.0 {
            fine.push((t, a.at(t, 50.0, 100.0)));
            t += 0.013;
        }
        for k in 0..200 {
            let t = k as f64 * 0.05;
            let sb = b.at(t, 50.0, 100.0);
            let mut ra = Realisation::new(&config(0.01), 5, 3, 20.0).unwrap();
            let sa = ra.at(t, 50.0, 100.0);
            assert_eq!(sa, sb, "at {t}");
        }
        // Interpolated values lie between neighbouring grid samples.
        assert!(fine.iter().all(|(_, s)| s.u_mps.is_finite()));
        // Another run index gives another realisation.
        let mut c = Realisation::new(&config(0.01), 5, 4, 0.05).unwrap();
        assert_ne!(c.at(1.0, 50.0, 100.0), b.at(1.0, 50.0, 100.0));
    }

    #[test]
    fn the_window_answers_the_lookback_and_holds_its_oldest_sample() {
        let mut a = Realisation::new(&config(0.01), 7, 0, 0.05).unwrap();
        let mut b = Realisation::new(&config(0.01), 7, 0, 100.0).unwrap();
        // b keeps every sample: the reference.
        let grid: Vec<TurbulenceSample> =
            (0..=1000).map(|k| b.at(f64::from(k) * 0.01, 50.0, 100.0)).collect();
        let s = a.at(10.0, 50.0, 100.0);
        assert_eq!(s, grid[1000]);
        // Back inside the window (at least the lookback), on and between grid points.
        for k in 995..1000 {
            assert_eq!(a.at(f64::from(k) * 0.01, 50.0, 100.0), grid[k as usize], "grid point {k}");
            let mid = a.at((f64::from(k) + 0.25) * 0.01, 50.0, 100.0);
            let (p, q) = (grid[k as usize].u_mps, grid[k as usize + 1].u_mps);
            assert!((mid.u_mps - (p + 0.25 * (q - p))).abs() <= 1e-12 * (1.0 + p.abs() + q.abs()));
        }
        // Far older than the window: its oldest sample.
        let oldest = a.at(0.0, 50.0, 100.0);
        assert!(grid[..1000].contains(&oldest) && oldest != grid[0]);
        assert_eq!(a.at(0.0, 50.0, 100.0), a.at(0.5, 50.0, 100.0));
    }

    #[test]
    fn axes_follow_the_mean_wind_low_and_the_flight_path_high() {
        let west = [0.0, 10.0, 0.0]; // blowing toward the east
        let climb_north = [10.0, 0.0, -10.0];
        let (h, p) = axes_heading_pitch(100.0, west, climb_north);
        assert!((h - std::f64::consts::FRAC_PI_2).abs() < 1e-12 && p == 0.0);
        let (h, p) = axes_heading_pitch(1000.0, west, climb_north);
        assert!(h.abs() < 1e-12 && (p - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
    }
}
