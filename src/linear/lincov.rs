//! Linear covariance analysis (LinCov) of the closed-loop 6-DOF aircraft in Dryden turbulence.
//!
//! The aircraft's linear model (x: the 12 states of [`super::system`]) is taken about the
//! **nominal trajectory** (the run without turbulence, with its steady wind and its control
//! law) at nodes every `node_s` seconds, re-linearised at each node (RP-1207's time-varying
//! linear model; a trimmed steady flight simply gives nearly the same model at every node), and
//! held constant between nodes. It is driven by the turbulence components g = (u_g, v_g, w_g,
//! p_g, q_g, r_g) in the turbulence axes of the simulation through the gust matrix
//! G = df/dg ([`super::LinearModel::gust`], central differences of the same model with the
//! sample applied as the simulation applies it). The loop is closed by the run's control law
//! through first-order actuators (d delta' = (c - d delta) / tau) where the law has them: the
//! state feedback c = -K dx plus the PID loops, each output kp e + ki I + kd d with e the
//! deviation of the measurement (and of an outer loop's output in a cascade), I' = e an
//! augmented state when ki != 0, and d = -xi' the derivative on the measurement filtered by
//! xi' = (m - xi) / tau, tau = tau_d + T/2 (the sampled difference lags by half a sample), an
//! augmented state when kd != 0. An airspeed measurement includes the gusts (the gust
//! observation matrix of [`super::LinearModel`]). This is a continuous approximation of the
//! sampled flight computer: its sample-and-hold delay T/2, the actuator rate and position
//! limits and the PID output limits are left out; set-point steps act through the nominal.
//! Canard laws (a [`crate::sim::control::Mixer::Canards`]) are refused.
//!
//! The Dryden shaping filters (MIL-F-8785C forms; the MIL-HDBK-1797 form is the same spectrum)
//! are augmented states in time, for airspeed V and scale lengths L (8785C symbols), tau = L / V,
//! driven by independent unit white noises n (E n(t) n(s) = delta(t - s)):
//!
//! ```text
//! u_g:  u' = -(V/L_u) u + sigma_u sqrt(2 V / L_u) n_u
//! v_g:  G_v(s) = sigma_v sqrt(tau_v) (1 + sqrt(3) tau_v s) / (1 + tau_v s)^2   (w_g alike)
//! r_g:  r' = (v_g' - V r) / L_r,  L_r = 3b/pi   ((1 + L_r d/ds) r_g = dv_g/ds)
//! q_g:  q' = (-w_g' - V q) / L_q, L_q = 4b/pi   ((1 + L_q d/ds) q_g = -dw_g/ds)
//! p_g:  p' = -(V/L_p) p + sigma_p sqrt(2 V / L_p) n_p,  L_p = 4b/pi,
//!       sigma_p = sqrt(0.1) pi (pi/4)^(1/6) sigma_w / (L_w^(1/3) b^(2/3))
//! ```
//!
//! the time-domain forms of the spatial spectra of [`crate::wind::turbulence`] (the same
//! filters the simulation discretises exactly). Intensities and scale lengths follow the
//! nominal's height above ground (MIL low-altitude model, [`crate::wind::turbulence::milspec`])
//! and V its airspeed relative to the mean wind, node by node. The covariance starts with the
//! filters stationary and the aircraft on its nominal (P_x = 0), as the simulation starts.
//!
//! The covariance P of the augmented state z = (x, actuators, filters) obeys the continuous
//! Lyapunov equation P' = F P + P F^T + b b^T, integrated with RK4 at `step_s`. One covariance
//! is propagated per independent noise source (u, v with r_g, w with q_g, p): their variances add
//! to the total. Because r_g is driven by the v noise and q_g by the w noise, the contribution of
//! each of the six components alone (the others' columns of G zeroed) is also propagated; those
//! six do not add up to the total (the v-r and w-q cross terms are missing). "linear" is the
//! response to u_g, v_g, w_g alone: the single-point (no gust gradient) approximation.
//!
//! Units SI; the cross-track deviation is -sin(chi) north + cos(chi) east with chi the launch
//! azimuth. Pure: no files, clocks or printing.

use super::system::{NX, OUTPUTS, ix};
use super::{LinearError, LinearModel, Options, linearize};
use crate::sim::RunInputs;
use crate::sim::control::{ControlLaw, Measure, PidLoop, PidOutput};
use crate::wind::turbulence::{TurbulenceForm, milspec};
use nalgebra::DMatrix;

/// LinCov settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinCovOptions {
    /// Interval between linearisation nodes, s.
    pub node_s: f64,
    /// Integration step of the Lyapunov equation, s.
    pub step_s: f64,
}

impl Default for LinCovOptions {
    fn default() -> Self {
        Self { node_s: 0.25, step_s: 0.01 }
    }
}

/// Names of the propagated sources, in the order of [`LinCov::variances`].
pub const SOURCES: [&str; 12] = [
    "total", "u", "v_with_r", "w_with_q", "p", "u_only", "v_only", "w_only", "p_only", "q_only", "r_only",
    "linear",
];

/// Names of the reported variables: the states ([`super::system::STATES`]), then `crosstrack_m`.
pub const VARIABLES: [&str; NX + 1] = {
    let mut v = [""; NX + 1];
    let mut i = 0;
    while i < NX {
        v[i] = super::system::STATES[i];
        i += 1;
    }
    v[NX] = "crosstrack_m";
    v
};

/// LinCov result: variances of [`VARIABLES`] against time, per source of [`SOURCES`].
#[derive(Debug, Clone, PartialEq)]
pub struct LinCov {
    /// Times, s.
    pub t_s: Vec<f64>,
    /// Variances indexed by source, time, variable: `variances[s][k][v]`.
    pub variances: Vec<Vec<[f64; NX + 1]>>,
    /// End time of the nominal, s.
    pub end_s: f64,
}

impl LinCov {
    /// RMS of `variable` at the last time for `source`.
    #[must_use]
    pub fn final_rms(&self, source: &str, variable: &str) -> Option<f64> {
        let s = SOURCES.iter().position(|n| *n == source)?;
        let v = VARIABLES.iter().position(|n| *n == variable)?;
        self.variances[s].last().map(|row| row[v].max(0.0).sqrt())
    }
}

/// A readable table of the RMS at the end time: rows the sources, columns the lateral states
/// and the cross-track deviation (angles in deg, rates in deg/s).
#[must_use]
pub fn summary(r: &LinCov, scenario: &str) -> String {
    use std::fmt::Write;
    let cols = [
        ("crosstrack_m", "cross-track m", 1.0),
        ("v_mps", "v m/s", 1.0),
        ("phi_rad", "phi deg", 180.0 / std::f64::consts::PI),
        ("psi_rad", "psi deg", 180.0 / std::f64::consts::PI),
        ("p_radps", "p deg/s", 180.0 / std::f64::consts::PI),
        ("r_radps", "r deg/s", 180.0 / std::f64::consts::PI),
        ("alt_m", "alt m", 1.0),
        ("u_mps", "u m/s", 1.0),
    ];
    let mut s = String::new();
    let _ = writeln!(s, "lincov {scenario}: RMS at the end of the nominal, t = {:.3} s", r.end_s);
    let _ = write!(s, "  {:10}", "source");
    for (_, label, _) in cols {
        let _ = write!(s, " {label:>13}");
    }
    let _ = writeln!(s);
    for src in SOURCES {
        let _ = write!(s, "  {src:10}");
        for (v, _, scale) in cols {
            let _ = write!(s, " {:>13.4}", r.final_rms(src, v).unwrap_or(f64::NAN) * scale);
        }
        let _ = writeln!(s);
    }
    s
}

/// Filter state indices within the filter block.
const FU: usize = 0;
const FV: usize = 1; // and FV + 1
const FR: usize = 3;
const FW: usize = 4; // and FW + 1
const FQ: usize = 6;
const FP: usize = 7;
const NF: usize = 8;

/// The filter block (NF x NF), its noise columns (NF x 4: n_u, n_v, n_w, n_p) and output map
/// (6 x NF) at airspeed `v` for the 8785C parameters.
fn filters(
    v: f64,
    sigma: [f64; 3],
    len: [f64; 3],
    span_m: Option<f64>,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let mut a = DMatrix::zeros(NF, NF);
    let mut b = DMatrix::zeros(NF, 4);
    let mut c = DMatrix::zeros(6, NF);
    // u.
    a[(FU, FU)] = -v / len[0];
    b[(FU, 0)] = sigma[0] * (2.0 * v / len[0]).sqrt();
    c[(0, FU)] = 1.0;
    // v, w: z1' = z2, z2' = -z1/tau^2 - 2 z2/tau + n, y = k (z1 + sqrt3 tau z2).
    let s3 = 3f64.sqrt();
    let mut transverse = |i0: usize, out: usize, noise: usize, sig: f64, l: f64| {
        let tau = l / v;
        let k = sig * tau.sqrt() / (tau * tau);
        a[(i0, i0 + 1)] = 1.0;
        a[(i0 + 1, i0)] = -1.0 / (tau * tau);
        a[(i0 + 1, i0 + 1)] = -2.0 / tau;
        b[(i0 + 1, noise)] = 1.0;
        c[(out, i0)] = k;
        c[(out, i0 + 1)] = k * s3 * tau;
        // y' = k (z2 + sqrt3 tau z2') = k (z2 + sqrt3 tau (-z1/tau^2 - 2 z2/tau + n)).
        let dy_dz = [-k * s3 / tau, k * (1.0 - 2.0 * s3)];
        (dy_dz, k * s3 * tau)
    };
    let (dv, nv) = transverse(FV, 1, 1, sigma[1], len[1]);
    let (dw, nw) = transverse(FW, 2, 2, sigma[2], len[2]);
    if let Some(span) = span_m {
        let pi = std::f64::consts::PI;
        // r_g' = (v_g' - V r_g) / L_r.
        let lr = 3.0 * span / pi;
        a[(FR, FR)] = -v / lr;
        a[(FR, FV)] = dv[0] / lr;
        a[(FR, FV + 1)] = dv[1] / lr;
        b[(FR, 1)] = nv / lr;
        c[(5, FR)] = 1.0;
        // q_g' = (-w_g' - V q_g) / L_q.
        let lq = 4.0 * span / pi;
        a[(FQ, FQ)] = -v / lq;
        a[(FQ, FW)] = -dw[0] / lq;
        a[(FQ, FW + 1)] = -dw[1] / lq;
        b[(FQ, 2)] = -nw / lq;
        c[(4, FQ)] = 1.0;
        // p_g: first order, scale L_p = 4b/pi.
        let lp = 4.0 * span / pi;
        let sigma_p = 0.1f64.sqrt() * pi * (pi / 4.0).powf(1.0 / 6.0) * sigma[2]
            / (len[2].cbrt() * span.powf(2.0 / 3.0));
        a[(FP, FP)] = -v / lp;
        b[(FP, 3)] = sigma_p * (2.0 * v / lp).sqrt();
        c[(3, FP)] = 1.0;
    } else {
        for i in [FR, FQ, FP] {
            a[(i, i)] = -1.0;
        }
    }
    (a, b, c)
}

/// Stationary covariance of x' = A x + B n (A stable): solves A P + P A^T + B B^T = 0 by the
/// Kronecker form.
fn stationary(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let eye = DMatrix::<f64>::identity(n, n);
    let m = eye.kronecker(a) + a.kronecker(&eye);
    let q = b * b.transpose();
    let rhs = -DMatrix::from_column_slice(n * n, 1, q.as_slice());
    let sol = m.lu().solve(&rhs).unwrap_or_else(|| DMatrix::zeros(n * n, 1));
    let p = DMatrix::from_column_slice(n, n, sol.as_slice());
    (&p + p.transpose()) * 0.5
}

/// The source definitions: (noise columns used, gust components fed to the aircraft).
fn source_masks() -> [([bool; 4], [bool; 6]); 12] {
    const ALL: [bool; 6] = [true; 6];
    let only = |k: usize| {
        let mut m = [false; 6];
        m[k] = true;
        m
    };
    [
        ([true; 4], ALL),
        ([true, false, false, false], ALL),
        ([false, true, false, false], ALL),
        ([false, false, true, false], ALL),
        ([false, false, false, true], ALL),
        ([true, false, false, false], only(0)),
        ([false, true, false, false], only(1)),
        ([false, false, true, false], only(2)),
        ([false, false, false, true], only(3)),
        ([false, false, true, false], only(4)),
        ([false, true, false, false], only(5)),
        ([true, true, true, false], [true, true, true, false, false, false]),
    ]
}

/// The layout and the linearised flight computer of the augmented state
/// z = (x, actuator positions, PID integrals, PID derivative filters, shaping filters).
struct ClosedLoop {
    /// State feedback gains, rows the channels.
    k_gain: [[f64; NX]; 4],
    /// (channel, time constant) of each lagging actuator, in z order.
    acts: Vec<(usize, f64)>,
    /// The PID loops.
    pids: Vec<PidLoop>,
    /// z index of each loop's integral (loops with ki != 0).
    integral: Vec<Option<usize>>,
    /// z index and time constant of each loop's derivative filter (loops with kd != 0).
    filter: Vec<Option<(usize, f64)>>,
    /// First shaping-filter index.
    filters: usize,
    /// Size of z.
    n: usize,
}

impl ClosedLoop {
    fn new(law: Option<&ControlLaw>) -> Self {
        let k_gain = law.map_or([[0.0; NX]; 4], ControlLaw::gain_matrix);
        let acts: Vec<(usize, f64)> = law
            .map(|l| {
                l.actuators
                    .iter()
                    .enumerate()
                    .filter_map(|(i, a)| {
                        a.filter(|a| a.time_constant_s > 0.0).map(|a| (i, a.time_constant_s))
                    })
                    .collect()
            })
            .unwrap_or_default();
        let pids = law.map(|l| l.pids.clone()).unwrap_or_default();
        let sample_s = law.map_or(0.0, |l| l.sample_s);
        let mut next = NX + acts.len();
        let integral = pids
            .iter()
            .map(|p| {
                (p.ki != 0.0).then(|| {
                    next += 1;
                    next - 1
                })
            })
            .collect();
        // The sampled derivative -(m_k - m_k-1) / T lags by T / 2: the continuous filter's
        // time constant is tau_d + T / 2.
        let filter = pids
            .iter()
            .map(|p| {
                (p.kd != 0.0).then(|| {
                    next += 1;
                    (next - 1, p.derivative_filter_s + 0.5 * sample_s)
                })
            })
            .collect();
        Self { k_gain, acts, pids, integral, filter, filters: next, n: next + NF }
    }

    /// The closed-loop matrix F of z' = F z + (noise) about the linear model `lm`, with the
    /// shaping filters (`af`, output map `cf`) feeding the gust components `comps` to the
    /// aircraft's dynamics and to its airspeed measurement.
    fn matrix(
        &self,
        lm: &LinearModel,
        af: &DMatrix<f64>,
        cf: &DMatrix<f64>,
        comps: &[bool; 6],
    ) -> DMatrix<f64> {
        let n = self.n;
        let off = self.filters;
        // The gust components as rows over z.
        let gust_rows =
            DMatrix::from_fn(6, n, |g, j| if comps[g] && j >= off { cf[(g, j - off)] } else { 0.0 });
        let airspeed = OUTPUTS.iter().position(|o| *o == "airspeed_mps").expect("an airspeed output");
        let measure = |m: Measure| -> DMatrix<f64> {
            let mut row = DMatrix::zeros(1, n);
            match m {
                Measure::State(i) => row[(0, i)] = 1.0,
                Measure::Airspeed => {
                    for j in 0..NX {
                        row[(0, j)] = lm.c[(airspeed, j)];
                    }
                    for g in 0..6 {
                        row += gust_rows.row(g) * lm.gust_outputs[(airspeed, g)];
                    }
                }
            }
            row
        };
        let mut f = DMatrix::zeros(n, n);
        // Channel commands: -K dx plus the PID outputs (set points fixed: deviations only).
        let mut cmd = DMatrix::zeros(4, n);
        for (ch, krow) in self.k_gain.iter().enumerate() {
            for j in 0..NX {
                cmd[(ch, j)] = -krow[j];
            }
        }
        let mut extra: Vec<DMatrix<f64>> = vec![DMatrix::zeros(1, n); self.pids.len()];
        for (j, p) in self.pids.iter().enumerate() {
            let m = measure(p.measure);
            let e = &extra[j] - &m;
            let mut out = &e * p.kp;
            if let Some(i) = self.integral[j] {
                out[(0, i)] += p.ki;
                f.row_mut(i).copy_from(&e);
            }
            if let Some((xi, tau)) = self.filter[j] {
                // xi' = (m - xi) / tau; the derivative on the measurement is -xi'.
                let mut rate = &m / tau;
                rate[(0, xi)] -= 1.0 / tau;
                out -= &rate * p.kd;
                f.row_mut(xi).copy_from(&rate);
            }
            match p.output {
                PidOutput::Channel(ch) => {
                    let row = cmd.row(ch) + &out;
                    cmd.row_mut(ch).copy_from(&row);
                }
                PidOutput::Loop(l) => extra[l] += &out,
            }
        }
        // The aircraft: A, the controls (through their actuators or directly), the gusts.
        for i in 0..NX {
            for j in 0..NX {
                f[(i, j)] = lm.a[(i, j)];
            }
        }
        for ch in 0..4 {
            match self.acts.iter().position(|(c, _)| *c == ch) {
                Some(k) => {
                    let (col, tau) = (NX + k, self.acts[k].1);
                    for i in 0..NX {
                        f[(i, col)] += lm.b[(i, ch)];
                    }
                    let row = cmd.row(ch) / tau;
                    f.row_mut(col).copy_from(&row);
                    f[(col, col)] -= 1.0 / tau;
                }
                None => {
                    for i in 0..NX {
                        let row = f.row(i) + cmd.row(ch) * lm.b[(i, ch)];
                        f.row_mut(i).copy_from(&row);
                    }
                }
            }
        }
        for i in 0..NX {
            for g in 0..6 {
                let row = f.row(i) + gust_rows.row(g) * lm.gust[(i, g)];
                f.row_mut(i).copy_from(&row);
            }
        }
        for i in 0..NF {
            for j in 0..NF {
                f[(off + i, off + j)] = af[(i, j)];
            }
        }
        f
    }
}

/// The LinCov analysis of the run `inp` (its turbulence, steady wind and control law).
pub fn lincov(inp: &RunInputs, opts: &LinCovOptions) -> Result<LinCov, LinearError> {
    let turb = inp
        .wind
        .turbulence
        .ok_or_else(|| LinearError("lincov needs a wind scenario with turbulence".into()))?;
    let form = turb.form;
    if !matches!(form, TurbulenceForm::Dryden8785C | TurbulenceForm::Dryden1797) {
        return Err(LinearError("lincov supports the Dryden turbulence forms only".into()));
    }
    let law = inp.control.clone();
    if law.as_ref().is_some_and(|l| l.mixer != crate::sim::control::Mixer::Direct) {
        return Err(LinearError("lincov supports aircraft control laws only (not canard mixing)".into()));
    }
    if !(opts.node_s > 0.0 && opts.step_s > 0.0 && opts.step_s <= opts.node_s) {
        return Err(LinearError("lincov needs 0 < step_s <= node_s".into()));
    }
    // The nominal's end (its termination event), without turbulence.
    let mut nom = inp.clone();
    nom.wind.turbulence = None;
    nom.trajectory_every_s = None;
    let end = crate::sim::simulate(&nom).map_err(|e| LinearError(format!("the nominal fails: {e}")))?;
    let end_s = end.summary.flight_time_s;

    let loop_ = ClosedLoop::new(law.as_ref());
    let n = loop_.n;
    let masks = source_masks();
    let az = inp.launch.azimuth_rad;
    let (sa, ca) = az.sin_cos();

    let mut p: Vec<DMatrix<f64>> = Vec::new();
    let mut t_s = Vec::new();
    let mut variances: Vec<Vec<[f64; NX + 1]>> = vec![Vec::new(); masks.len()];
    let record = |p: &[DMatrix<f64>], variances: &mut Vec<Vec<[f64; NX + 1]>>| {
        for (s, ps) in p.iter().enumerate() {
            let mut row = [0.0; NX + 1];
            for (i, r) in row.iter_mut().enumerate().take(NX) {
                *r = ps[(i, i)];
            }
            let (nn, ee, ne) =
                (ps[(ix::NORTH, ix::NORTH)], ps[(ix::EAST, ix::EAST)], ps[(ix::NORTH, ix::EAST)]);
            row[NX] = sa * sa * nn + ca * ca * ee - 2.0 * sa * ca * ne;
            variances[s].push(row);
        }
    };
    let mut t = 0.0;
    loop {
        let node_t = t;
        let lm = linearize(inp, &Options { time_s: Some(node_t), sensor_m: None })?;
        let speed = lm.y0[2 * NX + 2];
        let agl = lm.x0[ix::ALT] - inp.launch.ground_alt_m;
        let params = milspec(form, turb.w20_mps, turb.exceedance, agl.max(0.0));
        let mut len = [params.length_u_m, params.length_v_m, params.length_w_m];
        if form == TurbulenceForm::Dryden1797 {
            len[1] *= 2.0;
            len[2] *= 2.0;
        }
        let sigma = [params.sigma_u_mps, params.sigma_v_mps, params.sigma_w_mps];
        let (af, bf, cf) = filters(speed, sigma, len, turb.span_m);
        let off = loop_.filters;
        let systems: Vec<(DMatrix<f64>, DMatrix<f64>)> = masks
            .iter()
            .map(|(noise, comps)| {
                let f = loop_.matrix(&lm, &af, &cf, comps);
                let mut bq = DMatrix::zeros(n, n);
                for (k, on) in noise.iter().enumerate() {
                    if *on {
                        let col =
                            DMatrix::from_fn(n, 1, |i, _| if i >= off { bf[(i - off, k)] } else { 0.0 });
                        bq += &col * col.transpose();
                    }
                }
                (f, bq)
            })
            .collect();
        if p.is_empty() {
            // Stationary filters, the aircraft on its nominal.
            for (noise, _) in &masks {
                let mut bsel = bf.clone();
                for (k, on) in noise.iter().enumerate() {
                    if !on {
                        bsel.column_mut(k).fill(0.0);
                    }
                }
                let pf = stationary(&af, &bsel);
                let mut p0 = DMatrix::zeros(n, n);
                for i in 0..NF {
                    for j in 0..NF {
                        p0[(off + i, off + j)] = pf[(i, j)];
                    }
                }
                p.push(p0);
            }
            t_s.push(0.0);
            record(&p, &mut variances);
        }
        let node_end = (node_t + opts.node_s).min(end_s);
        while t < node_end - 1e-12 {
            let h = opts.step_s.min(node_end - t);
            for (ps, (f, q)) in p.iter_mut().zip(&systems) {
                let deriv = |pp: &DMatrix<f64>| {
                    let fp = f * pp;
                    &fp + fp.transpose() + q
                };
                let k1 = deriv(ps);
                let k2 = deriv(&(&*ps + &k1 * (0.5 * h)));
                let k3 = deriv(&(&*ps + &k2 * (0.5 * h)));
                let k4 = deriv(&(&*ps + &k3 * h));
                *ps += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
            }
            t += h;
            t_s.push(t);
            record(&p, &mut variances);
        }
        if t >= end_s - 1e-12 {
            break;
        }
    }
    Ok(LinCov { t_s, variances, end_s })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shaping_filters_have_the_dryden_variances_and_rate_variance() {
        let (v, b) = (40.0, 19.8);
        let sigma = [1.2, 1.1, 0.9];
        let len = [200.0, 200.0, 90.0];
        let (a, bn, c) = filters(v, sigma, len, Some(b));
        let p = stationary(&a, &bn);
        let y = &c * &p * c.transpose();
        for k in 0..3 {
            assert!((y[(k, k)].sqrt() - sigma[k]).abs() < 1e-9 * sigma[k], "{k}: {}", y[(k, k)].sqrt());
        }
        let pi = std::f64::consts::PI;
        let sigma_p = 0.95426 * sigma[2] / (len[2].cbrt() * b.powf(2.0 / 3.0));
        assert!((y[(3, 3)].sqrt() - sigma_p).abs() < 1e-4 * sigma_p);
        // q_g: variance of the filtered gradient, integral of Omega^2 / (1 + (L_q Omega)^2) Phi_w.
        let lq = 4.0 * b / pi;
        let phi_w = |om: f64| {
            let x = len[2] * om;
            sigma[2] * sigma[2] * len[2] / pi * (1.0 + 3.0 * x * x) / (1.0 + x * x).powi(2)
        };
        let n = 400_000;
        let top = 50.0;
        let dq: f64 = (0..n)
            .map(|i| {
                let om = (i as f64 + 0.5) * top / n as f64;
                om * om / (1.0 + (lq * om).powi(2)) * phi_w(om)
            })
            .sum::<f64>()
            * top
            / n as f64;
        assert!((y[(4, 4)] - dq).abs() < 1e-3 * dq, "{} vs {dq}", y[(4, 4)]);
    }
}
