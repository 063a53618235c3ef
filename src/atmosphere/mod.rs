//! U.S. Standard Atmosphere 1976, 0 to 86 km geometric altitude.
//!
//! Source: *U.S. Standard Atmosphere, 1976* (NOAA-S/T 76-1562), the seven-layer model below
//! 86 km. Constants and layer table (base pressures as published, and as tabulated by the
//! PDAS `atmos.f90` transcription of the standard as pressure ratios):
//! g0 = 9.80665 m/s², R* = 8.31432 J/(mol K), M0 = 0.0289644 kg/mol, r0 = 6 356 766 m (the
//! radius of the geopotential conversion), gamma = 1.4, Sutherland viscosity
//! mu = 1.458e-6 T^1.5 / (T + 110.4).
//!
//! Input is **geometric** altitude above mean sea level, converted to geopotential altitude
//! H = r0 z / (r0 + z) before the layer equations (feeding z straight into them is a classic
//! bug worth 2.4 % of pressure at 32 km). Between 80 and 86 km the kinetic temperature is the
//! molecular-scale temperature T_M times M/M0 (US76 Table 8, 0.5 km steps, interpolated
//! linearly; 1 below 80 km). As in the standard, pressure, density and speed of sound follow
//! from T_M, and the reported temperature and the viscosity use the kinetic temperature.
//!
//! Pressure below the last layer's base (84 852 m') is carried from the nearest of anchors
//! every 25 m' of geopotential altitude, computed once by the layer equations, by the series of
//! the layer equation in the distance from the anchor (see `Anchors`): the layer equation's value to
//! within a few ulp, without an `exp` and a `ln` at every call.
//!
//! Outside the model range: below the sea-level base the first layer's lapse rate continues
//! (as ISO 2533 does down to -2 km); above 86 km the atmosphere is continued as isothermal at
//! the 86 km temperature, a documented approximation (density there is below 7e-6 kg/m³).
//!
//! Tabulated atmosphere (a measured or forecast sounding, [`Tabulated`]): temperature is
//! interpolated linearly in altitude and pressure log-linearly (exact for an isothermal layer);
//! density and speed of sound follow from the ideal gas law. Outside the table the standard
//! atmosphere continues, joined continuously: its temperature is shifted by the table's
//! difference at the nearest end and its pressure scaled by the table's ratio there.
//!
//! Temperature offset (hot or cold day): the offset `dt_k` is added to the standard
//! temperature at every altitude, pressure is kept at its standard value for the altitude
//! (the pressure-altitude convention), and density and speed of sound follow from the ideal
//! gas law with the offset temperature.

/// Standard gravity used by the geopotential definition, m/s².
pub const G0_MPS2: f64 = 9.806_65;
/// Specific gas constant of air, R*/M0, J/(kg K).
pub const R_AIR_J_PER_KG_K: f64 = 8.314_32 / 0.028_964_4;
/// Ratio of specific heats.
pub const GAMMA: f64 = 1.4;
/// Earth radius used for geopotential altitude, m.
pub const R0_M: f64 = 6_356_766.0;

/// Layer bases: geopotential altitude (m'), lapse rate (K/m'), base temperature (K), base
/// pressure (Pa). Base pressures are the published values (reference §6).
const LAYERS: [(f64, f64, f64, f64); 8] = [
    (0.0, -0.0065, 288.15, 101_325.0),
    (11_000.0, 0.0, 216.65, 22_632.06),
    (20_000.0, 0.001, 216.65, 5_474.889),
    (32_000.0, 0.0028, 228.65, 868.018_7),
    (47_000.0, 0.0, 270.65, 110.906_3),
    (51_000.0, -0.0028, 270.65, 66.938_87),
    (71_000.0, -0.002, 214.65, 3.956_420),
    (84_852.0, 0.0, 186.946, 0.373_383_6),
];

/// The constant of each layer's pressure equation: -g0 / (R T_b) for an isothermal layer (the
/// factor of dh in the exponent, p = p_b exp(-g0 dh / (R T_b))), g0 / (R lapse) for a gradient
/// layer (the exponent c of p = p_b (T_b / T)^c). Evaluated at compile time.
const LAYER_CONSTANTS: [f64; 8] = layer_constants();

const fn layer_constants() -> [f64; 8] {
    let mut c = [0.0; 8];
    let mut i = 0;
    while i < LAYERS.len() {
        let (_, lapse, tb, _) = LAYERS[i];
        c[i] = if lapse == 0.0 {
            -G0_MPS2 / (R_AIR_J_PER_KG_K * tb)
        } else {
            G0_MPS2 / (R_AIR_J_PER_KG_K * lapse)
        };
        i += 1;
    }
    c
}

/// The pressure equation of layer `b` at `dh` m' above its base: p_b exp(-g0 dh / (R T_b))
/// for an isothermal layer, p_b (T_b / T)^c with c = g0 / (R lapse) for a gradient layer.
fn layer_pressure_pa(b: usize, dh: f64) -> f64 {
    let (_, lapse, tb, pb) = LAYERS[b];
    let c = LAYER_CONSTANTS[b];
    if lapse == 0.0 {
        pb * (c * dh).exp()
    } else {
        // (T_b / T)^c = exp(-c ln(1 + lapse dh / T_b)): `powf` of the rounded ratio T_b / T
        // would carry its rounding error times c (up to 34) into the result; ln_1p of the
        // small term keeps the error to a few ulp (|c ln| < 3 below 86 km).
        pb * (-c * (lapse * dh / tb).ln_1p()).exp()
    }
}

/// Spacing of the pressure anchors, m' (a divisor of every layer thickness below 71 km').
const ANCHOR_SPACING_M: f64 = 25.0;

/// Degree of the series that carries the pressure from an anchor to the altitude.
const SERIES_DEGREE: usize = 5;

/// The series coefficients a_k of each layer, p = p_j Σ a_k x^k: 1 / k! for an isothermal
/// layer (x = -g0 δ / (R T_b), the series of exp), the binomial coefficients of (1 + x)^(-c)
/// for a gradient layer (x = lapse δ / T_j). Evaluated at compile time.
const LAYER_SERIES: [[f64; SERIES_DEGREE + 1]; 8] = layer_series();

const fn layer_series() -> [[f64; SERIES_DEGREE + 1]; 8] {
    let mut a = [[0.0; SERIES_DEGREE + 1]; 8];
    let mut b = 0;
    while b < LAYERS.len() {
        let isothermal = LAYERS[b].1 == 0.0;
        let c = LAYER_CONSTANTS[b];
        a[b][0] = 1.0;
        let mut k = 1;
        while k <= SERIES_DEGREE {
            let kf = k as f64;
            a[b][k] = if isothermal { a[b][k - 1] / kf } else { a[b][k - 1] * (-c - (kf - 1.0)) / kf };
            k += 1;
        }
        b += 1;
    }
    a
}

/// 1.5 × 2⁵²: y + ROUND - ROUND is y rounded to the nearest integer for 0 ≤ y < 2⁵¹, and the
/// low bits of y + ROUND hold that integer.
const ROUND: f64 = 6_755_399_441_055_744.0;

/// The standard pressure at every [`ANCHOR_SPACING_M`] of geopotential altitude from the base
/// of each layer to its top (the first anchor at or above it) below the last layer (84 852
/// m'), by the layer equations, and the pressure elsewhere by the series of the layer equation
/// in the distance δ from the nearest anchor: exp(x) = Σ x^k / k! (isothermal,
/// x = -g0 δ / (R T_b)) or (1 + x)^(-c) = Σ C(-c, k) x^k (gradient, x = lapse δ / T_j). With
/// |δ| ≤ 12.5 m', |x| < 2e-3 (isothermal) and 4e-4 (gradient), so the first omitted term of
/// the degree-5 series is below 2e-19 of the pressure in every layer: the value is that of
/// the layer equation to within a few ulp (tested). The anchor is found by rounding in
/// floating point ([`ROUND`]), which keeps the chain from altitude to pressure short: it
/// feeds the density, the dynamic pressure and every aerodynamic force.
struct Anchors {
    /// Per anchor: the pressure (Pa) and the factor of δ in x.
    anchors: Vec<(f64, f64)>,
    /// Per layer: the index of its first anchor and its number of anchors (0 for the last).
    layers: [(usize, usize); 8],
}

/// Built once, on first use, from the layer equations (a pure function of the constants above).
static ANCHORS: std::sync::LazyLock<Anchors> = std::sync::LazyLock::new(Anchors::new);

impl Anchors {
    fn new() -> Self {
        let mut anchors = Vec::new();
        let mut layers = [(0, 0); 8];
        for b in 0..LAYERS.len() - 1 {
            let (hb, lapse, tb, _) = LAYERS[b];
            let thickness = LAYERS[b + 1].0 - hb;
            let count = (thickness / ANCHOR_SPACING_M).ceil() as usize + 1;
            layers[b] = (anchors.len(), count);
            for j in 0..count {
                let dh = j as f64 * ANCHOR_SPACING_M;
                let rate = if lapse == 0.0 { LAYER_CONSTANTS[b] } else { lapse / (tb + lapse * dh) };
                anchors.push((layer_pressure_pa(b, dh), rate));
            }
        }
        layers[LAYERS.len() - 1] = (anchors.len(), 0);
        Anchors { anchors, layers }
    }

    /// The pressure at `dh` m' above the base of layer `b`, or `None` where there are no
    /// anchors (below sea level, in the last layer, for NaN).
    #[inline]
    fn pressure_pa(&self, b: usize, dh: f64) -> Option<f64> {
        let (first, count) = self.layers[b];
        if dh.is_nan() || dh < 0.0 || count == 0 {
            return None;
        }
        // 0 <= dh < the layer's thickness: the nearest anchor is at most the last one (`min`
        // only guards the index).
        let r = dh * (1.0 / ANCHOR_SPACING_M) + ROUND;
        let j_f = r - ROUND;
        let j = ((r.to_bits() & 0xffff_ffff) as usize).min(count - 1);
        let (p_j, rate) = self.anchors[first + j];
        let x = rate * (dh - j_f * ANCHOR_SPACING_M);
        let a = &LAYER_SERIES[b];
        // Estrin's scheme: a shorter chain of dependent operations than Horner's.
        let x2 = x * x;
        let s = (a[0] + a[1] * x) + x2 * (a[2] + a[3] * x) + (x2 * x2) * (a[4] + a[5] * x);
        Some(p_j * s)
    }
}

/// Air properties at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirState {
    /// Static temperature, K.
    pub temperature_k: f64,
    /// Static pressure, Pa.
    pub pressure_pa: f64,
    /// Density, kg/m³.
    pub density_kgpm3: f64,
    /// Speed of sound, m/s.
    pub speed_of_sound_mps: f64,
    /// Dynamic viscosity, Pa s.
    pub viscosity_pa_s: f64,
}

/// The U.S. 1976 standard atmosphere with an optional uniform temperature offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Us1976 {
    /// Offset added to the standard temperature at every altitude, K.
    pub temperature_offset_k: f64,
}

impl Us1976 {
    /// The standard day.
    pub const STANDARD: Us1976 = Us1976 { temperature_offset_k: 0.0 };

    /// Geopotential altitude (m') of a geometric altitude (m).
    #[must_use]
    pub fn geopotential_m(alt_m: f64) -> f64 {
        R0_M * alt_m / (R0_M + alt_m)
    }

    /// Standard temperature (K) and pressure (Pa) at geopotential altitude `h` (m').
    #[inline]
    fn standard_t_p(h: f64) -> (f64, f64) {
        // The last layer whose base is at or below h (the first layer below its base and for
        // NaN), searched from the ground up, where flights spend their time.
        let b = LAYERS.iter().take_while(|l| h >= l.0).count().saturating_sub(1);
        let (hb, lapse, tb, _) = LAYERS[b];
        let dh = h - hb;
        let t = if lapse == 0.0 { tb } else { tb + lapse * dh };
        match ANCHORS.pressure_pa(b, dh) {
            Some(p) => (t, p),
            None => (t, layer_pressure_pa(b, dh)),
        }
    }

    /// The density (kg/m³) and speed of sound (m/s) of [`Us1976::at`], the same values, without
    /// its other fields (they do not depend on the molecular-weight ratio above 80 km).
    #[inline]
    #[must_use]
    pub fn density_and_speed_of_sound(&self, alt_m: f64) -> (f64, f64) {
        let (t_std, p) = Self::standard_t_p(Self::geopotential_m(alt_m));
        let a = air(t_std + self.temperature_offset_k, p);
        (a.density_kgpm3, a.speed_of_sound_mps)
    }

    /// Air properties at geometric altitude `alt_m` above mean sea level.
    #[must_use]
    pub fn at(&self, alt_m: f64) -> AirState {
        let (t_std, p) = Self::standard_t_p(Self::geopotential_m(alt_m));
        let t_m = t_std + self.temperature_offset_k;
        let mut a = air(t_m, p);
        if alt_m > 80_000.0 {
            let t = t_m * molecular_weight_ratio(alt_m);
            a.temperature_k = t;
            a.viscosity_pa_s = 1.458e-6 * t * t.sqrt() / (t + 110.4);
        }
        a
    }
}

/// M/M0 between 80 and 86 km geometric altitude, every 0.5 km (US76 Table 8).
const M_RATIO: [f64; 13] = [
    1.0, 0.999996, 0.999989, 0.999971, 0.999941, 0.999909, 0.999870, 0.999829, 0.999786, 0.999741, 0.999694,
    0.999641, 0.999579,
];

/// Ratio of the molecular weight of air to its sea-level value at `alt_m` (geometric).
fn molecular_weight_ratio(alt_m: f64) -> f64 {
    let x = ((alt_m - 80_000.0) / 500.0).clamp(0.0, 12.0);
    let i = (x.floor() as usize).min(11);
    M_RATIO[i] + (x - i as f64) * (M_RATIO[i + 1] - M_RATIO[i])
}

/// Air properties from temperature (K) and pressure (Pa) by the ideal gas law and Sutherland's
/// viscosity law.
#[inline]
#[must_use]
pub fn air(t: f64, p: f64) -> AirState {
    AirState {
        temperature_k: t,
        pressure_pa: p,
        density_kgpm3: p / (R_AIR_J_PER_KG_K * t),
        speed_of_sound_mps: (GAMMA * R_AIR_J_PER_KG_K * t).sqrt(),
        viscosity_pa_s: 1.458e-6 * t * t.sqrt() / (t + 110.4),
    }
}

/// A tabulated atmosphere joined to US 1976 outside its range.
#[derive(Debug, Clone, PartialEq)]
pub struct Tabulated {
    temperature_k: Table1,
    ln_pressure: Table1,
    temperature_offset_k: f64,
}

impl Tabulated {
    /// Builds the model from validated tables of temperature and natural log of pressure
    /// against altitude (m above mean sea level).
    #[must_use]
    pub fn new(temperature_k: Table1, ln_pressure: Table1, temperature_offset_k: f64) -> Self {
        Self { temperature_k, ln_pressure, temperature_offset_k }
    }

    /// The density and speed of sound of [`Tabulated::at`] (out of line, returned in
    /// registers).
    #[inline(never)]
    fn density_and_speed_of_sound(&self, alt_m: f64) -> (f64, f64) {
        let a = self.at(alt_m);
        (a.density_kgpm3, a.speed_of_sound_mps)
    }

    /// Air properties at geometric altitude `alt_m` above mean sea level.
    #[must_use]
    pub fn at(&self, alt_m: f64) -> AirState {
        let x = self.temperature_k.x();
        let (lo, hi) = (x[0], x[x.len() - 1]);
        let (t, p) = if (lo..=hi).contains(&alt_m) {
            (self.temperature_k.eval(alt_m), self.ln_pressure.eval(alt_m).exp())
        } else {
            let end = if alt_m < lo { lo } else { hi };
            let s_end = Us1976::STANDARD.at(end);
            let s = Us1976::STANDARD.at(alt_m);
            let t = s.temperature_k + self.temperature_k.eval(end) - s_end.temperature_k;
            (t, s.pressure_pa * self.ln_pressure.eval(end).exp() / s_end.pressure_pa)
        };
        air(t + self.temperature_offset_k, p)
    }
}

/// An atmosphere model.
#[derive(Debug, Clone, PartialEq)]
pub enum Atmosphere {
    /// U.S. Standard Atmosphere 1976, with its temperature offset.
    Standard(Us1976),
    /// A tabulated profile (boxed: its tables take some 30 times the standard day's 8 bytes).
    Tabulated(Box<Tabulated>),
}

impl Atmosphere {
    /// Air properties at geometric altitude `alt_m` above mean sea level.
    #[inline]
    #[must_use]
    pub fn at(&self, alt_m: f64) -> AirState {
        match self {
            Atmosphere::Standard(s) => s.at(alt_m),
            Atmosphere::Tabulated(t) => t.at(alt_m),
        }
    }

    /// Density (kg/m³) and speed of sound (m/s) at geometric altitude `alt_m`: the fields of
    /// [`Atmosphere::at`] that the aerodynamic loads need. The same values; returned in
    /// registers, so that the standard atmosphere's other fields (the viscosity) are not
    /// computed where they are not used.
    #[inline]
    #[must_use]
    pub fn density_and_speed_of_sound(&self, alt_m: f64) -> (f64, f64) {
        match self {
            Atmosphere::Standard(s) => s.density_and_speed_of_sound(alt_m),
            Atmosphere::Tabulated(t) => t.density_and_speed_of_sound(alt_m),
        }
    }
}

use crate::table::Table1;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tabulated_reproduces_its_points_and_joins_us1976() {
        // A table made of US 1976 values reproduces US 1976 at its points, between them to
        // within interpolation error, and beyond its ends exactly.
        let alts = [0.0, 1_000.0, 3_000.0, 6_000.0];
        let s: Vec<AirState> = alts.iter().map(|a| Us1976::STANDARD.at(*a)).collect();
        let t = Table1::new(alts.to_vec(), s.iter().map(|a| a.temperature_k).collect()).unwrap();
        let lp = Table1::new(alts.to_vec(), s.iter().map(|a| a.pressure_pa.ln()).collect()).unwrap();
        let tab = Tabulated::new(t, lp, 0.0);
        for (a, want) in alts.iter().zip(&s) {
            assert!(rel(tab.at(*a).pressure_pa, want.pressure_pa) < 1e-12);
        }
        assert!(rel(tab.at(2_000.0).density_kgpm3, Us1976::STANDARD.at(2_000.0).density_kgpm3) < 2e-3);
        for a in [-200.0, 10_000.0, 30_000.0] {
            let (x, y) = (tab.at(a), Us1976::STANDARD.at(a));
            assert!(
                rel(x.pressure_pa, y.pressure_pa) < 1e-12 && (x.temperature_k - y.temperature_k).abs() < 1e-9
            );
        }
    }

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    /// Reference values at geometric altitude: computed from the US76 equations by the project's
    /// reference notes and agreeing with the published PDAS/Carmichael US76 tables (every
    /// pressure within 7e-5 relative, T, rho and a within their rounding): (z_m, T_K, p_Pa, rho, a).
    /// The 84 km row is computed from the layer equations and Table 8's M/M0 = 0.999786
    /// (kinetic T = 190.841 K x 0.999786); its pressure and density agree with an independent
    /// public transcription of the US76 table (0.53105 Pa, 9.6940e-6 kg/m³) to its 5 digits.
    const REFERENCE: [(f64, f64, f64, f64, f64); 10] = [
        (0.0, 288.150, 101_325.0, 1.22500, 340.29),
        (1_000.0, 281.651, 89_876.0, 1.11166, 336.43),
        (5_000.0, 255.676, 54_048.0, 0.73643, 320.55),
        (11_000.0, 216.774, 22_700.0, 0.36480, 295.15),
        (20_000.0, 216.650, 5_529.3, 0.088910, 295.07),
        (32_000.0, 228.490, 889.06, 0.013555, 303.02),
        (47_000.0, 269.684, 115.85, 1.4965e-3, 329.21),
        (71_000.0, 216.846, 4.4796, 7.1965e-5, 295.20),
        (84_000.0, 190.800, 0.53104, 9.6939e-6, 276.94),
        (86_000.0, 186.867, 0.37338, 6.9578e-6, 274.10),
    ];

    #[test]
    fn matches_published_table() {
        for (z, t, p, rho, a) in REFERENCE {
            let s = Us1976::STANDARD.at(z);
            assert!((s.temperature_k - t).abs() < 2e-3, "T at {z}: {}", s.temperature_k);
            assert!(rel(s.pressure_pa, p) < 1e-4, "p at {z}: {}", s.pressure_pa);
            assert!(rel(s.density_kgpm3, rho) < 1e-4, "rho at {z}: {}", s.density_kgpm3);
            assert!((s.speed_of_sound_mps - a).abs() < 0.01, "a at {z}: {}", s.speed_of_sound_mps);
        }
        let s0 = Us1976::STANDARD.at(0.0);
        assert!(rel(s0.viscosity_pa_s, 1.7894e-5) < 1e-4);
    }

    #[test]
    fn anchored_pressure_is_the_layer_equation_to_a_few_ulp() {
        // Every 0.37 m' from below sea level to above the last anchor, and around each anchor
        // and layer base, against the layer equation evaluated directly.
        let mut worst = 0.0_f64;
        let mut check = |h: f64| {
            let b = LAYERS.iter().take_while(|l| h >= l.0).count().saturating_sub(1);
            let dh = h - LAYERS[b].0;
            let direct = layer_pressure_pa(b, dh);
            let p = Us1976::standard_t_p(h).1;
            worst = worst.max(rel(p, direct) / f64::EPSILON);
        };
        for i in 0..250_000 {
            check(-500.0 + 0.37 * f64::from(i));
        }
        for l in &LAYERS {
            for k in -40..40 {
                check(l.0 + f64::from(k) * 12.5 + 1e-9);
                check(l.0 + f64::from(k) * 12.5 - 1e-9);
            }
        }
        // 5.7 ulp seen (layer 5, where |c ln(T_b / T)| approaches 3).
        assert!(worst < 8.0, "worst difference {worst} ulp");
        for z in [-300.0, 0.0, 5_000.0, 11_019.0, 30_000.0, 83_000.0, 95_000.0] {
            let s = Us1976 { temperature_offset_k: 7.0 };
            let a = s.at(z);
            assert_eq!(s.density_and_speed_of_sound(z), (a.density_kgpm3, a.speed_of_sound_mps));
        }
        assert!(Us1976::standard_t_p(f64::NAN).1.is_nan());
        assert_eq!(Us1976::standard_t_p(f64::INFINITY).1, 0.0);
    }

    #[test]
    fn pressure_is_continuous_across_layer_bases() {
        for l in LAYERS.iter().skip(1) {
            let z = l.0 * R0_M / (R0_M - l.0);
            let below = Us1976::STANDARD.at(z - 1e-6).pressure_pa;
            let above = Us1976::STANDARD.at(z + 1e-6).pressure_pa;
            assert!(rel(below, above) < 1e-5, "jump at {z}: {below} vs {above}");
        }
    }

    #[test]
    fn temperature_offset_keeps_pressure_and_lowers_density() {
        let hot = Us1976 { temperature_offset_k: 15.0 }.at(1_000.0);
        let std = Us1976::STANDARD.at(1_000.0);
        assert_eq!(hot.pressure_pa, std.pressure_pa);
        assert!((hot.temperature_k - std.temperature_k - 15.0).abs() < 1e-12);
        assert!(rel(hot.density_kgpm3 * hot.temperature_k, std.density_kgpm3 * std.temperature_k) < 1e-12);
    }
}
