//! JSON: the command line's shape document ([`write_json`]) and the fast list writer it and
//! the spectrum share ([`JsonObject`]): numbers and index tuples formatted in blocks on every
//! core, byte for byte serde_json's text.

use std::io::Write;

use serde::Serialize;

use crate::polygons::Polygon;
use crate::topology::PersistencePair;

use super::document::ShapeDocument;

#[derive(Serialize)]
struct AlphaJson {
    /// None for weighted points: their disks' radii differ (`√(w + A)`).
    #[serde(skip_serializing_if = "Option::is_none")]
    radius: Option<f64>,
    squared: f64,
}

// The same as the `serde` feature's derive, which then takes its place.
#[cfg(not(feature = "serde"))]
impl Serialize for Polygon {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("Polygon", 2)?;
        st.serialize_field("exterior", &self.exterior)?;
        st.serialize_field("holes", &self.holes)?;
        st.end()
    }
}

/// The command line's JSON document, every field in a fixed order; the long lists
/// formatted in parallel — byte for byte what serde_json writes for the same struct (a test
/// checks), at a fraction of the time for millions of triangles.
///
/// ```
/// use alphashade_core::{io::ShapeDocument, Alpha, AlphaShape, Mode};
/// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
/// let shape = AlphaShape::new(&points).unwrap().at(Alpha::radius(1.0).unwrap(), Mode::Regularized);
/// let doc = ShapeDocument { shape: &shape, points: (&points).into(), unique_points: 4, duplicates: &[], backend: "cpu", adapter: None, mesh: None, crs: None, per_region: false, hidden_vertices: None };
/// let mut json = Vec::new();
/// alphashade_core::io::json::write_json(&doc, &mut json).unwrap();
/// let json = String::from_utf8(json).unwrap();
/// assert!(json.contains(r#""area":1.0"#) && json.contains(r#""betti":[1,0]"#));
/// ```
pub fn write_json<W: Write + ?Sized>(doc: &ShapeDocument<'_>, out: &mut W) -> std::io::Result<()> {
    let s = doc.shape;
    let alpha = AlphaJson {
        radius: doc.alpha_radius(),
        squared: s.alpha.as_squared(),
    };
    let mut json = JsonObject::new(out)?;
    json.field("alpha", &alpha)?;
    json.field("mode", s.mode.name())?;
    json.field("backend", doc.backend)?;
    json.field("adapter", &doc.adapter)?;
    if let Some(crs) = doc.crs {
        json.field("crs", &crs.name())?;
    }
    json.field("input_points", &doc.points.len())?;
    json.field("unique_points", &doc.unique_points)?;
    json.array("duplicates", doc.duplicates)?;
    if let Some(hidden) = doc.hidden_vertices {
        json.field("weighted", &true)?;
        json.array("hidden_vertices", hidden)?;
    }
    json.index_array("triangles", &s.triangles)?;
    json.index_array("regular_edges", &s.regular_edges)?;
    json.index_array("singular_edges", &s.singular_edges)?;
    json.array("singular_vertices", &s.singular_vertices)?;
    json.polygons("polygons", &s.polygons)?;
    json.field("area", &s.area)?;
    json.field("perimeter", &s.perimeter)?;
    json.field("regions", &s.regions)?;
    json.field("holes", &s.holes)?;
    json.field("betti", &s.betti)?;
    json.end()?;
    out.write_all(b"\n")
}

/// A JSON object written field by field, compact, as serde_json writes a struct — with
/// [`JsonObject::array`] formatting long lists on every core.
///
/// ```
/// use alphashade_core::io::json::JsonObject;
/// let mut out = Vec::new();
/// let mut json = JsonObject::new(&mut out).unwrap();
/// json.field("name", "spectrum").unwrap();
/// json.array("values", &[0.5, 1.0, 2.5]).unwrap();
/// json.end().unwrap();
/// assert_eq!(String::from_utf8(out).unwrap(), r#"{"name":"spectrum","values":[0.5,1.0,2.5]}"#);
/// ```
pub struct JsonObject<'w, W: Write + ?Sized> {
    out: &'w mut W,
    first: bool,
}

impl<'w, W: Write + ?Sized> JsonObject<'w, W> {
    /// Opens the object.
    ///
    /// ```
    /// let mut out = Vec::new();
    /// alphashade_core::io::json::JsonObject::new(&mut out).unwrap().end().unwrap();
    /// assert_eq!(out, b"{}");
    /// ```
    pub fn new(out: &'w mut W) -> std::io::Result<Self> {
        out.write_all(b"{")?;
        Ok(JsonObject { out, first: true })
    }

    fn key(&mut self, name: &str) -> std::io::Result<()> {
        if !self.first {
            self.out.write_all(b",")?;
        }
        self.first = false;
        serde_json::to_writer(&mut *self.out, name)?;
        self.out.write_all(b":")
    }

    /// A field with any serializable value.
    ///
    /// ```
    /// let mut out = Vec::new();
    /// let mut json = alphashade_core::io::json::JsonObject::new(&mut out).unwrap();
    /// json.field("betti", &[1, 0]).unwrap();
    /// json.field("adapter", &None::<&str>).unwrap();
    /// json.end().unwrap();
    /// assert_eq!(out, br#"{"betti":[1,0],"adapter":null}"#);
    /// ```
    pub fn field<T: Serialize + ?Sized>(&mut self, name: &str, value: &T) -> std::io::Result<()> {
        self.key(name)?;
        serde_json::to_writer(&mut *self.out, value)?;
        Ok(())
    }

    /// A field holding a list, its items formatted in blocks side by side (with the
    /// `parallel` feature) and written in order: the same bytes as [`JsonObject::field`].
    ///
    /// ```
    /// let values: Vec<f64> = (0..100_000).map(|i| i as f64 / 7.0).collect();
    /// let (mut a, mut b) = (Vec::new(), Vec::new());
    /// alphashade_core::io::json::JsonObject::new(&mut a).unwrap().array("v", &values).unwrap();
    /// alphashade_core::io::json::JsonObject::new(&mut b).unwrap().field("v", &values).unwrap();
    /// assert_eq!(a, b);
    /// ```
    pub fn array<T: Serialize + Sync>(&mut self, name: &str, items: &[T]) -> std::io::Result<()> {
        self.blocks(name, items, |text, item| {
            serde_json::to_writer(text, item).map_err(std::io::Error::from)
        })
    }

    /// [`JsonObject::array`] for numbers, each written as serde_json writes it (zmij's
    /// shortest digits, `null` when not finite) without a serializer a number: the same
    /// bytes.
    ///
    /// ```
    /// let values: Vec<f64> = [0.0, -0.0, 1.5, 1e-300, f64::MAX, f64::NAN, f64::INFINITY]
    ///     .into_iter()
    ///     .cycle()
    ///     .take(50_000)
    ///     .enumerate()
    ///     .map(|(i, v)| v / (1 + i % 7) as f64)
    ///     .collect();
    /// let (mut a, mut b) = (Vec::new(), Vec::new());
    /// alphashade_core::io::json::JsonObject::new(&mut a).unwrap().numbers("v", &values).unwrap();
    /// alphashade_core::io::json::JsonObject::new(&mut b).unwrap().field("v", &values).unwrap();
    /// assert_eq!(a, b);
    /// ```
    pub fn numbers(&mut self, name: &str, values: &[f64]) -> std::io::Result<()> {
        self.blocks(name, values, |text, &v| {
            push_number(text, v);
            Ok(())
        })
    }

    /// The persistence pairs as docs/CLI.md has them, `{"dim":…,"birth":…,"death":…}` (`death`
    /// `null` when infinite), written directly: the same bytes as serde_json's.
    ///
    /// ```
    /// use alphashade_core::{io::json::JsonObject, PersistencePair};
    /// let pairs: Vec<PersistencePair> = (0..30_000)
    ///     .map(|i| PersistencePair {
    ///         dimension: i % 2,
    ///         birth: i as f64 / 3.0,
    ///         death: (i % 5 != 0).then(|| i as f64 / 2.0),
    ///     })
    ///     .collect();
    /// #[derive(serde::Serialize)]
    /// struct Pair { dim: usize, birth: f64, death: Option<f64> }
    /// let documents: Vec<Pair> = pairs
    ///     .iter()
    ///     .map(|p| Pair { dim: p.dimension, birth: p.birth, death: p.death })
    ///     .collect();
    /// let (mut a, mut b) = (Vec::new(), Vec::new());
    /// JsonObject::new(&mut a).unwrap().persistence("p", &pairs).unwrap();
    /// JsonObject::new(&mut b).unwrap().field("p", &documents).unwrap();
    /// assert_eq!(a, b);
    /// ```
    pub fn persistence(&mut self, name: &str, pairs: &[PersistencePair]) -> std::io::Result<()> {
        self.blocks(name, pairs, |text, p| {
            text.extend_from_slice(b"{\"dim\":");
            text.extend_from_slice(itoa::Buffer::new().format(p.dimension).as_bytes());
            text.extend_from_slice(b",\"birth\":");
            push_number(text, p.birth);
            text.extend_from_slice(b",\"death\":");
            match p.death {
                Some(death) => push_number(text, death),
                None => text.extend_from_slice(b"null"),
            }
            text.push(b'}');
            Ok(())
        })
    }

    /// [`JsonObject::array`] for lists of index tuples (triangles, edges), the longest lists
    /// of a shape, written digit by digit rather than through serde: the same bytes.
    ///
    /// ```
    /// let triangles: Vec<[u32; 3]> = (0..50_000).map(|i| [i, i + 1, 4_000_000_000]).collect();
    /// let (mut a, mut b) = (Vec::new(), Vec::new());
    /// alphashade_core::io::json::JsonObject::new(&mut a).unwrap().index_array("t", &triangles).unwrap();
    /// alphashade_core::io::json::JsonObject::new(&mut b).unwrap().field("t", &triangles).unwrap();
    /// assert_eq!(a, b);
    /// ```
    pub fn index_array<const N: usize>(
        &mut self,
        name: &str,
        items: &[[u32; N]],
    ) -> std::io::Result<()> {
        self.blocks(name, items, |text, item| {
            push_index_tuple(text, item);
            Ok(())
        })
    }

    /// [`JsonObject::array`] for polygons, their rings written digit by digit as
    /// [`Self::index_array`] writes tuples: the same bytes as serde's.
    ///
    /// ```
    /// use alphashade_core::Polygon;
    /// let polygons = vec![
    ///     Polygon { exterior: vec![0, 10, 200], holes: vec![] },
    ///     Polygon { exterior: vec![3, 4, 5, 6], holes: vec![vec![7, 8, 9], vec![4_000_000_000, 1, 2]] },
    /// ];
    /// let (mut a, mut b) = (Vec::new(), Vec::new());
    /// alphashade_core::io::json::JsonObject::new(&mut a).unwrap().polygons("p", &polygons).unwrap();
    /// alphashade_core::io::json::JsonObject::new(&mut b).unwrap().field("p", &polygons).unwrap();
    /// assert_eq!(a, b);
    /// ```
    pub fn polygons(&mut self, name: &str, polygons: &[Polygon]) -> std::io::Result<()> {
        self.blocks(name, polygons, |text, polygon| {
            text.extend_from_slice(b"{\"exterior\":");
            push_index_list(text, &polygon.exterior);
            text.extend_from_slice(b",\"holes\":[");
            for (k, hole) in polygon.holes.iter().enumerate() {
                if k > 0 {
                    text.push(b',');
                }
                push_index_list(text, hole);
            }
            text.extend_from_slice(b"]}");
            Ok(())
        })
    }

    /// A list field, its items formatted by `format`, comma-separated, in blocks side by
    /// side (with the `parallel` feature) and written in order ([`write_in_blocks`]).
    fn blocks<T: Sync>(
        &mut self,
        name: &str,
        items: &[T],
        format: impl Fn(&mut Vec<u8>, &T) -> std::io::Result<()> + Sync + Send,
    ) -> std::io::Result<()> {
        self.key(name)?;
        self.out.write_all(b"[")?;
        write_in_blocks(&mut *self.out, items, b",", |block| {
            let mut text = Vec::with_capacity(block.len() * 32);
            for (i, item) in block.iter().enumerate() {
                if i > 0 {
                    text.push(b',');
                }
                format(&mut text, item)?;
            }
            Ok(text)
        })?;
        self.out.write_all(b"]")
    }

    /// Closes the object.
    ///
    /// ```
    /// let mut out = Vec::new();
    /// let mut json = alphashade_core::io::json::JsonObject::new(&mut out).unwrap();
    /// json.field("a", &1).unwrap();
    /// json.end().unwrap();
    /// assert_eq!(out, br#"{"a":1}"#);
    /// ```
    pub fn end(self) -> std::io::Result<()> {
        self.out.write_all(b"}")
    }
}

/// Writes `items` as the texts `block_text` makes of them, blocks of a few thousand items
/// formatted side by side (with the `parallel` feature) and written in order with
/// `separator` between them; a few blocks per core are in flight, so memory stays bounded
/// whatever the list's length.
pub(super) fn write_in_blocks<T: Sync, W: Write + ?Sized>(
    out: &mut W,
    items: &[T],
    separator: &[u8],
    block_text: impl Fn(&[T]) -> std::io::Result<Vec<u8>> + Sync + Send,
) -> std::io::Result<()> {
    const BLOCK: usize = 1 << 13;
    const IN_FLIGHT: usize = 16;
    for (k, group) in items.chunks(BLOCK * IN_FLIGHT).enumerate() {
        let texts = crate::parallel::map_chunks(group, BLOCK, &block_text);
        for (i, text) in texts.into_iter().enumerate() {
            if k > 0 || i > 0 {
                out.write_all(separator)?;
            }
            out.write_all(&text?)?;
        }
    }
    Ok(())
}

/// `v` appended to `text` as serde_json writes an `f64`: zmij's shortest digits, or `null`
/// when it is not finite.
#[inline]
pub(super) fn push_number(text: &mut Vec<u8>, v: f64) {
    if v.is_finite() {
        text.extend_from_slice(zmij::Buffer::new().format_finite(v).as_bytes());
    } else {
        text.extend_from_slice(b"null");
    }
}

/// `[a,b,c]` appended to `text`: [`push_index_list`] for a tuple.
#[inline]
fn push_index_tuple<const N: usize>(text: &mut Vec<u8>, tuple: &[u32; N]) {
    push_index_list(text, tuple);
}

/// `[a,b,…]` appended to `text`: the digits written in place, two at a time, into room
/// reserved for the longest list (copying each number's digits in, itoa's way, was a
/// third of a shape's JSON time).
#[inline]
fn push_index_list(text: &mut Vec<u8>, list: &[u32]) {
    const PAIRS: [u8; 200] = {
        let mut pairs = [0u8; 200];
        let mut i = 0;
        while i < 100 {
            pairs[2 * i] = b'0' + (i / 10) as u8;
            pairs[2 * i + 1] = b'0' + (i % 10) as u8;
            i += 1;
        }
        pairs
    };
    let start = text.len();
    text.resize(start + list.len() * 11 + 2, 0); // numbers of ≤ 10 digits, commas, brackets
    let room = &mut text[start..];
    room[0] = b'[';
    let mut end = 1;
    for (k, &index) in list.iter().enumerate() {
        if k > 0 {
            room[end] = b',';
            end += 1;
        }
        end += index.checked_ilog10().unwrap_or(0) as usize + 1;
        let (mut n, mut at) = (index, end);
        while n >= 100 {
            let pair = (n % 100) as usize * 2;
            n /= 100;
            at -= 2;
            room[at..at + 2].copy_from_slice(&PAIRS[pair..pair + 2]);
        }
        if n >= 10 {
            let pair = n as usize * 2;
            room[at - 2..at].copy_from_slice(&PAIRS[pair..pair + 2]);
        } else {
            room[at - 1] = b'0' + n as u8;
        }
    }
    room[end] = b']';
    text.truncate(start + end + 1);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{generate, Alpha, AlphaShape, Mode};

    /// The whole document as one serde struct: what `write_json` must equal.
    #[derive(Serialize)]
    /// The shape JSON as one struct: what [`write_json`] writes field by field (a test checks
    /// they agree byte for byte).
    #[cfg(test)]
    struct ShapeJson<'a> {
        alpha: AlphaJson,
        mode: &'a str,
        backend: &'a str,
        adapter: Option<&'a str>,
        #[serde(skip_serializing_if = "Option::is_none")]
        crs: Option<String>,
        input_points: usize,
        unique_points: usize,
        duplicates: &'a [Vec<u32>],
        #[serde(skip_serializing_if = "Option::is_none")]
        weighted: Option<bool>,
        #[serde(skip_serializing_if = "Option::is_none")]
        hidden_vertices: Option<&'a [u32]>,
        triangles: &'a [[u32; 3]],
        regular_edges: &'a [[u32; 2]],
        singular_edges: &'a [[u32; 2]],
        singular_vertices: &'a [u32],
        polygons: &'a [Polygon],
        area: f64,
        perimeter: f64,
        regions: usize,
        holes: usize,
        betti: [usize; 2],
    }

    /// Index tuples are serde_json's text at every digit count's borders.
    #[test]
    fn index_tuples_equal_serde() {
        let mut borders: Vec<u32> = vec![0, u32::MAX];
        for d in 1..10 {
            let p = 10u32.pow(d);
            borders.extend([p - 1, p, p + 1]);
        }
        for &a in &borders {
            for &b in &borders {
                let mut text = Vec::new();
                push_index_tuple(&mut text, &[a, b, a ^ b]);
                push_index_tuple(&mut text, &[b, a]);
                let expected = serde_json::to_string(&[a, b, a ^ b]).unwrap()
                    + &serde_json::to_string(&[b, a]).unwrap();
                assert_eq!(String::from_utf8(text).unwrap(), expected);
            }
        }
        let mut empty = Vec::new();
        push_index_tuple::<0>(&mut empty, &[]);
        assert_eq!(empty, b"[]");
    }

    /// `write_json` writes exactly what serde_json writes for the whole `ShapeJson` struct,
    /// on shapes with duplicates, holes, singular simplices, and lists longer than the
    /// blocks formatted in parallel; weighted ones too.
    #[test]
    fn field_by_field_json_equals_the_struct() {
        let mut points = generate::annulus(100_000, 0.3, 1.0, 5);
        points.extend_from_within(..10);
        let plain = AlphaShape::new(&points).unwrap();
        let weights: Vec<f64> = (0..points.len()).map(|i| (i % 7) as f64 * 1e-5).collect();
        let weighted = AlphaShape::weighted(&points, &weights).unwrap();
        assert!(!weighted.triangulation().hidden_vertices().is_empty());
        for (family, radius, mode) in [
            (&plain, 0.004, Mode::General),
            (&plain, 0.01, Mode::Regularized),
            (&plain, 1e-9, Mode::General),
            (&weighted, 0.004, Mode::General),
        ] {
            let shape = family.at(Alpha::radius(radius).unwrap(), mode);
            let doc = ShapeDocument::cpu(&shape, &points, family);
            let mut ours = Vec::new();
            write_json(&doc, &mut ours).unwrap();
            let s = doc.shape;
            let reference = ShapeJson {
                alpha: AlphaJson {
                    radius: (!family.is_weighted()).then(|| s.alpha.as_radius()),
                    squared: s.alpha.as_squared(),
                },
                mode: s.mode.name(),
                backend: doc.backend,
                adapter: doc.adapter,
                crs: doc.crs.map(|c| c.name()),
                input_points: doc.points.len(),
                unique_points: doc.unique_points,
                duplicates: doc.duplicates,
                weighted: family.is_weighted().then_some(true),
                hidden_vertices: doc.hidden_vertices,
                triangles: &s.triangles,
                regular_edges: &s.regular_edges,
                singular_edges: &s.singular_edges,
                singular_vertices: &s.singular_vertices,
                polygons: &s.polygons,
                area: s.area,
                perimeter: s.perimeter,
                regions: s.regions,
                holes: s.holes,
                betti: s.betti,
            };
            let mut theirs = serde_json::to_vec(&reference).unwrap();
            theirs.push(b'\n');
            assert!(
                ours == theirs,
                "radius {radius}: {} vs {} bytes",
                ours.len(),
                theirs.len()
            );
        }
    }
}
