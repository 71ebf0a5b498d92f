//! Double-double arithmetic (about 106 bits) for the values' fast paths in `squared_radius`
//! and `power_radius`: each operation's relative error is a few `2⁻¹⁰⁶`, so a result and
//! its error bound usually pin down the value's rounding without big integers.

use crate::geometry::expansion::two_sum;

/// `a · b = hi + lo` exactly, by Dekker's splitting (no fused multiply-add: without the
/// target feature it is a library call, several times slower here). Exact for the
/// magnitudes it is used at (below 2^996, products above the subnormals).
#[inline(always)]
pub(crate) fn two_product(a: f64, b: f64) -> (f64, f64) {
    let split = |x: f64| {
        let t = 134_217_729.0 * x; // 2^27 + 1
        let hi = t - (t - x);
        (hi, x - hi)
    };
    let p = a * b;
    let ((ah, al), (bh, bl)) = (split(a), split(b));
    (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
}

/// A double-double `hi + lo`, `|lo| ≤ ulp(hi) / 2`.
///
/// The relative error bounds the callers use, in units of `u² = 2⁻¹⁰⁶`, away from the
/// subnormals: `mul` 8, `div` 16, `add` and `add_positive` 4 of the exact sum (the sums of
/// each step's roundings are about 8, 10, 3 and 3).
#[derive(Clone, Copy)]
pub(crate) struct Dd {
    pub(crate) hi: f64,
    pub(crate) lo: f64,
}

impl Dd {
    /// `hi + lo` renormalised, for `|hi| ≥ |lo|` (Dekker's fast two-sum).
    #[inline(always)]
    pub(crate) fn quick(hi: f64, lo: f64) -> Dd {
        let s = hi + lo;
        Dd {
            hi: s,
            lo: lo - (s - hi),
        }
    }

    /// The accurate sum (the determinant's cancellation needs it).
    #[inline(always)]
    pub(crate) fn add(self, o: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, o.hi);
        let (t, f) = two_sum(self.lo, o.lo);
        let r = Dd::quick(s, e + t);
        Dd::quick(r.hi, r.lo + f)
    }

    /// The sum of two positive numbers: no cancellation, so the short form is as accurate.
    #[inline(always)]
    pub(crate) fn add_positive(self, o: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, o.hi);
        Dd::quick(s, e + (self.lo + o.lo))
    }

    #[inline(always)]
    pub(crate) fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }

    #[inline(always)]
    pub(crate) fn mul(self, o: Dd) -> Dd {
        let (p, e) = two_product(self.hi, o.hi);
        Dd::quick(p, e + (self.hi * o.lo + self.lo * o.hi))
    }

    /// One correction step after the double quotient: about 2⁻¹⁰⁴ relative.
    #[inline(always)]
    pub(crate) fn div(self, o: Dd) -> Dd {
        let q = self.hi / o.hi;
        let (p, e) = two_product(q, o.hi);
        let r = ((self.hi - p) - e) + self.lo - q * o.lo;
        Dd::quick(q, r / o.hi)
    }
}

/// Inside `[2^-900, 2^1000]`: where the double-double bound holds (no subnormal parts) and
/// nothing overflows.
pub(crate) fn in_range(x: f64) -> bool {
    (f64::from_bits(0x07b0_0000_0000_0000)..=f64::from_bits(0x7e70_0000_0000_0000))
        .contains(&x.abs())
}
