//! [`ShapeDocument`]: a shape with what a file about it says besides (the input points,
//! duplicates, the backend), and the [`OutputFormat`]s it is written in.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::crs::Crs;
use crate::alpha_shape::AlphaShape;
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::shape::Shape;

/// Output formats.
///
/// ```
/// use alphashade_core::io::OutputFormat;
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
    /// A GeoPackage (feature `gpkg`): a layer `regions` of one polygon per region with its
    /// area, perimeter, holes and the α; in GENERAL mode layers `singular_edges` and
    /// `singular_vertices`; the CRS.
    Gpkg,
    /// A FlatGeobuf file (feature `fgb`): a polygon feature per region with its area,
    /// perimeter, holes and the α; in GENERAL mode the singular edges and vertices; the CRS.
    Fgb,
}

impl OutputFormat {
    /// Every format, in the order messages list them.
    pub const ALL: [OutputFormat; 9] = [
        OutputFormat::Json,
        OutputFormat::GeoJson,
        OutputFormat::Wkt,
        OutputFormat::Svg,
        OutputFormat::Png,
        OutputFormat::Obj,
        OutputFormat::Ply,
        OutputFormat::Gpkg,
        OutputFormat::Fgb,
    ];

    /// The extension of the format's files, which is also its name on the command line.
    ///
    /// ```
    /// use alphashade_core::io::OutputFormat;
    /// for format in OutputFormat::ALL {
    ///     assert_eq!(format.extension().parse::<OutputFormat>(), Ok(format));
    /// }
    /// ```
    pub fn extension(self) -> &'static str {
        match self {
            OutputFormat::Json => "json",
            OutputFormat::GeoJson => "geojson",
            OutputFormat::Wkt => "wkt",
            OutputFormat::Svg => "svg",
            OutputFormat::Png => "png",
            OutputFormat::Obj => "obj",
            OutputFormat::Ply => "ply",
            OutputFormat::Gpkg => "gpkg",
            OutputFormat::Fgb => "fgb",
        }
    }

    /// The format's name in messages.
    pub fn name(self) -> &'static str {
        match self {
            OutputFormat::Json => "JSON",
            OutputFormat::GeoJson => "GeoJSON",
            OutputFormat::Wkt => "WKT",
            OutputFormat::Svg => "SVG",
            OutputFormat::Png => "PNG",
            OutputFormat::Obj => "OBJ",
            OutputFormat::Ply => "PLY",
            OutputFormat::Gpkg => "GeoPackage",
            OutputFormat::Fgb => "FlatGeobuf",
        }
    }

    /// The formats' names as a message lists them: `json, geojson, …, gpkg or fgb`.
    fn listed() -> String {
        let names: Vec<&str> = Self::ALL.iter().map(|f| f.extension()).collect();
        let (last, rest) = names.split_last().expect("there are formats");
        format!("{} or {last}", rest.join(", "))
    }
}

impl OutputFormat {
    /// The format named by a file's extension, if any.
    ///
    /// ```
    /// use alphashade_core::io::OutputFormat;
    /// use std::path::{Path, PathBuf};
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
        OutputFormat::ALL
            .into_iter()
            .find(|f| f.extension() == s)
            .ok_or_else(|| {
                format!(
                    "unknown output format '{s}' (expected {})",
                    OutputFormat::listed()
                )
            })
    }
}

/// The input points a document reads: all of them, or (a shape merged from tiles, whose
/// points were never in memory together) the coordinates of those its features use.
///
/// ```
/// use alphashade_core::io::DocumentPoints;
/// use std::collections::HashMap;
/// let all = [[0.0, 0.0], [1.0, 0.0]];
/// let points = DocumentPoints::from(&all);
/// assert_eq!((points.len(), points.at(1)), (2, [1.0, 0.0]));
/// let used = HashMap::from([(7, [2.0, 3.0])]);
/// let points = DocumentPoints::Used { input_points: 10, by_index: &used };
/// assert_eq!((points.len(), points.at(7), points.all()), (10, [2.0, 3.0], None));
/// ```
#[derive(Debug, Clone, Copy)]
pub enum DocumentPoints<'a> {
    /// Every input point, by input index.
    All(&'a [[f64; 2]]),
    /// How many input points there are, and the coordinates of those the shape's polygons
    /// and singular simplices use (by input index).
    Used {
        /// How many input points there are.
        input_points: usize,
        /// The coordinates of the points the shape's features use, by input index.
        by_index: &'a HashMap<u32, [f64; 2]>,
    },
}

impl<'a> DocumentPoints<'a> {
    /// How many input points there are.
    pub fn len(&self) -> usize {
        match self {
            DocumentPoints::All(points) => points.len(),
            DocumentPoints::Used { input_points, .. } => *input_points,
        }
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Input point `index`'s coordinates (NaN for one a [`DocumentPoints::Used`] lacks:
    /// [`ShapeDocument::check_points`] rules that out before a document is written).
    pub fn at(&self, index: u32) -> [f64; 2] {
        match self {
            DocumentPoints::All(points) => points[index as usize],
            DocumentPoints::Used { by_index, .. } => {
                by_index.get(&index).copied().unwrap_or([f64::NAN; 2])
            }
        }
    }

    /// Every input point, where the document has them (the pictures draw them all).
    pub fn all(&self) -> Option<&'a [[f64; 2]]> {
        match self {
            DocumentPoints::All(points) => Some(points),
            DocumentPoints::Used { .. } => None,
        }
    }
}

impl<'a> From<&'a [[f64; 2]]> for DocumentPoints<'a> {
    fn from(points: &'a [[f64; 2]]) -> Self {
        DocumentPoints::All(points)
    }
}

impl<'a> From<&'a Vec<[f64; 2]>> for DocumentPoints<'a> {
    fn from(points: &'a Vec<[f64; 2]>) -> Self {
        DocumentPoints::All(points)
    }
}

impl<'a, const N: usize> From<&'a [[f64; 2]; N]> for DocumentPoints<'a> {
    fn from(points: &'a [[f64; 2]; N]) -> Self {
        DocumentPoints::All(points)
    }
}

/// A shape with what a document about it needs besides: the input coordinates (by input
/// index), the point counts and duplicate groups, and which backend computed it.
///
/// ```
/// use alphashade_core::{io::ShapeDocument, Alpha, AlphaShape, Mode};
/// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
/// let shape = AlphaShape::new(&points).unwrap().at(Alpha::radius(1.0).unwrap(), Mode::Regularized);
/// let doc = ShapeDocument { shape: &shape, points: (&points).into(), unique_points: 4, duplicates: &[], backend: "cpu", adapter: None, mesh: None, crs: None, per_region: false, hidden_vertices: None };
/// let mut wkt = Vec::new();
/// alphashade_core::io::write_shape(&doc, alphashade_core::io::OutputFormat::Wkt, &mut wkt).unwrap();
/// assert!(String::from_utf8(wkt).unwrap().starts_with("MULTIPOLYGON"));
/// ```
#[derive(Debug, Clone, Copy)]
pub struct ShapeDocument<'a> {
    /// The shape.
    pub shape: &'a Shape,
    /// Input coordinates, by input index.
    pub points: DocumentPoints<'a>,
    /// Number of unique points (distinct positions: a weighted family's hidden points
    /// included).
    pub unique_points: usize,
    /// Groups of identical input points.
    pub duplicates: &'a [Vec<u32>],
    /// `"cpu"` or `"gpu"`.
    pub backend: &'a str,
    /// The GPU adapter's name, if the GPU computed it.
    pub adapter: Option<&'a str>,
    /// The shape's triangles as a mesh, for the mesh formats (OBJ, PLY).
    pub mesh: Option<&'a Mesh>,
    /// The points' CRS, written where the format holds one (JSON, GeoJSON, GeoPackage,
    /// FlatGeobuf, a `.prj` beside WKT).
    pub crs: Option<&'a Crs>,
    /// GeoJSON: one feature per region, each with its area, perimeter and holes, instead of
    /// one MultiPolygon feature with the shape's measures.
    pub per_region: bool,
    /// A weighted family's hidden points (input indices, ascending: the points whose power
    /// cell is empty, no vertex); `None` for unweighted points. JSON then says
    /// `"weighted": true` and lists them as `hidden_vertices`.
    pub hidden_vertices: Option<&'a [u32]>,
}

impl<'a> ShapeDocument<'a> {
    /// The document of a shape the CPU computed from `family`, the α-shapes of `points`.
    ///
    /// ```
    /// use alphashade_core::io::{write_shape, OutputFormat, ShapeDocument};
    /// use alphashade_core::{Alpha, AlphaShape, Mode};
    /// let points = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 0.0]];
    /// let family = AlphaShape::new(&points).unwrap();
    /// let shape = family.at(Alpha::radius(1.0).unwrap(), Mode::Regularized);
    /// let doc = ShapeDocument::cpu(&shape, &points, &family);
    /// assert_eq!((doc.unique_points, doc.duplicates.len(), doc.backend), (3, 1, "cpu"));
    /// let mut json = Vec::new();
    /// write_shape(&doc, OutputFormat::Json, &mut json).unwrap();
    /// assert!(String::from_utf8(json).unwrap().contains(r#""duplicates":[[1,3]]"#));
    /// ```
    pub fn cpu(shape: &'a Shape, points: &'a [[f64; 2]], family: &'a AlphaShape) -> Self {
        let t = family.triangulation();
        ShapeDocument {
            shape,
            points: points.into(),
            unique_points: t.unique_points() + t.hidden_vertices().len(),
            duplicates: t.duplicate_groups(),
            backend: "cpu",
            adapter: None,
            mesh: None,
            crs: None,
            per_region: false,
            hidden_vertices: family.is_weighted().then(|| t.hidden_vertices()),
        }
    }

    /// The α as a radius, where it is one: `None` for a weighted family, whose α is the
    /// amount A added to every weight (a disc's squared radius is w + A), no radius.
    ///
    /// ```
    /// use alphashade_core::io::ShapeDocument;
    /// use alphashade_core::{Alpha, AlphaShape, Mode};
    /// let points = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
    /// let plain = AlphaShape::new(&points).unwrap();
    /// let shape = plain.at(Alpha::radius(2.0).unwrap(), Mode::General);
    /// assert_eq!(ShapeDocument::cpu(&shape, &points, &plain).alpha_radius(), Some(2.0));
    /// let weighted = AlphaShape::weighted(&points, &[0.1, 0.2, 0.3]).unwrap();
    /// let shape = weighted.at(Alpha::squared(-0.05).unwrap(), Mode::General);
    /// let doc = ShapeDocument::cpu(&shape, &points, &weighted);
    /// assert_eq!(doc.alpha_radius(), None);
    /// assert_eq!(doc.alpha_words(), "A = -0.05 (weighted)");
    /// ```
    pub fn alpha_radius(&self) -> Option<f64> {
        self.hidden_vertices
            .is_none()
            .then(|| self.shape.alpha.as_radius())
    }

    /// The α in words for a caption or a description: `radius R`, or `A = x (weighted)`.
    pub fn alpha_words(&self) -> String {
        match self.alpha_radius() {
            Some(r) => format!("radius {r}"),
            None => format!("A = {} (weighted)", self.shape.alpha.as_squared()),
        }
    }

    /// Whether the document has the coordinates `format` writes: a picture draws every point
    /// (a document of only the [`DocumentPoints::Used`] has none), a polygon or singular
    /// simplex needs its vertices'. An error says which.
    pub fn check_points(&self, format: OutputFormat) -> std::io::Result<()> {
        let DocumentPoints::Used { by_index, .. } = self.points else {
            return Ok(());
        };
        if matches!(format, OutputFormat::Svg | OutputFormat::Png) {
            return Err(std::io::Error::other(format!(
                "{} draws every input point: this document holds only the shape's (a tiled \
                 shape): write json, geojson, wkt, gpkg or fgb",
                format.name()
            )));
        }
        let s = self.shape;
        let rings = s
            .polygons
            .iter()
            .flat_map(|p| std::iter::once(&p.exterior).chain(&p.holes))
            .flatten();
        let used = rings
            .chain(s.singular_edges.iter().flatten())
            .chain(&s.singular_vertices);
        match used.copied().find(|i| !by_index.contains_key(i)) {
            None => Ok(()),
            Some(i) => Err(std::io::Error::other(format!(
                "the document lacks the coordinates of input point {i}, a vertex of the shape"
            ))),
        }
    }

    /// The document with the points' CRS.
    pub fn with_crs(self, crs: Option<&'a Crs>) -> Self {
        ShapeDocument { crs, ..self }
    }

    /// The `.prj` file beside a WKT output at `path` (written in `format`), with its text,
    /// where the document has a CRS whose WKT definition is known.
    ///
    /// ```
    /// use alphashade_core::io::{Crs, OutputFormat, ShapeDocument};
    /// use alphashade_core::{Alpha, AlphaShape, Mode};
    /// let points = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
    /// let family = AlphaShape::new(&points).unwrap();
    /// let shape = family.at(Alpha::radius(1.0).unwrap(), Mode::Regularized);
    /// let crs = Crs::Epsg(25832);
    /// let doc = ShapeDocument::cpu(&shape, &points, &family).with_crs(Some(&crs));
    /// let (prj, text) = doc.prj_beside("out/shape.wkt".as_ref(), OutputFormat::Wkt).unwrap();
    /// assert_eq!(prj, std::path::Path::new("out/shape.prj"));
    /// assert!(text.starts_with(r#"PROJCS["ETRS89 / UTM zone 32N""#));
    /// // GeoJSON holds its CRS; a .prj is never the output itself.
    /// assert!(doc.prj_beside("shape.geojson".as_ref(), OutputFormat::GeoJson).is_none());
    /// assert!(doc.prj_beside("shape.prj".as_ref(), OutputFormat::Wkt).is_none());
    /// ```
    pub fn prj_beside(&self, path: &Path, format: OutputFormat) -> Option<(PathBuf, String)> {
        let prj = path.with_extension("prj");
        if format != OutputFormat::Wkt || prj == path {
            return None;
        }
        let wkt = self.crs?.wkt()?;
        Some((prj, wkt.into_owned()))
    }

    /// Writes the document to `path` in the format its extension names (`.json`,
    /// `.geojson`, `.wkt`, `.svg`, `.png`, `.gpkg`, `.fgb`; `.obj` and `.ply` need
    /// [`ShapeDocument::mesh`]),
    /// whole or not at all ([`super::output::write_file_atomically`]), and a WKT output's
    /// `.prj` beside it where the CRS is known ([`Self::prj_beside`]). An unknown extension
    /// is refused before anything is written.
    ///
    /// ```
    /// use alphashade_core::{io::ShapeDocument, Alpha, AlphaShape, Mode};
    /// let dir = tempfile::tempdir().unwrap();
    /// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    /// let family = AlphaShape::new(&points).unwrap();
    /// let shape = family.at(Alpha::radius(1.0).unwrap(), Mode::Regularized);
    /// let doc = ShapeDocument::cpu(&shape, &points, &family);
    /// doc.write_file(dir.path().join("square.wkt")).unwrap();
    /// let wkt = std::fs::read_to_string(dir.path().join("square.wkt")).unwrap();
    /// assert_eq!(wkt, "MULTIPOLYGON(((0 0,1 0,1 1,0 1,0 0)))\n");
    /// let refused = doc.write_file(dir.path().join("square.shp")).unwrap_err();
    /// assert!(refused.to_string().contains("expected json, geojson"));
    /// assert!(doc.write_file(dir.path().join("square.obj")).is_err()); // no mesh
    /// assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1); // nothing else written
    /// ```
    pub fn write_file(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let format = path
            .extension()
            .and_then(|e| e.to_str())
            .ok_or_else(|| {
                Error::Usage(format!(
                    "{}: no extension to name the format ({})",
                    path.display(),
                    OutputFormat::listed()
                ))
            })?
            .to_ascii_lowercase()
            .parse::<OutputFormat>()
            .map_err(|e| Error::Usage(format!("{}: {e}", path.display())))?;
        super::output::write_file_atomically(path, &[], |w| super::write_shape(self, format, w))?;
        if let Some((prj, text)) = self.prj_beside(path, format) {
            super::output::write_file_atomically(&prj, &[], |w| {
                std::io::Write::write_all(w, text.as_bytes())
            })?;
        }
        Ok(())
    }
}
