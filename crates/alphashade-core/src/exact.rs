//! Exact arithmetic for the few decisions a double cannot make: every double is a *dyadic*
//! number `m · 2^e` (an integer times a power of two), and so are the differences and products
//! of doubles — held here without rounding, in a big integer and an exponent.
//! Slow next to f64, so used only where the f64 result is within its error bound of the
//! answer (α values compared across conventions; see also `geometry`'s exact orientation).

use std::cmp::Ordering;

use num_bigint::BigInt;

/// An exact dyadic number `mantissa · 2^exponent`.
#[derive(Debug, Clone)]
pub(crate) struct Dyadic {
    mantissa: BigInt,
    exponent: i64,
}

impl Dyadic {
    /// Zero.
    pub(crate) fn zero() -> Dyadic {
        Dyadic {
            mantissa: BigInt::from(0),
            exponent: 0,
        }
    }

    /// The double `x` exactly (`None` for NaN and ±∞).
    pub(crate) fn from_f64(x: f64) -> Option<Dyadic> {
        if !x.is_finite() {
            return None;
        }
        if x == 0.0 {
            return Some(Dyadic::zero());
        }
        let bits = x.to_bits();
        let negative = bits >> 63 == 1;
        let biased = ((bits >> 52) & 0x7ff) as i64;
        let fraction = bits & ((1u64 << 52) - 1);
        let (mut m, exponent) = if biased == 0 {
            (fraction, -1074) // subnormal
        } else {
            (fraction | (1u64 << 52), biased - 1075)
        };
        let shift = m.trailing_zeros();
        m >>= shift;
        let mantissa = if negative {
            -BigInt::from(m)
        } else {
            BigInt::from(m)
        };
        Some(Dyadic {
            mantissa,
            exponent: exponent + i64::from(shift),
        })
    }

    /// The two numbers on one exponent (the smaller): their mantissas.
    fn aligned(&self, other: &Dyadic) -> (BigInt, BigInt, i64) {
        let e = self.exponent.min(other.exponent);
        let shift = |d: &Dyadic| -> BigInt { d.mantissa.clone() << ((d.exponent - e) as usize) };
        (shift(self), shift(other), e)
    }

    /// `self − other`, exactly.
    pub(crate) fn sub(&self, other: &Dyadic) -> Dyadic {
        let (a, b, exponent) = self.aligned(other);
        Dyadic {
            mantissa: a - b,
            exponent,
        }
    }

    /// `self + other`, exactly.
    pub(crate) fn add(&self, other: &Dyadic) -> Dyadic {
        let (a, b, exponent) = self.aligned(other);
        Dyadic {
            mantissa: a + b,
            exponent,
        }
    }

    /// `self · 2^k`, exactly.
    pub(crate) fn times_power_of_two(&self, k: i64) -> Dyadic {
        Dyadic {
            mantissa: self.mantissa.clone(),
            exponent: self.exponent + k,
        }
    }

    /// `self · other`, exactly.
    pub(crate) fn mul(&self, other: &Dyadic) -> Dyadic {
        Dyadic {
            mantissa: &self.mantissa * &other.mantissa,
            exponent: self.exponent + other.exponent,
        }
    }

    /// The sign: −1, 0 or 1.
    pub(crate) fn signum(&self) -> i32 {
        match self.mantissa.sign() {
            num_bigint::Sign::Minus => -1,
            num_bigint::Sign::NoSign => 0,
            num_bigint::Sign::Plus => 1,
        }
    }

    /// The exact order of `self` and `other`.
    pub(crate) fn cmp(&self, other: &Dyadic) -> Ordering {
        self.sub(other).signum().cmp(&0)
    }
}

/// `(numerator, denominator)` with a positive denominator: an exact rational of dyadics.
pub(crate) type Ratio = (Dyadic, Dyadic);

/// The smallest double `≥ num / den` (`num ≥ 0`, `den > 0`): `+∞` beyond the largest
/// finite double, the smallest subnormal for a positive value below it.
pub(crate) fn round_up(num: &Dyadic, den: &Dyadic) -> f64 {
    debug_assert!(num.signum() >= 0 && den.signum() > 0);
    if num.signum() == 0 {
        return 0.0;
    }
    let (n, d) = (num.mantissa.magnitude(), den.mantissa.magnitude());
    // A quotient of at least 55 bits (the double's 53 and a guard), the rest in `sticky`.
    let shift = (55 + d.bits() as i64 - n.bits() as i64).max(0);
    let shifted = n << shift as usize;
    let (q, sticky) = (
        &shifted / d,
        &shifted % d != num_bigint::BigUint::from(0u32),
    );
    // num / den = (q + r/d) · 2^scale, and q has `bits` bits.
    let scale = num.exponent - den.exponent - shift;
    let top = q.bits() as i64 - 1 + scale; // the value lies in [2^top, 2^(top+1))
    if top > 1023 {
        return f64::INFINITY;
    }
    // The last bit a double keeps: 52 below the top, or 2^-1074 among the subnormals.
    let dropped = (top - 52).max(-1074) - scale;
    let mut m = &q >> dropped as usize;
    if sticky || (&m << dropped as usize) != q {
        m += 1u32;
    }
    let m = u64::try_from(&m).expect("at most 2^53");
    times_power_of_two(m as f64, scale + dropped)
}

/// `x · 2^k` for a product a double holds exactly, in steps that stay in range.
fn times_power_of_two(mut x: f64, mut k: i64) -> f64 {
    while k != 0 {
        let step = k.clamp(-1000, 1000);
        x *= f64::from_bits(((1023 + step) as u64) << 52);
        k -= step;
    }
    x
}

/// The exact order of `a` and `b` (denominators positive).
pub(crate) fn cmp_ratio(a: &Ratio, b: &Ratio) -> Ordering {
    a.0.mul(&b.1).cmp(&b.0.mul(&a.1))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Doubles keep their order and their differences, subnormals and extremes included.
    #[test]
    fn doubles_are_held_exactly() {
        let xs = [
            -2.5,
            -0.0,
            0.0,
            5e-324,
            1e-310,
            f64::MIN_POSITIVE,
            0.1,
            1.0,
            f64::MAX,
        ];
        for (i, &x) in xs.iter().enumerate() {
            for (j, &y) in xs.iter().enumerate() {
                let (dx, dy) = (Dyadic::from_f64(x).unwrap(), Dyadic::from_f64(y).unwrap());
                assert_eq!(
                    dx.cmp(&dy),
                    x.partial_cmp(&y).unwrap(),
                    "{x:e} vs {y:e} ({i}, {j})"
                );
            }
        }
        let (tiny, twice) = (
            Dyadic::from_f64(5e-324).unwrap(),
            Dyadic::from_f64(1e-323).unwrap(),
        );
        assert_eq!(twice.sub(&tiny).cmp(&tiny), Ordering::Equal);
    }

    #[test]
    fn a_third_summed_thrice_is_below_one() {
        let third = Dyadic::from_f64(1.0 / 3.0).unwrap(); // the double nearest 1/3, exactly
        let three = Dyadic::from_f64(3.0).unwrap();
        assert_eq!(
            third.mul(&three).cmp(&Dyadic::from_f64(1.0).unwrap()),
            Ordering::Less
        ); // 1 − 2⁻⁵⁴
        assert!(Dyadic::from_f64(f64::INFINITY).is_none());
    }

    #[test]
    fn sums_and_products_are_exact() {
        let d = |x: f64| Dyadic::from_f64(x).unwrap();
        // (1e16 − 1) − 1e16 is −1 exactly, where f64 gives 0.
        assert_eq!(
            d(1e16).sub(&d(1.0)).sub(&d(1e16)).cmp(&d(-1.0)),
            Ordering::Equal
        );
        // 0.1² is not the double 0.01.
        assert_ne!(d(0.1).mul(&d(0.1)).cmp(&d(0.01)), Ordering::Equal);
        assert_eq!(d(3.0).mul(&d(-0.5)).cmp(&d(-1.5)), Ordering::Equal);
        assert_eq!(d(f64::MAX).mul(&d(f64::MAX)).signum(), 1); // beyond f64, still exact
        let a: Ratio = (d(1.0), d(3.0));
        let b: Ratio = (d(2.0), d(6.0));
        assert_eq!(cmp_ratio(&a, &b), Ordering::Equal);
        assert_eq!(cmp_ratio(&a, &(d(1.0), d(2.0))), Ordering::Less);
    }
}
