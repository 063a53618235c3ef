//! Continuous turbulence: Dryden (MIL-F-8785C and MIL-HDBK-1797 forms) and von Kármán, as a
//! random velocity field frozen in the air mass and sampled along the flight path.
//!
//! # What is modelled
//!
//! Turbulence is a stationary Gaussian velocity field that moves with the mean wind (Taylor's
//! frozen-turbulence hypothesis, valid while σ ≪ V). The vehicle samples it at the distance
//! s = ∫ V dt it has flown through the air, V being the airspeed relative to the mean wind. The
//! components u, v and w are independent, each with a one-sided **spatial** power spectral
//! density Φ(Ω), Ω in rad/m, normalised as in the MIL documents: σ² = ∫₀^∞ Φ(Ω) dΩ. At constant
//! airspeed the temporal PSD is Φ_t(ω) = Φ(ω / V) / V (per rad/s) and the one-sided PSD per
//! hertz is G(f) = 2π Φ_t(2π f). With x = L Ω:
//!
//! ```text
//! Dryden, MIL-F-8785C (3.7.1.2):  Φ_u = σ_u² (2 L_u/π) / (1 + x²)
//!                                 Φ_v = σ_v² (L_v/π) (1 + 3 x²) / (1 + x²)²          (Φ_w alike)
//! Dryden, MIL-HDBK-1797:          Φ_u as 8785C
//!                                 Φ_v = σ_v² (2 L_v/π) (1 + 12 x²) / (1 + 4 x²)²     (Φ_w alike)
//! von Kármán, 8785C form:         Φ_u = σ_u² (2 L_u/π) / (1 + (a x)²)^(5/6)
//!                                 Φ_v = σ_v² (L_v/π) (1 + (8/3)(a x)²) / (1 + (a x)²)^(11/6)
//!                                 a = 1.339 (makes the variance σ²)
//! ```
//!
//! The handbook writes its transverse scale lengths as **half** the specification's (below
//! 1000 ft L_w = h/2 and L_v = L_u/2; above 2000 ft L_v = L_w = 875 ft): with
//! L(1797) = L(8785C)/2 the two Dryden forms are the same spectrum. [`TurbulenceParams`] holds
//! the lengths in the symbols of its form, and the generator converts 1797 lengths to the 8785C
//! ones, so both forms give bit-identical samples from the same streams. Mixing the conventions
//! (1797 lengths into an 8785C generator or the reverse) keeps the variance but halves or doubles
//! the correlation length: always build the parameters with the form of the generator.
//!
//! von Kármán is not rational, so it is generated with the rational forming filters of the
//! MathWorks Aerospace Blockset "Von Karman Wind Turbulence Model (Continuous)" (τ = L / V):
//!
//! ```text
//! H_u ∝ (1 + 0.25 τs) / (1 + 1.357 τs + 0.1987 (τs)²)
//! H_v ∝ (1 + 2.7478 τs + 0.3398 (τs)²) / (1 + 2.9958 τs + 1.9754 (τs)² + 0.1539 (τs)³)
//! H_w alike
//! ```
//!
//! Their spectra are within 3.3 % (u) and 4.5 % (v, w) of von Kármán for LΩ ≤ 10, then roll
//! off as Ω⁻² instead of Ω^(−5/3) (0.81 of von Kármán for u and 0.90 for v, w at LΩ = 30). The
//! published gains are kept, so the generated variances are 0.9687 σ² (u) and 0.9623 σ² (v, w);
//! the deficit is not renormalised away. [`psd_u`], [`psd_v`] and [`psd_w`] return the exact
//! von Kármán spectra.
//!
//! # Intensities and scale lengths
//!
//! h is the height above ground level, W20 the mean wind speed at 20 ft (6.1 m). The MIL
//! formulas are in feet and are evaluated in feet; results are in metres and m/s.
//!
//! - Low altitude, h < 1000 ft ([`low_altitude`]): σ_w = 0.1 W20,
//!   σ_u = σ_v = σ_w / (0.177 + 0.000823 h)^0.4, L_u = L_v = h / (0.177 + 0.000823 h)^1.2,
//!   L_w = h (8785C symbols). h is clipped below at 10 ft as in JSBSim (the specification gives
//!   no lower bound; L_w → 0 at the ground) and above at 1000 ft, where the formulas give
//!   L_u = L_v = L_w = 1000 ft and σ_u = σ_w. von Kármán uses the same values.
//! - Medium/high altitude, h > 2000 ft ([`high_altitude`]): σ_u = σ_v = σ_w from the
//!   probability-of-exceedance chart of MIL-F-8785C Figure 7 as tabulated in JSBSim and by Gage
//!   (AIAA 2003-5529), interpolated linearly in altitude; L = 1750 ft for Dryden and 2500 ft for
//!   von Kármán (8785C symbols). Outside the table (500 to 80 000 ft) the end values are held,
//!   as JSBSim's table lookup does: severe turbulence (10⁻⁵) keeps 5.1 ft/s above 80 000 ft.
//!   The table is entered with the height above ground, like the low-altitude model.
//! - 1000 to 2000 ft ([`milspec`]): parameter interpolation as in JSBSim: L ramps linearly
//!   from 1000 ft to the high-altitude length, σ_u = σ_v = σ_w ramps linearly from 0.1 W20 to
//!   the table value at h. It is continuous with both neighbours. (MATLAB blends the outputs of
//!   the two models instead; LADAC/Gage ramp σ to the table value at 2000 ft.)
//!
//! # Axes and frames
//!
//! The velocities are in the model's own right-handed axes: u along the reference direction x,
//! v to its right (y), w down (z). They are air velocities: add them to the mean wind and
//! subtract the total from the vehicle velocity. MIL-F-8785C defines the axes as mean-wind axes
//! below 1000 ft (x horizontal along the mean wind, w vertical) and as body axes above
//! 2000 ft, where the field is isotropic (equal σ, equal L in 8785C symbols); [`to_ned`] rotates
//! a sample into NED for an x-axis of given heading and pitch. The longitudinal spectrum is
//! strictly that of the component along the flight path; putting u along the mean wind near
//! the ground is the specification's approximation, and near-vertical flight of a rocket is an
//! extrapolation of a model built for airplanes in horizontal flight.
//!
//! # Gust rates
//!
//! With a span b (a representative lateral dimension for a rocket), body-axis gust rates are
//! produced, in rad/s, defined as the rotation of the air that the body rates are measured
//! against: the air-relative rates are (p − p_g, q − q_g, r − r_g). For a rigidly rotating air
//! mass this gives p_g = ∂w_g/∂y, q_g = −∂w_g/∂x and r_g = +∂v_g/∂x (the MathWorks "(−q +r)"
//! variant; the sign pair is a convention, JSBSim uses (+q +r)). In spatial form:
//!
//! ```text
//! p_g: own first-order process, scale L_p = 4b/π,
//!      Φ_p(Ω) = σ_w²/L_w · 0.8 (π L_w/(4b))^(1/3) / (1 + (4bΩ/π)²)
//!      σ_p = √0.1 π (π/4)^(1/6) σ_w / (L_w^(1/3) b^(2/3)) = 0.95426 σ_w / (L_w^(1/3) b^(2/3))
//! q_g: (1 + L_q d/ds) q_g = −dw_g/ds,  L_q = 4b/π,   Φ_q = Ω² / (1 + (L_q Ω)²) Φ_w
//! r_g: (1 + L_r d/ds) r_g = +dv_g/ds,  L_r = 3b/π,   Φ_r = Ω² / (1 + (L_r Ω)²) Φ_v
//! ```
//!
//! These are the MIL-F-8785C / MathWorks H_p, H_q and H_r filters (L_w in 8785C symbols; the
//! 1797 H_p with (2 L_w)^(1/3) is the same), not the Yeager/JSBSim fit σ_p = 1.9 σ_w/√(L_w b).
//! q_g and r_g are driven by the same noise as w_g and v_g (they are filtered gradients of the
//! same field); p_g by its own.
//!
//! # Generation
//!
//! Each forming filter is a linear system in the dimensionless distance ξ = s / L, driven by
//! unit white noise, with states z normalised to unit stationary covariance and output σ c·z.
//! One [`Turbulence::step`] advances it over the distance Δs = V Δt flown in one grid interval
//! by the exact discretisation, with r = Δs / L:
//!
//! ```text
//! z ← Φ(r) z + chol(Q(r)) η,   η ~ N(0, I),
//! Φ = exp(A r),   Q = ∫₀^r exp(A t) B Bᵀ exp(Aᵀ t) dt = I − Φ Φᵀ
//! ```
//!
//! This is the sampled form of the MIL filter H(s) (|H(jω)|² = Φ_t(ω)) driven by white noise of
//! one-sided unit PSD per rad/s, i.e. a sampled variance of π/Δt and not 1/Δt; for u it reduces
//! to z ← e^(−r) z + √(1 − e^(−2r)) η, whose gain σ_u √(1 − e^(−2r)) tends to the familiar
//! σ_u √(2 V Δt / L_u) for small steps. It is exact and stable at any step, so the statistics do
//! not depend on Δt, and because the states keep unit covariance whatever r, the airspeed, σ and
//! L (hence the altitude) may change from step to step without transients. The initial state is
//! drawn from the stationary distribution.
//!
//! The step is not exactly the distance flown: r, and the ratio ρ of a rate filter's length to
//! its channel's, are rounded to 10 significant bits ([`quantise`], [`step_key`]: 1024 values
//! per octave, evenly spaced within each octave), and each channel keeps the discretisation of
//! its current rounded step, recomputing it only when the rounded value changes (as the
//! airspeed drifts: on a quarter of the grid steps of the 122 mm benchmark flight; above
//! 2000 ft the u, v and w steps are equal and share one exponential). The realised field is
//! therefore that of steps up to 2⁻¹¹ = 0.049 % longer or shorter than the distance flown (at a
//! constant airspeed, the field of a scale length up to 0.049 % off), far below the uncertainty
//! of the models, and deterministic: a function of the airspeeds and heights met. The
//! statistics are unchanged, each update being the exact discretisation of its own rounded
//! step. The Dryden filters are discretised in closed form, from one exponential per rounded
//! step: u and p (first order), v and w (double pole: Φ = e^(−r) [[1 + r, r], [−r, 1 − r]],
//! with the series of Q₁₁ = P(3, 2r) for small r to avoid cancellation), and the v or w filter
//! augmented by its rate state ([`dryden_rate_step`]: Φ's rate row from two exponential
//! integrals, Q = P − Φ P Φᵀ with the augmented stationary covariance P in closed form, for
//! steps of at least [`RATE_CLOSED_FORM_MIN_R`] scale lengths); the update then costs the
//! normal draws and a few products per state. von Kármán, and the Dryden rate filters in
//! shorter steps, use scaling and squaring of the Taylor series of Φ and Q (Van Loan's
//! integral), which has no cancellation at small r and no overflow at large r; that costs
//! thousands of operations, so its results are memoised with those of the rounded steps met
//! before ([`Memo`]).
//!
//! An exact n-state update needs n normal draws per step, so each velocity axis draws n of them
//! (Dryden: u 1, v 2, w 2; von Kármán: u 2, v 3, w 3), and the v and w axes one more for the part
//! of r_g and q_g not explained by them — drawn even without a span, so that the velocities do
//! not depend on whether rates are requested. p_g draws one per step from its own stream.
//!
//! A step that flies no distance (airspeed ≤ 0 or NaN) leaves the field frozen: the state and the
//! streams are untouched and the output is the frozen state scaled by the current σ (JSBSim
//! returns zero turbulence at V = 0 instead).
//!
//! # Sources
//!
//! - MIL-F-8785C, *Military Specification: Flying Qualities of Piloted Airplanes*, 5 Nov 1980,
//!   §3.7 (Dryden and von Kármán forms, low-altitude scale lengths and intensities, Figure 7
//!   exceedance chart).
//! - MIL-HDBK-1797, *Flying Qualities of Piloted Aircraft*, 19 Dec 1997 (the half-length
//!   symbols).
//! - MathWorks Aerospace Blockset, "Dryden Wind Turbulence Model (Continuous)" and "Von Karman
//!   Wind Turbulence Model (Continuous)" (forming filters, noise power π, light/moderate/severe
//!   W20 of 15/30/45 kt, rational von Kármán filters).
//! - JSBSim, `src/models/atmosphere/FGWinds.cpp` (10 ft clip, the 1000–2000 ft parameter
//!   interpolation, the exceedance table and its end-value clamping); J. C. Yeager,
//!   *Implementation and Testing of Turbulence Models for the F18-HARV Simulation*,
//!   NASA CR-1998-206937, 1998.
//! - S. Gage, *Creating a Unified Graphical Wind Turbulence Model from Multiple Specifications*,
//!   AIAA 2003-5529 (exceedance rows: 10⁻² light, 10⁻³ moderate, 10⁻⁵ severe).
//! - B. Etkin, *Dynamics of Atmospheric Flight*, Wiley, 1972 (Dover, 2005) (von Kármán
//!   spectra).
//! - C. F. Van Loan, "Computing integrals involving the matrix exponential", IEEE Trans.
//!   Automatic Control 23(3), 1978 (the covariance Q).

use std::collections::BTreeMap;
use std::f64::consts::PI;

/// √3 (correctly rounded, the value of `3f64.sqrt()`).
const SQRT_3: f64 = 1.732_050_807_568_877_2;

use rand_distr::{Distribution, StandardNormal};

use crate::rng::StreamRng;

/// One foot, m.
const FT_M: f64 = 0.3048;
/// One knot, m/s.
const KT_MPS: f64 = 1852.0 / 3600.0;
/// Lowest height of the low-altitude model, ft (JSBSim's clip).
const LOW_MIN_FT: f64 = 10.0;
/// Top of the low-altitude model (bottom of the transition band), ft.
const LOW_TOP_FT: f64 = 1000.0;
/// Top of the transition band (bottom of the high-altitude model), ft.
const HIGH_BOTTOM_FT: f64 = 2000.0;
/// Medium/high-altitude Dryden scale length (MIL-F-8785C symbols), ft.
const DRYDEN_HIGH_L_FT: f64 = 1750.0;
/// Medium/high-altitude von Kármán scale length (MIL-F-8785C symbols), ft.
const VON_KARMAN_HIGH_L_FT: f64 = 2500.0;
/// The von Kármán constant a that makes the variance of the spectra σ².
const VON_KARMAN_A: f64 = 1.339;

/// Altitudes of the exceedance table, ft.
const POE_ALT_FT: [f64; 12] =
    [500.0, 1750.0, 3750.0, 7500.0, 15000.0, 25000.0, 35000.0, 45000.0, 55000.0, 65000.0, 75000.0, 80000.0];

/// σ (ft/s) by exceedance row (2e-1, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6) and altitude: MIL-F-8785C
/// Figure 7 as tabulated in JSBSim `FGWinds.cpp` and LADAC (MathWorks data).
const POE_SIGMA_FTPS: [[f64; 12]; 7] = [
    [3.2, 2.2, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [4.2, 3.6, 3.3, 1.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0],
    [8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0],
    [11.8, 13.0, 16.0, 15.1, 11.6, 9.7, 8.1, 8.2, 7.9, 4.9, 3.2, 2.1],
    [15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1],
    [18.7, 21.5, 28.4, 30.2, 30.7, 31.0, 25.2, 23.1, 17.5, 10.7, 8.4, 7.2],
];

/// MathWorks rational approximation of the von Kármán u filter, in τs (ascending powers).
const VK_U_NUM: [f64; 2] = [1.0, 0.25];
const VK_U_DEN: [f64; 3] = [1.0, 1.357, 0.1987];
/// MathWorks rational approximation of the von Kármán v and w filters, in τs.
const VK_VW_NUM: [f64; 3] = [1.0, 2.7478, 0.3398];
const VK_VW_DEN: [f64; 4] = [1.0, 2.9958, 1.9754, 0.1539];

/// Which turbulence spectra, and which scale-length symbols.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TurbulenceForm {
    /// Dryden spectra, MIL-F-8785C form and symbols (L_v = L_u, L_w = h below 1000 ft).
    Dryden8785C,
    /// Dryden spectra, MIL-HDBK-1797 form and symbols: L_v and L_w are half the 8785C values
    /// (L_v = L_u / 2, L_w = h / 2 below 1000 ft). The same turbulence as
    /// [`Dryden8785C`](Self::Dryden8785C).
    Dryden1797,
    /// von Kármán spectra, MIL-F-8785C form and symbols, generated by the MathWorks rational
    /// forming filters (see the module doc for their accuracy).
    VonKarman,
}

/// Row of the MIL-F-8785C probability-of-exceedance chart (Figure 7): the probability that the
/// turbulence intensity at an altitude exceeds the tabulated σ.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exceedance {
    /// 2 × 10⁻¹.
    P2em1,
    /// 10⁻¹.
    P1em1,
    /// 10⁻², "light".
    P1em2,
    /// 10⁻³, "moderate".
    P1em3,
    /// 10⁻⁴.
    P1em4,
    /// 10⁻⁵, "severe".
    P1em5,
    /// 10⁻⁶.
    P1em6,
}

impl Exceedance {
    /// Every row, most probable (weakest) first.
    pub const ALL: [Exceedance; 7] = [
        Exceedance::P2em1,
        Exceedance::P1em1,
        Exceedance::P1em2,
        Exceedance::P1em3,
        Exceedance::P1em4,
        Exceedance::P1em5,
        Exceedance::P1em6,
    ];

    /// The probability of exceedance of the row.
    #[must_use]
    pub fn probability(self) -> f64 {
        match self {
            Exceedance::P2em1 => 0.2,
            Exceedance::P1em1 => 0.1,
            Exceedance::P1em2 => 1e-2,
            Exceedance::P1em3 => 1e-3,
            Exceedance::P1em4 => 1e-4,
            Exceedance::P1em5 => 1e-5,
            Exceedance::P1em6 => 1e-6,
        }
    }

    /// The row whose probability is `p` (to 1e-9 relative), if any.
    #[must_use]
    pub fn from_probability(p: f64) -> Option<Exceedance> {
        Self::ALL.into_iter().find(|e| (e.probability() - p).abs() <= 1e-9 * e.probability())
    }

    /// Index of the row in [`POE_SIGMA_FTPS`].
    fn row(self) -> usize {
        self as usize
    }
}

/// The MathWorks severity presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    /// W20 = 15 kt, exceedance 10⁻².
    Light,
    /// W20 = 30 kt, exceedance 10⁻³.
    Moderate,
    /// W20 = 45 kt, exceedance 10⁻⁵.
    Severe,
}

impl Severity {
    /// Mean wind speed at 20 ft for the low-altitude model, m/s (15, 30 or 45 kt).
    #[must_use]
    pub fn w20_mps(self) -> f64 {
        KT_MPS
            * match self {
                Severity::Light => 15.0,
                Severity::Moderate => 30.0,
                Severity::Severe => 45.0,
            }
    }

    /// Exceedance row for the medium/high-altitude model.
    #[must_use]
    pub fn exceedance(self) -> Exceedance {
        match self {
            Severity::Light => Exceedance::P1em2,
            Severity::Moderate => Exceedance::P1em3,
            Severity::Severe => Exceedance::P1em5,
        }
    }
}

/// Intensities and scale lengths of the three velocity components, in the symbols of a
/// [`TurbulenceForm`]: for [`TurbulenceForm::Dryden1797`] `length_v_m` and `length_w_m` are the
/// handbook's, half the MIL-F-8785C values; for the other two forms they are MIL-F-8785C's.
///
/// Valid parameters ([`validate`](Self::validate)) have finite σ ≥ 0 and finite L > 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurbulenceParams {
    /// Standard deviation of u, m/s.
    pub sigma_u_mps: f64,
    /// Standard deviation of v, m/s.
    pub sigma_v_mps: f64,
    /// Standard deviation of w, m/s.
    pub sigma_w_mps: f64,
    /// Scale length L_u, m.
    pub length_u_m: f64,
    /// Scale length L_v, m (form's symbols).
    pub length_v_m: f64,
    /// Scale length L_w, m (form's symbols).
    pub length_w_m: f64,
}

impl TurbulenceParams {
    /// Checks that every σ is finite and non-negative and every L finite and positive.
    ///
    /// # Errors
    ///
    /// [`TurbulenceError::InvalidParam`] naming the first offending field.
    pub fn validate(&self) -> Result<(), TurbulenceError> {
        let sigmas = [
            ("sigma_u_mps", self.sigma_u_mps),
            ("sigma_v_mps", self.sigma_v_mps),
            ("sigma_w_mps", self.sigma_w_mps),
        ];
        for (name, value) in sigmas {
            if !(value.is_finite() && value >= 0.0) {
                return Err(TurbulenceError::InvalidParam { name, requirement: "finite and >= 0", value });
            }
        }
        let lengths = [
            ("length_u_m", self.length_u_m),
            ("length_v_m", self.length_v_m),
            ("length_w_m", self.length_w_m),
        ];
        for (name, value) in lengths {
            if !(value.is_finite() && value > 0.0) {
                return Err(TurbulenceError::InvalidParam { name, requirement: "finite and > 0", value });
            }
        }
        Ok(())
    }

    /// Parameters from MIL-F-8785C lengths, converted to the symbols of `form`.
    fn from_8785c(form: TurbulenceForm, sigma_mps: [f64; 3], length_m: [f64; 3]) -> Self {
        let half = if form == TurbulenceForm::Dryden1797 { 0.5 } else { 1.0 };
        TurbulenceParams {
            sigma_u_mps: sigma_mps[0],
            sigma_v_mps: sigma_mps[1],
            sigma_w_mps: sigma_mps[2],
            length_u_m: length_m[0],
            length_v_m: half * length_m[1],
            length_w_m: half * length_m[2],
        }
    }

    /// Scale lengths (u, v, w) in MIL-F-8785C symbols, m.
    fn lengths_8785c(&self, form: TurbulenceForm) -> [f64; 3] {
        let twice = if form == TurbulenceForm::Dryden1797 { 2.0 } else { 1.0 };
        [self.length_u_m, twice * self.length_v_m, twice * self.length_w_m]
    }
}

/// Why a turbulence generator or its parameters were rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TurbulenceError {
    /// The grid interval is not positive and finite.
    #[error("turbulence grid step must be positive and finite, got {0} s")]
    InvalidGridStep(f64),
    /// The span is not positive and finite.
    #[error("turbulence span must be positive and finite, got {0} m")]
    InvalidSpan(f64),
    /// A parameter is out of range.
    #[error("turbulence parameter `{name}` must be {requirement}, got {value}")]
    InvalidParam {
        /// Field name.
        name: &'static str,
        /// What it must be.
        requirement: &'static str,
        /// The rejected value.
        value: f64,
    },
}

/// Height above ground in ft, clipped below at 10 ft; a NaN stays NaN.
fn clipped_height_ft(agl_m: f64) -> f64 {
    let h_ft = agl_m / FT_M;
    if h_ft < LOW_MIN_FT { LOW_MIN_FT } else { h_ft }
}

/// Medium/high-altitude scale length of `form` in MIL-F-8785C symbols, ft.
fn high_length_ft(form: TurbulenceForm) -> f64 {
    match form {
        TurbulenceForm::Dryden8785C | TurbulenceForm::Dryden1797 => DRYDEN_HIGH_L_FT,
        TurbulenceForm::VonKarman => VON_KARMAN_HIGH_L_FT,
    }
}

/// σ of the exceedance table at `h_ft`, m/s: linear in altitude, end values held outside.
#[inline]
fn poe_sigma_mps(poe: Exceedance, h_ft: f64) -> f64 {
    let row = &POE_SIGMA_FTPS[poe.row()];
    if h_ft.is_nan() {
        return f64::NAN;
    }
    if h_ft <= POE_ALT_FT[0] {
        return FT_M * row[0];
    }
    for (i, alt) in POE_ALT_FT.windows(2).enumerate() {
        if h_ft <= alt[1] {
            let f = (h_ft - alt[0]) / (alt[1] - alt[0]);
            return FT_M * (row[i] + f * (row[i + 1] - row[i]));
        }
    }
    FT_M * row[row.len() - 1]
}

/// Low-altitude (h < 1000 ft) intensities and scale lengths (MIL-F-8785C), in the symbols of
/// `form`, for the wind speed `w20_mps` (m/s, ≥ 0) at 20 ft and the height `agl_m` above
/// ground. The height is clipped to 10..1000 ft (3.048..304.8 m): below 10 ft the values at
/// 10 ft are used (JSBSim's clip), above 1000 ft those at 1000 ft (use [`milspec`] there).
#[must_use]
pub fn low_altitude(form: TurbulenceForm, w20_mps: f64, agl_m: f64) -> TurbulenceParams {
    let h_ft = clipped_height_ft(agl_m);
    let h_ft = if h_ft > LOW_TOP_FT { LOW_TOP_FT } else { h_ft };
    let k = 0.177 + 0.000823 * h_ft;
    let length_u_m = FT_M * h_ft / k.powf(1.2);
    let sigma_w_mps = 0.1 * w20_mps;
    let sigma_u_mps = sigma_w_mps / k.powf(0.4);
    TurbulenceParams::from_8785c(
        form,
        [sigma_u_mps, sigma_u_mps, sigma_w_mps],
        [length_u_m, length_u_m, FT_M * h_ft],
    )
}

/// Medium/high-altitude (h > 2000 ft) intensities and scale lengths, in the symbols of `form`:
/// σ_u = σ_v = σ_w from the exceedance row `poe` at the height `agl_m` above ground,
/// interpolated linearly in altitude and held at the end values outside 500..80 000 ft;
/// L = 1750 ft (Dryden) or 2500 ft (von Kármán) in MIL-F-8785C symbols.
#[must_use]
#[inline]
pub fn high_altitude(form: TurbulenceForm, poe: Exceedance, agl_m: f64) -> TurbulenceParams {
    let sigma = poe_sigma_mps(poe, agl_m / FT_M);
    let length = FT_M * high_length_ft(form);
    TurbulenceParams::from_8785c(form, [sigma; 3], [length; 3])
}

/// Intensities and scale lengths at any height `agl_m` above ground, in the symbols of `form`:
/// [`low_altitude`] up to 1000 ft, [`high_altitude`] from 2000 ft, and in between the JSBSim
/// parameter interpolation: with f = (h − 1000 ft) / 1000 ft,
/// L_u = L_v = L_w = 1000 ft + f (L_high − 1000 ft) (8785C symbols) and
/// σ_u = σ_v = σ_w = 0.1 W20 + f (σ_table(h) − 0.1 W20). Continuous in h.
#[must_use]
#[inline]
pub fn milspec(form: TurbulenceForm, w20_mps: f64, poe: Exceedance, agl_m: f64) -> TurbulenceParams {
    let h_ft = clipped_height_ft(agl_m);
    if h_ft <= LOW_TOP_FT {
        return low_altitude(form, w20_mps, agl_m);
    }
    if h_ft >= HIGH_BOTTOM_FT {
        return high_altitude(form, poe, agl_m);
    }
    let f = (h_ft - LOW_TOP_FT) / (HIGH_BOTTOM_FT - LOW_TOP_FT);
    let length = FT_M * (LOW_TOP_FT + f * (high_length_ft(form) - LOW_TOP_FT));
    let sigma_low = 0.1 * w20_mps;
    let sigma = sigma_low + f * (poe_sigma_mps(poe, h_ft) - sigma_low);
    TurbulenceParams::from_8785c(form, [sigma; 3], [length; 3])
}

/// One-sided spatial PSD of u, (m/s)² per rad/m, at the spatial frequency `omega_rad_per_m`
/// (even in Ω), normalised so that σ_u² = ∫₀^∞ Φ_u dΩ. For [`TurbulenceForm::VonKarman`] the
/// exact von Kármán spectrum (the generator follows its rational approximation).
#[must_use]
pub fn psd_u(form: TurbulenceForm, params: &TurbulenceParams, omega_rad_per_m: f64) -> f64 {
    let (s, l) = (params.sigma_u_mps, params.length_u_m);
    let x = l * omega_rad_per_m;
    let shape = match form {
        TurbulenceForm::Dryden8785C | TurbulenceForm::Dryden1797 => 1.0 / (1.0 + x * x),
        TurbulenceForm::VonKarman => (1.0 + (VON_KARMAN_A * x).powi(2)).powf(-5.0 / 6.0),
    };
    s * s * 2.0 * l / PI * shape
}

/// One-sided spatial PSD of v, (m/s)² per rad/m; see [`psd_u`].
#[must_use]
pub fn psd_v(form: TurbulenceForm, params: &TurbulenceParams, omega_rad_per_m: f64) -> f64 {
    psd_transverse(form, params.sigma_v_mps, params.length_v_m, omega_rad_per_m)
}

/// One-sided spatial PSD of w, (m/s)² per rad/m; see [`psd_u`].
#[must_use]
pub fn psd_w(form: TurbulenceForm, params: &TurbulenceParams, omega_rad_per_m: f64) -> f64 {
    psd_transverse(form, params.sigma_w_mps, params.length_w_m, omega_rad_per_m)
}

/// Transverse (v, w) spectrum with the length in the symbols of `form`.
fn psd_transverse(form: TurbulenceForm, sigma: f64, length: f64, omega: f64) -> f64 {
    let x = length * omega;
    let x2 = x * x;
    match form {
        TurbulenceForm::Dryden8785C => sigma * sigma * length / PI * (1.0 + 3.0 * x2) / (1.0 + x2).powi(2),
        TurbulenceForm::Dryden1797 => {
            sigma * sigma * 2.0 * length / PI * (1.0 + 12.0 * x2) / (1.0 + 4.0 * x2).powi(2)
        }
        TurbulenceForm::VonKarman => {
            let ax2 = VON_KARMAN_A * VON_KARMAN_A * x2;
            sigma * sigma * length / PI * (1.0 + 8.0 / 3.0 * ax2) / (1.0 + ax2).powf(11.0 / 6.0)
        }
    }
}

/// One output of the generator: gust velocities in the model's axes (u along the reference
/// direction, v to its right, w down), m/s, and body-axis gust rates, rad/s (zero without a
/// span). See the module doc for the axes and the sign of the rates.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TurbulenceSample {
    /// Gust velocity along x, m/s.
    pub u_mps: f64,
    /// Gust velocity along y (right), m/s.
    pub v_mps: f64,
    /// Gust velocity along z (down), m/s.
    pub w_mps: f64,
    /// Roll gust rate p_g (spanwise gradient of w), rad/s.
    pub p_rps: f64,
    /// Pitch gust rate q_g = −∂w_g/∂x (filtered), rad/s.
    pub q_rps: f64,
    /// Yaw gust rate r_g = +∂v_g/∂x (filtered), rad/s.
    pub r_rps: f64,
}

/// The gust velocity of `sample` in NED (m/s) for model axes whose x-axis has the heading
/// `axis_heading_rad` (clockwise from north) and the pitch `axis_pitch_rad` (positive above the
/// horizon), with zero roll (y horizontal, to the right):
///
/// ```text
/// NED = u x + v y + w z,   x = (cosθ cosψ, cosθ sinψ, −sinθ),   y = (−sinψ, cosψ, 0),
///                          z = (sinθ cosψ, sinθ sinψ, cosθ)
/// ```
///
/// Low altitude (mean-wind axes): the heading the mean wind blows **toward** (its "from"
/// azimuth + π, as in [`super::dir_to_ned`]) and zero pitch, so that +u strengthens the mean
/// wind. High altitude (body axes): the heading and pitch of the air-relative velocity; roll
/// does not matter there because v and w have the same statistics.
#[must_use]
pub fn to_ned(sample: &TurbulenceSample, axis_heading_rad: f64, axis_pitch_rad: f64) -> [f64; 3] {
    let (sp, cp) = axis_heading_rad.sin_cos();
    let (st, ct) = axis_pitch_rad.sin_cos();
    let (u, v, w) = (sample.u_mps, sample.v_mps, sample.w_mps);
    [u * ct * cp - v * sp + w * st * cp, u * ct * sp + v * cp + w * st * sp, -u * st + w * ct]
}

// ---------------------------------------------------------------------------------------------
// Linear algebra on small matrices (at most NMAX states).

/// Largest number of states of a filter: the von Kármán v or w filter with its rate state.
const NMAX: usize = 4;
type Vector = [f64; NMAX];
type Matrix = [[f64; NMAX]; NMAX];
const ZERO: Matrix = [[0.0; NMAX]; NMAX];

/// Number of terms of the scaled Taylor series (‖A h‖ ≤ 1/2: the last term is below 1/20!).
const TAYLOR_TERMS: usize = 20;
/// |Φ| below which a filter counts as having forgotten its state (stationary).
const STATIONARY_PHI: f64 = 1e-18;

#[inline(always)]
fn identity(n: usize) -> Matrix {
    let mut m = ZERO;
    for (i, row) in m.iter_mut().enumerate().take(n) {
        row[i] = 1.0;
    }
    m
}

/// a · b.
#[inline(always)]
fn mul(n: usize, a: &Matrix, b: &Matrix) -> Matrix {
    let mut c = ZERO;
    for i in 0..n {
        for k in 0..n {
            let aik = a[i][k];
            for j in 0..n {
                c[i][j] += aik * b[k][j];
            }
        }
    }
    c
}

/// a · b · aᵀ.
#[inline(always)]
fn sandwich(n: usize, a: &Matrix, b: &Matrix) -> Matrix {
    let ab = mul(n, a, b);
    let mut c = ZERO;
    for i in 0..n {
        for j in 0..n {
            c[i][j] = (0..n).map(|k| ab[i][k] * a[j][k]).sum();
        }
    }
    c
}

/// Infinity norm (largest absolute row sum).
#[inline(always)]
fn norm_inf(n: usize, a: &Matrix) -> f64 {
    a.iter().take(n).map(|row| row.iter().take(n).map(|x| x.abs()).sum::<f64>()).fold(0.0, f64::max)
}

/// Lower Cholesky factor of the symmetric positive semi-definite `q`; a pivot that rounding
/// makes non-positive gives a zero column.
fn cholesky(n: usize, q: &Matrix) -> Matrix {
    let mut l = ZERO;
    for j in 0..n {
        let d = q[j][j] - (0..j).map(|k| l[j][k] * l[j][k]).sum::<f64>();
        if d > 0.0 {
            let ljj = d.sqrt();
            l[j][j] = ljj;
            for i in j + 1..n {
                let s = q[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>();
                l[i][j] = s / ljj;
            }
        }
    }
    l
}

/// Inverse of a lower-triangular matrix with a non-zero diagonal.
fn lower_inverse(n: usize, l: &Matrix) -> Matrix {
    let mut inv = ZERO;
    for j in 0..n {
        inv[j][j] = 1.0 / l[j][j];
        for i in j + 1..n {
            let s: f64 = (j..i).map(|k| l[i][k] * inv[k][j]).sum();
            inv[i][j] = -s / l[i][i];
        }
    }
    inv
}

/// Exact discretisation over `r` of dz/dξ = A z + B ε (ε unit white noise): Φ = exp(A r) and
/// Q = ∫₀^r exp(A t) B Bᵀ exp(Aᵀ t) dt. Scaling and squaring: Taylor series over h = r / 2^k
/// with ‖A‖ h ≤ 1/2 (the terms of Q follow S ← h/(j+1) (A S + S Aᵀ)), then k doublings
/// Φ(2h) = Φ(h)², Q(2h) = Q(h) + Φ(h) Q(h) Φ(h)ᵀ, which add positive semi-definite terms only.
fn lti_discretise(n: usize, a: &Matrix, b: &Vector, r: f64) -> (Matrix, Matrix) {
    // The same computation with n a constant in each arm: the kernels below are inlined into
    // it and their loops unroll (the rate filters discretise often as the airspeed drifts).
    match n {
        1 => lti_discretise_n(1, a, b, r),
        2 => lti_discretise_n(2, a, b, r),
        3 => lti_discretise_n(3, a, b, r),
        4 => lti_discretise_n(4, a, b, r),
        _ => lti_discretise_n(n, a, b, r),
    }
}

/// [`lti_discretise`], inlined into its dispatch on `n`.
#[inline(always)]
fn lti_discretise_n(n: usize, a: &Matrix, b: &Vector, r: f64) -> (Matrix, Matrix) {
    let norm = norm_inf(n, a);
    let mut h = r;
    let mut k = 0;
    while norm * h > 0.5 && k < 1000 {
        h *= 0.5;
        k += 1;
    }
    let (mut phi, mut q) = taylor(n, a, b, h);
    for _ in 0..k {
        let next = sandwich(n, &phi, &q);
        for i in 0..n {
            for j in 0..n {
                q[i][j] += next[i][j];
            }
        }
        phi = mul(n, &phi, &phi);
    }
    (phi, q)
}

/// Taylor series of (Φ, Q) over a step h with ‖A‖ h ≤ 1/2.
#[inline(always)]
fn taylor(n: usize, a: &Matrix, b: &Vector, h: f64) -> (Matrix, Matrix) {
    let mut phi = identity(n);
    let mut term = identity(n);
    let mut s = ZERO;
    for i in 0..n {
        for j in 0..n {
            s[i][j] = h * b[i] * b[j];
        }
    }
    let mut q = s;
    for j in 1..TAYLOR_TERMS {
        let jf = j as f64;
        term = mul(n, &term, a);
        let as_ = mul(n, a, &s);
        for r in 0..n {
            for c in 0..n {
                term[r][c] *= h / jf;
                phi[r][c] += term[r][c];
            }
        }
        let mut next = ZERO;
        for r in 0..n {
            for c in 0..n {
                next[r][c] = h / (jf + 1.0) * (as_[r][c] + as_[c][r]);
                q[r][c] += next[r][c];
            }
        }
        s = next;
        // The terms fall factorially: stop once the last ones no longer change the sums in
        // double precision (for the usual V h / L of 1e-3 .. 1e-1 that is after 5 to 9 terms).
        if norm_max(n, &term) <= 1e-18 * norm_max(n, &phi) && norm_max(n, &s) <= 1e-18 * norm_max(n, &q) {
            break;
        }
    }
    (phi, q)
}

#[inline(always)]
fn norm_max(n: usize, m: &Matrix) -> f64 {
    m.iter().take(n).flat_map(|row| row.iter().take(n)).fold(0.0, |a, v| a.max(v.abs()))
}

/// Stationary covariance of dz/dξ = A z + B ε (A stable), and a step beyond which Φ is
/// negligible: the Q of ever longer steps by doubling until Φ has decayed.
fn lti_stationary(n: usize, a: &Matrix, b: &Vector) -> (Matrix, f64) {
    let norm = norm_inf(n, a);
    let mut r = 0.5 / norm;
    let (mut phi, mut q) = taylor(n, a, b, r);
    for _ in 0..1000 {
        let big = phi.iter().take(n).flat_map(|row| row.iter().take(n)).any(|x| x.abs() > STATIONARY_PHI);
        if !big {
            break;
        }
        let next = sandwich(n, &phi, &q);
        for i in 0..n {
            for j in 0..n {
                q[i][j] += next[i][j];
            }
        }
        phi = mul(n, &phi, &phi);
        r *= 2.0;
    }
    (q, r)
}

// ---------------------------------------------------------------------------------------------
// Forming filters.

/// How a [`Shape`] is discretised.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// Dryden u, p: √2 / (1 + p).
    FirstOrder,
    /// Dryden v, w: (1 + √3 p) / (1 + p)².
    DoublePole,
    /// Any other rational filter (von Kármán), by [`lti_discretise`].
    General,
}

/// A forming filter in the dimensionless distance ξ = s / L, normalised to unit stationary
/// state covariance: dz/dξ = A z + B ε, y = c·z, with ε unit-intensity white noise. Its
/// one-sided spatial PSD is (L/π) |G(j L Ω)|², G(p) = c (p I − A)⁻¹ B.
#[derive(Debug, Clone)]
struct Shape {
    kind: Kind,
    n: usize,
    a: Matrix,
    b: Vector,
    c: Vector,
    /// Steps longer than this (in ξ) forget the state: they are shortened to it.
    r_cap: f64,
}

impl Shape {
    fn first_order() -> Self {
        let mut a = ZERO;
        a[0][0] = -1.0;
        Shape {
            kind: Kind::FirstOrder,
            n: 1,
            a,
            b: [2f64.sqrt(), 0.0, 0.0, 0.0],
            c: [1.0, 0.0, 0.0, 0.0],
            r_cap: DRYDEN_R_CAP,
        }
    }

    /// Controllable canonical form x'' + 2x' + x = ε scaled by the stationary standard
    /// deviations √P∞ = diag(1/2, 1/2), which leaves A unchanged.
    fn double_pole() -> Self {
        let mut a = ZERO;
        a[0][1] = 1.0;
        a[1][0] = -1.0;
        a[1][1] = -2.0;
        Shape {
            kind: Kind::DoublePole,
            n: 2,
            a,
            b: [0.0, 2.0, 0.0, 0.0],
            c: [DP_C[0], DP_C[1], 0.0, 0.0],
            r_cap: DRYDEN_R_CAP,
        }
    }

    /// G(p) = N(p) / D(p) (ascending coefficients, N of lower degree than D) in controllable
    /// canonical form, normalised by the Cholesky factor of its stationary covariance.
    fn rational(num: &[f64], den: &[f64]) -> Self {
        let n = den.len() - 1;
        let lead = den[n];
        let mut a = ZERO;
        for i in 0..n - 1 {
            a[i][i + 1] = 1.0;
        }
        for (j, d) in den.iter().take(n).enumerate() {
            a[n - 1][j] = -d / lead;
        }
        let mut b = [0.0; NMAX];
        b[n - 1] = 1.0;
        let mut c = [0.0; NMAX];
        for (j, x) in num.iter().enumerate() {
            c[j] = x / lead;
        }
        let (p, r_cap) = lti_stationary(n, &a, &b);
        let lp = cholesky(n, &p);
        let li = lower_inverse(n, &lp);
        let az = mul(n, &mul(n, &li, &a), &lp);
        let mut bz = [0.0; NMAX];
        let mut cz = [0.0; NMAX];
        for i in 0..n {
            bz[i] = (0..n).map(|k| li[i][k] * b[k]).sum();
            cz[i] = (0..n).map(|k| c[k] * lp[k][i]).sum();
        }
        Shape { kind: Kind::General, n, a: az, b: bz, c: cz, r_cap }
    }

    /// The u shape of `form`.
    fn longitudinal(form: TurbulenceForm) -> Self {
        match form {
            TurbulenceForm::Dryden8785C | TurbulenceForm::Dryden1797 => Shape::first_order(),
            TurbulenceForm::VonKarman => {
                let num = VK_U_NUM.map(|x| x * 2f64.sqrt());
                Shape::rational(&num, &VK_U_DEN)
            }
        }
    }

    /// The v and w shape of `form` (8785C lengths).
    fn transverse(form: TurbulenceForm) -> Self {
        match form {
            TurbulenceForm::Dryden8785C | TurbulenceForm::Dryden1797 => Shape::double_pole(),
            TurbulenceForm::VonKarman => Shape::rational(&VK_VW_NUM, &VK_VW_DEN),
        }
    }

    /// Φ(r) and the lower Cholesky factor of Q(r).
    fn discretise(&self, r: f64) -> (Matrix, Matrix) {
        let r = r.min(self.r_cap);
        match self.kind {
            Kind::FirstOrder => first_order_discretise((-r).exp_m1()),
            Kind::DoublePole => double_pole_discretise(r, (-r).exp_m1()),
            Kind::General => {
                let (phi, q) = lti_discretise(self.n, &self.a, &self.b, r);
                (phi, cholesky(self.n, &q))
            }
        }
    }
}

/// Coefficients of Q₁₁(u) = P(3, u) = (u³/2) Σₖ (−u)ᵏ / (k! (k + 3)) of the double-pole filter,
/// for u < 0.1 (twelve terms: the next is below 1e-18 of the sum).
const Q11_SERIES: [f64; 12] = {
    let mut c = [0.0; 12];
    let (mut k, mut factorial) = (0, 1.0);
    while k < 12 {
        c[k] = 1.0 / (factorial * (k as f64 + 3.0));
        k += 1;
        factorial *= k as f64;
    }
    c
};

/// Closed-form (Φ, chol Q) of the normalised first-order filter over a step r, given
/// `em` = e^(−r) − 1 (`(-r).exp_m1()`): Φ = e^(−r), Q = 1 − e^(−2r) = −em (2 + em).
#[inline]
fn first_order_step(em: f64) -> (f64, f64) {
    (1.0 + em, (-em * (2.0 + em)).sqrt())
}

/// [`first_order_step`] as matrices.
fn first_order_discretise(em: f64) -> (Matrix, Matrix) {
    let (mut phi, mut l) = (ZERO, ZERO);
    (phi[0][0], l[0][0]) = first_order_step(em);
    (phi, l)
}

/// Closed-form (Φ, chol Q) of the normalised Dryden transverse filter over r, given
/// `em` = e^(−r) − 1, as matrices.
fn double_pole_discretise(r: f64, em: f64) -> (Matrix, Matrix) {
    let s = double_pole_step(r, em);
    let (mut phi, mut l) = (ZERO, ZERO);
    for (row, from) in phi.iter_mut().zip(&s.phi) {
        row[..2].copy_from_slice(from);
    }
    (l[0][0], l[1][0], l[1][1]) = (s.l00, s.l10, s.l11);
    (phi, l)
}

/// One step of the normalised Dryden transverse filter: Φ and the lower Cholesky factor
/// [[l00, 0], [l10, l11]] of Q.
#[derive(Debug, Clone, Copy)]
struct DoublePoleStep {
    phi: [[f64; 2]; 2],
    l00: f64,
    l10: f64,
    l11: f64,
}

/// The closed-form [`DoublePoleStep`] over r, given `em` = e^(−r) − 1 (one exponential per
/// step: e^(−2r) = (e^(−r))², 1 − e^(−2r) = −em (2 + em)).
#[inline]
fn double_pole_step(r: f64, em: f64) -> DoublePoleStep {
    let e = 1.0 + em;
    let u = 2.0 * r;
    let e2 = e * e;
    let phi = [[e * (1.0 + r), e * r], [-e * r, e * (1.0 - r)]];
    // Q11 = P(3, u) = 1 - e^-u (1 + u + u²/2), by its series for small u (cancellation).
    let q11 = if u < 0.1 {
        let mut sum = Q11_SERIES[Q11_SERIES.len() - 1];
        for c in Q11_SERIES.iter().rev().skip(1) {
            sum = sum * -u + c;
        }
        0.5 * u * u * u * sum
    } else {
        1.0 - e2 * (1.0 + u + 0.5 * u * u)
    };
    let q12 = 0.5 * u * u * e2;
    let q22 = -em * (2.0 + em) + e2 * (u - 0.5 * u * u);
    let (l00, l10) = if q11 > 0.0 {
        let l00 = q11.sqrt();
        (l00, q12 / l00)
    } else {
        (0.0, 0.0)
    };
    DoublePoleStep { phi, l00, l10, l11: (q22 - l10 * l10).max(0.0).sqrt() }
}

/// Discretisations computed in this run, by key (the bits of the quantised step, see
/// [`quantise`]): the one in use and, up to [`MEMO_CAPACITY`], those met before, since the
/// airspeed passes through the same quantised values again (on the way down from apogee the
/// speeds of the way up). Each value is a pure function of its key, so reusing one changes
/// nothing, and a run's memo is its own.
///
/// A memo that keeps no earlier values holds just the one in use (for the closed-form
/// discretisations, cheaper to recompute than to look up).
#[derive(Debug, Clone)]
struct Memo<K, V> {
    current: Option<(K, V)>,
    earlier: BTreeMap<K, V>,
    keep_earlier: bool,
}

/// Most earlier discretisations a [`Memo`] keeps: a bound on the memory of a run, above what
/// a flight meets (1024 quantised values per octave of airspeed or scale length).
const MEMO_CAPACITY: usize = 4096;

impl<K: Ord + Copy, V> Memo<K, V> {
    fn new(keep_earlier: bool) -> Self {
        Memo { current: None, earlier: BTreeMap::new(), keep_earlier }
    }

    /// The value for `key`, computed by `compute` unless met before.
    fn get(&mut self, key: K, compute: impl FnOnce() -> V) -> &V {
        if self.current.as_ref().is_none_or(|(k, _)| *k != key) {
            let earlier = if self.keep_earlier { self.earlier.remove(&key) } else { None };
            let value = earlier.unwrap_or_else(compute);
            if let Some((k, old)) = self.current.replace((key, value))
                && self.keep_earlier
                && self.earlier.len() < MEMO_CAPACITY
            {
                self.earlier.insert(k, old);
            }
        }
        &self.current.as_ref().expect("memo just filled").1
    }
}

/// Rows of the augmented (filter + rate) discretisation.
#[derive(Debug, Clone)]
struct RateStep {
    /// Last row of Φ of the augmented system (filter states, then the rate state).
    phi_row: Vector,
    /// Weights of the filter's normals in the rate update.
    l_row: Vector,
    /// Weight of the rate's own normal.
    l_own: f64,
}

/// A gust-rate filter attached to a transverse channel: the gradient of the channel's
/// normalised output y, low-passed, ρ dq/dξ = −q + dy/dξ, with ρ = L_rate / L. The physical rate
/// is (σ / L) q.
#[derive(Debug, Clone)]
struct Rate {
    length_m: f64,
    q: f64,
    started: bool,
    /// Discretisations by (r, ρ) bits.
    cache: Memo<(u64, u64), RateStep>,
    /// The [`step_key`] of the rounded ρ of the closed-form steps and its [`RateStationary`].
    stationary: (u64, RateStationary),
}

/// The filter `shape` augmented by the rate state, for ρ.
fn augmented(shape: &Shape, rho: f64) -> (usize, Matrix, Vector) {
    let n = shape.n;
    let mut a = ZERO;
    let mut b = [0.0; NMAX];
    for i in 0..n {
        a[i][..n].copy_from_slice(&shape.a[i][..n]);
        b[i] = shape.b[i];
    }
    for (j, x) in a[n].iter_mut().enumerate().take(n) {
        *x = (0..n).map(|i| shape.c[i] * shape.a[i][j]).sum::<f64>() / rho;
    }
    a[n][n] = -1.0 / rho;
    b[n] = (0..n).map(|i| shape.c[i] * shape.b[i]).sum::<f64>() / rho;
    (n + 1, a, b)
}

/// Shortest step (in scale lengths) of the closed-form Dryden rate step
/// ([`dryden_rate_step`]): from there up its rate row of Q agrees with Van Loan's integral to
/// 1e-9 (the cross-covariance with the filter's first state, of order r² against r³ for that
/// state's variance, comes from a difference of order-one terms); shorter steps use
/// [`lti_discretise`]. Below 1e-4 scale lengths per step only at a few m/s.
const RATE_CLOSED_FORM_MIN_R: f64 = 1e-4;

/// Output weights c of the normalised double-pole filter.
const DP_C: [f64; 2] = [0.5, 0.5 * SQRT_3];

/// (cA)₀ and (cA)₁ of the normalised double-pole filter (c = [1/2, √3/2], A = [[0, 1], [−1, −2]]):
/// the rate state is driven by ρ⁻¹ (cA z + cB ε), cB = √3.
const DP_CA: [f64; 2] = [-0.5 * SQRT_3, 0.5 - SQRT_3];

/// Stationary covariance of the Dryden transverse filter (states z, unit covariance) augmented
/// by its rate state q, for 1/ρ = `inv_rho`: (cov(z, q), var q). From the Lyapunov equation
/// A P + P Aᵀ + B Bᵀ = 0 of the augmented system, whose (z, q) block is
/// (A − I/ρ) p = −(cA + 2√3 e₂)ᵀ / ρ (det (A − I/ρ) = (1 + 1/ρ)²) and whose (q, q) entry is
/// var q = cA·p + 3 / (2ρ).
fn dryden_rate_stationary(inv_rho: f64) -> ([f64; 2], f64) {
    let [a0, a1] = DP_CA;
    let (r0, r1) = (-inv_rho * a0, -inv_rho * (a1 + 2.0 * SQRT_3));
    let det = (1.0 + inv_rho) * (1.0 + inv_rho);
    let p = [((-2.0 - inv_rho) * r0 - r1) / det, (r0 - inv_rho * r1) / det];
    (p, a0 * p[0] + a1 * p[1] + 1.5 * inv_rho)
}

/// E₁(x) = (1 − e^(−x)) / x and E₂(x) = (1 − e^(−x) (1 + x)) / x² for x ≥ 0, given
/// `em` = e^(−x) − 1; E₂ by its series Σₖ (−x)ᵏ (k + 1) / (k + 2)! below x = 1/2 (cancellation).
fn e1_e2(x: f64, em: f64) -> (f64, f64) {
    if x < 0.5 {
        let (mut e2, mut term, mut factorial) = (0.0, 1.0, 2.0);
        for k in 0..16 {
            let kf = f64::from(k);
            e2 += term * (kf + 1.0) / factorial;
            term *= -x;
            factorial *= kf + 3.0;
        }
        let e1 = if x > 0.0 { -em / x } else { 1.0 };
        (e1, e2)
    } else {
        (-em / x, (-em - x * (1.0 + em)) / (x * x))
    }
}

/// What the closed-form rate step needs of ρ: 1/ρ and the stationary covariance
/// ([`dryden_rate_stationary`]).
#[derive(Debug, Clone, Copy)]
struct RateStationary {
    inv_rho: f64,
    p: [f64; 2],
    s: f64,
}

impl RateStationary {
    fn new(rho: f64) -> Self {
        let inv_rho = 1.0 / rho;
        let (p, s) = dryden_rate_stationary(inv_rho);
        RateStationary { inv_rho, p, s }
    }
}

/// The closed-form joint step of the Dryden transverse filter and its rate state over r, for
/// ρ (given by its [`RateStationary`] `st`), given e = e^(−r) and the filter's own step
/// `z_step` (Φ_z and chol Q_z).
///
/// The rate row of Φ is φ = ρ⁻¹ ∫₀^r e^(−(r−s)/ρ) cA Φ_z(s) ds with cA Φ_z(s) =
/// e^(−s) (cA + (cA₀ − cA₁) s [1, 1]), and with μ = 1/ρ − 1:
///
/// ```text
/// μ ≥ 0, x = μ r:    φⱼ = e^(−r) r / ρ · ((cAⱼ + d r) E₁(x) − d r E₂(x)),   e_q = e^(−r) e^(−x)
/// μ < 0, y = −μ r:   φⱼ = e^(−r/ρ) r / ρ · (cAⱼ E₁(y) + d r E₂(y)),        e_q = e^(−r/ρ)
/// ```
///
/// (d = cA₀ − cA₁, E₁ and E₂ of [`e1_e2`], only ever at non-negative arguments, so nothing
/// overflows), and Q = P − Φ P Φᵀ with P the stationary covariance
/// ([`dryden_rate_stationary`]). The same values as [`lti_discretise`] of the augmented system
/// ([`augmented`]) to rounding, at the cost of one exponential.
fn dryden_rate_step(r: f64, st: RateStationary, e: f64, z_step: &DoublePoleStep) -> RateStep {
    let [a0, a1] = DP_CA;
    let d = a0 - a1;
    let inv_rho = st.inv_rho;
    let mu = inv_rho - 1.0;
    let (phi0, phi1, e_q) = if mu >= 0.0 {
        let x = mu * r;
        let em = (-x).exp_m1();
        let (e1, e2) = e1_e2(x, em);
        let k = e * r * inv_rho;
        let common = d * r * (e1 - e2);
        (k * (a0 * e1 + common), k * (a1 * e1 + common), e * (1.0 + em))
    } else {
        let y = -mu * r;
        let e_q = (-r * inv_rho).exp();
        let (e1, e2) = e1_e2(y, (-y).exp_m1());
        let k = e_q * r * inv_rho;
        let common = d * r * e2;
        (k * (a0 * e1 + common), k * (a1 * e1 + common), e_q)
    };
    let (p, s) = (st.p, st.s);
    // Q_zq = p − Φ_z (φᵀ + e_q p), Q_qq = s − (|φ|² + 2 e_q φ·p + e_q² s).
    let (phi_z, l) = (&z_step.phi, z_step);
    let g = [phi0 + e_q * p[0], phi1 + e_q * p[1]];
    let q_z =
        [p[0] - (phi_z[0][0] * g[0] + phi_z[0][1] * g[1]), p[1] - (phi_z[1][0] * g[0] + phi_z[1][1] * g[1])];
    let q_qq = s - (phi0 * phi0 + phi1 * phi1 + 2.0 * e_q * (phi0 * p[0] + phi1 * p[1]) + e_q * e_q * s);
    // Lower Cholesky extension: l_z l_row = Q_zq, l_own² = Q_qq − |l_row|².
    let l0 = if l.l00 > 0.0 { q_z[0] / l.l00 } else { 0.0 };
    let l1 = if l.l11 > 0.0 { (q_z[1] - l.l10 * l0) / l.l11 } else { 0.0 };
    RateStep {
        phi_row: [phi0, phi1, e_q, 0.0],
        l_row: [l0, l1, 0.0, 0.0],
        l_own: (q_qq - l0 * l0 - l1 * l1).max(0.0).sqrt(),
    }
}

impl Rate {
    fn new(length_m: f64) -> Self {
        let none = RateStationary { inv_rho: f64::NAN, p: [f64::NAN; 2], s: f64::NAN };
        Rate { length_m, q: 0.0, started: false, cache: Memo::new(true), stationary: (NO_KEY, none) }
    }

    /// The [`RateStationary`] of the rounded ρ of key `rho_key`, memoised (ρ is constant above
    /// 2000 ft).
    fn stationary(&mut self, rho_key: u64) -> RateStationary {
        if self.stationary.0 != rho_key {
            self.stationary = (rho_key, RateStationary::new(key_value(rho_key)));
        }
        self.stationary.1
    }

    /// ρ for the channel's scale length `l` (8785C symbols), m.
    fn rho(&self, l: f64) -> f64 {
        self.length_m / l
    }

    /// Draws the rate from its stationary distribution given the filter state `z`, which is the
    /// filter's initial draw (unit covariance), with the extra normal `extra0`.
    fn start(&mut self, shape: &Shape, z: &Vector, extra0: f64, rho: f64) {
        let n = shape.n;
        let (p_zq, p_qq) = if shape.kind == Kind::DoublePole {
            let (p, s) = dryden_rate_stationary(1.0 / rho);
            ([p[0], p[1], 0.0, 0.0], s)
        } else {
            let (m, a, b) = augmented(shape, rho);
            let (p, _) = lti_stationary(m, &a, &b);
            (std::array::from_fn(|i| p[i][n]), p[n][n])
        };
        let mut q = 0.0;
        let mut explained = 0.0;
        for i in 0..n {
            q += p_zq[i] * z[i];
            explained += p_zq[i] * p_zq[i];
        }
        self.q = q + (p_qq - explained).max(0.0).sqrt() * extra0;
        self.started = true;
    }

    /// The joint step of a general (von Kármán) filter with the rate, by [`lti_discretise`] of
    /// the augmented system, memoised: `l_z` is the filter's chol Q over `r`.
    fn general_step(&mut self, shape: &Shape, r: f64, rho: f64, l_z: &Matrix) -> &RateStep {
        let n = shape.n;
        let r = r.min(shape.r_cap.max(60.0 * rho));
        let key = (r.to_bits(), rho.to_bits());
        self.cache.get(key, || {
            let (m, a, b) = augmented(shape, rho);
            let (phi, q) = lti_discretise(m, &a, &b, r);
            let mut phi_row = [0.0; NMAX];
            phi_row[..m].copy_from_slice(&phi[n][..m]);
            // Lower Cholesky extension: l_z l_row = Q_zq, l_own² = Q_qq − |l_row|².
            let mut l_row = [0.0; NMAX];
            for i in 0..n {
                let s = q[i][n] - (0..i).map(|k| l_z[i][k] * l_row[k]).sum::<f64>();
                l_row[i] = if l_z[i][i] > 0.0 { s / l_z[i][i] } else { 0.0 };
            }
            let explained: f64 = l_row.iter().map(|x| x * x).sum();
            let l_own = (q[n][n] - explained).max(0.0).sqrt();
            RateStep { phi_row, l_row, l_own }
        })
    }
}

impl RateStep {
    /// The rate state after the step `self` from `q`, jointly with the `n` filter states `z`
    /// (before the step): `eta` holds the filter's normals followed by the rate's own (`eta[n]`).
    fn apply(&self, n: usize, q: f64, z: &Vector, eta: &Vector) -> f64 {
        let c = self;
        let mut q = c.phi_row[n] * q + c.l_own * eta[n];
        for i in 0..n {
            q += c.phi_row[i] * z[i] + c.l_row[i] * eta[i];
        }
        q
    }
}

/// Significant bits of the mantissa kept by [`step_key`] (1024 values per octave).
const KEY_BITS: u32 = 10;
/// Bits of the mantissa dropped by [`step_key`].
const KEY_SHIFT: u32 = 52 - KEY_BITS;

/// The key of a positive step length (in scale lengths) or length ratio `x`: `x` rounded to
/// [`KEY_BITS`] significant bits (to nearest, ties away from zero), as the top bits of its bit
/// pattern. Integer operations only: adding half a unit of the last kept bit carries into the
/// exponent where it must. The rounded value is [`key_value`] of the key, at most
/// 2⁻¹¹ = 0.049 % (relative) from `x`; keys grow with `x`.
#[inline(always)]
const fn step_key(x: f64) -> u64 {
    (x.to_bits() + (1 << (KEY_SHIFT - 1))) >> KEY_SHIFT
}

/// The value of a [`step_key`].
#[inline(always)]
const fn key_value(key: u64) -> f64 {
    f64::from_bits(key << KEY_SHIFT)
}

/// A key no step has (keys of finite values are below 2¹²).
const NO_KEY: u64 = u64::MAX;

/// Rounds a positive step length (in scale lengths) or length ratio to [`KEY_BITS`]
/// significant bits, a grid of 1024 points per octave evenly spaced within each octave
/// (spacing 0.049 % to 0.098 %), so that the discretisation of a filter is reused while the
/// airspeed and the scale length drift slowly. The realised field is then that of a step up to
/// 2⁻¹¹ = 0.049 % longer or shorter than the exact one: far below the uncertainty of the
/// turbulence models, and deterministic. Non-positive and non-finite values are kept.
fn quantise(x: f64) -> f64 {
    if x > 0.0 && x.is_finite() { key_value(step_key(x)) } else { x }
}

/// Step cap of the Dryden shapes (in scale lengths): e^(−60) ≈ 9e-27, the state is forgotten.
const DRYDEN_R_CAP: f64 = 60.0;

/// Steps shorter than this (in scale lengths, rounded) use the general discretisation for a
/// Dryden rate filter: the key of [`RATE_CLOSED_FORM_MIN_R`].
const RATE_CLOSED_FORM_MIN_KEY: u64 = step_key(RATE_CLOSED_FORM_MIN_R);

/// e^(−min(r, 60)) − 1 and the [`DoublePoleStep`] of the rounded step of the last key asked
/// for, shared by the channels whose steps are equal (above 2000 ft the three lengths are).
#[derive(Debug, Clone, Copy)]
struct SharedExp {
    key: u64,
    em: f64,
    double_pole: Option<DoublePoleStep>,
}

impl SharedExp {
    fn new() -> Self {
        SharedExp { key: NO_KEY, em: f64::NAN, double_pole: None }
    }

    /// e^(−min(r, 60)) − 1 for r = [`key_value`]`(key)`.
    #[inline]
    fn em(&mut self, key: u64) -> f64 {
        if self.key != key {
            self.key = key;
            self.em = (-key_value(key).min(DRYDEN_R_CAP)).exp_m1();
            self.double_pole = None;
        }
        self.em
    }

    /// [`em`](Self::em) and [`double_pole_step`] for r = [`key_value`]`(key)` (capped at 60).
    fn double_pole(&mut self, key: u64) -> (f64, DoublePoleStep) {
        let em = self.em(key);
        let s =
            *self.double_pole.get_or_insert_with(|| double_pole_step(key_value(key).min(DRYDEN_R_CAP), em));
        (em, s)
    }
}

/// Discretisation of a channel.
#[derive(Debug, Clone)]
struct ChannelStep {
    phi: Matrix,
    l: Matrix,
}

/// The discretisation of a Dryden channel in use, in the form its update applies: for the
/// rounded step of key `key` and (with a rate filter) the rounded ρ of key `rho_key`.
///
/// ```text
/// z₀ ← φ₀₀ z₀ + φ₀₁ z₁ + l₀ η₀                       (first order: z₀ ← φ₀₀ z₀ + l₀ η₀)
/// z₁ ← φ₁₀ z₀ + φ₁₁ z₁ + l₁ η₀ + l₂ η₁
/// q  ← g₀ z₀ + g₁ z₁ + g₂ q + m₀ η₀ + m₁ η₁ + m₂ η₂   (the rate state, with its own η₂)
/// ```
#[derive(Debug, Clone, Copy)]
struct DrydenStep {
    key: u64,
    rho_key: u64,
    phi: [[f64; 2]; 2],
    l: [f64; 3],
    /// g: the rate row of Φ (z₀, z₁, q).
    rate_phi: [f64; 3],
    /// m: the rate row of chol Q (η₀, η₁, η₂).
    rate_l: [f64; 3],
}

impl DrydenStep {
    const UNSET: DrydenStep = DrydenStep {
        key: NO_KEY,
        rho_key: NO_KEY,
        phi: [[0.0; 2]; 2],
        l: [0.0; 3],
        rate_phi: [0.0; 3],
        rate_l: [0.0; 3],
    };
}

/// One velocity component (or p): its filter, state and optional rate filter.
#[derive(Debug, Clone)]
struct Channel {
    shape: Shape,
    z: Vector,
    /// Draws one more normal per step (the rate's), with or without a rate filter.
    extra: bool,
    /// The extra normal of the initial draw.
    extra0: f64,
    /// General discretisations by the bits of the rounded step.
    cache: Memo<u64, ChannelStep>,
    /// The Dryden discretisation in use.
    dryden: DrydenStep,
    rate: Option<Rate>,
}

/// Draws one standard normal (inlined into the filter updates).
#[inline(always)]
fn normal(rng: &mut StreamRng) -> f64 {
    StandardNormal.sample(rng)
}

impl Channel {
    /// Draws the initial state from the stationary distribution.
    fn new(shape: Shape, rng: &mut StreamRng, extra: bool, rate: Option<Rate>) -> Self {
        let mut z = [0.0; NMAX];
        for x in z.iter_mut().take(shape.n) {
            *x = normal(rng);
        }
        let extra0 = if extra { normal(rng) } else { 0.0 };
        let keep_earlier = shape.kind == Kind::General;
        Channel { shape, z, extra, extra0, cache: Memo::new(keep_earlier), dryden: DrydenStep::UNSET, rate }
    }

    /// Normalised output c·z (unit variance for the Dryden shapes).
    fn output(&self) -> f64 {
        (0..self.shape.n).map(|i| self.shape.c[i] * self.z[i]).sum()
    }

    /// [`output`](Self::output) of a first-order shape (c = 1).
    #[inline(always)]
    fn output_first_order(&self) -> f64 {
        self.z[0]
    }

    /// [`output`](Self::output) of a double-pole shape.
    #[inline(always)]
    fn output_double_pole(&self) -> f64 {
        DP_C[0] * self.z[0] + DP_C[1] * self.z[1]
    }

    /// Starts the rate filter, if any and not yet started, for ρ.
    fn start_rate(&mut self, rho: f64) {
        if let Some(rate) = self.rate.as_mut().filter(|r| !r.started) {
            rate.start(&self.shape, &self.z, self.extra0, rho);
        }
    }

    /// Advances a first-order (Dryden u or p) channel over `r` scale lengths, at the rounded
    /// step: one normal, and the closed form ([`first_order_step`]) recomputed only when the
    /// rounded step changes, from the exponential of `shared`.
    #[inline(always)]
    fn advance_first_order(&mut self, rng: &mut StreamRng, r: f64, shared: &mut SharedExp) {
        debug_assert!(self.shape.kind == Kind::FirstOrder && !self.extra && self.rate.is_none());
        let eta0 = normal(rng);
        let key = step_key(r);
        if key != self.dryden.key {
            let (phi, l) = first_order_step(shared.em(key));
            self.dryden.key = key;
            self.dryden.phi[0][0] = phi;
            self.dryden.l[0] = l;
        }
        self.z[0] = self.dryden.phi[0][0] * self.z[0] + self.dryden.l[0] * eta0;
    }

    /// Advances a double-pole (Dryden v or w) channel and its rate filter over `r` scale
    /// lengths, at the rounded step and the rounded ρ (`rho`, key `rho_key`): two normals and
    /// the extra one, and the closed forms ([`double_pole_step`], [`dryden_rate_step`])
    /// recomputed only when a key changes. Rate filters in steps shorter than
    /// [`RATE_CLOSED_FORM_MIN_R`] take [`advance_general`](Self::advance_general).
    #[inline(always)]
    fn advance_double_pole(
        &mut self,
        rng: &mut StreamRng,
        r: f64,
        rho: f64,
        rho_key: u64,
        shared: &mut SharedExp,
    ) {
        debug_assert!(self.shape.kind == Kind::DoublePole);
        let key = step_key(r);
        if self.rate.is_some() && key < RATE_CLOSED_FORM_MIN_KEY {
            self.advance_general(rng, r, rho);
            return;
        }
        let eta0 = normal(rng);
        let eta1 = normal(rng);
        let eta2 = if self.extra { normal(rng) } else { 0.0 };
        if key != self.dryden.key || rho_key != self.dryden.rho_key {
            self.recompute_double_pole(key, rho_key, shared);
        }
        let s = &self.dryden;
        let (z0, z1) = (self.z[0], self.z[1]);
        if let Some(rate) = self.rate.as_mut() {
            let (g, m) = (&s.rate_phi, &s.rate_l);
            rate.q = g[0] * z0 + g[1] * z1 + g[2] * rate.q + m[0] * eta0 + m[1] * eta1 + m[2] * eta2;
        }
        self.z[0] = s.phi[0][0] * z0 + s.phi[0][1] * z1 + s.l[0] * eta0;
        self.z[1] = s.phi[1][0] * z0 + s.phi[1][1] * z1 + s.l[1] * eta0 + s.l[2] * eta1;
    }

    /// The [`DrydenStep`] of a double-pole channel for the keys (with `rho_key` ignored
    /// without a rate filter).
    #[inline(never)]
    fn recompute_double_pole(&mut self, key: u64, rho_key: u64, shared: &mut SharedExp) {
        let r = key_value(key);
        let (em, s) = shared.double_pole(key);
        let mut step = DrydenStep {
            key,
            rho_key,
            phi: s.phi,
            l: [s.l00, s.l10, s.l11],
            rate_phi: [0.0; 3],
            rate_l: [0.0; 3],
        };
        if let Some(rate) = self.rate.as_mut() {
            let e = if r <= DRYDEN_R_CAP { 1.0 + em } else { (-r).exp() };
            let c = dryden_rate_step(r, rate.stationary(rho_key), e, &s);
            step.rate_phi = [c.phi_row[0], c.phi_row[1], c.phi_row[2]];
            step.rate_l = [c.l_row[0], c.l_row[1], c.l_own];
        }
        self.dryden = step;
    }

    /// Advances over `r` (distance in scale lengths) by the general discretisation
    /// ([`Shape::discretise`] and, with a rate filter, [`Rate::general_step`]) at the
    /// [`quantise`]d step and ρ (`rho` is the rate filter's ρ), memoised: von Kármán, and the
    /// Dryden rate filters in steps shorter than [`RATE_CLOSED_FORM_MIN_R`].
    fn advance_general(&mut self, rng: &mut StreamRng, r: f64, rho: f64) {
        let n = self.shape.n;
        let mut eta = [0.0; NMAX];
        for x in eta.iter_mut().take(n) {
            *x = normal(rng);
        }
        eta[n] = if self.extra { normal(rng) } else { 0.0 };
        let z = self.z;
        let r_cap = self.shape.r_cap;
        let r = quantise(r);
        let shape = &self.shape;
        let step = self.cache.get(r.min(r_cap).to_bits(), || {
            let (phi, l) = shape.discretise(r);
            ChannelStep { phi, l }
        });
        if let Some(rate) = self.rate.as_mut() {
            let c = rate.general_step(shape, r, quantise(rho), &step.l).clone();
            rate.q = c.apply(n, rate.q, &z, &eta);
        }
        for i in 0..n {
            self.z[i] = (0..n).map(|k| step.phi[i][k] * z[k] + step.l[i][k] * eta[k]).sum();
        }
    }
}

/// The scale lengths of the last step and what follows from them.
#[derive(Debug, Clone, Copy)]
struct Scales {
    /// L_u, L_v, L_w (8785C symbols), m.
    l: [f64; 3],
    /// 1 / L_u, 1 / L_v, 1 / L_w, 1/m.
    inv_l: [f64; 3],
    /// ρ of the r_g (v) and q_g (w) rate filters (1 without a span).
    rho: [f64; 2],
    /// Their [`step_key`]s.
    rho_key: [u64; 2],
    /// σ_p / σ_w = [`sigma_p_coefficient`] / (L_w^(1/3) b^(2/3)) (NaN without a span), 1/m.
    sigma_p_per_sigma_w: f64,
}

/// A continuous-turbulence generator: the stateful shaping filters of one run, advanced on a
/// fixed time grid.
#[derive(Debug)]
pub struct Turbulence {
    form: TurbulenceForm,
    span_m: Option<f64>,
    grid_dt_s: f64,
    rngs: [StreamRng; 4],
    u: Channel,
    v: Channel,
    w: Channel,
    p: Channel,
    /// [`sigma_p_coefficient`] / (b²)^(1/3) (NaN without a span).
    sigma_p_per_span: f64,
    /// π / (4 b): the p filter's steps per metre (NaN without a span).
    p_per_m: f64,
    /// The scale lengths of the last step (NaN before the first).
    scales: Scales,
    /// Whether the rate filters have been started (at the first step).
    started: bool,
    /// The exponential of the u, v and w steps, and that of the p steps.
    exp_uvw: SharedExp,
    exp_p: SharedExp,
}

/// √0.1 π (π/4)^(1/6): σ_p = this σ_w / (L_w^(1/3) b^(2/3)) (8785C L_w).
fn sigma_p_coefficient() -> f64 {
    0.1f64.sqrt() * PI * (PI / 4.0).powf(1.0 / 6.0)
}

impl Turbulence {
    /// A generator of `form`, with gust rates for the span `span_m` (m) if given, advanced by
    /// `grid_dt_s` (s) per [`step`](Self::step), drawing from the four noise streams `rngs`:
    /// `[u, v, w, p]`, which the caller creates with
    /// `crate::rng::stream(seed, run_index, "turbulence:u")`, `"turbulence:v"`,
    /// `"turbulence:w"` and `"turbulence:p"`. The v stream also drives r_g and the w stream q_g;
    /// the p stream is used only with a span. The initial state is drawn here, from the
    /// stationary distribution.
    ///
    /// # Errors
    ///
    /// [`TurbulenceError::InvalidGridStep`] unless `grid_dt_s` is positive and finite,
    /// [`TurbulenceError::InvalidSpan`] unless the span is positive and finite.
    pub fn new(
        form: TurbulenceForm,
        span_m: Option<f64>,
        grid_dt_s: f64,
        rngs: [StreamRng; 4],
    ) -> Result<Self, TurbulenceError> {
        if !(grid_dt_s.is_finite() && grid_dt_s > 0.0) {
            return Err(TurbulenceError::InvalidGridStep(grid_dt_s));
        }
        if let Some(b) = span_m.filter(|b| !(b.is_finite() && *b > 0.0)) {
            return Err(TurbulenceError::InvalidSpan(b));
        }
        let mut rngs = rngs;
        let [ru, rv, rw, rp] = &mut rngs;
        let rate = |k: f64| span_m.map(|b| Rate::new(k * b / PI));
        let u = Channel::new(Shape::longitudinal(form), ru, false, None);
        let v = Channel::new(Shape::transverse(form), rv, true, rate(3.0));
        let w = Channel::new(Shape::transverse(form), rw, true, rate(4.0));
        let p = Channel::new(Shape::first_order(), rp, false, None);
        let sigma_p_per_span = span_m.map_or(f64::NAN, |b| sigma_p_coefficient() / (b * b).cbrt());
        let nan = f64::NAN;
        Ok(Turbulence {
            form,
            span_m,
            grid_dt_s,
            rngs,
            u,
            v,
            w,
            p,
            sigma_p_per_span,
            p_per_m: span_m.map_or(f64::NAN, |b| PI / (4.0 * b)),
            scales: Scales {
                l: [nan; 3],
                inv_l: [nan; 3],
                rho: [nan; 2],
                rho_key: [NO_KEY; 2],
                sigma_p_per_sigma_w: nan,
            },
            started: false,
            exp_uvw: SharedExp::new(),
            exp_p: SharedExp::new(),
        })
    }

    /// The spectral form.
    #[must_use]
    pub fn form(&self) -> TurbulenceForm {
        self.form
    }

    /// The span used for the gust rates, m.
    #[must_use]
    pub fn span_m(&self) -> Option<f64> {
        self.span_m
    }

    /// The grid interval of one step, s.
    #[must_use]
    pub fn grid_dt_s(&self) -> f64 {
        self.grid_dt_s
    }

    /// The [`Scales`] of the 8785C lengths `l`.
    #[inline(never)]
    fn scales(&self, l: [f64; 3]) -> Scales {
        let rho_of = |c: &Channel, l: f64| c.rate.as_ref().map_or(1.0, |r| r.rho(l));
        let rho = [rho_of(&self.v, l[1]), rho_of(&self.w, l[2])];
        Scales {
            l,
            inv_l: l.map(|x| 1.0 / x),
            rho,
            rho_key: rho.map(step_key),
            sigma_p_per_sigma_w: self.sigma_p_per_span / l[2].cbrt(),
        }
    }

    /// Advances the field by one grid interval at the airspeed `airspeed_mps` (m/s, relative to
    /// the mean wind, e.g. at the start of the interval), i.e. over the distance
    /// V · `grid_dt_s`, with the parameters `params` (in the symbols of the generator's form;
    /// they may change from step to step), and returns the new sample, to be held over the
    /// interval. An airspeed ≤ 0 or NaN freezes the field (see the module doc).
    ///
    /// `params` must be valid ([`TurbulenceParams::validate`]; checked in debug builds).
    pub fn step(&mut self, airspeed_mps: f64, params: &TurbulenceParams) -> TurbulenceSample {
        debug_assert!(params.validate().is_ok(), "invalid turbulence parameters {params:?}");
        let l = params.lengths_8785c(self.form);
        if l != self.scales.l {
            self.scales = self.scales(l);
        }
        let sc = &self.scales;
        if !self.started {
            self.v.start_rate(sc.rho[0]);
            self.w.start_rate(sc.rho[1]);
            self.started = true;
        }
        let ds = if airspeed_mps > 0.0 { airspeed_mps * self.grid_dt_s } else { 0.0 };
        if ds > 0.0 {
            let [ru, rv, rw, rp] = &mut self.rngs;
            let [r_u, r_v, r_w] = [ds * sc.inv_l[0], ds * sc.inv_l[1], ds * sc.inv_l[2]];
            if self.form == TurbulenceForm::VonKarman {
                self.u.advance_general(ru, r_u, 1.0);
                self.v.advance_general(rv, r_v, sc.rho[0]);
                self.w.advance_general(rw, r_w, sc.rho[1]);
            } else {
                let rho_r = key_value(sc.rho_key[0]);
                let rho_q = key_value(sc.rho_key[1]);
                self.u.advance_first_order(ru, r_u, &mut self.exp_uvw);
                self.v.advance_double_pole(rv, r_v, rho_r, sc.rho_key[0], &mut self.exp_uvw);
                self.w.advance_double_pole(rw, r_w, rho_q, sc.rho_key[1], &mut self.exp_uvw);
            }
            if self.span_m.is_some() {
                self.p.advance_first_order(rp, ds * self.p_per_m, &mut self.exp_p);
            }
        }
        let (y_u, y_v, y_w) = if self.form == TurbulenceForm::VonKarman {
            (self.u.output(), self.v.output(), self.w.output())
        } else {
            (self.u.output_first_order(), self.v.output_double_pole(), self.w.output_double_pole())
        };
        let mut sample = TurbulenceSample {
            u_mps: params.sigma_u_mps * y_u,
            v_mps: params.sigma_v_mps * y_v,
            w_mps: params.sigma_w_mps * y_w,
            ..TurbulenceSample::default()
        };
        if self.span_m.is_some() {
            sample.p_rps = sc.sigma_p_per_sigma_w * params.sigma_w_mps * self.p.output_first_order();
            sample.q_rps = -params.sigma_w_mps * sc.inv_l[2] * self.w.rate.as_ref().map_or(0.0, |r| r.q);
            sample.r_rps = params.sigma_v_mps * sc.inv_l[1] * self.v.rate.as_ref().map_or(0.0, |r| r.q);
        }
        sample
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::stream;

    const STREAMS: [&str; 4] = ["turbulence:u", "turbulence:v", "turbulence:w", "turbulence:p"];
    const DRYDEN: [TurbulenceForm; 2] = [TurbulenceForm::Dryden8785C, TurbulenceForm::Dryden1797];

    fn streams(seed: u64, run: u64) -> [StreamRng; 4] {
        STREAMS.map(|s| stream(seed, run, s))
    }

    fn generator(form: TurbulenceForm, span_m: Option<f64>, dt_s: f64, seed: u64, run: u64) -> Turbulence {
        Turbulence::new(form, span_m, dt_s, streams(seed, run)).expect("valid generator")
    }

    /// `n` samples at constant airspeed and parameters: u, v, w, and p, q, r if `rates`.
    fn record(
        t: &mut Turbulence,
        v_mps: f64,
        params: &TurbulenceParams,
        n: usize,
        rates: bool,
    ) -> Vec<Vec<f64>> {
        let k = if rates { 6 } else { 3 };
        let mut out: Vec<Vec<f64>> = (0..k).map(|_| Vec::with_capacity(n)).collect();
        for _ in 0..n {
            let s = t.step(v_mps, params);
            let all = [s.u_mps, s.v_mps, s.w_mps, s.p_rps, s.q_rps, s.r_rps];
            for (o, x) in out.iter_mut().zip(all) {
                o.push(x);
            }
        }
        out
    }

    /// The §5.1 reference case of the reference note: h = 100 m, W20 = 15 m/s (V = 50 m/s).
    fn case(form: TurbulenceForm) -> TurbulenceParams {
        low_altitude(form, 15.0, 100.0)
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    fn rel_close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs()
    }

    fn assert_identity(n: usize, p: &Matrix, tol: f64) {
        for (i, row) in p.iter().enumerate().take(n) {
            for (j, x) in row.iter().enumerate().take(n) {
                assert!(close(*x, if i == j { 1.0 } else { 0.0 }, tol), "not the identity: {p:?}");
            }
        }
    }

    // --- statistics helpers ------------------------------------------------------------------

    fn mean_square(x: &[f64]) -> f64 {
        x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64
    }

    /// Sample autocorrelation at `lag` (known zero mean).
    fn acf(x: &[f64], lag: usize) -> f64 {
        let num: f64 = x.iter().zip(&x[lag..]).map(|(a, b)| a * b).sum();
        num / x.iter().map(|v| v * v).sum::<f64>()
    }

    /// Sample correlation coefficient at lag 0 (known zero means).
    fn correlation(x: &[f64], y: &[f64]) -> f64 {
        let xy: f64 = x.iter().zip(y).map(|(a, b)| a * b).sum();
        xy / (x.iter().map(|v| v * v).sum::<f64>() * y.iter().map(|v| v * v).sum::<f64>()).sqrt()
    }

    /// Relative standard error of the mean square of n samples of a zero-mean Gaussian process
    /// whose correlation at a lag of k samples is `rho(k)`: var(σ̂²)/σ⁴ = (2/n) Σ_k ρ_k².
    fn rel_se_ms(rho: impl Fn(f64) -> f64, n: usize, max_lag: usize) -> f64 {
        let s = 1.0 + 2.0 * (1..=max_lag).map(|k| rho(k as f64).powi(2)).sum::<f64>();
        (2.0 * s / n as f64).sqrt()
    }

    /// Standard error of the sample correlation of two independent processes with
    /// correlations `rx` and `ry`: var = (1/n) Σ_k ρx_k ρy_k.
    fn se_cross(rx: impl Fn(f64) -> f64, ry: impl Fn(f64) -> f64, n: usize, max_lag: usize) -> f64 {
        let s = 1.0 + 2.0 * (1..=max_lag).map(|k| rx(k as f64) * ry(k as f64)).sum::<f64>();
        (s / n as f64).sqrt()
    }

    /// Bartlett's standard error of the sample autocorrelation at lag k.
    fn se_acf(rho: impl Fn(f64) -> f64, k: usize, n: usize, max_lag: usize) -> f64 {
        let r = |m: i64| rho(m.unsigned_abs() as f64);
        let (k, max) = (k as i64, max_lag as i64);
        let rk = r(k);
        let s: f64 = (-max..=max)
            .map(|m| {
                r(m).powi(2) + r(m + k) * r(m - k) - 4.0 * rk * r(m) * r(m - k) + 2.0 * rk * rk * r(m).powi(2)
            })
            .sum();
        (s / n as f64).sqrt()
    }

    /// Dryden correlations at the spatial lag ξ for the (8785C) scale length L.
    fn rho_longitudinal(xi: f64, l: f64) -> f64 {
        (-xi / l).exp()
    }

    fn rho_transverse(xi: f64, l: f64) -> f64 {
        (1.0 - xi / (2.0 * l)) * (-xi / l).exp()
    }

    /// ∫₀^∞ f(Ω) dΩ by Ω = scale e^t, trapezoid in t over [−40, 60] (spectrally accurate for
    /// integrands that decay as powers at both ends).
    fn integral(f: impl Fn(f64) -> f64, scale: f64) -> f64 {
        let h = 0.002;
        let n = 50_000;
        let mut s = 0.0;
        for i in 0..=n {
            let o = scale * (-40.0 + h * i as f64).exp();
            let w = if i == 0 || i == n { 0.5 } else { 1.0 };
            s += w * f(o) * o;
        }
        s * h
    }

    /// Welch estimate of the one-sided spatial PSD (per rad/m) of `x` sampled every `ds` m:
    /// Hann windows of `m` samples, no overlap, direct DFT at the bins `bins`
    /// (Ω_j = 2π j / (m ds)). Φ̂ = ds |X|² / (π Σ w²).
    fn welch(x: &[f64], ds: f64, m: usize, bins: &[usize]) -> Vec<f64> {
        let w: Vec<f64> = (0..m).map(|k| 0.5 - 0.5 * (2.0 * PI * k as f64 / m as f64).cos()).collect();
        let sw2: f64 = w.iter().map(|v| v * v).sum();
        let segments = x.len() / m;
        bins.iter()
            .map(|&j| {
                let (c, s): (Vec<f64>, Vec<f64>) = (0..m)
                    .map(|k| {
                        let ph = 2.0 * PI * ((j * k) % m) as f64 / m as f64;
                        (w[k] * ph.cos(), w[k] * ph.sin())
                    })
                    .unzip();
                let mut acc = 0.0;
                for seg in x.chunks_exact(m) {
                    let re: f64 = seg.iter().zip(&c).map(|(a, b)| a * b).sum();
                    let im: f64 = seg.iter().zip(&s).map(|(a, b)| a * b).sum();
                    acc += re * re + im * im;
                }
                acc / segments as f64 * ds / (PI * sw2)
            })
            .collect()
    }

    /// The PSD of a process sampled every `ds`: the aliases Φ(|Ω + 2πk/ds|) summed.
    fn aliased(f: &dyn Fn(f64) -> f64, omega: f64, ds: f64) -> f64 {
        (-4000i32..=4000).map(|k| f((omega + 2.0 * PI * f64::from(k) / ds).abs())).sum()
    }

    /// Compares the Welch PSD of `x` with `model` (the generated spectrum, aliased) at the
    /// dimensionless frequencies `targets` (L Ω), each averaged over the bins j − 4 .. j + 4 in
    /// steps of 2 (j − 2, j, j + 2 near DC), bin j being nearest to the target. The average of
    /// B bins over K segments has a relative standard error 1/√(B K) (bins two apart are
    /// nearly uncorrelated with a Hann window); tolerance 4.5 SE + 1 % (leakage bias). If
    /// `reference` is given, also checks the estimate against it within its own tolerance plus
    /// the statistical one. Returns the worst ratio error.
    fn check_psd(
        label: &str,
        x: &[f64],
        ds: f64,
        l: f64,
        targets: &[f64],
        model: &dyn Fn(f64) -> f64,
        reference: Option<(&dyn Fn(f64) -> f64, f64)>,
    ) -> f64 {
        let m = 2048;
        let mut worst: f64 = 0.0;
        for &t in targets {
            let j = (t * m as f64 * ds / (2.0 * PI * l)).round() as usize;
            assert!(j >= 3, "{label}: target {t} too close to DC");
            let bins: Vec<usize> =
                if j >= 6 { vec![j - 4, j - 2, j, j + 2, j + 4] } else { vec![j - 2, j, j + 2] };
            let nb = bins.len() as f64;
            let tol = 4.5 / (nb * (x.len() / m) as f64).sqrt() + 0.01;
            let omegas: Vec<f64> = bins.iter().map(|&b| 2.0 * PI * b as f64 / (m as f64 * ds)).collect();
            let est: f64 = welch(x, ds, m, &bins).iter().sum::<f64>() / nb;
            let ana: f64 = omegas.iter().map(|&o| aliased(model, o, ds)).sum::<f64>() / nb;
            let ratio = est / ana;
            worst = worst.max((ratio - 1.0).abs());
            assert!(
                (ratio - 1.0).abs() < tol,
                "{label}: LΩ = {t}: estimate/model = {ratio:.4}, tol {tol:.4}"
            );
            if let Some((r, rtol)) = reference {
                let refv: f64 = omegas.iter().map(|&o| aliased(r, o, ds)).sum::<f64>() / nb;
                let ratio = est / refv;
                assert!(
                    (ratio - 1.0).abs() < tol + rtol,
                    "{label}: LΩ = {t}: estimate/reference = {ratio:.4}, tol {:.4}",
                    tol + rtol
                );
            }
        }
        worst
    }

    /// (1/π) |G(jκ)|² of a shape: its spatial PSD per unit σ² and unit L.
    fn shape_psd(shape: &Shape, kappa: f64) -> f64 {
        // Solve (jκ I − A) x = b as the real system [[−A, −κI], [κI, −A]] [xr; xi] = [b; 0].
        let n = shape.n;
        let m = 2 * n;
        let mut a = vec![vec![0.0; m + 1]; m];
        for i in 0..n {
            for j in 0..n {
                a[i][j] = -shape.a[i][j];
                a[n + i][n + j] = -shape.a[i][j];
            }
            a[i][n + i] = -kappa;
            a[n + i][i] = kappa;
            a[i][m] = shape.b[i];
        }
        for col in 0..m {
            let piv = (col..m).max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs())).unwrap();
            a.swap(col, piv);
            for row in 0..m {
                if row != col {
                    let pivot = a[col].clone();
                    let f = a[row][col] / pivot[col];
                    for (x, p) in a[row].iter_mut().zip(&pivot).skip(col) {
                        *x -= f * p;
                    }
                }
            }
        }
        let x: Vec<f64> = (0..m).map(|i| a[i][m] / a[i][i]).collect();
        let re: f64 = (0..n).map(|i| shape.c[i] * x[i]).sum();
        let im: f64 = (0..n).map(|i| shape.c[i] * x[n + i]).sum();
        (re * re + im * im) / PI
    }

    /// Normalised autocorrelation of a shape's output at lags of k steps of r: c Φ(r)^k cᵀ / c cᵀ.
    fn shape_acf(shape: &Shape, r: f64, max_lag: usize) -> Vec<f64> {
        let n = shape.n;
        let (phi, _) = lti_discretise(n, &shape.a, &shape.b, r);
        let var: f64 = shape.c.iter().map(|c| c * c).sum();
        let mut v = shape.c;
        let mut out = vec![1.0];
        for _ in 0..max_lag {
            let mut next = [0.0; NMAX];
            for (i, x) in next.iter_mut().enumerate().take(n) {
                *x = (0..n).map(|k| phi[i][k] * v[k]).sum();
            }
            v = next;
            out.push((0..n).map(|i| shape.c[i] * v[i]).sum::<f64>() / var);
        }
        out
    }

    // --- parameters --------------------------------------------------------------------------

    #[test]
    fn low_altitude_matches_reference_table() {
        // Reference §1.4 (computed): h, L_u, σ_u/σ_w; light/moderate/severe σ_u.
        let rows = [
            (10.0, 67.37, 1.889, [1.457, 2.915, 4.372]),
            (50.0, 202.29, 1.593, [1.230, 2.459, 3.689]),
            (100.0, 262.79, 1.380, [1.065, 2.130, 3.195]),
            (200.0, 298.12, 1.142, [0.882, 1.763, 2.645]),
            (304.8, 304.80, 1.000, [0.772, 1.543, 2.315]),
        ];
        for (h, lu, ratio, sigmas) in rows {
            let p = low_altitude(TurbulenceForm::Dryden8785C, 10.0, h);
            assert!(close(p.length_u_m, lu, 0.005) && p.length_v_m == p.length_u_m, "h {h}: {p:?}");
            assert!(close(p.length_w_m, h, 1e-9), "h {h}: {p:?}");
            assert!(close(p.sigma_u_mps / p.sigma_w_mps, ratio, 5e-4) && p.sigma_v_mps == p.sigma_u_mps);
            for (sev, s) in [Severity::Light, Severity::Moderate, Severity::Severe].into_iter().zip(sigmas) {
                let p = low_altitude(TurbulenceForm::Dryden8785C, sev.w20_mps(), h);
                assert!(close(p.sigma_u_mps, s, 1e-3), "h {h} {sev:?}: {p:?}");
                assert!(close(p.sigma_w_mps, 0.1 * sev.w20_mps(), 1e-12));
            }
            // 1797 symbols: L_v = L_u / 2, L_w = h / 2; von Kármán as 8785C.
            let q = low_altitude(TurbulenceForm::Dryden1797, 10.0, h);
            assert!(q.length_v_m == 0.5 * p.length_u_m && close(q.length_w_m, 0.5 * h, 1e-9));
            assert_eq!(low_altitude(TurbulenceForm::VonKarman, 10.0, h), p);
        }
        // §5.1: W20 = 15 m/s, h = 100 m.
        let p = case(TurbulenceForm::Dryden8785C);
        assert!(close(p.length_u_m, 262.794, 1e-3) && close(p.sigma_w_mps, 1.5, 1e-12));
        assert!(close(p.sigma_u_mps, 2.06997, 1e-5));
        let q = case(TurbulenceForm::Dryden1797);
        assert!(close(q.length_v_m, 131.397, 1e-3) && close(q.length_w_m, 50.0, 1e-9));
        // Clipped at 10 ft and at 1000 ft.
        let at = |h| low_altitude(TurbulenceForm::Dryden8785C, 10.0, h);
        assert_eq!(at(0.0), at(10.0 * FT_M));
        assert_eq!(at(-5.0), at(10.0 * FT_M));
        assert_eq!(at(2000.0), at(1000.0 * FT_M));
        assert!(close(at(10.0 * FT_M).length_w_m, 3.048, 1e-12));
        assert!(at(f64::NAN).length_u_m.is_nan());
    }

    #[test]
    fn high_altitude_matches_exceedance_table() {
        // The table in m/s at its breakpoints (reference §1.4, computed).
        let rows = [
            (Severity::Light, vec![2.012, 2.103, 2.256, 2.042, 1.402, 0.823, 0.122, 0.0]),
            (Severity::Moderate, vec![2.621, 2.926, 3.231, 3.078, 2.438, 2.012, 1.524, 1.280, 0.823, 0.0]),
            (
                Severity::Severe,
                vec![4.755, 5.364, 7.010, 7.193, 6.736, 6.096, 4.877, 4.602, 3.688, 2.408, 1.890, 1.554],
            ),
        ];
        for (sev, sigmas) in rows {
            for (alt_ft, s) in POE_ALT_FT.iter().zip(sigmas) {
                let p = high_altitude(TurbulenceForm::Dryden8785C, sev.exceedance(), alt_ft * FT_M);
                assert!(close(p.sigma_u_mps, s, 5e-4), "{sev:?} {alt_ft} ft: {p:?}");
                assert!(p.sigma_v_mps == p.sigma_u_mps && p.sigma_w_mps == p.sigma_u_mps);
            }
        }
        // Moderate at 3000 m: σ = 9.444 ft/s = 2.8786 m/s, L = 533.4 m.
        let p = high_altitude(TurbulenceForm::Dryden8785C, Exceedance::P1em3, 3000.0);
        assert!(close(p.sigma_w_mps, 2.8786, 1e-4) && close(p.length_u_m, 533.4, 1e-9), "{p:?}");
        assert!(p.length_v_m == p.length_u_m && p.length_w_m == p.length_u_m);
        let q = high_altitude(TurbulenceForm::Dryden1797, Exceedance::P1em3, 3000.0);
        assert!(
            close(q.length_u_m, 533.4, 1e-9)
                && close(q.length_v_m, 266.7, 1e-9)
                && q.length_w_m == q.length_v_m
        );
        let k = high_altitude(TurbulenceForm::VonKarman, Exceedance::P1em3, 3000.0);
        assert!(close(k.length_u_m, 762.0, 1e-9) && k.length_w_m == k.length_u_m);
        // End values held outside 500..80 000 ft.
        let sev = |h_m| high_altitude(TurbulenceForm::Dryden8785C, Exceedance::P1em5, h_m).sigma_w_mps;
        assert_eq!(sev(10.0), sev(500.0 * FT_M));
        assert_eq!(sev(40_000.0), sev(80_000.0 * FT_M));
        assert!(close(sev(40_000.0), 5.1 * FT_M, 1e-12));
        // Row 1 (2e-1) is zero from 7500 ft.
        assert_eq!(high_altitude(TurbulenceForm::Dryden8785C, Exceedance::P2em1, 5000.0).sigma_u_mps, 0.0);
    }

    #[test]
    fn transition_matches_jsbsim_table() {
        // Reference §1.4, moderate (W20 = 30 kt): h ft, L ft, σ m/s.
        let rows = [
            (1000.0, 1000.0, 1.543),
            (1250.0, 1187.5, 1.859),
            (1500.0, 1375.0, 2.204),
            (1750.0, 1562.5, 2.580),
            (2000.0, 1750.0, 2.964),
        ];
        let m = Severity::Moderate;
        for (h_ft, l_ft, s) in rows {
            let p = milspec(TurbulenceForm::Dryden8785C, m.w20_mps(), m.exceedance(), h_ft * FT_M);
            assert!(
                close(p.length_u_m, l_ft * FT_M, 1e-9) && close(p.length_w_m, l_ft * FT_M, 1e-9),
                "{h_ft}: {p:?}"
            );
            assert!(close(p.sigma_u_mps, s, 5e-4) && close(p.sigma_w_mps, s, 5e-4), "{h_ft}: {p:?}");
            let q = milspec(TurbulenceForm::Dryden1797, m.w20_mps(), m.exceedance(), h_ft * FT_M);
            assert!(close(q.length_v_m, 0.5 * p.length_v_m, 1e-9) && q.length_u_m == p.length_u_m);
        }
        // von Kármán ramps to 2500 ft.
        let k = milspec(TurbulenceForm::VonKarman, m.w20_mps(), m.exceedance(), 1500.0 * FT_M);
        assert!(close(k.length_u_m, 1750.0 * FT_M, 1e-9));
        // Continuous at both ends, and equal to the low / high models beyond them.
        for form in [TurbulenceForm::Dryden8785C, TurbulenceForm::Dryden1797, TurbulenceForm::VonKarman] {
            for (edge, eps) in [(LOW_TOP_FT, 1e-6), (HIGH_BOTTOM_FT, 1e-6)] {
                let below = milspec(form, m.w20_mps(), m.exceedance(), (edge - eps) * FT_M);
                let above = milspec(form, m.w20_mps(), m.exceedance(), (edge + eps) * FT_M);
                for (a, b) in [
                    (below.sigma_u_mps, above.sigma_u_mps),
                    (below.sigma_v_mps, above.sigma_v_mps),
                    (below.sigma_w_mps, above.sigma_w_mps),
                    (below.length_u_m, above.length_u_m),
                    (below.length_v_m, above.length_v_m),
                    (below.length_w_m, above.length_w_m),
                ] {
                    assert!(close(a, b, 1e-6), "{form:?} at {edge} ft: {below:?} vs {above:?}");
                }
            }
            assert_eq!(milspec(form, 10.0, Exceedance::P1em3, 100.0), low_altitude(form, 10.0, 100.0));
            assert_eq!(
                milspec(form, 10.0, Exceedance::P1em3, 3000.0),
                high_altitude(form, Exceedance::P1em3, 3000.0)
            );
        }
    }

    #[test]
    fn severity_presets_and_exceedance_rows() {
        assert!(close(Severity::Light.w20_mps(), 7.717, 5e-4));
        assert!(close(Severity::Moderate.w20_mps(), 15.433, 5e-4));
        assert!(close(Severity::Severe.w20_mps(), 23.150, 5e-4));
        assert_eq!(Severity::Light.exceedance(), Exceedance::P1em2);
        assert_eq!(Severity::Moderate.exceedance(), Exceedance::P1em3);
        assert_eq!(Severity::Severe.exceedance(), Exceedance::P1em5);
        for e in Exceedance::ALL {
            assert_eq!(Exceedance::from_probability(e.probability()), Some(e));
        }
        assert_eq!(Exceedance::from_probability(0.2), Some(Exceedance::P2em1));
        assert_eq!(Exceedance::from_probability(1e-3 * (1.0 + 1e-12)), Some(Exceedance::P1em3));
        assert_eq!(Exceedance::from_probability(5e-3), None);
    }

    #[test]
    fn validation_rejects_bad_inputs() {
        let p = case(TurbulenceForm::Dryden8785C);
        assert!(p.validate().is_ok());
        assert!(TurbulenceParams { sigma_u_mps: 0.0, ..p }.validate().is_ok());
        for bad in [
            TurbulenceParams { sigma_v_mps: -1.0, ..p },
            TurbulenceParams { sigma_w_mps: f64::NAN, ..p },
            TurbulenceParams { length_u_m: 0.0, ..p },
            TurbulenceParams { length_w_m: f64::INFINITY, ..p },
        ] {
            assert!(matches!(bad.validate(), Err(TurbulenceError::InvalidParam { .. })), "{bad:?}");
        }
        let f = TurbulenceForm::Dryden8785C;
        for dt in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                Turbulence::new(f, None, dt, streams(1, 0)),
                Err(TurbulenceError::InvalidGridStep(_))
            ));
        }
        for b in [0.0, -2.0, f64::NAN] {
            assert!(matches!(
                Turbulence::new(f, Some(b), 0.01, streams(1, 0)),
                Err(TurbulenceError::InvalidSpan(_))
            ));
        }
    }

    // --- spectra and discretisation ----------------------------------------------------------

    #[test]
    fn psd_functions_match_reference_values_and_integrate_to_variance() {
        // Reference §5.1, temporal one-sided PSD per rad/s at V = 50 m/s: Φ_t(ω) = Φ(ω/V)/V.
        let v = 50.0;
        let rows = [
            (0.0, 14.3368, 7.16842, 1.43239),
            (0.01, 12.9271, 7.73469, 1.45397),
            (0.1, 1.20421, 1.70517, 1.23546),
            (1.0, 0.0131342, 0.0196893, 0.0269276),
        ];
        for form in DRYDEN {
            let p = case(form);
            for (f_hz, pu, pv, pw) in rows {
                let o = 2.0 * PI * f_hz / v;
                assert!(rel_close(psd_u(form, &p, o) / v, pu, 5e-5), "{form:?} {f_hz} Hz u");
                assert!(rel_close(psd_v(form, &p, o) / v, pv, 5e-5), "{form:?} {f_hz} Hz v");
                assert!(rel_close(psd_w(form, &p, o) / v, pw, 5e-5), "{form:?} {f_hz} Hz w");
            }
        }
        // Variance: ∫ Φ dΩ = σ² (von Kármán to the rounding of a = 1.339).
        for (form, tol) in [
            (TurbulenceForm::Dryden8785C, 1e-9),
            (TurbulenceForm::Dryden1797, 1e-9),
            (TurbulenceForm::VonKarman, 3e-4),
        ] {
            let p = case(form);
            let iu = integral(|o| psd_u(form, &p, o), 1.0 / p.length_u_m);
            let iv = integral(|o| psd_v(form, &p, o), 1.0 / p.length_v_m);
            let iw = integral(|o| psd_w(form, &p, o), 1.0 / p.length_w_m);
            assert!(rel_close(iu, p.sigma_u_mps.powi(2), tol), "{form:?} u {iu}");
            assert!(rel_close(iv, p.sigma_v_mps.powi(2), tol), "{form:?} v {iv}");
            assert!(rel_close(iw, p.sigma_w_mps.powi(2), tol), "{form:?} w {iw}");
        }
        // 8785C and 1797 are the same spectra once the lengths are converted (§1.2, §1.4).
        let (a, b) = (case(TurbulenceForm::Dryden8785C), case(TurbulenceForm::Dryden1797));
        for i in 0..200 {
            let o = 1e-5 * 1.08f64.powi(i);
            for (x, y) in [
                (psd_u(TurbulenceForm::Dryden8785C, &a, o), psd_u(TurbulenceForm::Dryden1797, &b, o)),
                (psd_v(TurbulenceForm::Dryden8785C, &a, o), psd_v(TurbulenceForm::Dryden1797, &b, o)),
                (psd_w(TurbulenceForm::Dryden8785C, &a, o), psd_w(TurbulenceForm::Dryden1797, &b, o)),
            ] {
                assert!(rel_close(x, y, 1e-13), "Ω {o}: {x} vs {y}");
            }
        }
        // The filters' spectra equal the analytic Dryden spectra.
        for i in 0..60 {
            let k = 1e-3 * 1.2f64.powi(i);
            assert!(rel_close(PI * shape_psd(&Shape::first_order(), k), 2.0 / (1.0 + k * k), 1e-12));
            let t = (1.0 + 3.0 * k * k) / (1.0 + k * k).powi(2);
            assert!(rel_close(PI * shape_psd(&Shape::double_pole(), k), t, 1e-12));
        }
    }

    /// The double-pole discretisation over r.
    fn dp(r: f64) -> (Matrix, Matrix) {
        Shape::double_pole().discretise(r)
    }

    #[test]
    fn discretisation_matches_reference_values() {
        // u, §5.1, Δt = 0.01 s: a = e^(−VΔt/L_u), b = σ_u √(1 − a²).
        let p = case(TurbulenceForm::Dryden8785C);
        let (phi, l) = Shape::first_order().discretise(50.0 * 0.01 / p.length_u_m);
        assert!(close(phi[0][0], 0.998_099_180, 2e-9));
        assert!(close(p.sigma_u_mps * l[0][0], 0.127_568_4, 5e-7));
        // w, r = 0.005.
        let (phi, l) = dp(0.005);
        let want = [[0.999_987_54, 0.004_975_06], [-0.004_975_06, 0.990_037_42]];
        for i in 0..2 {
            for j in 0..2 {
                assert!(close(phi[i][j], want[i][j], 5e-9), "Φ[{i}][{j}] = {}", phi[i][j]);
            }
        }
        let q = |l: &Matrix| [l[0][0] * l[0][0], l[1][0] * l[0][0], l[1][0] * l[1][0] + l[1][1] * l[1][1]];
        let [q11, q12, q22] = q(&l);
        assert!(
            rel_close(q11, 1.654_217e-7, 1e-6)
                && rel_close(q12, 4.950_249e-5, 1e-6)
                && rel_close(q22, 1.980_116e-2, 1e-6)
        );
        // v, r = 0.00190263.
        let [q11, q12, q22] = q(&dp(0.001_902_63).1);
        assert!(
            rel_close(q11, 9.1572e-9, 1e-4)
                && rel_close(q12, 7.2125e-6, 1e-4)
                && rel_close(q22, 7.58163e-3, 1e-5)
        );
        // No cancellation at tiny r: Q11 = u³/6 − u⁴/8 + …, u = 2r.
        let u: f64 = 2e-6;
        let [q11, _, _] = q(&dp(1e-6).1);
        assert!(rel_close(q11, u.powi(3) / 6.0 - u.powi(4) / 8.0 + u.powi(5) / 20.0, 1e-12));
        // Both branches of Q11 agree at the switch.
        let below = q(&dp(0.05 * (1.0 - 1e-12)).1)[0];
        let above = q(&dp(0.05 * (1.0 + 1e-12)).1)[0];
        assert!(rel_close(below, above, 1e-9));
    }

    #[test]
    fn generic_discretisation_agrees_with_closed_forms() {
        for shape in [Shape::first_order(), Shape::double_pole()] {
            let n = shape.n;
            for r in [1e-7, 1e-4, 0.005, 0.3, 2.0, 20.0, 200.0] {
                let (phi_c, l_c) = shape.discretise(r);
                let q_c = sandwich(n, &l_c, &identity(n));
                let (phi_g, q_g) = lti_discretise(n, &shape.a, &shape.b, r.min(shape.r_cap));
                for i in 0..n {
                    for j in 0..n {
                        assert!(close(phi_g[i][j], phi_c[i][j], 1e-13), "{:?} r {r} Φ[{i}][{j}]", shape.kind);
                        let tol = 1e-10 * q_c[i][j].abs() + 1e-15 * (q_c[i][i] * q_c[j][j]).sqrt();
                        assert!(
                            close(q_g[i][j], q_c[i][j], tol),
                            "{:?} r {r} Q[{i}][{j}]: {} vs {}",
                            shape.kind,
                            q_g[i][j],
                            q_c[i][j]
                        );
                    }
                }
            }
            // Stationary covariance: identity (normalised states).
            assert_identity(n, &lti_stationary(n, &shape.a, &shape.b).0, 1e-12);
        }
    }

    #[test]
    fn rate_update_preserves_the_stationary_covariance() {
        // One joint step of (z, q) from the stationary covariance P must return P:
        // F P Fᵀ + G Gᵀ = P, F = [[Φ_z, 0], [φ_row]], G = [[chol Q_z, 0], [l_row, l_own]].
        let shapes = [
            Shape::double_pole(),
            Shape::transverse(TurbulenceForm::VonKarman),
            Shape::longitudinal(TurbulenceForm::VonKarman),
        ];
        for shape in &shapes {
            let n = shape.n;
            for rho in [0.003, 0.127, 1.0, 12.0] {
                let (m, a, b) = augmented(shape, rho);
                let (p, _) = lti_stationary(m, &a, &b);
                for r in [1e-7, 1e-4, 0.01, 0.3, 3.0, 100.0] {
                    let mut rate = Rate::new(f64::NAN); // the length only sets ρ, given here
                    let (phi_z, l_z) = shape.discretise(r);
                    let c = if shape.kind == Kind::DoublePole && r >= RATE_CLOSED_FORM_MIN_R {
                        dryden_rate_step(
                            r,
                            RateStationary::new(rho),
                            (-r).exp(),
                            &double_pole_step(r, (-r).exp_m1()),
                        )
                    } else {
                        rate.general_step(shape, r, rho, &l_z).clone()
                    };
                    let (mut f, mut g) = (ZERO, ZERO);
                    for i in 0..n {
                        f[i][..n].copy_from_slice(&phi_z[i][..n]);
                        g[i][..n].copy_from_slice(&l_z[i][..n]);
                    }
                    f[n][..m].copy_from_slice(&c.phi_row[..m]);
                    g[n][..n].copy_from_slice(&c.l_row[..n]);
                    g[n][n] = c.l_own;
                    let fpf = sandwich(m, &f, &p);
                    let ggt = sandwich(m, &g, &identity(m));
                    for i in 0..m {
                        for j in 0..m {
                            let scale = (p[i][i] * p[j][j]).sqrt();
                            let err = (fpf[i][j] + ggt[i][j] - p[i][j]).abs() / scale;
                            assert!(err < 1e-9, "{:?} ρ {rho} r {r}: P[{i}][{j}] off by {err:e}", shape.kind);
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn closed_form_rate_step_agrees_with_the_general_discretisation() {
        // The Dryden rate filter's closed forms against Van Loan's integral of the augmented
        // system, on both sides of ρ = 1 (μ = 1/ρ − 1 changes sign) and across the E₂ series.
        let shape = Shape::double_pole();
        for rho in [6e-4, 0.003, 0.127, 0.7, 1.0 - 1e-9, 1.0, 1.0 + 1e-9, 1.9, 12.0] {
            let (m, a, b) = augmented(&shape, rho);
            let (p, _) = lti_stationary(m, &a, &b);
            let (p_zq, p_qq) = dryden_rate_stationary(1.0 / rho);
            let scale = p_qq.sqrt();
            for i in 0..2 {
                assert!(
                    close(p_zq[i], p[i][2], 1e-11 * scale),
                    "ρ {rho}: P[{i}][2] {} vs {}",
                    p_zq[i],
                    p[i][2]
                );
            }
            assert!(rel_close(p_qq, p[2][2], 1e-11), "ρ {rho}: P[2][2] {p_qq} vs {}", p[2][2]);
            for r in
                [RATE_CLOSED_FORM_MIN_R, 3e-4, 0.003, 0.05, 0.3, 0.49 * rho, 0.51 * rho, 2.0, 20.0, 300.0]
            {
                let l_z = shape.discretise(r).1;
                let c = dryden_rate_step(
                    r,
                    RateStationary::new(rho),
                    (-r).exp(),
                    &double_pole_step(r, (-r).exp_m1()),
                );
                let (phi, q) = lti_discretise(m, &a, &b, r);
                for (j, (got, want)) in c.phi_row.iter().zip(&phi[2]).take(m).enumerate() {
                    let tol = 1e-12 * (1.0 + want.abs()).max(scale * 1e-3);
                    assert!(close(*got, *want, tol), "ρ {rho} r {r}: φ[{j}] {got} vs {want}");
                }
                // Q's rate row from the Cholesky rows: Q_zq = l_z l_row, Q_qq = |l_row|² + l_own².
                let q_zq = [l_z[0][0] * c.l_row[0], l_z[1][0] * c.l_row[0] + l_z[1][1] * c.l_row[1]];
                let q_qq = c.l_row[0] * c.l_row[0] + c.l_row[1] * c.l_row[1] + c.l_own * c.l_own;
                let tol = 1e-9 * (q[2][2] * q[0][0].max(q[1][1])).sqrt() + 1e-15 * p_qq;
                for i in 0..2 {
                    assert!(
                        close(q_zq[i], q[i][2], tol),
                        "ρ {rho} r {r}: Q[{i}][2] {} vs {}",
                        q_zq[i],
                        q[i][2]
                    );
                }
                assert!(
                    close(q_qq, q[2][2], 1e-9 * q[2][2] + 1e-15 * p_qq),
                    "ρ {rho} r {r}: Q[2][2] {q_qq} vs {}",
                    q[2][2]
                );
            }
        }
        // E₂ is continuous where its series hands over.
        let (x0, x1) = (0.5 * (1.0 - 1e-12), 0.5 * (1.0 + 1e-12));
        let (a, b) = (e1_e2(x0, (-x0).exp_m1()).1, e1_e2(x1, (-x1).exp_m1()).1);
        assert!(rel_close(a, b, 1e-12), "{a} {b}");
    }

    #[test]
    fn von_karman_filters_are_the_published_rational_forms() {
        let g = |num: &[f64], den: &[f64], k: f64| {
            let ev = |c: &[f64]| {
                let (mut re, mut im) = (0.0, 0.0);
                for (i, x) in c.iter().enumerate() {
                    // (jk)^i
                    let (pr, pi) = match i % 4 {
                        0 => (1.0, 0.0),
                        1 => (0.0, 1.0),
                        2 => (-1.0, 0.0),
                        _ => (0.0, -1.0),
                    };
                    let m = k.powi(i as i32) * x;
                    re += m * pr;
                    im += m * pi;
                }
                re * re + im * im
            };
            ev(num) / ev(den) / PI
        };
        let u = Shape::longitudinal(TurbulenceForm::VonKarman);
        let vw = Shape::transverse(TurbulenceForm::VonKarman);
        let num_u = VK_U_NUM.map(|x| x * 2f64.sqrt());
        for i in 0..50 {
            let k = 1e-3 * 1.3f64.powi(i);
            assert!(rel_close(shape_psd(&u, k), g(&num_u, &VK_U_DEN, k), 1e-10), "u at {k}");
            assert!(rel_close(shape_psd(&vw, k), g(&VK_VW_NUM, &VK_VW_DEN, k), 1e-10), "vw at {k}");
        }
        // Normalised: unit stationary covariance; output variance c·c = 0.9687 (u), 0.9623 (v, w).
        for (shape, var) in [(&u, 0.9687), (&vw, 0.9623)] {
            assert_identity(shape.n, &lti_stationary(shape.n, &shape.a, &shape.b).0, 1e-10);
            let cc: f64 = shape.c.iter().map(|c| c * c).sum();
            assert!(close(cc, var, 5e-5), "{cc}");
            assert!(rel_close(integral(|k| shape_psd(shape, k), 1.0), cc, 1e-8));
        }
        // Accuracy against von Kármán (per unit σ² and L) up to LΩ = 10: −3.3..+2.8 % (u),
        // −4.5..+1.4 % (v, w).
        let p = TurbulenceParams {
            sigma_u_mps: 1.0,
            sigma_v_mps: 1.0,
            sigma_w_mps: 1.0,
            length_u_m: 1.0,
            length_v_m: 1.0,
            length_w_m: 1.0,
        };
        for i in 0..=40 {
            let k = 0.01 * 1.122f64.powi(i * 2);
            if k > 10.0 {
                break;
            }
            let ru = shape_psd(&u, k) / psd_u(TurbulenceForm::VonKarman, &p, k);
            let rv = shape_psd(&vw, k) / psd_v(TurbulenceForm::VonKarman, &p, k);
            assert!((ru - 1.0).abs() < 0.034 && (rv - 1.0).abs() < 0.046, "LΩ {k}: {ru} {rv}");
        }
    }

    // --- statistics of the generated field ---------------------------------------------------

    #[test]
    fn dryden_variance_is_sigma_squared_at_two_steps_and_altitudes() {
        let m = Severity::Moderate;
        let mut seed = 100;
        for form in DRYDEN {
            let low = (case(form), 50.0);
            let high = (milspec(form, m.w20_mps(), m.exceedance(), 3000.0), 150.0);
            for (params, v) in [low, high] {
                let [lu, lv, lw] = params.lengths_8785c(form);
                for dt in [0.2, 2.0] {
                    seed += 1;
                    let n = 500_000;
                    let ds = v * dt;
                    let x = record(&mut generator(form, None, dt, seed, 0), v, &params, n, false);
                    let se = [
                        rel_se_ms(|k| rho_longitudinal(k * ds, lu), n, (40.0 * lu / ds) as usize + 10),
                        rel_se_ms(|k| rho_transverse(k * ds, lv), n, (40.0 * lv / ds) as usize + 10),
                        rel_se_ms(|k| rho_transverse(k * ds, lw), n, (40.0 * lw / ds) as usize + 10),
                    ];
                    let sig = [params.sigma_u_mps, params.sigma_v_mps, params.sigma_w_mps];
                    for axis in 0..3 {
                        let ratio = mean_square(&x[axis]) / sig[axis].powi(2);
                        assert!(
                            (ratio - 1.0).abs() < 4.5 * se[axis],
                            "{form:?} V {v} dt {dt} axis {axis}: var/σ² = {ratio:.4}, SE {:.4}",
                            se[axis]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn autocorrelation_matches_dryden_forms() {
        // §5.1 at V = 50 m/s, Δt = 0.1 s (5 m per step); lags 0.5, 1, 2, 5 s.
        let table = [
            (5, 0.9093, 0.8660, 0.6815),
            (10, 0.8267, 0.7481, 0.4549),
            (20, 0.6835, 0.5535, 0.1839),
            (50, 0.3862, 0.2025, -0.0205),
        ];
        let ds = 5.0;
        for (form, seed, n) in
            [(TurbulenceForm::Dryden8785C, 7, 1_000_000), (TurbulenceForm::Dryden1797, 8, 1_000_000)]
        {
            let p = case(form);
            let [lu, lv, lw] = p.lengths_8785c(form);
            let x = record(&mut generator(form, None, 0.1, seed, 0), 50.0, &p, n, false);
            let rhos: [&dyn Fn(f64) -> f64; 3] =
                [&|k| rho_longitudinal(k * ds, lu), &|k| rho_transverse(k * ds, lv), &|k| {
                    rho_transverse(k * ds, lw)
                }];
            for (lag, ru, rv, rw) in table {
                for (axis, want) in [ru, rv, rw].into_iter().enumerate() {
                    let theory = rhos[axis](lag as f64);
                    assert!(close(theory, want, 6e-5), "table vs theory {theory} {want}");
                    let se = se_acf(rhos[axis], lag, n, 3000);
                    let got = acf(&x[axis], lag);
                    assert!(
                        (got - theory).abs() < 4.5 * se,
                        "{form:?} axis {axis} lag {lag}: {got:.4} vs {theory:.4}, SE {se:.4}"
                    );
                }
            }
            // The transverse zero crossing at ξ = 2 L_w = 200 m (40 steps).
            let se = se_acf(rhos[2], 40, n, 3000);
            assert!(acf(&x[2], 40).abs() < 4.5 * se);
        }
    }

    #[test]
    fn psd_estimates_match_analytic_spectra() {
        // V = 50 m/s, Δt = 0.1 s: 5 m per step (LΩ up to 165 for u, 63 for w at Nyquist);
        // 2^22 samples in 2048 Hann segments of 2048.
        let ds = 5.0;
        let n = 1 << 22;
        for (form, seed) in [(TurbulenceForm::Dryden8785C, 11), (TurbulenceForm::Dryden1797, 12)] {
            let p = case(form);
            let x = record(&mut generator(form, None, 0.1, seed, 0), 50.0, &p, n, false);
            let [lu, lv, lw] = p.lengths_8785c(form);
            let fu = |o: f64| psd_u(form, &p, o);
            let fv = |o: f64| psd_v(form, &p, o);
            let fw = |o: f64| psd_w(form, &p, o);
            check_psd(&format!("{form:?} u"), &x[0], ds, lu, &[1.0, 3.0, 10.0], &fu, None);
            check_psd(&format!("{form:?} v"), &x[1], ds, lv, &[1.0, 3.0, 10.0], &fv, None);
            check_psd(&format!("{form:?} w"), &x[2], ds, lw, &[0.3, 1.0, 3.0, 10.0], &fw, None);
        }
    }

    #[test]
    fn forms_8785c_and_1797_generate_the_same_field() {
        for (h, span) in [(100.0, None), (100.0, Some(10.0)), (3000.0, Some(10.0))] {
            let mut a = generator(TurbulenceForm::Dryden8785C, span, 0.05, 21, 3);
            let mut b = generator(TurbulenceForm::Dryden1797, span, 0.05, 21, 3);
            let m = Severity::Moderate;
            for k in 0..2000 {
                let v = 30.0 + 0.05 * f64::from(k);
                let hk = h + 0.1 * f64::from(k);
                let pa = milspec(TurbulenceForm::Dryden8785C, m.w20_mps(), m.exceedance(), hk);
                let pb = milspec(TurbulenceForm::Dryden1797, m.w20_mps(), m.exceedance(), hk);
                assert_eq!(a.step(v, &pa), b.step(v, &pb), "step {k}");
            }
        }
    }

    #[test]
    fn gust_rates_have_their_analytic_variances() {
        // §5.1 with b = 10 m: σ_p = 0.066439, σ_q = 0.047569, σ_r = 0.049421 rad/s.
        let form = TurbulenceForm::Dryden8785C;
        let p = case(form);
        let b = 10.0;
        let (lq, lr) = (4.0 * b / PI, 3.0 * b / PI);
        let sp = sigma_p_coefficient() * p.sigma_w_mps / (p.length_w_m.cbrt() * (b * b).cbrt());
        assert!(close(sp, 0.066_439, 1e-6) && close(sigma_p_coefficient(), 0.954_26, 1e-5));
        let fq = |o: f64| o * o / (1.0 + (lq * o).powi(2)) * psd_w(form, &p, o);
        let fr = |o: f64| o * o / (1.0 + (lr * o).powi(2)) * psd_v(form, &p, o);
        let vq = integral(fq, 1.0 / p.length_w_m);
        let vr = integral(fr, 1.0 / p.length_v_m);
        assert!(
            close(vq.sqrt(), 0.047_569, 2e-6) && close(vr.sqrt(), 0.049_420, 2e-6),
            "{} {}",
            vq.sqrt(),
            vr.sqrt()
        );
        // Standard errors from Σρ² ≈ (π/ds) ∫Φ² dΩ / σ⁴ (+15 % for the discrete sum).
        let iq = integral(|o| fq(o).powi(2), 1.0 / lq);
        let ir = integral(|o| fr(o).powi(2), 1.0 / lr);
        for (dt, seed) in [(0.01, 31), (0.1, 32)] {
            let n = 1_000_000;
            let ds = 50.0 * dt;
            let x = record(&mut generator(form, Some(b), dt, seed, 0), 50.0, &p, n, true);
            let se_p =
                rel_se_ms(|k| rho_longitudinal(k * ds, 4.0 * b / PI), n, (40.0 * lq / ds) as usize + 10);
            let se_q = 1.15 * (2.0 / n as f64 * PI / ds * iq / (vq * vq)).sqrt();
            let se_r = 1.15 * (2.0 / n as f64 * PI / ds * ir / (vr * vr)).sqrt();
            for (axis, var, se) in [(3, sp * sp, se_p), (4, vq, se_q), (5, vr, se_r)] {
                let ratio = mean_square(&x[axis]) / var;
                assert!(
                    (ratio - 1.0).abs() < 4.5 * se,
                    "dt {dt} axis {axis}: var ratio {ratio:.4}, SE {se:.4}"
                );
            }
            // Signs: q_g = −∂w/∂x, r_g = +∂v/∂x: q anti-correlates with the last increment of w,
            // r correlates with that of v; p is independent of w.
            let dw: Vec<f64> = x[2].windows(2).map(|w| w[1] - w[0]).collect();
            let dv: Vec<f64> = x[1].windows(2).map(|w| w[1] - w[0]).collect();
            let cq = correlation(&x[4][1..], &dw);
            let cr = correlation(&x[5][1..], &dv);
            assert!(cq < -0.1 && cr > 0.1, "dt {dt}: corr(q, Δw) = {cq}, corr(r, Δv) = {cr}");
            assert!(correlation(&x[3], &x[2]).abs() < 0.01);
        }
    }

    #[test]
    fn span_affects_only_the_rates() {
        for form in [TurbulenceForm::Dryden8785C, TurbulenceForm::VonKarman] {
            let mut a = generator(form, None, 0.02, 41, 0);
            let mut b = generator(form, Some(3.0), 0.02, 41, 0);
            for k in 0..3000 {
                let p = milspec(form, 12.0, Exceedance::P1em3, 50.0 + 0.5 * f64::from(k));
                let (sa, sb) = (a.step(60.0, &p), b.step(60.0, &p));
                assert_eq!((sa.u_mps, sa.v_mps, sa.w_mps), (sb.u_mps, sb.v_mps, sb.w_mps));
                assert_eq!((sa.p_rps, sa.q_rps, sa.r_rps), (0.0, 0.0, 0.0));
                assert!(sb.p_rps != 0.0 && sb.q_rps != 0.0 && sb.r_rps != 0.0);
            }
        }
    }

    #[test]
    fn von_karman_variance_psd_and_rates() {
        let form = TurbulenceForm::VonKarman;
        let p = case(form);
        let b = 10.0;
        let ds = 5.0;
        let n = 1 << 21;
        let x = record(&mut generator(form, Some(b), 0.1, 51, 0), 50.0, &p, n, true);
        let su = Shape::longitudinal(form);
        let st = Shape::transverse(form);
        let var_u: f64 = su.c.iter().map(|c| c * c).sum();
        let var_t: f64 = st.c.iter().map(|c| c * c).sum();
        // Variance: the approximation's own (0.9687 σ², 0.9623 σ²), SE from its exact ACF.
        let axes = [
            (&su, var_u, p.sigma_u_mps, p.length_u_m),
            (&st, var_t, p.sigma_v_mps, p.length_v_m),
            (&st, var_t, p.sigma_w_mps, p.length_w_m),
        ];
        for (axis, (shape, var, sigma, l)) in axes.into_iter().enumerate() {
            let max_lag = (60.0 * l / ds) as usize;
            let rho = shape_acf(shape, ds / l, max_lag);
            let se = rel_se_ms(|k| rho[k as usize], n, max_lag);
            let ratio = mean_square(&x[axis]) / (var * sigma * sigma);
            assert!((ratio - 1.0).abs() < 4.5 * se, "axis {axis}: var ratio {ratio:.4}, SE {se:.4}");
            let vs_sigma = mean_square(&x[axis]) / (sigma * sigma);
            assert!((vs_sigma - 1.0).abs() < 0.04 + 4.5 * se, "axis {axis}: var/σ² {vs_sigma:.4}");
            // Lag correlations against the approximation's exact ACF.
            for lag in [5, 20, 50] {
                let se = se_acf(|k| rho[(k as usize).min(max_lag)], lag, n, max_lag);
                let got = acf(&x[axis], lag);
                assert!((got - rho[lag]).abs() < 4.5 * se, "axis {axis} lag {lag}: {got} vs {}", rho[lag]);
            }
        }
        // PSD: against the rational filter's spectrum, and against exact von Kármán within the
        // approximation's error (3.4 % for u, 4.6 % for v, w up to LΩ = 10).
        fn model(shape: &Shape, sigma: f64, l: f64) -> impl Fn(f64) -> f64 + '_ {
            move |o: f64| sigma * sigma * l * shape_psd(shape, l * o)
        }
        let (mu, mv, mw) = (
            model(&su, p.sigma_u_mps, p.length_u_m),
            model(&st, p.sigma_v_mps, p.length_v_m),
            model(&st, p.sigma_w_mps, p.length_w_m),
        );
        let ru = |o: f64| psd_u(form, &p, o);
        let rv = |o: f64| psd_v(form, &p, o);
        let rw = |o: f64| psd_w(form, &p, o);
        check_psd("vK u", &x[0], ds, p.length_u_m, &[1.0, 3.0, 10.0], &mu, Some((&ru, 0.034)));
        check_psd("vK v", &x[1], ds, p.length_v_m, &[1.0, 3.0, 10.0], &mv, Some((&rv, 0.046)));
        check_psd("vK w", &x[2], ds, p.length_w_m, &[0.3, 1.0, 3.0, 10.0], &mw, Some((&rw, 0.046)));
        // Rates: variance of q and r against the integral of the rational spectra.
        let (lq, lr) = (4.0 * b / PI, 3.0 * b / PI);
        let fq = |o: f64| o * o / (1.0 + (lq * o).powi(2)) * mw(o);
        let fr = |o: f64| o * o / (1.0 + (lr * o).powi(2)) * mv(o);
        let vq = integral(fq, 1.0 / p.length_w_m);
        let vr = integral(fr, 1.0 / p.length_v_m);
        let iq = integral(|o| fq(o).powi(2), 1.0 / lq);
        let ir = integral(|o| fr(o).powi(2), 1.0 / lr);
        for (axis, var, i2) in [(4, vq, iq), (5, vr, ir)] {
            let se = 1.15 * (2.0 / n as f64 * PI / ds * i2 / (var * var)).sqrt();
            let ratio = mean_square(&x[axis]) / var;
            assert!((ratio - 1.0).abs() < 4.5 * se, "axis {axis}: var ratio {ratio:.4}, SE {se:.4}");
        }
    }

    #[test]
    fn varying_airspeed_and_altitude_keep_the_statistics() {
        let form = TurbulenceForm::Dryden8785C;
        let p = case(form);
        let [lu, lv, lw] = p.lengths_8785c(form);
        // Airspeed cycling through 20, 200, 50, 120 and 5 m/s at Δt = 0.1 s: 39.5 m per cycle.
        // Sampled once per cycle the field is a stationary series at a spacing of 39.5 m.
        let speeds = [20.0, 200.0, 50.0, 120.0, 5.0];
        let cycle_m = 39.5;
        let mut t = generator(form, None, 0.1, 61, 0);
        let cycles = 200_000;
        let mut x: Vec<Vec<f64>> = (0..3).map(|_| Vec::with_capacity(cycles)).collect();
        let mut all = [0.0; 3];
        for _ in 0..cycles {
            let mut s = TurbulenceSample::default();
            for v in speeds {
                s = t.step(v, &p);
                all[0] += (s.u_mps / p.sigma_u_mps).powi(2);
                all[1] += (s.v_mps / p.sigma_v_mps).powi(2);
                all[2] += (s.w_mps / p.sigma_w_mps).powi(2);
            }
            x[0].push(s.u_mps);
            x[1].push(s.v_mps);
            x[2].push(s.w_mps);
        }
        let rhos: [&dyn Fn(f64) -> f64; 3] = [
            &|k| rho_longitudinal(k * cycle_m, lu),
            &|k| rho_longitudinal(k * cycle_m, lu).max(0.0) * 0.0 + rho_transverse(k * cycle_m, lv),
            &|k| rho_transverse(k * cycle_m, lw),
        ];
        for axis in 0..3 {
            // Over all steps: each step's sample has unit normalised variance; the SE of the
            // per-cycle series bounds that of the 5-times denser one.
            let se = rel_se_ms(rhos[axis], cycles, 400);
            let ratio = all[axis] / (5 * cycles) as f64;
            assert!((ratio - 1.0).abs() < 4.5 * se, "axis {axis}: normalised variance {ratio:.4}");
            for lag in [1, 2, 5] {
                let theory = rhos[axis](lag as f64);
                let se = se_acf(rhos[axis], lag, cycles, 400);
                let got = acf(&x[axis], lag);
                assert!((got - theory).abs() < 4.5 * se, "axis {axis} lag {lag}: {got:.4} vs {theory:.4}");
            }
        }
        // Altitude sweeping 10..300 m and back every 4000 steps at V = 50 m/s: σ and L change at
        // every step; the normalised variance stays 1 (no transients). SE bounded with the
        // largest L of the sweep.
        let mut t = generator(form, None, 0.1, 62, 0);
        let n = 1_000_000;
        let mut acc = [0.0; 3];
        for k in 0..n {
            let h = 10.0 + 290.0 * (0.5 - 0.5 * (2.0 * PI * k as f64 / 4000.0).cos());
            let pk = low_altitude(form, 15.0, h);
            let s = t.step(50.0, &pk);
            acc[0] += (s.u_mps / pk.sigma_u_mps).powi(2);
            acc[1] += (s.v_mps / pk.sigma_v_mps).powi(2);
            acc[2] += (s.w_mps / pk.sigma_w_mps).powi(2);
        }
        let l_max = low_altitude(form, 15.0, 300.0).length_u_m;
        let se_u = rel_se_ms(|k| rho_longitudinal(5.0 * k, l_max), n, 3000);
        let se_t = rel_se_ms(|k| rho_transverse(5.0 * k, l_max), n, 3000);
        for (axis, se) in [(0, se_u), (1, se_t), (2, se_t)] {
            let ratio = acc[axis] / n as f64;
            assert!(
                (ratio - 1.0).abs() < 4.5 * se,
                "sweep axis {axis}: normalised variance {ratio:.4}, SE {se:.4}"
            );
        }
    }

    #[test]
    fn same_streams_same_output_other_runs_uncorrelated() {
        for form in [TurbulenceForm::Dryden8785C, TurbulenceForm::VonKarman] {
            let mut a = generator(form, Some(5.0), 0.05, 71, 4);
            let mut b = generator(form, Some(5.0), 0.05, 71, 4);
            for k in 0..2000 {
                let v = 40.0 + 20.0 * (0.01 * f64::from(k)).sin();
                let p = milspec(form, 10.0, Exceedance::P1em3, 20.0 + f64::from(k));
                let (sa, sb) = (a.step(v, &p), b.step(v, &p));
                assert_eq!(sa, sb, "{form:?} step {k}");
            }
        }
        // Runs 0 and 1 of one seed, and the axes of one run, are uncorrelated.
        let form = TurbulenceForm::Dryden8785C;
        let p = case(form);
        let [lu, lv, lw] = p.lengths_8785c(form);
        let ds = 5.0;
        let n = 500_000;
        let x0 = record(&mut generator(form, None, 0.1, 72, 0), 50.0, &p, n, false);
        let x1 = record(&mut generator(form, None, 0.1, 72, 1), 50.0, &p, n, false);
        let rhos: [&dyn Fn(f64) -> f64; 3] =
            [&|k| rho_longitudinal(k * ds, lu), &|k| rho_transverse(k * ds, lv), &|k| {
                rho_transverse(k * ds, lw)
            }];
        let max_lag = 3000;
        for i in 0..3 {
            let se = se_cross(rhos[i], rhos[i], n, max_lag);
            let c = correlation(&x0[i], &x1[i]);
            assert!(c.abs() < 4.5 * se, "runs 0/1 axis {i}: {c:.4}, SE {se:.4}");
            for j in i + 1..3 {
                let se = se_cross(rhos[i], rhos[j], n, max_lag);
                let c = correlation(&x0[i], &x0[j]);
                assert!(c.abs() < 4.5 * se, "axes {i}/{j}: {c:.4}, SE {se:.4}");
            }
        }
    }

    #[test]
    fn zero_airspeed_freezes_the_field() {
        let form = TurbulenceForm::Dryden8785C;
        let p = case(form);
        let mut a = generator(form, Some(8.0), 0.05, 81, 0);
        let mut b = generator(form, Some(8.0), 0.05, 81, 0);
        let mut last = TurbulenceSample::default();
        for _ in 0..10 {
            last = a.step(50.0, &p);
            assert_eq!(last, b.step(50.0, &p));
        }
        for v in [0.0, -3.0, f64::NAN, 0.0] {
            assert_eq!(a.step(v, &p), last);
        }
        // The frozen state scaled by the current σ.
        let double = TurbulenceParams { sigma_u_mps: 2.0 * p.sigma_u_mps, ..p };
        assert_eq!(a.step(0.0, &double).u_mps, 2.0 * last.u_mps);
        for k in 0..10 {
            assert_eq!(a.step(50.0, &p), b.step(50.0, &p), "after the freeze, step {k}");
        }
        // Rates are defined from the first call even if it does not move.
        let mut c = generator(form, Some(8.0), 0.05, 82, 0);
        let s = c.step(0.0, &p);
        assert!(s.q_rps != 0.0 && s.r_rps != 0.0 && s.p_rps != 0.0);
    }

    #[test]
    fn rounded_steps_are_within_half_a_unit_of_ten_bits() {
        let mut prev = 0;
        for k in 0..200_000 {
            let x = 1e-7 * 1.0002f64.powi(k);
            let key = step_key(x);
            let q = key_value(key);
            assert!(((q - x) / x).abs() <= 2f64.powi(-11), "{x} -> {q}");
            assert!(key >= prev, "keys grow with x");
            prev = key;
            assert_eq!(step_key(q), key, "rounding a rounded value keeps it");
            assert_eq!(quantise(x), q);
        }
        // Carry into the exponent, and values kept as they are.
        assert_eq!(quantise(2.0 - 1e-6), 2.0);
        for x in [0.0, -1.0, f64::INFINITY, f64::NAN] {
            assert!(quantise(x) == x || x.is_nan() && quantise(x).is_nan());
        }
    }

    /// Forgets every memoised discretisation (the next step recomputes them all).
    fn forget(t: &mut Turbulence) {
        for c in [&mut t.u, &mut t.v, &mut t.w, &mut t.p] {
            c.dryden = DrydenStep::UNSET;
            c.cache = Memo::new(c.shape.kind == Kind::General);
            if let Some(r) = c.rate.as_mut() {
                r.stationary.0 = NO_KEY;
                r.cache = Memo::new(true);
            }
        }
        (t.exp_uvw, t.exp_p) = (SharedExp::new(), SharedExp::new());
        t.scales.l = [f64::NAN; 3];
    }

    #[test]
    fn memoised_discretisations_change_nothing() {
        // Through every altitude band, with the airspeed drifting (keys kept and changed) and
        // jumping to a few m/s (the general rate step): the same samples as a generator that
        // recomputes every discretisation at every step.
        for form in [TurbulenceForm::Dryden8785C, TurbulenceForm::Dryden1797, TurbulenceForm::VonKarman] {
            let mut a = generator(form, Some(0.5), 0.01, 95, 0);
            let mut b = generator(form, Some(0.5), 0.01, 95, 0);
            for k in 0..20_000 {
                let kf = f64::from(k);
                let v = if k % 3000 < 50 { 0.5 } else { 250.0 - 0.01 * kf + 0.3 * (0.05 * kf).sin() };
                let h = if k < 10_000 { 1.0 + 0.08 * kf } else { 800.0 - 0.03 * (kf - 10_000.0) };
                let p = milspec(form, 15.0, Exceedance::P1em3, h);
                let sa = a.step(v, &p);
                forget(&mut b);
                assert_eq!(sa, b.step(v, &p), "{form:?} step {k}");
            }
        }
    }

    #[test]
    fn extreme_steps_stay_finite_and_exact() {
        // Tiny and huge distances per step, and a tiny span: finite, unit normalised variance.
        for form in [TurbulenceForm::Dryden8785C, TurbulenceForm::VonKarman] {
            for (v, dt, span) in
                [(1e-3, 1e-3, Some(0.05)), (3000.0, 1.0, Some(0.05)), (300.0, 0.01, Some(50.0))]
            {
                let mut t = generator(form, span, dt, 91, 0);
                let p = low_altitude(form, 15.0, 1.0);
                for _ in 0..2000 {
                    let s = t.step(v, &p);
                    for x in [s.u_mps, s.v_mps, s.w_mps, s.p_rps, s.q_rps, s.r_rps] {
                        assert!(x.is_finite(), "{form:?} V {v} dt {dt}: {s:?}");
                    }
                }
            }
        }
        // At 3000 m per step (r ≫ 1) successive samples are independent with variance σ².
        let p = low_altitude(TurbulenceForm::Dryden8785C, 15.0, 1.0);
        let n = 200_000;
        let x = record(&mut generator(TurbulenceForm::Dryden8785C, None, 1.0, 92, 0), 3000.0, &p, n, false);
        let se = (2.0 / n as f64).sqrt();
        for (axis, s) in [p.sigma_u_mps, p.sigma_v_mps, p.sigma_w_mps].into_iter().enumerate() {
            let ratio = mean_square(&x[axis]) / (s * s);
            assert!((ratio - 1.0).abs() < 4.5 * se, "axis {axis}: {ratio}");
            assert!(acf(&x[axis], 1).abs() < 4.5 / (n as f64).sqrt());
        }
    }

    #[test]
    fn to_ned_rotates_model_axes() {
        let s = TurbulenceSample { u_mps: 1.0, v_mps: 2.0, w_mps: 3.0, ..TurbulenceSample::default() };
        let near = |a: [f64; 3], b: [f64; 3]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12);
        assert!(near(to_ned(&s, 0.0, 0.0), [1.0, 2.0, 3.0]));
        // Heading east: u east, v south.
        assert!(near(to_ned(&s, PI / 2.0, 0.0), [-2.0, 1.0, 3.0]));
        // x-axis straight up: u up (−down), w north, v east.
        assert!(near(to_ned(&s, 0.0, PI / 2.0), [3.0, 2.0, -1.0]));
        // Mean-wind axes of a westerly (from 270°): x toward the east, as super::dir_to_ned.
        let from = 270f64.to_radians();
        let d = super::super::dir_to_ned(from);
        let u_only = TurbulenceSample { u_mps: 1.0, ..TurbulenceSample::default() };
        assert!(near(to_ned(&u_only, from + PI, 0.0), d));
        // A rotation: the norm is kept.
        let r = to_ned(&s, 0.7, -0.3);
        assert!(close(r.iter().map(|x| x * x).sum::<f64>(), 14.0, 1e-12));
    }
}
