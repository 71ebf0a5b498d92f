//! Measures of a shape: compensated sums of triangle areas and edge lengths, so that a
//! million terms add up to within a few ulps and in a fixed order (CPU and GPU agree).

/// Compensated (Neumaier) summation: areas and lengths of millions of terms, to ~1 ulp.
///
/// ```
/// use alphashade_core::internals::measure::CompensatedSum;
/// let mut sum = CompensatedSum::default();
/// sum.add(1.0);
/// for _ in 0..10 {
///     sum.add(1e-16); // each lost to plain rounding
/// }
/// assert_eq!(sum.value(), 1.0 + 1e-15);
/// ```
#[derive(Debug, Clone, Copy, Default)]
pub struct CompensatedSum {
    sum: f64,
    compensation: f64,
}

impl CompensatedSum {
    /// Adds `x`.
    ///
    /// ```
    /// let mut sum = alphashade_core::internals::measure::CompensatedSum::default();
    /// for x in [1e16, 1.0, -1e16] {
    ///     sum.add(x);
    /// }
    /// assert_eq!(sum.value(), 1.0); // plain f64: 0
    /// ```
    #[inline]
    pub fn add(&mut self, x: f64) {
        let t = self.sum + x;
        if self.sum.abs() >= x.abs() {
            self.compensation += (self.sum - t) + x;
        } else {
            self.compensation += (x - t) + self.sum;
        }
        self.sum = t;
    }

    /// The sum so far.
    ///
    /// ```
    /// let mut sum = alphashade_core::internals::measure::CompensatedSum::default();
    /// assert_eq!(sum.value(), 0.0);
    /// (0..10).for_each(|_| sum.add(0.1));
    /// assert_eq!(sum.value(), 1.0); // plain f64: 0.9999999999999999
    /// ```
    pub fn value(&self) -> f64 {
        self.sum + self.compensation
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compensated_sum_beats_naive() {
        let mut c = CompensatedSum::default();
        c.add(1.0);
        for _ in 0..10 {
            c.add(1e-16);
        }
        assert_eq!(c.value(), 1.0 + 1e-15);
    }
}
