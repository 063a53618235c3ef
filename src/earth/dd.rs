//! Double-double arithmetic (an unevaluated sum `hi + lo` of two f64, about 106 bits), used
//! where a geodetic height must be resolved below the f64 spacing of ECEF coordinates (about
//! 1e-9 m at the Earth's surface).
//!
//! Error-free transformations: Knuth's TwoSum, Dekker's Fast2Sum and the FMA TwoProduct; the
//! composite operations are the "sloppy" double-double algorithms of Hida, Li and Bailey
//! (QD library, 2001), accurate to a few units of 2^-104 relative, far below what is needed.

/// `hi + lo` with `|lo| <= ulp(hi) / 2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Dd {
    hi: f64,
    lo: f64,
}

/// `a + b` exactly (Knuth).
fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    Dd { hi: s, lo: (a - (s - bb)) + (b - bb) }
}

/// `a + b` exactly when `|a| >= |b|` (Dekker).
fn fast_two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    Dd { hi: s, lo: b - (s - a) }
}

impl Dd {
    /// The value `x`.
    pub(super) const fn from(x: f64) -> Dd {
        Dd { hi: x, lo: 0.0 }
    }

    /// `a b` exactly.
    pub(super) fn prod(a: f64, b: f64) -> Dd {
        let p = a * b;
        Dd { hi: p, lo: a.mul_add(b, -p) }
    }

    /// `a + b` exactly.
    pub(super) fn sum(a: f64, b: f64) -> Dd {
        two_sum(a, b)
    }

    /// The nearest f64.
    pub(super) fn to_f64(self) -> f64 {
        self.hi + self.lo
    }

    pub(super) fn add(self, o: Dd) -> Dd {
        let s = two_sum(self.hi, o.hi);
        fast_two_sum(s.hi, s.lo + self.lo + o.lo)
    }

    pub(super) fn sub(self, o: Dd) -> Dd {
        self.add(Dd { hi: -o.hi, lo: -o.lo })
    }

    pub(super) fn mul(self, o: Dd) -> Dd {
        let p = Dd::prod(self.hi, o.hi);
        fast_two_sum(p.hi, p.lo + (self.hi * o.lo + self.lo * o.hi))
    }

    pub(super) fn mul_f(self, b: f64) -> Dd {
        let p = Dd::prod(self.hi, b);
        fast_two_sum(p.hi, p.lo + self.lo * b)
    }

    pub(super) fn div(self, o: Dd) -> Dd {
        let q1 = self.hi / o.hi;
        let r = self.sub(o.mul_f(q1));
        let q2 = r.hi / o.hi;
        let r = r.sub(o.mul_f(q2));
        let q3 = r.hi / o.hi;
        let q = fast_two_sum(q1, q2);
        q.add(Dd::from(q3))
    }

    /// Square root of a non-negative value (one Newton step on the f64 root).
    pub(super) fn sqrt(self) -> Dd {
        if self.hi <= 0.0 {
            return Dd::from(self.hi.max(0.0).sqrt());
        }
        let x = self.hi.sqrt();
        let r = self.sub(Dd::prod(x, x));
        fast_two_sum(x, r.hi / (2.0 * x))
    }
}

#[cfg(test)]
mod tests {
    use super::Dd;

    #[test]
    fn double_double_resolves_below_f64() {
        // (1 + 2^-60)^2 - 1 = 2^-59 + 2^-120: invisible in f64, exact here to 2^-104.
        let x = Dd::sum(1.0, 2f64.powi(-60));
        let y = x.mul(x).sub(Dd::from(1.0)).to_f64();
        assert_eq!(y, 2f64.powi(-59) + 2f64.powi(-120));
        // sqrt(2)^2 = 2 and 1/3 * 3 = 1 to double-double precision.
        let s = Dd::from(2.0).sqrt();
        assert!(s.mul(s).sub(Dd::from(2.0)).to_f64().abs() < 1e-30);
        let t = Dd::from(1.0).div(Dd::from(3.0));
        assert!(t.mul_f(3.0).sub(Dd::from(1.0)).to_f64().abs() < 1e-31);
        assert_eq!(Dd::prod(3.0, 0.1).to_f64(), 0.30000000000000004);
        assert_eq!(Dd::from(0.0).sqrt().to_f64(), 0.0);
    }
}
