//! Shape writers: JSON (the CLI contract), GeoJSON and WKT (through the `geojson` and `wkt`
//! crates on geo-types), SVG and PNG pictures, and OBJ / PLY meshes. Every writer streams to a `Write`;
//! [`output::write_file_atomically`](super::output::write_file_atomically) gives the "never a half-written file" guarantee.

use std::io::Write;
use std::path::Path;

use serde::Serialize;

use crate::classification::Mode;
use crate::polygons::Polygon;
use crate::shape::Shape;
use crate::topology::PersistencePair;
use crate::triangulation::Triangulation;

use super::picture::{hex, View, FILL, OUTLINE, POINT, SINGULAR};

/// Output formats.
///
/// ```
/// use alphashade_core::io::write::OutputFormat;
/// assert_eq!("wkt".parse::<OutputFormat>(), Ok(OutputFormat::Wkt));
/// assert!("xyz".parse::<OutputFormat>().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputFormat {
    /// The CLI contract's JSON document.
    Json,
    /// A GeoJSON FeatureCollection: the polygons (MultiPolygon) with the measures as
    /// properties, plus singular edges and vertices in GENERAL mode.
    GeoJson,
    /// WKT: a MULTIPOLYGON (a GEOMETRYCOLLECTION with the singular parts in GENERAL mode).
    Wkt,
    /// An SVG picture (y up, like the data).
    Svg,
    /// A Wavefront OBJ mesh of the interior triangles (z = 0).
    Obj,
    /// An ascii PLY mesh of the interior triangles (z = 0).
    Ply,
    /// A PNG picture, the same as the SVG (feature `png`).
    Png,
}

impl OutputFormat {
    /// The format named by a file's extension, if any.
    ///
    /// ```
    /// use alphashade_core::io::write::OutputFormat;
    /// use std::path::Path;
    /// assert_eq!(OutputFormat::from_path(Path::new("shape.SVG")), Some(OutputFormat::Svg));
    /// assert_eq!(OutputFormat::from_path(Path::new("shape.txt")), None);
    /// assert_eq!(OutputFormat::from_path(Path::new("shape")), None);
    /// ```
    pub fn from_path(path: &Path) -> Option<OutputFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        ext.parse().ok()
    }
}

impl std::str::FromStr for OutputFormat {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        Ok(match s {
            "json" => OutputFormat::Json,
            "geojson" => OutputFormat::GeoJson,
            "wkt" => OutputFormat::Wkt,
            "svg" => OutputFormat::Svg,
            "obj" => OutputFormat::Obj,
            "ply" => OutputFormat::Ply,
            "png" => OutputFormat::Png,
            _ => {
                return Err(format!(
                "unknown output format '{s}' (expected json, geojson, wkt, svg, obj, ply or png)"
            ))
            }
        })
    }
}

/// A shape with what a document about it needs besides: the input coordinates (by input
/// index), the point counts and duplicate groups, and which backend computed it.
///
/// ```
/// use alphashade_core::{io::write::ShapeDocument, Alpha, AlphaShape, Mode};
/// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
/// let shape = AlphaShape::new(&points).unwrap().at(Alpha::radius(1.0).unwrap(), Mode::Regularized);
/// let doc = ShapeDocument { shape: &shape, points: &points, unique_points: 4, duplicates: &[], backend: "cpu", adapter: None };
/// let mut wkt = Vec::new();
/// alphashade_core::io::write::write_shape(&doc, alphashade_core::io::write::OutputFormat::Wkt, &mut wkt).unwrap();
/// assert!(String::from_utf8(wkt).unwrap().starts_with("MULTIPOLYGON"));
/// ```
#[derive(Debug, Clone, Copy)]
pub struct ShapeDocument<'a> {
    /// The shape.
    pub shape: &'a Shape,
    /// Input coordinates, by input index.
    pub points: &'a [[f64; 2]],
    /// Number of unique points.
    pub unique_points: usize,
    /// Groups of identical input points.
    pub duplicates: &'a [Vec<u32>],
    /// `"cpu"` or `"gpu"`.
    pub backend: &'a str,
    /// The GPU adapter's name, if the GPU computed it.
    pub adapter: Option<&'a str>,
}

impl<'a> ShapeDocument<'a> {
    /// The document of a shape the CPU computed from triangulation `t` of `points`.
    ///
    /// ```
    /// use alphashade_core::io::write::{write_shape, OutputFormat, ShapeDocument};
    /// use alphashade_core::{Alpha, AlphaShape, Mode};
    /// let points = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 0.0]];
    /// let family = AlphaShape::new(&points).unwrap();
    /// let shape = family.at(Alpha::radius(1.0).unwrap(), Mode::Regularized);
    /// let doc = ShapeDocument::cpu(&shape, &points, family.triangulation());
    /// assert_eq!((doc.unique_points, doc.duplicates.len(), doc.backend), (3, 1, "cpu"));
    /// let mut json = Vec::new();
    /// write_shape(&doc, OutputFormat::Json, &mut json).unwrap();
    /// assert!(String::from_utf8(json).unwrap().contains(r#""duplicates":[[1,3]]"#));
    /// ```
    pub fn cpu(shape: &'a Shape, points: &'a [[f64; 2]], t: &'a Triangulation) -> Self {
        ShapeDocument {
            shape,
            points,
            unique_points: t.unique_points(),
            duplicates: t.duplicate_groups(),
            backend: "cpu",
            adapter: None,
        }
    }
}

#[derive(Serialize)]
struct AlphaJson {
    radius: f64,
    squared: f64,
}

/// The shape JSON as one struct: what [`write_json`] writes field by field (a test checks
/// they agree byte for byte).
#[cfg(test)]
#[derive(Serialize)]
struct ShapeJson<'a> {
    alpha: AlphaJson,
    mode: &'a str,
    backend: &'a str,
    adapter: Option<&'a str>,
    input_points: usize,
    unique_points: usize,
    duplicates: &'a [Vec<u32>],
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

impl Serialize for Polygon {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("Polygon", 2)?;
        st.serialize_field("exterior", &self.exterior)?;
        st.serialize_field("holes", &self.holes)?;
        st.end()
    }
}

/// Writes `doc` in `format`.
///
/// ```
/// use alphashade_core::io::write::{write_shape, OutputFormat};
/// # use alphashade_core::{io::write::ShapeDocument, Alpha, AlphaShape, Mode};
/// # let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
/// # let shape = AlphaShape::new(&points).unwrap().at(Alpha::radius(1.0).unwrap(), Mode::Regularized);
/// # let doc = ShapeDocument { shape: &shape, points: &points, unique_points: 4, duplicates: &[], backend: "cpu", adapter: None };
/// let mut obj = Vec::new();
/// write_shape(&doc, OutputFormat::Obj, &mut obj).unwrap();
/// let obj = String::from_utf8(obj).unwrap();
/// assert_eq!(obj.lines().filter(|l| l.starts_with("v ")).count(), 4);
/// assert_eq!(obj.lines().filter(|l| l.starts_with("f ")).count(), 2);
/// ```
pub fn write_shape<W: Write + ?Sized>(
    doc: &ShapeDocument<'_>,
    format: OutputFormat,
    out: &mut W,
) -> std::io::Result<()> {
    match format {
        OutputFormat::Json => write_json(doc, out),
        OutputFormat::GeoJson => write_geojson(doc, out),
        OutputFormat::Wkt => write_wkt(doc, out),
        OutputFormat::Svg => write_svg(doc, out),
        OutputFormat::Obj => write_obj(doc, out),
        OutputFormat::Ply => write_ply(doc, out),
        #[cfg(feature = "png")]
        OutputFormat::Png => super::png::write_png(doc, out),
        #[cfg(not(feature = "png"))]
        OutputFormat::Png => Err(std::io::Error::other(
            "PNG output needs alphashade's `png` feature",
        )),
    }
}

/// The CLI contract's JSON (see `design/CLI.md`).
///
/// ```
/// use alphashade_core::{io::write::ShapeDocument, Alpha, AlphaShape, Mode};
/// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
/// let shape = AlphaShape::new(&points).unwrap().at(Alpha::radius(1.0).unwrap(), Mode::Regularized);
/// let doc = ShapeDocument { shape: &shape, points: &points, unique_points: 4, duplicates: &[], backend: "cpu", adapter: None };
/// let mut json = Vec::new();
/// alphashade_core::io::write::write_json(&doc, &mut json).unwrap();
/// let json = String::from_utf8(json).unwrap();
/// assert!(json.contains(r#""area":1.0"#) && json.contains(r#""betti":[1,0]"#));
/// ```
pub fn write_json<W: Write + ?Sized>(doc: &ShapeDocument<'_>, out: &mut W) -> std::io::Result<()> {
    write_json_fields(doc, out, |json| {
        json.index_array("triangles", &doc.shape.triangles)
    })
}

/// [`write_json`] with the shape's triangle list copied from `text`, the triangles of the
/// shape's triangulation formatted once — `in_shape(tri)` says, by triangle id, which are
/// the shape's (its interior triangles: [`crate::AlphaShape::prepared_interior`]). The
/// same bytes, at a fraction of the time, for several shapes of one filtration. An error
/// (some bytes written) when the selection is not the shape's triangles — not as many, or
/// not the same first and last (a text of another triangulation, say).
///
/// ```
/// use alphashade_core::io::write::{write_json, write_json_sharing, ShapeDocument, TriangleText};
/// use alphashade_core::{Alpha, AlphaShape, Mode};
/// let points = alphashade_core::generate::uniform(5000, 2);
/// let family = AlphaShape::new(&points).unwrap();
/// let t = family.triangulation();
/// let text = TriangleText::new(t);
/// let alphas = [Alpha::radius(0.01).unwrap(), Alpha::radius(0.02).unwrap()];
/// family.prepare_regions(&alphas);
/// for alpha in alphas {
///     let shape = family.at(alpha, Mode::Regularized);
///     let doc = ShapeDocument::cpu(&shape, &points, t);
///     let in_shape = family.prepared_interior(alpha).unwrap();
///     let (mut plain, mut shared) = (Vec::new(), Vec::new());
///     write_json(&doc, &mut plain).unwrap();
///     write_json_sharing(&doc, &text, &in_shape, &mut shared).unwrap();
///     assert_eq!(plain, shared);
/// }
/// ```
pub fn write_json_sharing<W: Write + ?Sized>(
    doc: &ShapeDocument<'_>,
    text: &TriangleText,
    in_shape: &impl Fn(usize) -> bool,
    out: &mut W,
) -> std::io::Result<()> {
    write_json_fields(doc, out, |json| {
        json.key("triangles")?;
        let (written, ends) = text.write_list(&mut *json.out, in_shape)?;
        // The selection must be the shape's: as many triangles, the same first and last.
        let shape = &doc.shape.triangles;
        let tuple = |t: &[u32; 3]| {
            let mut tuple = Vec::new();
            push_index_tuple(&mut tuple, t);
            tuple
        };
        let same_ends = match (ends, shape.first(), shape.last()) {
            (Some([first, last]), Some(a), Some(b)) => {
                text.tuple(first) == tuple(a) && text.tuple(last) == tuple(b)
            }
            (None, None, None) => true,
            _ => false,
        };
        if written != shape.len() || !same_ends {
            return Err(std::io::Error::other(format!(
                "the shared text's selection ({written} triangles) is not the shape's ({})",
                shape.len()
            )));
        }
        Ok(())
    })
}

/// The fields of `ShapeJson`, in its order, with the long lists formatted in parallel:
/// byte for byte what serde_json writes for the struct (a test checks), at a fraction of
/// the time for millions of triangles; the triangles' field written by `triangles`.
fn write_json_fields<W: Write + ?Sized>(
    doc: &ShapeDocument<'_>,
    out: &mut W,
    triangles: impl FnOnce(&mut JsonObject<'_, W>) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let s = doc.shape;
    let alpha = AlphaJson {
        radius: s.alpha.radius_value(),
        squared: s.alpha.squared_radius(),
    };
    let mut json = JsonObject::new(out)?;
    json.field("alpha", &alpha)?;
    json.field("mode", s.mode.name())?;
    json.field("backend", doc.backend)?;
    json.field("adapter", &doc.adapter)?;
    json.field("input_points", &doc.points.len())?;
    json.field("unique_points", &doc.unique_points)?;
    json.array("duplicates", doc.duplicates)?;
    triangles(&mut json)?;
    json.index_array("regular_edges", &s.regular_edges)?;
    json.index_array("singular_edges", &s.singular_edges)?;
    json.array("singular_vertices", &s.singular_vertices)?;
    json.polygons("polygons", &s.polygons)?;
    json.field("area", &s.area)?;
    json.field("perimeter", &s.perimeter)?;
    json.field("regions", &s.regions)?;
    json.field("holes", &s.holes())?;
    json.field("betti", &s.betti)?;
    json.end()?;
    out.write_all(b"\n")
}

/// Every triangle's JSON tuple (`[a,b,c]`: its input indices as [`Shape::triangles`] has
/// them), formatted once for a triangulation — what the JSON of several shapes of one
/// filtration shares ([`write_json_sharing`]): each copies the runs of its triangles
/// instead of formatting them.
/// About 30 bytes a triangle.
#[derive(Debug, Clone)]
pub struct TriangleText {
    blocks: Vec<TextBlock>,
}

/// The tuples of [`TEXT_BLOCK`] consecutive triangles, each followed by a comma, and where
/// each ends (past its comma).
#[derive(Debug, Clone)]
struct TextBlock {
    text: Vec<u8>,
    ends: Vec<u32>,
}

/// Triangles a [`TextBlock`] holds.
const TEXT_BLOCK: usize = 1 << 14;

impl TriangleText {
    /// The tuples of every triangle of `t`, by triangle id.
    pub fn new(t: &Triangulation) -> Self {
        Self::of_input_triangles(t.input_triangles())
    }

    /// The tuples of `triangles`, the [`Triangulation::input_triangles`] of a triangulation:
    /// what [`TriangleText::new`] makes of it, for a text formatted while the triangulation
    /// is still finding its edges ([`Triangulation::new_beside`]).
    ///
    /// ```
    /// use alphashade_core::{generate, io::write::TriangleText, Triangulation};
    /// let points = generate::uniform(2000, 4);
    /// let (t, text) = Triangulation::new_beside(&points, TriangleText::of_input_triangles).unwrap();
    /// assert_eq!(format!("{text:?}"), format!("{:?}", TriangleText::new(&t)));
    /// ```
    pub fn of_input_triangles(triangles: &[[u32; 3]]) -> Self {
        let blocks = crate::parallel::map_chunks(triangles, TEXT_BLOCK, |chunk| {
            let mut text = Vec::with_capacity(chunk.len() * 26);
            let ends = chunk
                .iter()
                .map(|tri| {
                    push_index_tuple(&mut text, tri);
                    text.push(b',');
                    text.len() as u32
                })
                .collect();
            TextBlock { text, ends }
        });
        TriangleText { blocks }
    }

    /// Heap memory held, in bytes.
    pub fn heap_bytes(&self) -> usize {
        self.blocks
            .iter()
            .map(|b| b.text.capacity() + 4 * b.ends.capacity())
            .sum()
    }

    /// `[`, the tuples of the triangles `in_shape` holds, in id order and comma-separated,
    /// `]` to `out`, the runs of consecutive ones written straight from the text, many in
    /// one vectored write (a file's writes then copy each byte once, into the page cache,
    /// not first into a buffer); how many, and the first and last. (One shape's list on
    /// one core: the shapes that share a text are written side by side.)
    fn write_list<W: Write + ?Sized>(
        &self,
        out: &mut W,
        in_shape: &impl Fn(usize) -> bool,
    ) -> std::io::Result<(usize, Option<[usize; 2]>)> {
        use std::io::IoSlice;
        // Up to IOV_MAX runs or ~1 MiB a write: above the buffer's size, so a buffered
        // writer hands them on to the file.
        const RUNS: usize = 1024;
        const BYTES: usize = 1 << 20;
        let mut runs: Vec<IoSlice<'_>> = Vec::with_capacity(RUNS);
        let mut bytes = 0;
        out.write_all(b"[")?;
        let (mut written, mut ends) = (0, None::<[usize; 2]>);
        // Each tuple is followed by its comma, so each run goes with its last comma — all
        // but the final run, which is held back until it is known to be the final one.
        let mut held: Option<&[u8]> = None;
        for (k, block) in self.blocks.iter().enumerate() {
            let base = k * TEXT_BLOCK;
            let mut i = 0;
            while i < block.ends.len() {
                if !in_shape(base + i) {
                    i += 1;
                    continue;
                }
                let first = i;
                while i < block.ends.len() && in_shape(base + i) {
                    i += 1;
                }
                let run = &block.text[block.start(first)..block.ends[i - 1] as usize];
                if let Some(previous) = held.replace(run) {
                    bytes += previous.len();
                    runs.push(IoSlice::new(previous));
                    if runs.len() == RUNS || bytes >= BYTES {
                        write_all_vectored(out, &mut runs)?;
                        bytes = 0;
                    }
                }
                written += i - first;
                let run = [base + first, base + i - 1];
                ends = Some(ends.map_or(run, |[start, _]| [start, run[1]]));
            }
        }
        if let Some(last) = held {
            runs.push(IoSlice::new(&last[..last.len() - 1]));
        }
        write_all_vectored(out, &mut runs)?;
        out.write_all(b"]")?;
        Ok((written, ends))
    }

    /// Triangle `tri`'s tuple (without its comma).
    fn tuple(&self, tri: usize) -> &[u8] {
        let block = &self.blocks[tri / TEXT_BLOCK];
        let i = tri % TEXT_BLOCK;
        &block.text[block.start(i)..block.ends[i] as usize - 1]
    }
}

impl TextBlock {
    /// Where the block's `i`-th tuple starts (past the comma of the one before).
    fn start(&self, i: usize) -> usize {
        if i == 0 {
            0
        } else {
            self.ends[i - 1] as usize
        }
    }
}

/// Writes all of `slices` to `out`, however much each vectored write takes, and empties it.
fn write_all_vectored<W: Write + ?Sized>(
    out: &mut W,
    slices: &mut Vec<std::io::IoSlice<'_>>,
) -> std::io::Result<()> {
    let mut rest = &mut slices[..];
    std::io::IoSlice::advance_slices(&mut rest, 0); // (past any empty ones)
    while !rest.is_empty() {
        match out.write_vectored(rest) {
            Ok(0) => return Err(std::io::ErrorKind::WriteZero.into()),
            Ok(n) => std::io::IoSlice::advance_slices(&mut rest, n),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    slices.clear();
    Ok(())
}

/// A JSON object written field by field, compact, as serde_json writes a struct — with
/// [`JsonObject::array`] formatting long lists on every core.
///
/// ```
/// use alphashade_core::io::write::JsonObject;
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
    /// alphashade_core::io::write::JsonObject::new(&mut out).unwrap().end().unwrap();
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
    /// let mut json = alphashade_core::io::write::JsonObject::new(&mut out).unwrap();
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
    /// alphashade_core::io::write::JsonObject::new(&mut a).unwrap().array("v", &values).unwrap();
    /// alphashade_core::io::write::JsonObject::new(&mut b).unwrap().field("v", &values).unwrap();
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
    /// alphashade_core::io::write::JsonObject::new(&mut a).unwrap().numbers("v", &values).unwrap();
    /// alphashade_core::io::write::JsonObject::new(&mut b).unwrap().field("v", &values).unwrap();
    /// assert_eq!(a, b);
    /// ```
    pub fn numbers(&mut self, name: &str, values: &[f64]) -> std::io::Result<()> {
        self.blocks(name, values, |text, &v| {
            push_number(text, v);
            Ok(())
        })
    }

    /// The persistence pairs as CLI.md has them, `{"dim":…,"birth":…,"death":…}` (`death`
    /// `null` when infinite), written directly: the same bytes as serde_json's.
    ///
    /// ```
    /// use alphashade_core::{io::write::JsonObject, PersistencePair};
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
    /// alphashade_core::io::write::JsonObject::new(&mut a).unwrap().index_array("t", &triangles).unwrap();
    /// alphashade_core::io::write::JsonObject::new(&mut b).unwrap().field("t", &triangles).unwrap();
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
    /// alphashade_core::io::write::JsonObject::new(&mut a).unwrap().polygons("p", &polygons).unwrap();
    /// alphashade_core::io::write::JsonObject::new(&mut b).unwrap().field("p", &polygons).unwrap();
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
    /// let mut json = alphashade_core::io::write::JsonObject::new(&mut out).unwrap();
    /// json.field("a", &1).unwrap();
    /// json.end().unwrap();
    /// assert_eq!(out, br#"{"a":1}"#);
    /// ```
    pub fn end(self) -> std::io::Result<()> {
        self.out.write_all(b"}")
    }
}

fn ring_coords(ring: &[u32], points: &[[f64; 2]]) -> geo_types::LineString<f64> {
    // geo-types closes the ring (repeats the first coordinate), as OGC wants.
    ring.iter()
        .map(|&i| {
            let p = points[i as usize];
            geo_types::coord! { x: p[0], y: p[1] }
        })
        .collect()
}

/// The polygons as a geo-types MultiPolygon (exterior counter-clockwise, holes clockwise).
///
/// ```
/// use alphashade_core::{io::write::to_multi_polygon, Alpha, AlphaShape, Mode};
/// let points = alphashade_core::generate::annulus(2000, 0.5, 1.0, 1);
/// let shape = AlphaShape::new(&points).unwrap().at(Alpha::radius(0.08).unwrap(), Mode::Regularized);
/// let multi = to_multi_polygon(&shape, &points);
/// assert_eq!((multi.0.len(), multi.0[0].interiors().len()), (1, 1)); // one polygon, one hole
/// let ring = &multi.0[0].exterior().0;
/// assert_eq!(ring.first(), ring.last()); // closed, as OGC wants
/// ```
pub fn to_multi_polygon(shape: &Shape, points: &[[f64; 2]]) -> geo_types::MultiPolygon<f64> {
    geo_types::MultiPolygon(
        shape
            .polygons
            .iter()
            .map(|p| {
                geo_types::Polygon::new(
                    ring_coords(&p.exterior, points),
                    p.holes.iter().map(|h| ring_coords(h, points)).collect(),
                )
            })
            .collect(),
    )
}

fn singular_lines(shape: &Shape, points: &[[f64; 2]]) -> geo_types::MultiLineString<f64> {
    geo_types::MultiLineString(
        shape
            .singular_edges
            .iter()
            .map(|e| ring_coords(e, points))
            .map(|mut l| {
                l.0.truncate(2);
                l
            })
            .collect(),
    )
}

fn singular_points(shape: &Shape, points: &[[f64; 2]]) -> geo_types::MultiPoint<f64> {
    shape
        .singular_vertices
        .iter()
        .map(|&i| geo_types::Point::new(points[i as usize][0], points[i as usize][1]))
        .collect()
}

fn write_geojson<W: Write + ?Sized>(doc: &ShapeDocument<'_>, out: &mut W) -> std::io::Result<()> {
    let s = doc.shape;
    let mut properties = geojson::JsonObject::new();
    properties.insert("part".into(), "polygons".into());
    properties.insert("alpha_radius".into(), s.alpha.radius_value().into());
    properties.insert("alpha_squared".into(), s.alpha.squared_radius().into());
    properties.insert("mode".into(), s.mode.name().into());
    properties.insert("area".into(), s.area.into());
    properties.insert("perimeter".into(), s.perimeter.into());
    properties.insert("regions".into(), s.regions.into());
    properties.insert("holes".into(), s.holes().into());
    properties.insert("betti".into(), serde_json::json!(s.betti));
    let feature = |value: geojson::Value, props: geojson::JsonObject| geojson::Feature {
        bbox: None,
        geometry: Some(geojson::Geometry::new(value)),
        id: None,
        properties: Some(props),
        foreign_members: None,
    };
    let mut features = vec![feature(
        geojson::Value::from(&to_multi_polygon(s, doc.points)),
        properties,
    )];
    if s.mode == Mode::General {
        let part = |name: &str| {
            let mut p = geojson::JsonObject::new();
            p.insert("part".into(), name.into());
            p
        };
        features.push(feature(
            geojson::Value::from(&singular_lines(s, doc.points)),
            part("singular_edges"),
        ));
        features.push(feature(
            geojson::Value::from(&singular_points(s, doc.points)),
            part("singular_vertices"),
        ));
    }
    let fc = geojson::FeatureCollection {
        bbox: None,
        features,
        foreign_members: None,
    };
    serde_json::to_writer(&mut *out, &fc)?;
    out.write_all(b"\n")
}

fn write_wkt<W: Write + ?Sized>(doc: &ShapeDocument<'_>, out: &mut W) -> std::io::Result<()> {
    use wkt::ToWkt;
    let s = doc.shape;
    let mp = to_multi_polygon(s, doc.points);
    let text = if s.mode == Mode::General
        && (!s.singular_edges.is_empty() || !s.singular_vertices.is_empty())
    {
        geo_types::GeometryCollection::new_from(vec![
            geo_types::Geometry::MultiPolygon(mp),
            geo_types::Geometry::MultiLineString(singular_lines(s, doc.points)),
            geo_types::Geometry::MultiPoint(singular_points(s, doc.points)),
        ])
        .wkt_string()
    } else {
        mp.wkt_string()
    };
    out.write_all(text.as_bytes())?;
    out.write_all(b"\n")
}

fn write_svg<W: Write + ?Sized>(doc: &ShapeDocument<'_>, out: &mut W) -> std::io::Result<()> {
    let s = doc.shape;
    let pts = doc.points;
    let view = View::fit(pts, 1000.0, 20.0);
    let tx = |p: [f64; 2]| view.map(p);
    let (w, h, dot) = (view.width, view.height, view.dot);
    writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {w:.2} {h:.2}" width="{w:.0}" height="{h:.0}">"#
    )?;
    writeln!(
        out,
        "<title>alpha-shape, radius {} ({}), area {}, {} regions, betti {:?}</title>",
        s.alpha.radius_value(),
        s.mode.name(),
        s.area,
        s.regions,
        s.betti
    )?;
    writeln!(
        out,
        r##"<rect width="100%" height="100%" fill="#ffffff"/>"##
    )?;
    writeln!(
        out,
        r#"<g fill="{}" fill-opacity="{:.2}" stroke="{}" stroke-width="1" stroke-linejoin="round" fill-rule="evenodd">"#,
        hex(FILL),
        FILL[3] as f64 / 255.0,
        hex(OUTLINE)
    )?;
    for poly in &s.polygons {
        out.write_all(b"<path d=\"")?;
        for ring in std::iter::once(&poly.exterior).chain(&poly.holes) {
            for (k, &i) in ring.iter().enumerate() {
                let (x, y) = tx(pts[i as usize]);
                write!(out, "{}{x:.2} {y:.2} ", if k == 0 { 'M' } else { 'L' })?;
            }
            out.write_all(b"Z ")?;
        }
        out.write_all(b"\"/>\n")?;
    }
    writeln!(out, "</g>")?;
    if !s.singular_edges.is_empty() {
        writeln!(out, r#"<g stroke="{}" stroke-width="1.2">"#, hex(SINGULAR))?;
        for e in &s.singular_edges {
            let (ax, ay) = tx(pts[e[0] as usize]);
            let (bx, by) = tx(pts[e[1] as usize]);
            writeln!(
                out,
                r#"<line x1="{ax:.2}" y1="{ay:.2}" x2="{bx:.2}" y2="{by:.2}"/>"#
            )?;
        }
        writeln!(out, "</g>")?;
    }
    writeln!(out, r#"<g fill="{}">"#, hex(POINT))?;
    for &p in pts {
        let (x, y) = tx(p);
        writeln!(out, r#"<circle cx="{x:.2}" cy="{y:.2}" r="{dot:.2}"/>"#)?;
    }
    writeln!(out, "</g>")?;
    if !s.singular_vertices.is_empty() {
        writeln!(out, r#"<g fill="{}">"#, hex(SINGULAR))?;
        for &i in &s.singular_vertices {
            let (x, y) = tx(pts[i as usize]);
            writeln!(
                out,
                r#"<circle cx="{x:.2}" cy="{y:.2}" r="{:.2}"/>"#,
                dot * 1.6
            )?;
        }
        writeln!(out, "</g>")?;
    }
    writeln!(out, "</svg>")
}

/// The mesh of the interior triangles: used input indices in ascending order, and the
/// triangles re-indexed onto them.
fn mesh(shape: &Shape, points: &[[f64; 2]]) -> (Vec<[f64; 2]>, Vec<[u32; 3]>) {
    let mut used: Vec<u32> = shape.triangles.iter().flatten().copied().collect();
    used.sort_unstable();
    used.dedup();
    let mut local = std::collections::HashMap::with_capacity(used.len());
    for (k, &i) in used.iter().enumerate() {
        local.insert(i, k as u32);
    }
    let positions = used.iter().map(|&i| points[i as usize]).collect();
    let faces = shape
        .triangles
        .iter()
        .map(|t| t.map(|i| local[&i]))
        .collect();
    (positions, faces)
}

fn write_obj<W: Write + ?Sized>(doc: &ShapeDocument<'_>, out: &mut W) -> std::io::Result<()> {
    let (positions, faces) = mesh(doc.shape, doc.points);
    writeln!(
        out,
        "# alphashade: alpha radius {}, {} mode",
        doc.shape.alpha.radius_value(),
        doc.shape.mode.name()
    )?;
    for p in &positions {
        writeln!(out, "v {} {} 0", p[0], p[1])?;
    }
    for f in &faces {
        writeln!(out, "f {} {} {}", f[0] + 1, f[1] + 1, f[2] + 1)?;
    }
    Ok(())
}

fn write_ply<W: Write + ?Sized>(doc: &ShapeDocument<'_>, out: &mut W) -> std::io::Result<()> {
    let (positions, faces) = mesh(doc.shape, doc.points);
    writeln!(
        out,
        "ply\nformat ascii 1.0\ncomment alphashade: alpha radius {}, {} mode",
        doc.shape.alpha.radius_value(),
        doc.shape.mode.name()
    )?;
    writeln!(
        out,
        "element vertex {}\nproperty double x\nproperty double y\nproperty double z",
        positions.len()
    )?;
    writeln!(
        out,
        "element face {}\nproperty list uchar uint vertex_indices\nend_header",
        faces.len()
    )?;
    for p in &positions {
        writeln!(out, "{} {} 0", p[0], p[1])?;
    }
    for f in &faces {
        writeln!(out, "3 {} {} {}", f[0], f[1], f[2])?;
    }
    Ok(())
}

/// Writes `items` as the texts `block_text` makes of them, blocks of a few thousand items
/// formatted side by side (with the `parallel` feature) and written in order with
/// `separator` between them; a few blocks per core are in flight, so memory stays bounded
/// whatever the list's length.
fn write_in_blocks<T: Sync, W: Write + ?Sized>(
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
fn push_number(text: &mut Vec<u8>, v: f64) {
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

/// The Betti curve as CSV: a `radius,b0,b1` header, then one row a step, formatted in
/// blocks side by side. A radius is written as the spectrum's JSON writes its values
/// (serde_json's shortest round-trip digits), so the two documents' radii match as text.
///
/// ```
/// let curve = [(0.0, 3, 0), (0.5, 1, 0), (0.625, 1, 1), (2.0, 1, 0)];
/// let mut text = Vec::new();
/// alphashade_core::io::write::write_betti_curve(&curve, &mut text).unwrap();
/// assert_eq!(text, b"radius,b0,b1\n0.0,3,0\n0.5,1,0\n0.625,1,1\n2.0,1,0\n");
/// ```
pub fn write_betti_curve<W: Write + ?Sized>(
    curve: &[(f64, usize, usize)],
    out: &mut W,
) -> std::io::Result<()> {
    out.write_all(b"radius,b0,b1\n")?;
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
    use crate::{generate, Alpha, AlphaShape, Mode};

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

    /// `write_json` writes exactly what serde_json writes for the whole `ShapeJson` struct,
    /// on shapes with duplicates, holes, singular simplices, and lists longer than the
    /// blocks formatted in parallel.
    #[test]
    fn field_by_field_json_equals_the_struct() {
        let mut points = generate::annulus(100_000, 0.3, 1.0, 5);
        points.extend_from_within(..10);
        let family = AlphaShape::new(&points).unwrap();
        for (radius, mode) in [
            (0.004, Mode::General),
            (0.01, Mode::Regularized),
            (1e-9, Mode::General),
        ] {
            let shape = family.at(Alpha::radius(radius).unwrap(), mode);
            let doc = ShapeDocument::cpu(&shape, &points, family.triangulation());
            let mut ours = Vec::new();
            write_json(&doc, &mut ours).unwrap();
            let s = doc.shape;
            let reference = ShapeJson {
                alpha: AlphaJson {
                    radius: s.alpha.radius_value(),
                    squared: s.alpha.squared_radius(),
                },
                mode: s.mode.name(),
                backend: doc.backend,
                adapter: doc.adapter,
                input_points: doc.points.len(),
                unique_points: doc.unique_points,
                duplicates: doc.duplicates,
                triangles: &s.triangles,
                regular_edges: &s.regular_edges,
                singular_edges: &s.singular_edges,
                singular_vertices: &s.singular_vertices,
                polygons: &s.polygons,
                area: s.area,
                perimeter: s.perimeter,
                regions: s.regions,
                holes: s.holes(),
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

    /// A writer that takes at most 37 bytes a write (and one slice a vectored write).
    struct Trickle(Vec<u8>);

    impl Write for Trickle {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            let n = buf.len().min(37);
            self.0.extend_from_slice(&buf[..n]);
            Ok(n)
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    /// The shared triangle text gives the same bytes as formatting, for selections that
    /// start, end and break at block borders (more triangles than a block), none, all and
    /// every other one; a selection of another size than the shape's is an error.
    #[test]
    fn shared_triangles_are_the_formatted_ones() {
        // (Enough triangles that all of them are more than one vectored write's bytes.)
        let points = generate::uniform(30_000, 6);
        let family = AlphaShape::new(&points).unwrap();
        let t = family.triangulation();
        let text = TriangleText::new(t);
        let n = t.triangles().len();
        assert!(n > 2 * TEXT_BLOCK);
        assert!(text.heap_bytes() > 1 << 20);
        let selections: Vec<Box<dyn Fn(usize) -> bool + Sync>> = vec![
            Box::new(|_| false),
            Box::new(|_| true),
            Box::new(|tri| tri % 2 == 1),
            Box::new(|tri| tri < TEXT_BLOCK),
            Box::new(move |tri| tri + 1 == n || tri == TEXT_BLOCK || tri + 1 == TEXT_BLOCK),
            Box::new(|tri| (tri / 7) % 3 != 0),
        ];
        let shape = family.at(Alpha::radius(0.01).unwrap(), Mode::Regularized);
        for in_shape in &selections {
            let triangles: Vec<[u32; 3]> = (0..n)
                .filter(|&tri| in_shape(tri))
                .map(|tri| t.input_triangles()[tri])
                .collect();
            let chosen = Shape {
                triangles,
                ..shape.clone()
            };
            let doc = ShapeDocument::cpu(&chosen, &points, t);
            let (mut plain, mut shared) = (Vec::new(), Vec::new());
            write_json(&doc, &mut plain).unwrap();
            write_json_sharing(&doc, &text, in_shape, &mut shared).unwrap();
            assert!(
                plain == shared,
                "{} against {} bytes",
                shared.len(),
                plain.len()
            );
            // The same through a small buffer, and through writes that take a few bytes
            // each (the vectored writes then end inside slices).
            let mut buffered = std::io::BufWriter::with_capacity(64, Vec::new());
            write_json_sharing(&doc, &text, in_shape, &mut buffered).unwrap();
            assert!(buffered.into_inner().unwrap() == plain);
            let mut trickle = Trickle(Vec::new());
            write_json_sharing(&doc, &text, in_shape, &mut trickle).unwrap();
            assert!(trickle.0 == plain);
        }
        let doc = ShapeDocument::cpu(&shape, &points, t);
        let wrong = write_json_sharing(&doc, &text, &|tri: usize| tri < 5, &mut Vec::new());
        assert!(wrong.unwrap_err().to_string().contains("not the shape's"));
        // A smaller family's shape, with the text of this triangulation: as many triangles
        // chosen, but not the same ones.
        let small = generate::uniform(300, 7);
        let other = AlphaShape::new(&small).unwrap();
        let alpha = Alpha::radius(0.08).unwrap();
        other.prepare_regions(&[alpha]);
        let shape = other.at(alpha, Mode::Regularized);
        assert!(!shape.triangles.is_empty());
        let doc = ShapeDocument::cpu(&shape, &small, other.triangulation());
        let in_shape = other.prepared_interior(alpha).unwrap();
        assert!(write_json_sharing(&doc, &text, &in_shape, &mut Vec::new()).is_err());
        let own = TriangleText::new(other.triangulation());
        let (mut plain, mut shared) = (Vec::new(), Vec::new());
        write_json(&doc, &mut plain).unwrap();
        write_json_sharing(&doc, &own, &in_shape, &mut shared).unwrap();
        assert!(plain == shared);
    }
}
