//! The Betti curve as CSV (`radius,b0,b1` rows), its radii serde_json's text of the numbers.

use std::io::Write;

use super::json::write_in_blocks;

/// The Betti curve as CSV: a `radius,b0,b1` header, then one row a step, formatted in
/// blocks side by side. A radius is written as the spectrum's JSON writes its values
/// (serde_json's shortest round-trip digits), so the two documents' radii match as text.
///
/// ```
/// let curve = [(0.0, 3, 0), (0.5, 1, 0), (0.625, 1, 1), (2.0, 1, 0)];
/// let mut text = Vec::new();
/// alphashade_core::io::table::write_betti_curve(&curve, &mut text).unwrap();
/// assert_eq!(text, b"radius,b0,b1\n0.0,3,0\n0.5,1,0\n0.625,1,1\n2.0,1,0\n");
/// ```
pub fn write_betti_curve<W: Write + ?Sized>(
    curve: &[(f64, usize, usize)],
    out: &mut W,
) -> std::io::Result<()> {
    write_curve(b"radius,b0,b1\n", curve, out)
}

/// The Betti curve in squared values (a weighted family's
/// [`AlphaShape::betti_curve_squared`](crate::AlphaShape::betti_curve_squared)) as CSV: an
/// `A,b0,b1` header, then one row a step.
///
/// ```
/// let curve = [(-0.25, 1, 0), (0.0, 2, 0), (0.5, 1, 0)];
/// let mut text = Vec::new();
/// alphashade_core::io::table::write_betti_curve_squared(&curve, &mut text).unwrap();
/// assert_eq!(text, b"A,b0,b1\n-0.25,1,0\n0.0,2,0\n0.5,1,0\n");
/// ```
pub fn write_betti_curve_squared<W: Write + ?Sized>(
    curve: &[(f64, usize, usize)],
    out: &mut W,
) -> std::io::Result<()> {
    write_curve(b"A,b0,b1\n", curve, out)
}

fn write_curve<W: Write + ?Sized>(
    header: &[u8],
    curve: &[(f64, usize, usize)],
    out: &mut W,
) -> std::io::Result<()> {
    out.write_all(header)?;
    write_in_blocks(out, curve, b"", |rows| {
        let mut text = Vec::with_capacity(rows.len() * 32);
        let (mut radius, mut count) = (zmij::Buffer::new(), itoa::Buffer::new());
        for &(r, b0, b1) in rows {
            text.extend_from_slice(radius.format(r).as_bytes());
            text.push(b',');
            text.extend_from_slice(count.format(b0).as_bytes());
            text.push(b',');
            text.extend_from_slice(count.format(b1).as_bytes());
            text.push(b'\n');
        }
        Ok(text)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The CSV's radii are serde_json's text of the same numbers, and read back exactly;
    /// more rows than one block.
    #[test]
    fn betti_curve_csv_radii_are_the_json_numbers() {
        let curve: Vec<(f64, usize, usize)> = (0..20_000)
            .map(|i| (i as f64 * 0.37e-3 + 1e-7, 20_000 - i, i % 3))
            .collect();
        let mut text = Vec::new();
        write_betti_curve(&curve, &mut text).unwrap();
        let text = String::from_utf8(text).unwrap();
        let mut rows = text.lines();
        assert_eq!(rows.next(), Some("radius,b0,b1"));
        let mut n = 0;
        for (row, &(r, b0, b1)) in rows.zip(&curve) {
            assert_eq!(
                row,
                format!("{},{b0},{b1}", serde_json::to_string(&r).unwrap())
            );
            let radius: f64 = row.split(',').next().unwrap().parse().unwrap();
            assert_eq!(radius.to_bits(), r.to_bits());
            n += 1;
        }
        assert_eq!(n, curve.len());
    }
}
