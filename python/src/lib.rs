//! `alphashade._alphashade`: the engine for the `alphashade` Python package. The Python
//! layer (`python/alphashade/`) checks and converts the inputs and builds the shapely and
//! GeoPandas objects; this module takes an (N, 2) float64 array and answers with NumPy
//! arrays and the command line's documents. The GIL is released while the engine runs, and
//! every failure is a Python exception (ValueError for what the caller gave), never a panic.

use std::sync::Mutex;

use alphashade::gpu::{Backend, ContextOptions, GpuAlphaShape, GpuContext, GpuError, WithFallback};
use alphashade::io::{write_shape, OutputFormat, ShapeDocument};
use alphashade::tiles::{BoundaryEdge, Cell, TileGrid, TilePieces};
use alphashade::{
    Alpha, AlphaShape, AreaFilter, Classification, Classifier, Cpu, Mesh, MeshOptions, Mode, Shape,
    Triangulation,
};
use numpy::{
    PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyRuntimeError, PyRuntimeWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

fn gpu_error(e: GpuError) -> PyErr {
    match e {
        GpuError::Shape(e) => value_error(e),
        e => PyRuntimeError::new_err(format!("the GPU failed: {e}")),
    }
}

/// The α from its convention's name and value (exact: never converted through a double).
fn alpha(kind: &str, value: f64) -> PyResult<Alpha> {
    match kind {
        "radius" => Alpha::radius(value),
        // A negative A is for weighted points, which this module does not take.
        "squared" if value < 0.0 => Err(alphashade::Error::InvalidAlpha(format!(
            "the squared radius must be a non-negative number, got {value}"
        ))),
        "squared" => Alpha::squared(value),
        "inverse" => Alpha::inverse(value),
        "inverse_squared" => Alpha::inverse_squared(value),
        _ => return Err(value_error(format!("unknown α convention {kind:?}"))),
    }
    .map_err(value_error)
}

fn mode(name: &str) -> PyResult<Mode> {
    name.parse().map_err(|e: String| value_error(e))
}

/// Rows of `K` values as a (rows, K) array.
fn matrix<'py, T: numpy::Element + Copy, const K: usize>(
    py: Python<'py>,
    rows: &[[T; K]],
) -> PyResult<Bound<'py, PyArray2<T>>> {
    let flat: Vec<T> = rows.iter().flatten().copied().collect();
    PyArray1::from_vec(py, flat).reshape([rows.len(), K])
}

fn indices<const K: usize>(rows: &[[u32; K]]) -> Vec<[i64; K]> {
    rows.iter().map(|r| r.map(i64::from)).collect()
}

/// Where the filtration lives: the CPU reference, or the GPU pipeline beside it (one per
/// family, so the variants' sizes do not matter).
#[allow(clippy::large_enum_variant)]
enum Engine {
    Cpu(AlphaShape),
    Gpu(GpuAlphaShape),
}

/// The α-filtration of a point set, built once (`AlphaShape` in Python).
#[pyclass(frozen, module = "alphashade._alphashade")]
struct Family {
    engine: Engine,
    /// What a GPU failure does (`auto`: the CPU answers, with a RuntimeWarning).
    backend: Backend,
    /// The input points, in input order (shapes name them by index).
    points: Vec<[f64; 2]>,
}

impl Family {
    fn family(&self) -> &AlphaShape {
        match &self.engine {
            Engine::Cpu(f) => f,
            Engine::Gpu(g) => g.family(),
        }
    }

    /// Runs `work` without the GIL with the family's classifier; a GPU failure that fell
    /// back to the CPU (under `auto`) is said afterwards as a RuntimeWarning.
    fn classifying<T: Send>(
        &self,
        py: Python<'_>,
        work: impl Send + FnOnce(&Classify<'_>) -> Result<T, GpuError>,
    ) -> PyResult<T> {
        let fell_back = Mutex::new(None);
        let out = py.detach(|| {
            work(&Classify {
                family: self,
                fell_back: &fell_back,
            })
        });
        if let Some(message) = fell_back.into_inner().unwrap_or(None) {
            let message = std::ffi::CString::new(message).map_err(value_error)?;
            PyErr::warn(py, &py.get_type::<PyRuntimeWarning>(), &message, 1)?;
        }
        out.map_err(gpu_error)
    }

    fn document<'a>(&'a self, shape: &'a Shape, adapter: &'a Option<String>) -> ShapeDocument<'a> {
        let doc = ShapeDocument::cpu(shape, &self.points, self.family());
        match &self.engine {
            Engine::Cpu(_) => doc,
            Engine::Gpu(_) => ShapeDocument {
                backend: "gpu",
                adapter: adapter.as_deref(),
                ..doc
            },
        }
    }
}

/// A family's classifier: the CPU's, or the GPU's with the backend's fallback (the
/// failure noted in `fell_back`).
struct Classify<'a> {
    family: &'a Family,
    fell_back: &'a Mutex<Option<String>>,
}

impl Classifier for Classify<'_> {
    type Error = GpuError;

    fn classify(
        &self,
        family: &AlphaShape,
        alpha: Alpha,
        mode: Mode,
    ) -> Result<Classification, GpuError> {
        match &self.family.engine {
            Engine::Cpu(_) => Ok(family.classify(alpha, mode)),
            Engine::Gpu(gpu) => WithFallback {
                gpu,
                backend: self.family.backend,
                on_fallback: |what: &str, e: &GpuError| {
                    if let Ok(mut note) = self.fell_back.lock() {
                        *note = Some(format!("the GPU failed {what} ({e}): using the CPU"));
                    }
                },
            }
            .classify(family, alpha, mode),
        }
    }

    fn mirrors_the_values(&self) -> bool {
        match &self.family.engine {
            Engine::Cpu(_) => Cpu.mirrors_the_values(),
            Engine::Gpu(gpu) => gpu.mirrors_the_values(),
        }
    }
}

#[pymethods]
impl Family {
    /// Triangulates `points`, an (N, 2) float64 array, on `backend` ("cpu", "gpu", "auto").
    #[new]
    fn new(py: Python<'_>, points: PyReadonlyArray2<'_, f64>, backend: &str) -> PyResult<Self> {
        if points.shape()[1] != 2 {
            return Err(value_error(format!(
                "points must be an (N, 2) array, not {:?}",
                points.shape()
            )));
        }
        let backend: Backend = backend.parse().map_err(value_error)?;
        // The family keeps one copy, to name coordinates by input index later.
        let points = coordinates(&points)?;
        py.detach(move || {
            let triangulation = Triangulation::new(&points).map_err(value_error)?;
            let gpu = if backend.wants_gpu(points.len()) {
                let found = GpuContext::new(&ContextOptions::default());
                let accepted = backend
                    .accept(found)
                    .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
                match accepted
                    .context
                    .map(|ctx| GpuAlphaShape::new(&ctx, triangulation.clone()))
                {
                    Some(Ok(gpu)) => Some(gpu),
                    // The points themselves are refused: no backend would take them.
                    Some(Err(GpuError::Shape(e))) => return Err(value_error(e)),
                    Some(Err(e)) if !backend.falls_back() => return Err(gpu_error(e)),
                    Some(Err(_)) | None => None,
                }
            } else {
                None
            };
            let engine = match gpu {
                Some(gpu) => Engine::Gpu(gpu),
                None => {
                    Engine::Cpu(AlphaShape::from_triangulation(triangulation).map_err(value_error)?)
                }
            };
            Ok(Family {
                engine,
                backend,
                points,
            })
        })
    }

    /// "cpu" or "gpu": where the shapes are classified.
    #[getter]
    fn backend(&self) -> &'static str {
        match self.engine {
            Engine::Cpu(_) => "cpu",
            Engine::Gpu(_) => "gpu",
        }
    }

    /// The GPU adapter's name, or None on the CPU.
    #[getter]
    fn adapter(&self) -> Option<String> {
        self.adapter_name()
    }

    #[getter]
    fn input_points(&self) -> usize {
        self.points.len()
    }

    #[getter]
    fn unique_points(&self) -> usize {
        self.family().triangulation().unique_points()
    }

    /// The shape at one α.
    fn shape(
        slf: Bound<'_, Self>,
        kind: &str,
        value: f64,
        mode_name: &str,
    ) -> PyResult<NativeShape> {
        let (a, m) = (alpha(kind, value)?, mode(mode_name)?);
        let (none, plain) = (AreaFilter::default(), MeshOptions::default());
        let family = slf.get();
        let shape = family.classifying(slf.py(), |classifier| {
            family.family().shape_with(classifier, a, m, &none, &plain)
        })?;
        Ok(NativeShape::new(slf.unbind(), shape))
    }

    /// The shapes at several α, made as one batch.
    fn shapes(
        slf: Bound<'_, Self>,
        alphas: Vec<(String, f64)>,
        mode_name: &str,
    ) -> PyResult<Vec<NativeShape>> {
        let m = mode(mode_name)?;
        let alphas: Vec<Alpha> = alphas
            .iter()
            .map(|(kind, value)| alpha(kind, *value))
            .collect::<PyResult<_>>()?;
        let family = slf.get();
        let shapes = family.classifying(slf.py(), |classifier| {
            let batch = family.family().batch(&alphas);
            let (none, plain) = (AreaFilter::default(), MeshOptions::default());
            alphas
                .iter()
                .map(|&a| batch.shape_with(classifier, a, m, &none, &plain))
                .collect::<Result<Vec<Shape>, GpuError>>()
        })?;
        let py = slf.py();
        let owner = slf.unbind();
        Ok(shapes
            .into_iter()
            .map(|s| NativeShape::new(owner.clone_ref(py), s))
            .collect())
    }

    /// The ascending critical radii of `mode`.
    fn spectrum<'py>(
        &self,
        py: Python<'py>,
        mode_name: &str,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let m = mode(mode_name)?;
        let radii = py.detach(|| self.family().spectrum(m));
        Ok(PyArray1::from_vec(py, radii))
    }

    /// Persistence pairs of the GENERAL filtration: rows of (dimension, birth, death), the
    /// radii; death inf for a class that never dies.
    fn persistence<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let pairs = py.detach(|| self.family().persistence());
        let rows: Vec<[f64; 3]> = pairs
            .iter()
            .map(|p| {
                [
                    p.dimension as f64,
                    p.birth,
                    p.death.unwrap_or(f64::INFINITY),
                ]
            })
            .collect();
        matrix(py, &rows)
    }

    /// The Betti curve: rows of (radius, b0, b1) where they change.
    fn betti_curve<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let curve = py.detach(|| self.family().betti_curve());
        let rows: Vec<[f64; 3]> = curve
            .iter()
            .map(|&(r, b0, b1)| [r, b0 as f64, b1 as f64])
            .collect();
        matrix(py, &rows)
    }

    /// The smallest radius covering every point, and the smallest with one region too
    /// (None where there is none).
    fn optimal_alpha(&self, py: Python<'_>) -> (Option<f64>, Option<f64>) {
        let best = py.detach(|| self.family().optimal_alpha());
        (
            best.all_points.map(|a| a.as_radius()),
            best.one_region.map(|a| a.as_radius()),
        )
    }

    /// For each row of `xy`: the region (polygon index) of the shape containing it, or -1.
    fn contains<'py>(
        &self,
        py: Python<'py>,
        kind: &str,
        value: f64,
        mode_name: &str,
        xy: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<i64>>> {
        let (a, m) = (alpha(kind, value)?, mode(mode_name)?);
        if xy.shape()[1] != 2 {
            return Err(value_error(format!(
                "xy must be an (N, 2) array, not {:?}",
                xy.shape()
            )));
        }
        let queries = coordinates(&xy)?;
        if queries.iter().flatten().any(|v| !v.is_finite()) {
            return Err(value_error("xy has a NaN or infinite coordinate"));
        }
        let regions = py.detach(|| {
            let q = self.family().query(a, m);
            q.contains_many(&queries)
                .into_iter()
                .map(|hit| hit.map_or(-1, |h| h.polygon as i64))
                .collect::<Vec<i64>>()
        });
        Ok(PyArray1::from_vec(py, regions))
    }

    /// The radius, area, perimeter and counts of the union of the disks of the α's radius.
    #[allow(clippy::type_complexity)]
    fn union_of_disks(
        &self,
        py: Python<'_>,
        kind: &str,
        value: f64,
    ) -> PyResult<(f64, f64, f64, usize, usize, usize)> {
        let a = alpha(kind, value)?;
        let u = py.detach(|| self.family().union_of_disks(a));
        Ok((
            u.radius,
            u.area,
            u.perimeter,
            u.vertices,
            u.edges,
            u.triangles,
        ))
    }

    /// The regularized shape's mesh: vertices (V, 2), triangles (T, 3) into them, each
    /// triangle's region, each vertex's input index.
    #[allow(clippy::type_complexity)]
    fn mesh<'py>(
        &self,
        py: Python<'py>,
        kind: &str,
        value: f64,
        protect_points: bool,
        prevent_windmills: bool,
        largest_region_only: bool,
    ) -> PyResult<(
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray2<i64>>,
        Bound<'py, PyArray1<i64>>,
        Bound<'py, PyArray1<i64>>,
    )> {
        let a = alpha(kind, value)?;
        let options = MeshOptions {
            protect_points,
            prevent_windmills,
            largest_region_only,
        };
        let mesh = self.classifying(py, |classifier| {
            let f = self.family();
            let classes = f.classes_with(
                classifier,
                a,
                Mode::Regularized,
                &AreaFilter::default(),
                &options,
            )?;
            Ok(Mesh::from_classification(f.triangulation(), &classes))
        })?;
        let triangles: Vec<[i64; 3]> = mesh
            .indices
            .chunks_exact(3)
            .map(|t| [i64::from(t[0]), i64::from(t[1]), i64::from(t[2])])
            .collect();
        Ok((
            matrix(py, &mesh.vertices)?,
            matrix(py, &triangles)?,
            PyArray1::from_vec(
                py,
                mesh.triangle_regions
                    .iter()
                    .map(|&r| i64::from(r))
                    .collect(),
            ),
            PyArray1::from_vec(
                py,
                mesh.input_indices.iter().map(|&i| i64::from(i)).collect(),
            ),
        ))
    }
}

/// One shape, with the family its indices refer to.
#[pyclass(frozen, module = "alphashade._alphashade")]
struct NativeShape {
    family: Py<Family>,
    shape: Shape,
}

impl NativeShape {
    fn new(family: Py<Family>, shape: Shape) -> Self {
        NativeShape { family, shape }
    }

    fn document_bytes(
        &self,
        py: Python<'_>,
        format: OutputFormat,
        per_region: bool,
    ) -> PyResult<String> {
        let family = self.family.get();
        let adapter = family.adapter_name();
        let mut out = Vec::new();
        let doc = ShapeDocument {
            per_region,
            ..family.document(&self.shape, &adapter)
        };
        py.detach(|| write_shape(&doc, format, &mut out))
            .map_err(value_error)?;
        String::from_utf8(out).map_err(value_error)
    }
}

impl Family {
    fn adapter_name(&self) -> Option<String> {
        match &self.engine {
            Engine::Cpu(_) => None,
            Engine::Gpu(g) => Some(g.context().adapter_name()),
        }
    }
}

#[pymethods]
impl NativeShape {
    #[getter]
    fn radius(&self) -> f64 {
        self.shape.alpha.as_radius()
    }
    #[getter]
    fn squared(&self) -> f64 {
        self.shape.alpha.as_squared()
    }
    #[getter]
    fn mode(&self) -> &'static str {
        self.shape.mode.name()
    }
    #[getter]
    fn area(&self) -> f64 {
        self.shape.area
    }
    #[getter]
    fn perimeter(&self) -> f64 {
        self.shape.perimeter
    }
    #[getter]
    fn regions(&self) -> usize {
        self.shape.regions
    }
    #[getter]
    fn holes(&self) -> usize {
        self.shape.holes
    }
    #[getter]
    fn betti(&self) -> (usize, usize) {
        (self.shape.betti[0], self.shape.betti[1])
    }
    #[getter]
    fn triangles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        matrix(py, &indices(&self.shape.triangles))
    }
    #[getter]
    fn regular_edges<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        matrix(py, &indices(&self.shape.regular_edges))
    }
    #[getter]
    fn singular_edges<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        matrix(py, &indices(&self.shape.singular_edges))
    }
    #[getter]
    fn singular_vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_vec(
            py,
            self.shape
                .singular_vertices
                .iter()
                .map(|&v| i64::from(v))
                .collect(),
        )
    }

    /// The polygons as shapely's ragged arrays: closed rings' coordinates (M, 2), each
    /// ring's start in them (rings + 1), each polygon's first ring (polygons + 1).
    #[allow(clippy::type_complexity)]
    fn ragged<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray1<i64>>,
        Bound<'py, PyArray1<i64>>,
    )> {
        let points = &self.family.get().points;
        let (mut coords, mut ring_offsets, mut polygon_offsets) =
            (Vec::new(), vec![0i64], vec![0i64]);
        for p in &self.shape.polygons {
            for ring in std::iter::once(&p.exterior).chain(&p.holes) {
                coords.extend(ring.iter().map(|&i| points[i as usize]));
                coords.push(points[ring[0] as usize]);
                ring_offsets.push(coords.len() as i64);
            }
            polygon_offsets.push(ring_offsets.len() as i64 - 1);
        }
        Ok((
            matrix(py, &coords)?,
            PyArray1::from_vec(py, ring_offsets),
            PyArray1::from_vec(py, polygon_offsets),
        ))
    }

    /// The command line's JSON document of this shape.
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        self.document_bytes(py, OutputFormat::Json, false)
    }

    /// The GeoJSON FeatureCollection (one feature per region with `explode`).
    #[pyo3(signature = (explode = false))]
    fn to_geojson(&self, py: Python<'_>, explode: bool) -> PyResult<String> {
        self.document_bytes(py, OutputFormat::GeoJson, explode)
    }
}

/// An (N, 2) float64 array's rows.
fn coordinates(points: &PyReadonlyArray2<'_, f64>) -> PyResult<Vec<[f64; 2]>> {
    if points.shape()[1] != 2 {
        return Err(value_error(format!(
            "points must be an (N, 2) array, not {:?}",
            points.shape()
        )));
    }
    // (An empty array's data pointer need not be aligned: no slice is made of it.)
    if points.shape()[0] == 0 {
        return Ok(Vec::new());
    }
    Ok(match points.as_slice() {
        Ok(flat) => flat.as_chunks::<2>().0.to_vec(),
        Err(_) => points
            .as_array()
            .rows()
            .into_iter()
            .map(|r| [r[0], r[1]])
            .collect(),
    })
}

/// The grid every worker rebuilds from the same three numbers (so all of them cut alike).
fn tile_grid(bounds: ([f64; 2], [f64; 2]), tile_size: f64) -> PyResult<TileGrid> {
    TileGrid::new(bounds.0, bounds.1, tile_size).map_err(value_error)
}

/// The halo width that makes a tile exact at `radius` on the grid of `bounds` and `tile_size`.
#[pyfunction]
fn tile_margin(bounds: ([f64; 2], [f64; 2]), tile_size: f64, radius: f64) -> PyResult<f64> {
    let alpha = Alpha::radius(radius).map_err(value_error)?;
    if alpha.is_infinite() {
        return Err(value_error(
            "an infinite radius's halo is every point: compute it on one machine",
        ));
    }
    Ok(tile_grid(bounds, tile_size)?.margin(radius))
}

/// The tiles that hold each point (its cell's and every halo of `margin` it falls in): a
/// (K, 3) int64 array of (row of `points`, column, row of the grid).
#[pyfunction]
fn tile_assignment<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    bounds: ([f64; 2], [f64; 2]),
    tile_size: f64,
    margin: f64,
) -> PyResult<Bound<'py, PyArray2<i64>>> {
    let points = coordinates(&points)?;
    let grid = tile_grid(bounds, tile_size)?;
    grid.check_copies(margin).map_err(value_error)?;
    let rows = py.detach(|| {
        let mut rows: Vec<[i64; 3]> = Vec::new();
        for (cell, ids) in grid.split(&points, margin) {
            for i in ids {
                rows.push([i64::from(i), i64::from(cell.column), i64::from(cell.row)]);
            }
        }
        rows
    });
    matrix(py, &rows)
}

/// The tile kernel: the pieces cell `cell` owns at each radius, from its tile's points
/// (with their global indices `ids`), as dicts of NumPy arrays.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn tile_pieces<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    ids: PyReadonlyArray1<'py, u32>,
    bounds: ([f64; 2], [f64; 2]),
    tile_size: f64,
    cell: (u32, u32),
    margin: f64,
    radii: Vec<f64>,
    mode: &str,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let points = coordinates(&points)?;
    let ids: Vec<u32> = if ids.len() == 0 {
        Vec::new()
    } else {
        ids.as_array().to_vec()
    };
    let grid = tile_grid(bounds, tile_size)?;
    let mode = self::mode(mode)?;
    let alphas = radii
        .iter()
        .map(|&r| alpha("radius", r))
        .collect::<PyResult<Vec<_>>>()?;
    let cell = Cell {
        column: cell.0,
        row: cell.1,
    };
    let pieces = py
        .detach(|| {
            alphashade::tiles::tile_pieces(&points, &ids, &grid, cell, margin, &alphas, mode)
        })
        .map_err(value_error)?;
    pieces.iter().map(|p| pieces_dict(py, p)).collect()
}

fn pieces_dict<'py>(py: Python<'py>, p: &TilePieces) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("cell", (p.cell.column, p.cell.row))?;
    d.set_item("radius", p.alpha.as_radius())?;
    d.set_item("mode", p.mode.name())?;
    d.set_item("triangles", matrix(py, &p.triangles)?)?;
    let ends: Vec<[u32; 2]> = p.regular_edges.iter().map(|b| b.ends).collect();
    let xy: Vec<[f64; 4]> = p
        .regular_edges
        .iter()
        .map(|b| {
            [
                b.points[0][0],
                b.points[0][1],
                b.points[1][0],
                b.points[1][1],
            ]
        })
        .collect();
    let components: Vec<u32> = p.regular_edges.iter().map(|b| b.component).collect();
    d.set_item("regular_ends", matrix(py, &ends)?)?;
    d.set_item("regular_points", matrix(py, &xy)?)?;
    d.set_item("regular_components", PyArray1::from_vec(py, components))?;
    d.set_item("singular_edges", matrix(py, &p.singular_edges)?)?;
    d.set_item(
        "singular_vertices",
        PyArray1::from_slice(py, &p.singular_vertices),
    )?;
    let crossing_edges: Vec<[u32; 2]> = p.crossings.iter().map(|c| c.0).collect();
    let crossing_components: Vec<u32> = p.crossings.iter().map(|c| c.1).collect();
    d.set_item("crossing_edges", matrix(py, &crossing_edges)?)?;
    d.set_item(
        "crossing_components",
        PyArray1::from_vec(py, crossing_components),
    )?;
    d.set_item("components", p.components)?;
    d.set_item("counts", PyArray1::from_slice(py, &p.counts))?;
    d.set_item("area", p.area)?;
    d.set_item("perimeter", p.perimeter)?;
    Ok(d)
}

/// A pieces dict back (from any worker: checked, never trusted).
fn pieces_of(d: &Bound<'_, PyDict>) -> PyResult<TilePieces> {
    fn get<'py>(d: &Bound<'py, PyDict>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        d.get_item(key)?
            .ok_or_else(|| value_error(format!("tile pieces without {key:?}")))
    }
    fn rows<'py, T: numpy::Element + Copy + 'static, const K: usize>(
        d: &Bound<'py, PyDict>,
        key: &str,
    ) -> PyResult<Vec<[T; K]>> {
        let any = get(d, key)?;
        let a = any.cast::<PyArray2<T>>()?.readonly();
        if a.shape()[0] == 0 {
            return Ok(Vec::new()); // (its data pointer need not be aligned)
        }
        if a.shape()[1] != K {
            return Err(value_error(format!("tile pieces' {key:?} is not (N, {K})")));
        }
        Ok(a.as_array()
            .rows()
            .into_iter()
            .map(|r| std::array::from_fn(|k| r[k]))
            .collect())
    }
    fn vector<'py, T: numpy::Element + Copy + 'static>(
        d: &Bound<'py, PyDict>,
        key: &str,
    ) -> PyResult<Vec<T>> {
        let any = get(d, key)?;
        let a = any.cast::<PyArray1<T>>()?.readonly();
        if a.len() == 0 {
            return Ok(Vec::new());
        }
        Ok(a.as_array().to_vec())
    }
    let (column, row): (u32, u32) = get(d, "cell")?.extract()?;
    let radius: f64 = get(d, "radius")?.extract()?;
    let mode_name: String = get(d, "mode")?.extract()?;
    let ends: Vec<[u32; 2]> = rows(d, "regular_ends")?;
    let xy: Vec<[f64; 4]> = rows(d, "regular_points")?;
    let components: Vec<u32> = vector(d, "regular_components")?;
    let crossing_edges: Vec<[u32; 2]> = rows(d, "crossing_edges")?;
    let crossing_components: Vec<u32> = vector(d, "crossing_components")?;
    let counts: Vec<u64> = vector(d, "counts")?;
    if xy.len() != ends.len()
        || components.len() != ends.len()
        || crossing_components.len() != crossing_edges.len()
        || counts.len() != 3
    {
        return Err(value_error("tile pieces whose arrays do not match"));
    }
    Ok(TilePieces {
        cell: Cell { column, row },
        alpha: alpha("radius", radius)?,
        mode: mode(&mode_name)?,
        triangles: rows(d, "triangles")?,
        regular_edges: ends
            .iter()
            .zip(&xy)
            .zip(&components)
            .map(|((&ends, p), &component)| BoundaryEdge {
                ends,
                points: [[p[0], p[1]], [p[2], p[3]]],
                component,
            })
            .collect(),
        singular_edges: rows(d, "singular_edges")?,
        singular_vertices: vector(d, "singular_vertices")?,
        // What only a document of the merged shape reads (Python makes none from it).
        singular_points: Vec::new(),
        unique_points: 0,
        duplicates: Vec::new(),
        crossings: crossing_edges
            .into_iter()
            .zip(crossing_components)
            .collect(),
        components: get(d, "components")?.extract()?,
        counts: [counts[0], counts[1], counts[2]],
        area: get(d, "area")?.extract()?,
        perimeter: get(d, "perimeter")?.extract()?,
    })
}

/// A ring as Python gets it: its global indices and their coordinates.
type Ring<'py> = (Bound<'py, PyArray1<u32>>, Bound<'py, PyArray2<f64>>);

/// Merges every tile's pieces at one radius: a dict with the polygons (rings of global
/// indices and their coordinates), the regions, holes, Betti numbers, area, perimeter and
/// the sorted lists.
#[pyfunction]
fn merge_tiles<'py>(
    py: Python<'py>,
    pieces: Vec<Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let pieces = pieces.iter().map(pieces_of).collect::<PyResult<Vec<_>>>()?;
    let merged = py
        .detach(|| alphashade::tiles::merge(pieces))
        .map_err(value_error)?;
    let s = &merged.shape;
    let d = PyDict::new(py);
    let ring = |r: &[u32]| -> PyResult<Ring<'py>> {
        let xy = merged
            .ring_coordinates(r)
            .ok_or_else(|| value_error("a ring vertex without coordinates"))?;
        Ok((PyArray1::from_slice(py, r), matrix(py, &xy)?))
    };
    let polygons = s
        .polygons
        .iter()
        .map(|p| {
            Ok((
                ring(&p.exterior)?,
                p.holes
                    .iter()
                    .map(|h| ring(h))
                    .collect::<PyResult<Vec<_>>>()?,
            ))
        })
        .collect::<PyResult<Vec<_>>>()?;
    d.set_item("polygons", polygons)?;
    d.set_item("radius", s.alpha.as_radius())?;
    d.set_item("mode", s.mode.name())?;
    d.set_item("regions", s.regions)?;
    d.set_item("holes", s.holes)?;
    d.set_item("betti", (s.betti[0], s.betti[1]))?;
    d.set_item("area", s.area)?;
    d.set_item("perimeter", s.perimeter)?;
    d.set_item("triangles", matrix(py, &indices(&s.triangles))?)?;
    d.set_item("regular_edges", matrix(py, &indices(&s.regular_edges))?)?;
    d.set_item("singular_edges", matrix(py, &indices(&s.singular_edges))?)?;
    let vertices: Vec<i64> = s.singular_vertices.iter().map(|&v| i64::from(v)).collect();
    d.set_item("singular_vertices", PyArray1::from_vec(py, vertices))?;
    Ok(d)
}

/// The points of a file by alphashade's own readers (delimited text, GeoJSON, PLY, LAS/LAZ;
/// the format from the extension unless named), with the CRS's name where the file gives one
/// (a LAS header's, a GeoJSON `crs`); LAS/LAZ thinned to `classes` when given.
#[pyfunction]
#[pyo3(signature = (path, format=None, classes=None))]
fn read_points<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    format: Option<String>,
    classes: Option<Vec<u8>>,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Option<String>)> {
    use alphashade::io::read::{read_file, InputFormat, ReadOptions};
    let format = format
        .map(|f| f.parse::<InputFormat>())
        .transpose()
        .map_err(value_error)?;
    let options = ReadOptions {
        classes,
        ..Default::default()
    };
    let file = py
        .detach(|| read_file(&path, format, &options))
        .map_err(value_error)?;
    Ok((matrix(py, &file.points)?, file.crs.map(|c| c.name())))
}

#[pymodule]
fn _alphashade(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Family>()?;
    m.add_class::<NativeShape>()?;
    m.add_function(wrap_pyfunction!(tile_margin, m)?)?;
    m.add_function(wrap_pyfunction!(tile_assignment, m)?)?;
    m.add_function(wrap_pyfunction!(tile_pieces, m)?)?;
    m.add_function(wrap_pyfunction!(merge_tiles, m)?)?;
    m.add_function(wrap_pyfunction!(read_points, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
