//! Small fixed-size linear algebra for the rigid-body models: 3-vectors, 3x3 matrices and unit
//! quaternions, as plain arrays (no allocation, no generic machinery in the hot loop).
//!
//! Conventions (Stevens, Lewis and Johnson, *Aircraft Control and Simulation*, 3rd ed., §1.3
//! and §1.8; NASA RP-1207 §2):
//! - a direction cosine matrix `c_b_a` maps components in frame A to components in frame B:
//!   `v_b = c_b_a * v_a`; `c_a_b = c_b_a^T`;
//! - a quaternion `[q0, q1, q2, q3]` (scalar first) represents the same rotation from A to B;
//!   its DCM is [`quat::dcm`];
//! - Euler angles are the aerospace 3-2-1 sequence (yaw psi about z, then pitch theta about
//!   the new y, then roll phi about the new x), in radians, of frame B relative to frame A;
//! - the kinematic equation is `q_dot = 1/2 q (x) (0, omega_b)` with `omega_b` the angular
//!   velocity of B relative to A in B components.

/// A 3-vector.
pub type Vec3 = [f64; 3];

/// A 3x3 matrix, row-major: `m[row][col]`.
pub type Mat3 = [[f64; 3]; 3];

/// The 3x3 identity.
pub const IDENTITY: Mat3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// a + b.
#[inline]
#[must_use]
pub fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// a - b.
#[inline]
#[must_use]
pub fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// s a.
#[inline]
#[must_use]
pub fn scale(a: Vec3, s: f64) -> Vec3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// a . b.
#[inline]
#[must_use]
pub fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// a x b.
#[inline]
#[must_use]
pub fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// |a|.
#[inline]
#[must_use]
pub fn norm(a: Vec3) -> f64 {
    dot(a, a).sqrt()
}

/// m v.
#[inline]
#[must_use]
pub fn mul_vec(m: &Mat3, v: Vec3) -> Vec3 {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}

/// m^T v.
#[inline]
#[must_use]
pub fn mul_t_vec(m: &Mat3, v: Vec3) -> Vec3 {
    [
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    ]
}

/// a b.
#[must_use]
pub fn mul(a: &Mat3, b: &Mat3) -> Mat3 {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j])
    })
}

/// m^T.
#[must_use]
pub fn transpose(m: &Mat3) -> Mat3 {
    std::array::from_fn(|i| std::array::from_fn(|j| m[j][i]))
}

/// Inverse of a symmetric positive-definite (or any invertible) 3x3 matrix by cofactors, or
/// `None` when it is singular to working precision.
#[must_use]
pub fn inverse(m: &Mat3) -> Option<Mat3> {
    let c = |i: usize, j: usize| {
        let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
        let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
        m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1]
    };
    let det = m[0][0] * c(0, 0) + m[0][1] * c(0, 1) + m[0][2] * c(0, 2);
    let scale_m = m.iter().flatten().fold(0.0_f64, |a, v| a.max(v.abs()));
    if !det.is_finite() || det.abs() <= 1e-14 * scale_m.powi(3) {
        return None;
    }
    // inverse = adjugate / det, adjugate = cofactor^T.
    Some(std::array::from_fn(|i| std::array::from_fn(|j| c(j, i) / det)))
}

/// A unit quaternion, scalar first, for the rotation from frame A to frame B.
pub type Quat = [f64; 4];

/// Quaternion helpers.
pub mod quat {
    use super::{Mat3, Quat, Vec3};

    /// Quaternion of the 3-2-1 Euler angles (yaw, pitch, roll) of B relative to A, rad.
    #[must_use]
    pub fn from_euler321(yaw: f64, pitch: f64, roll: f64) -> Quat {
        let (sy, cy) = (0.5 * yaw).sin_cos();
        let (sp, cp) = (0.5 * pitch).sin_cos();
        let (sr, cr) = (0.5 * roll).sin_cos();
        [
            cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
        ]
    }

    /// Direction cosine matrix c_b_a of the quaternion (which need not be exactly unit: the
    /// matrix is that of the normalised quaternion).
    #[must_use]
    pub fn dcm(q: &Quat) -> Mat3 {
        let [q0, q1, q2, q3] = *q;
        let n = q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3;
        let s = 2.0 / n;
        [
            [1.0 - s * (q2 * q2 + q3 * q3), s * (q1 * q2 + q0 * q3), s * (q1 * q3 - q0 * q2)],
            [s * (q1 * q2 - q0 * q3), 1.0 - s * (q1 * q1 + q3 * q3), s * (q2 * q3 + q0 * q1)],
            [s * (q1 * q3 + q0 * q2), s * (q2 * q3 - q0 * q1), 1.0 - s * (q1 * q1 + q2 * q2)],
        ]
    }

    /// Quaternion of a direction cosine matrix c_b_a (Shepperd's method), with q0 >= 0.
    #[must_use]
    pub fn from_dcm(c: &Mat3) -> Quat {
        let tr = c[0][0] + c[1][1] + c[2][2];
        let cand = [tr, c[0][0], c[1][1], c[2][2]];
        let mut k = 0;
        for i in 1..4 {
            if cand[i] > cand[k] {
                k = i;
            }
        }
        let q = match k {
            0 => {
                let s = 2.0 * (1.0 + tr).sqrt();
                [0.25 * s, (c[1][2] - c[2][1]) / s, (c[2][0] - c[0][2]) / s, (c[0][1] - c[1][0]) / s]
            }
            1 => {
                let s = 2.0 * (1.0 + 2.0 * c[0][0] - tr).sqrt();
                [(c[1][2] - c[2][1]) / s, 0.25 * s, (c[0][1] + c[1][0]) / s, (c[2][0] + c[0][2]) / s]
            }
            2 => {
                let s = 2.0 * (1.0 + 2.0 * c[1][1] - tr).sqrt();
                [(c[2][0] - c[0][2]) / s, (c[0][1] + c[1][0]) / s, 0.25 * s, (c[1][2] + c[2][1]) / s]
            }
            _ => {
                let s = 2.0 * (1.0 + 2.0 * c[2][2] - tr).sqrt();
                [(c[0][1] - c[1][0]) / s, (c[2][0] + c[0][2]) / s, (c[1][2] + c[2][1]) / s, 0.25 * s]
            }
        };
        if q[0] < 0.0 { [-q[0], -q[1], -q[2], -q[3]] } else { q }
    }

    /// 3-2-1 Euler angles (yaw, pitch, roll), rad, of a direction cosine matrix c_b_a. Yaw and
    /// roll are in (-pi, pi], pitch in [-pi/2, pi/2].
    #[must_use]
    pub fn euler321_of_dcm(c: &Mat3) -> (f64, f64, f64) {
        let pitch = (-c[0][2]).clamp(-1.0, 1.0).asin();
        (c[0][1].atan2(c[0][0]), pitch, c[1][2].atan2(c[2][2]))
    }

    /// Time derivative of `q` for the angular velocity `w_b` of B relative to A in B axes.
    #[inline]
    #[must_use]
    pub fn derivative(q: &Quat, w_b: Vec3) -> Quat {
        let [q0, q1, q2, q3] = *q;
        let [p, r_q, r] = w_b;
        [
            -0.5 * (p * q1 + r_q * q2 + r * q3),
            0.5 * (p * q0 + r * q2 - r_q * q3),
            0.5 * (r_q * q0 - r * q1 + p * q3),
            0.5 * (r * q0 + r_q * q1 - p * q2),
        ]
    }

    /// `q` scaled to unit norm.
    #[must_use]
    pub fn normalized(q: &Quat) -> Quat {
        let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
        [q[0] / n, q[1] / n, q[2] / n, q[3] / n]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &Mat3, b: &Mat3, tol: f64) -> bool {
        a.iter().flatten().zip(b.iter().flatten()).all(|(x, y)| (x - y).abs() < tol)
    }

    /// Rotation about one axis by `a`: the frame rotation matrix of Stevens and Lewis eq. 1.3-4.
    fn axis(k: usize, a: f64) -> Mat3 {
        let (s, c) = a.sin_cos();
        match k {
            0 => [[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]],
            1 => [[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]],
            _ => [[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]],
        }
    }

    #[test]
    fn euler_quaternion_and_dcm_agree() {
        let (y, p, r) = (2.1, -0.4, 0.7);
        let want = mul(&axis(0, r), &mul(&axis(1, p), &axis(2, y)));
        let q = quat::from_euler321(y, p, r);
        assert!(close(&quat::dcm(&q), &want, 1e-15));
        let (y2, p2, r2) = quat::euler321_of_dcm(&want);
        assert!((y2 - y).abs() < 1e-14 && (p2 - p).abs() < 1e-14 && (r2 - r).abs() < 1e-14);
        let q2 = quat::from_dcm(&want);
        assert!(q.iter().zip(q2).all(|(a, b)| (a - b).abs() < 1e-15));
        // Body x axis in A: first row of c_b_a.
        let x_a = mul_t_vec(&want, [1.0, 0.0, 0.0]);
        assert!((x_a[2] + p.sin()).abs() < 1e-15, "pitch up raises the nose (z down)");
    }

    #[test]
    fn quaternion_derivative_is_rotation_at_constant_rate() {
        // Integrate q_dot for a constant body rate about z; the result is a yaw rotation.
        let w = [0.0, 0.0, 0.3];
        let mut q = [1.0, 0.0, 0.0, 0.0];
        let h = 1e-3;
        for _ in 0..1000 {
            let f = |q: &Quat| quat::derivative(q, w);
            let k1 = f(&q);
            let k2 = f(&std::array::from_fn(|i| q[i] + 0.5 * h * k1[i]));
            let k3 = f(&std::array::from_fn(|i| q[i] + 0.5 * h * k2[i]));
            let k4 = f(&std::array::from_fn(|i| q[i] + h * k3[i]));
            q = std::array::from_fn(|i| q[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        }
        let (y, p, r) = quat::euler321_of_dcm(&quat::dcm(&q));
        assert!((y - 0.3).abs() < 1e-12 && p.abs() < 1e-14 && r.abs() < 1e-14);
    }

    #[test]
    fn inverse_and_products() {
        let m = [[2.0, 0.1, -0.3], [0.1, 3.0, 0.2], [-0.3, 0.2, 4.0]];
        let inv = inverse(&m).unwrap();
        assert!(close(&mul(&m, &inv), &IDENTITY, 1e-15));
        assert!(inverse(&[[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 0.0, 1.0]]).is_none());
        let v = [1.0, -2.0, 0.5];
        assert_eq!(mul_t_vec(&m, v), mul_vec(&transpose(&m), v));
        assert_eq!(cross([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]), [0.0, 0.0, 1.0]);
    }
}
