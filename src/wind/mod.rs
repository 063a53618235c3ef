//! Mean-wind models.
//!
//! Frame and conventions: the wind is a velocity of the air relative to the ground, in the
//! local NED frame (north, east, down), m/s. Directions are meteorological: `from_deg` is the
//! azimuth (clockwise from true north) the wind blows **from**; the air moves toward
//! `from + 180 deg`. A westerly (`from_deg = 270`) blows toward the east, so its NED velocity
//! is (0, +speed, 0). Heights are **above ground level** (the launch site altitude), which is
//! how boundary-layer profiles are defined. These models are horizontal: the down component
//! is zero.
//!
//! Models:
//! - none: still air;
//! - constant: the same wind at every height;
//! - power law: W(h) = W_ref (h / h_ref)^n for h > 0 (zero at and below the ground), capped at
//!   the optional gradient height h_G above which W = W(h_G). The seed-002 rural boundary
//!   layer is n = 0.16, h_G = 305 m, W_G = 20.1 m/s (Nahon, UTIAS TN 240, 1983). The neutral
//!   "1/7 law" (n = 0.143) is the usual open-country value.

/// A mean-wind model resolved into SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MeanWind {
    /// Still air.
    None,
    /// The same wind at every height.
    Constant {
        /// Air velocity over the ground, NED, m/s.
        vel_ned_mps: [f64; 3],
    },
    /// Power-law boundary layer.
    PowerLaw {
        /// Unit vector of the direction the air moves toward, NED.
        dir_to_ned: [f64; 3],
        /// Speed at the reference height, m/s.
        speed_mps: f64,
        /// Reference height above ground, m.
        ref_height_m: f64,
        /// Exponent n.
        exponent: f64,
        /// Height above which the speed stays constant (gradient height), m.
        cap_height_m: f64,
    },
}

/// Unit vector (NED) toward which a wind blowing from azimuth `from_rad` moves.
#[must_use]
pub fn dir_to_ned(from_rad: f64) -> [f64; 3] {
    [-from_rad.cos(), -from_rad.sin(), 0.0]
}

impl MeanWind {
    /// Wind velocity (NED, m/s) at height `agl_m` above ground level.
    #[must_use]
    pub fn vel_ned_mps(&self, agl_m: f64) -> [f64; 3] {
        match *self {
            MeanWind::None => [0.0; 3],
            MeanWind::Constant { vel_ned_mps } => vel_ned_mps,
            MeanWind::PowerLaw { dir_to_ned, speed_mps, ref_height_m, exponent, cap_height_m } => {
                if agl_m <= 0.0 {
                    return [0.0; 3];
                }
                let h = agl_m.min(cap_height_m);
                let w = speed_mps * (h / ref_height_m).powf(exponent);
                [w * dir_to_ned[0], w * dir_to_ned[1], 0.0]
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn westerly_blows_east() {
        let w = MeanWind::Constant {
            vel_ned_mps: {
                let d = dir_to_ned(270f64.to_radians());
                [10.0 * d[0], 10.0 * d[1], 0.0]
            },
        };
        let v = w.vel_ned_mps(100.0);
        assert!(v[0].abs() < 1e-12 && (v[1] - 10.0).abs() < 1e-12);
    }

    #[test]
    fn power_law_matches_reference_ratios() {
        // Reference §3.1: n = 0.16, h_G = 305 m: W/W_G = 0.579 at 10 m, 0.837 at 100 m.
        let w = MeanWind::PowerLaw {
            dir_to_ned: dir_to_ned(0.0),
            speed_mps: 20.1,
            ref_height_m: 305.0,
            exponent: 0.16,
            cap_height_m: 305.0,
        };
        let s = |h: f64| {
            let v = w.vel_ned_mps(h);
            (v[0] * v[0] + v[1] * v[1]).sqrt() / 20.1
        };
        assert!((s(10.0) - 0.579).abs() < 5e-4);
        assert!((s(100.0) - 0.837).abs() < 5e-4);
        assert!((s(1_000.0) - 1.0).abs() < 1e-12);
        assert_eq!(s(0.0), 0.0);
        // From the north means blowing toward the south: negative north component.
        assert!(w.vel_ned_mps(50.0)[0] < 0.0);
    }
}
