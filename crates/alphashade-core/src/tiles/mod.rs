//! Tiles: the α-shape of a point set from pieces, each computed from one cell's points and a
//! halo of its neighbours' — for point sets larger than one machine holds. The proof that a
//! halo of 3r makes every piece exact, the ownership rules and the merge are in
//! `docs/TILES.md`.
//!
//! [`TileGrid`] cuts the plane into cells; [`tile_pieces`] is the tile kernel (pure: points
//! with their global indices in, owned pieces out); [`merge`] joins the pieces of every tile
//! into the [`Shape`] one machine computes, with the same polygons. [`tiled_shape`] runs the
//! three in memory; [`file::shapes_of_file`] runs them on a file larger than memory.

#[cfg(feature = "io")]
pub mod file;

use std::collections::HashMap;

use crate::alpha::Alpha;
use crate::alpha_shape::AlphaShape;
use crate::classification::{Class, Mode};
use crate::error::{Error, Result};
use crate::geometry::orientation;
use crate::measure::CompensatedSum;
use crate::polygons::{rings_into_polygons, Polygon};
use crate::shape::Shape;
use crate::triangulation::NONE;
use crate::union_find::DisjointSets;

/// One cell of a [`TileGrid`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Cell {
    /// Column, from the left.
    pub column: u32,
    /// Row, from the bottom.
    pub row: u32,
}

/// Square cells of one size over a bounding box: cell `(i, j)` holds the points with
/// `⌊(x − x₀)/size⌋ = i` and `⌊(y − y₀)/size⌋ = j` (the last column and row also take the
/// box's far edges), so every point has exactly one cell.
///
/// ```
/// use alphashade_core::tiles::{Cell, TileGrid};
/// let grid = TileGrid::new([0.0, 0.0], [10.0, 4.0], 5.0).unwrap();
/// assert_eq!((grid.columns(), grid.rows()), (2, 1));
/// assert_eq!(grid.cell_of([5.0, 1.0]), Cell { column: 1, row: 0 }); // a border: the right cell
/// assert_eq!(grid.cell_of([10.0, 4.0]), Cell { column: 1, row: 0 }); // the far corner
/// assert!(TileGrid::new([0.0, 0.0], [1.0, 1.0], 0.0).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TileGrid {
    origin: [f64; 2],
    size: f64,
    columns: u32,
    rows: u32,
    /// The largest coordinate magnitude: the scale of the ownership points' rounding.
    magnitude: f64,
}

/// Cells a grid may have at most (a tile's pieces are addressed by a `u32`).
pub const MAX_CELLS: u64 = 1 << 32;

/// Tiles one point may be copied into at most (see [`TileGrid::check_copies`]).
pub const MAX_COPIES: f64 = 4096.0;

impl TileGrid {
    /// Cells of side `size` over the box from `min` to `max`.
    pub fn new(min: [f64; 2], max: [f64; 2], size: f64) -> Result<Self> {
        let finite = min.iter().chain(&max).all(|v| v.is_finite());
        if !(size.is_finite() && size > 0.0 && finite) || min[0] > max[0] || min[1] > max[1] {
            return Err(Error::Tiles(format!(
                "tiles of size {size} over [{min:?}, {max:?}]: a tile size is a positive \
                 finite number over a finite box"
            )));
        }
        let count = |k: usize| ((max[k] - min[k]) / size).ceil().max(1.0);
        let (columns, rows) = (count(0), count(1));
        if columns * rows > MAX_CELLS as f64 {
            return Err(Error::Tiles(format!(
                "tiles of size {size}: {columns} × {rows} cells, more than {MAX_CELLS}"
            )));
        }
        let magnitude = min.iter().chain(&max).fold(0.0f64, |m, v| m.max(v.abs()));
        Ok(TileGrid {
            origin: min,
            size,
            columns: columns as u32,
            rows: rows as u32,
            magnitude,
        })
    }

    /// The grid over `points`' bounding box.
    pub fn over(points: &[[f64; 2]], size: f64) -> Result<Self> {
        let (min, max) = crate::geometry::bounding_box(points).unwrap_or(([0.0; 2], [0.0; 2]));
        Self::new(min, max, size)
    }

    /// Columns of cells.
    pub fn columns(&self) -> u32 {
        self.columns
    }

    /// Rows of cells.
    pub fn rows(&self) -> u32 {
        self.rows
    }

    /// The side of a cell.
    pub fn size(&self) -> f64 {
        self.size
    }

    /// Every cell, row by row.
    pub fn cells(&self) -> impl Iterator<Item = Cell> + '_ {
        (0..self.rows)
            .flat_map(move |row| (0..self.columns).map(move |column| Cell { column, row }))
    }

    /// The cell that owns position `p` (clamped into the grid).
    pub fn cell_of(&self, p: [f64; 2]) -> Cell {
        let index = |k: usize, n: u32| {
            let i = ((p[k] - self.origin[k]) / self.size).floor();
            if i.is_nan() || i < 0.0 {
                0
            } else {
                (i as u64).min(u64::from(n) - 1) as u32
            }
        };
        Cell {
            column: index(0, self.columns),
            row: index(1, self.rows),
        }
    }

    /// The halo width that makes a tile exact at `radius`: 3r, and room for the rounding of
    /// the ownership points (docs/TILES.md).
    pub fn margin(&self, radius: f64) -> f64 {
        3.0 * radius * (1.0 + 1e-9) + 1e-9 * (self.magnitude + self.size)
    }

    /// About how many tiles hold each point with a halo of `margin` (its cell's and the
    /// halos it falls in): 1 for no halo, large when the cells are small beside the halo.
    pub fn copies(&self, margin: f64) -> f64 {
        let side = ((self.size + 2.0 * margin) / self.size).ceil();
        let (columns, rows) = (f64::from(self.columns), f64::from(self.rows));
        side.min(columns) * side.min(rows)
    }

    /// Refuses a halo of `margin` that would copy every point into more than
    /// [`MAX_COPIES`] tiles (cells far smaller than the radius).
    pub fn check_copies(&self, margin: f64) -> Result<()> {
        let copies = self.copies(margin);
        if copies > MAX_COPIES {
            return Err(Error::Tiles(format!(
                "tiles of size {} with a halo of {margin} would hold each point {copies:.0} \
                 times (at most {MAX_COPIES}): choose tiles larger than the radius",
                self.size
            )));
        }
        Ok(())
    }

    /// Whether `p` lies in cell `cell` grown by `margin` on every side (closed).
    pub fn in_tile(&self, cell: Cell, margin: f64, p: [f64; 2]) -> bool {
        let lo = [
            self.origin[0] + f64::from(cell.column) * self.size,
            self.origin[1] + f64::from(cell.row) * self.size,
        ];
        (0..2).all(|k| p[k] >= lo[k] - margin && p[k] <= lo[k] + self.size + margin)
    }

    /// The cells whose tile (the cell grown by `margin`) holds `p`.
    ///
    /// ```
    /// use alphashade_core::tiles::{Cell, TileGrid};
    /// let grid = TileGrid::new([0.0, 0.0], [10.0, 10.0], 5.0).unwrap();
    /// assert_eq!(grid.tiles_of([1.0, 1.0], 0.5).count(), 1);
    /// let at_the_centre: Vec<Cell> = grid.tiles_of([5.0, 5.0], 0.5).collect();
    /// assert_eq!(at_the_centre.len(), 4);
    /// ```
    pub fn tiles_of(&self, p: [f64; 2], margin: f64) -> impl Iterator<Item = Cell> + '_ {
        // Cells within reach of the point's own (never more than the grid).
        let cells = f64::from(self.columns.max(self.rows));
        let reach = (margin / self.size).ceil().min(cells) as i64 + 1;
        let home = self.cell_of(p);
        let (c0, r0) = (i64::from(home.column), i64::from(home.row));
        let columns = (c0 - reach).max(0)..=(c0 + reach).min(i64::from(self.columns) - 1);
        ((r0 - reach).max(0)..=(r0 + reach).min(i64::from(self.rows) - 1))
            .flat_map(move |row| {
                columns.clone().map(move |column| Cell {
                    column: column as u32,
                    row: row as u32,
                })
            })
            .filter(move |&cell| self.in_tile(cell, margin, p))
    }

    /// The input indices of each cell's tile (its points and its halo of `margin`), in the
    /// order of [`TileGrid::cells`]; cells with no point in reach are left out.
    pub fn split(&self, points: &[[f64; 2]], margin: f64) -> Vec<(Cell, Vec<u32>)> {
        let mut tiles: HashMap<Cell, Vec<u32>> = HashMap::new();
        for (i, &p) in points.iter().enumerate() {
            for cell in self.tiles_of(p, margin) {
                tiles.entry(cell).or_default().push(i as u32);
            }
        }
        let mut out: Vec<(Cell, Vec<u32>)> = tiles.into_iter().collect();
        out.sort_by_key(|(c, _)| (c.row, c.column));
        out
    }
}

/// A regular edge as a tile reports it: its ends (global indices, the interior on the left),
/// their coordinates, and the tile's component of its interior triangle.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundaryEdge {
    /// Tail and head, global indices.
    pub ends: [u32; 2],
    /// Their coordinates.
    pub points: [[f64; 2]; 2],
    /// The tile's component of the interior triangle on its left.
    pub component: u32,
}

/// What one tile owns of the α-shape at one α: global indices throughout.
#[derive(Debug, Clone, PartialEq)]
pub struct TilePieces {
    /// The tile's cell.
    pub cell: Cell,
    /// The α.
    pub alpha: Alpha,
    /// The mode.
    pub mode: Mode,
    /// Owned interior triangles, counter-clockwise from their smallest index.
    pub triangles: Vec<[u32; 3]>,
    /// Regular edges of the owned interior triangles.
    pub regular_edges: Vec<BoundaryEdge>,
    /// Owned singular edges, `[smaller, larger]` (GENERAL mode).
    pub singular_edges: Vec<[u32; 2]>,
    /// Owned singular vertices (GENERAL mode).
    pub singular_vertices: Vec<u32>,
    /// The coordinates of the owned singular edges' ends and singular vertices.
    pub singular_points: Vec<(u32, [f64; 2])>,
    /// Interior edges from an owned interior triangle to one another tile owns: the edge
    /// (`[smaller, larger]`) and the owned triangle's component.
    pub crossings: Vec<([u32; 2], u32)>,
    /// Components of the owned interior triangles (joined across edges between two of them).
    pub components: u32,
    /// Owned vertices, edges and triangles of the complex (for the Euler characteristic).
    pub counts: [u64; 3],
    /// Owned distinct positions (whatever the α).
    pub unique_points: u64,
    /// Groups of identical owned points, global indices ascending, groups by their first
    /// (whatever the α: a group's points share a position, so one tile owns them all).
    pub duplicates: Vec<Vec<u32>>,
    /// Σ of the owned triangles' areas.
    pub area: f64,
    /// Σ of the owned regular edges' lengths.
    pub perimeter: f64,
}

/// The circumcentre of a triangle, from its corners in the order of their global indices (so
/// that every tile computes the same bits), within a few units in the last place: in f64
/// where the triangle is well conditioned, else from the exact offsets and determinant (a
/// sliver's f64 centre can be far off, and its owner's halo would not hold its disc).
fn circumcentre(mut corners: [(u32, [f64; 2]); 3]) -> [f64; 2] {
    corners.sort_by_key(|c| c.0);
    let [a, b, c] = corners.map(|c| c.1);
    let (bx, by) = (b[0] - a[0], b[1] - a[1]);
    let (cx, cy) = (c[0] - a[0], c[1] - a[1]);
    let d = 2.0 * (bx * cy - by * cx);
    let scale = 2.0 * ((bx * cy).abs() + (by * cx).abs());
    if d.abs() >= scale * (1.0 / (1u64 << 20) as f64) && d.is_finite() && d != 0.0 {
        let (b2, c2) = (bx * bx + by * by, cx * cx + cy * cy);
        let centre = [
            a[0] + (cy * b2 - by * c2) / d,
            a[1] + (bx * c2 - cx * b2) / d,
        ];
        if centre.iter().all(|v| v.is_finite()) {
            return centre;
        }
    }
    exact_circumcentre(a, b, c)
}

/// [`circumcentre`] from exact dyadic offsets: each coordinate's offset from `a` rounded once.
fn exact_circumcentre(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> [f64; 2] {
    use crate::exact::{round_up, Dyadic};
    let exact = |x: f64| Dyadic::from_f64(x).unwrap_or_else(Dyadic::zero);
    let (ax, ay) = (exact(a[0]), exact(a[1]));
    let (bx, by) = (exact(b[0]).sub(&ax), exact(b[1]).sub(&ay));
    let (cx, cy) = (exact(c[0]).sub(&ax), exact(c[1]).sub(&ay));
    let d = bx.mul(&cy).sub(&by.mul(&cx)).times_power_of_two(1);
    let b2 = bx.mul(&bx).add(&by.mul(&by));
    let c2 = cx.mul(&cx).add(&cy.mul(&cy));
    let ux = cy.mul(&b2).sub(&by.mul(&c2));
    let uy = bx.mul(&c2).sub(&cx.mul(&b2));
    let quotient = |num: &Dyadic| -> f64 {
        let (sign, den) = match (num.signum() * d.signum(), d.signum() < 0) {
            (0, _) => return 0.0,
            (s, true) => (s, Dyadic::zero().sub(&d)),
            (s, false) => (s, d.clone()),
        };
        let magnitude = if num.signum() < 0 {
            Dyadic::zero().sub(num)
        } else {
            num.clone()
        };
        f64::from(sign) * round_up(&magnitude, &den)
    };
    if d.signum() == 0 {
        return [f64::NAN; 2]; // (no triangle of a triangulation is degenerate)
    }
    [a[0] + quotient(&ux), a[1] + quotient(&uy)]
}

/// The tile kernel: the pieces cell `cell` of `grid` owns at each α, from its tile's
/// `points` (its cell's and its halo's, with their global indices `ids`) — exact when the
/// halo holds every point within `margin` of the cell and `margin` is at least
/// [`TileGrid::margin`] of each α's radius (an α that needs more is refused).
///
/// ```
/// use alphashade_core::tiles::{merge, tile_pieces, TileGrid};
/// use alphashade_core::{Alpha, AlphaShape, Mode};
/// let points = alphashade_core::generate::uniform(2000, 1);
/// let alpha = Alpha::radius(0.03).unwrap();
/// let grid = TileGrid::over(&points, 0.25).unwrap();
/// let margin = grid.margin(0.03);
/// let mut pieces = Vec::new();
/// for (cell, ids) in grid.split(&points, margin) {
///     let tile: Vec<[f64; 2]> = ids.iter().map(|&i| points[i as usize]).collect();
///     pieces.extend(tile_pieces(&tile, &ids, &grid, cell, margin, &[alpha], Mode::Regularized).unwrap());
/// }
/// let tiled = merge(pieces).unwrap().shape;
/// let whole = AlphaShape::new(&points).unwrap().at(alpha, Mode::Regularized);
/// assert_eq!(tiled.polygons, whole.polygons);
/// assert_eq!((tiled.regions, tiled.holes, tiled.betti), (whole.regions, whole.holes, whole.betti));
/// ```
pub fn tile_pieces(
    points: &[[f64; 2]],
    ids: &[u32],
    grid: &TileGrid,
    cell: Cell,
    margin: f64,
    alphas: &[Alpha],
    mode: Mode,
) -> Result<Vec<TilePieces>> {
    if points.len() != ids.len() {
        return Err(Error::Tiles(format!(
            "a tile of {} points with {} indices",
            points.len(),
            ids.len()
        )));
    }
    for &alpha in alphas {
        let radius = alpha.as_radius();
        if grid.margin(radius) > margin || margin.is_nan() {
            return Err(Error::Tiles(format!(
                "the α of radius {radius} needs a halo of {}, the tile has {margin}: \
                 split the points with a wider halo",
                grid.margin(radius)
            )));
        }
    }
    let empty = |alpha| TilePieces {
        cell,
        alpha,
        mode,
        triangles: Vec::new(),
        regular_edges: Vec::new(),
        singular_edges: Vec::new(),
        singular_vertices: Vec::new(),
        singular_points: Vec::new(),
        crossings: Vec::new(),
        components: 0,
        counts: [0; 3],
        unique_points: 0,
        duplicates: Vec::new(),
        area: 0.0,
        perimeter: 0.0,
    };
    if points.is_empty() {
        return Ok(alphas.iter().map(|&a| empty(a)).collect());
    }
    // In global order, so that a group of duplicates keeps its smallest global index.
    let mut order: Vec<u32> = (0..ids.len() as u32).collect();
    order.sort_unstable_by_key(|&i| ids[i as usize]);
    let ids: Vec<u32> = order.iter().map(|&i| ids[i as usize]).collect();
    let local: Vec<[f64; 2]> = order.iter().map(|&i| points[i as usize]).collect();
    let family = AlphaShape::new(&local)?;
    let t = family.triangulation();
    let global = |v: u32| ids[t.vertex_input()[v as usize] as usize];
    let triangle_owner: Vec<Cell> = t
        .triangles()
        .iter()
        .map(|tri| grid.cell_of(circumcentre(tri.map(|v| (global(v), t.vertex(v))))))
        .collect();
    let owned_position = |v: u32| grid.cell_of(t.vertex(v)) == cell;
    let unique_points = (0..t.unique_points() as u32)
        .filter(|&v| owned_position(v))
        .count() as u64;
    // Local order is global order: a group stays ascending, and groups by their first.
    let duplicates: Vec<Vec<u32>> = t
        .duplicate_groups()
        .iter()
        .filter(|g| grid.cell_of(local[g[0] as usize]) == cell)
        .map(|g| g.iter().map(|&i| ids[i as usize]).collect())
        .collect();
    let midpoint_owner = |e: usize| {
        let [a, b] = t.edges()[e].map(|v| t.vertex(v));
        grid.cell_of([(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0])
    };
    let mut out = Vec::with_capacity(alphas.len());
    for &alpha in alphas {
        let c = family.classify(alpha, mode);
        let interior = |tri: u32| tri != NONE && c.triangles[tri as usize] == Class::Interior;
        let owned = |tri: u32| interior(tri) && triangle_owner[tri as usize] == cell;
        let mut pieces = TilePieces {
            unique_points,
            duplicates: duplicates.clone(),
            ..empty(alpha)
        };
        // Components of the owned interior triangles.
        let mut sets = DisjointSets::new(t.triangles().len());
        for (e, &[l, r]) in t.edge_triangles().iter().enumerate() {
            if owned(l) && owned(r) {
                sets.union(l, r);
            }
            match c.edges[e] {
                Class::Interior if midpoint_owner(e) == cell => pieces.counts[1] += 1,
                Class::Singular if midpoint_owner(e) == cell => {
                    let [a, b] = t.edges()[e].map(global);
                    pieces.singular_edges.push([a.min(b), a.max(b)]);
                    for v in t.edges()[e] {
                        pieces.singular_points.push((global(v), t.vertex(v)));
                    }
                    pieces.counts[1] += 1;
                }
                _ => {}
            }
        }
        let mut component = vec![NONE; t.triangles().len()];
        let (mut area, mut perimeter) = (CompensatedSum::default(), CompensatedSum::default());
        for tri in 0..t.triangles().len() as u32 {
            if !owned(tri) {
                continue;
            }
            let root = sets.find(tri) as usize;
            if component[root] == NONE {
                component[root] = pieces.components;
                pieces.components += 1;
            }
            let id = component[root];
            pieces
                .triangles
                .push(t.input_triangles()[tri as usize].map(|i| ids[i as usize]));
            area.add(t.triangle_areas()[tri as usize]);
            let corners = t.triangles()[tri as usize];
            for (k, &e) in t.triangle_edges()[tri as usize].iter().enumerate() {
                let [l, r] = t.edge_triangles()[e as usize];
                let other = if l == tri { r } else { l };
                let [a, b] = t.edges()[e as usize].map(global);
                if interior(other) {
                    if !owned(other) {
                        pieces.crossings.push(([a.min(b), a.max(b)], id));
                    }
                    continue;
                }
                // A regular edge, as it runs in this counter-clockwise triangle (its edge k
                // goes from corner k to corner k + 1).
                let (tail, head) = (corners[k], corners[(k + 1) % 3]);
                let (p, q) = (t.vertex(tail), t.vertex(head));
                perimeter.add(crate::geometry::squared_distance(p, q).sqrt());
                pieces.regular_edges.push(BoundaryEdge {
                    ends: [global(tail), global(head)],
                    points: [p, q],
                    component: id,
                });
                pieces.counts[1] += 1;
            }
        }
        pieces.counts[2] = pieces.triangles.len() as u64;
        for v in 0..t.unique_points() as u32 {
            if !owned_position(v) || c.vertices[v as usize] == Class::Exterior {
                continue;
            }
            pieces.counts[0] += 1;
            if c.vertices[v as usize] == Class::Singular {
                pieces.singular_vertices.push(global(v));
                pieces.singular_points.push((global(v), t.vertex(v)));
            }
        }
        pieces.area = area.value();
        pieces.perimeter = perimeter.value();
        out.push(pieces);
    }
    Ok(out)
}

/// A merged shape and what a document about it needs besides: the coordinates of its
/// rings' and singular simplices' vertices (what a polygon writer needs, without the points
/// inside the shape), the distinct positions and the groups of duplicates.
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    /// The shape.
    pub shape: Shape,
    /// Each ring vertex's and singular simplex vertex's coordinates, by its global index.
    pub points: HashMap<u32, [f64; 2]>,
    /// Distinct positions among the points.
    pub unique_points: u64,
    /// The complex's vertices, edges and triangles (the triangles counted whether or not
    /// their list was kept).
    pub counts: [u64; 3],
    /// Groups of identical points (global indices ascending, groups by their first), as
    /// [`Triangulation::duplicate_groups`](crate::Triangulation::duplicate_groups).
    pub duplicates: Vec<Vec<u32>>,
}

impl Merged {
    /// A ring's coordinates (global indices of [`Merged::shape`]'s polygons; `None` for an
    /// index that is on no ring).
    pub fn ring_coordinates(&self, ring: &[u32]) -> Option<Vec<[f64; 2]>> {
        ring.iter().map(|v| self.points.get(v).copied()).collect()
    }
}

/// Joins the pieces of every tile at one α into its shape: the polygons, regions, holes and
/// Betti numbers one machine computes, the lists sorted (triangles, edges and vertices by
/// their indices), area and perimeter summed tile by tile. Pieces at different α or modes,
/// or an interior edge not seen from both sides (a halo too thin), are an error.
pub fn merge(pieces: Vec<TilePieces>) -> Result<Merged> {
    let Some(first) = pieces.first() else {
        return Err(Error::Tiles("no tile to merge".into()));
    };
    let (alpha, mode) = (first.alpha, first.mode);
    if let Some(p) = pieces.iter().find(|p| p.alpha != alpha || p.mode != mode) {
        return Err(Error::Tiles(format!(
            "tile {:?} is at another α or mode than the first",
            p.cell
        )));
    }
    let mut cells: Vec<Cell> = pieces.iter().map(|p| p.cell).collect();
    cells.sort_unstable();
    if let Some(w) = cells.windows(2).find(|w| w[0] == w[1]) {
        return Err(Error::Tiles(format!("tile {:?} is given twice", w[0])));
    }
    // Every tile's components, numbered one after the other, joined across the tiles.
    let mut offset = Vec::with_capacity(pieces.len());
    let mut nodes = 0u32;
    for p in &pieces {
        let within = |c: u32| c < p.components;
        if !p.regular_edges.iter().all(|b| within(b.component))
            || !p.crossings.iter().all(|&(_, c)| within(c))
        {
            return Err(Error::Tiles(format!(
                "tile {:?} names a component it does not have",
                p.cell
            )));
        }
        offset.push(nodes);
        nodes = nodes
            .checked_add(p.components)
            .ok_or_else(|| Error::Tiles("more components than 2³² across the tiles".into()))?;
    }
    let mut sets = DisjointSets::new(nodes as usize);
    let mut crossings: Vec<([u32; 2], u32)> = pieces
        .iter()
        .zip(&offset)
        .flat_map(|(p, &o)| p.crossings.iter().map(move |&(e, c)| (e, o + c)))
        .collect();
    crossings.sort_unstable();
    let mut k = 0;
    while k < crossings.len() {
        let edge = crossings[k].0;
        let run = crossings[k..].iter().take_while(|c| c.0 == edge).count();
        if run != 2 {
            return Err(Error::Tiles(format!(
                "the interior edge {edge:?} is seen from {run} side(s) across the tiles, not \
                 two: a tile missing, or a halo too thin"
            )));
        }
        sets.union(crossings[k].1, crossings[k + 1].1);
        k += 2;
    }
    // The boundary, its regions numbered by root.
    let mut ends = Vec::new();
    let mut region_root = Vec::new();
    let mut coordinates: HashMap<u32, [f64; 2]> = HashMap::new();
    for (p, &o) in pieces.iter().zip(&offset) {
        for b in &p.regular_edges {
            ends.push(b.ends);
            region_root.push(sets.find(o + b.component));
            coordinates.insert(b.ends[0], b.points[0]);
            coordinates.insert(b.ends[1], b.points[1]);
        }
    }
    let mut region_of_root: HashMap<u32, u32> = HashMap::new();
    let region: Vec<u32> = region_root
        .iter()
        .map(|&r| {
            let next = region_of_root.len() as u32;
            *region_of_root.entry(r).or_insert(next)
        })
        .collect();
    let regions = region_of_root.len();
    let successor = successors(&ends, &region, &|v| coordinates[&v]);
    let point = |v: u32| coordinates[&v];
    let (polygons, _) =
        rings_into_polygons(&ends, &successor, |i| region[i], regions, point, |v| v);
    let betti = betti(&pieces, &ends, &region, regions);
    let holes = polygons.iter().map(|p: &Polygon| p.holes.len()).sum();
    let (mut area, mut perimeter) = (CompensatedSum::default(), CompensatedSum::default());
    for p in &pieces {
        area.add(p.area);
        perimeter.add(p.perimeter);
    }
    let mut shape = Shape {
        alpha,
        mode,
        triangles: pieces
            .iter()
            .flat_map(|p| p.triangles.iter().copied())
            .collect(),
        regular_edges: ends,
        singular_edges: pieces
            .iter()
            .flat_map(|p| p.singular_edges.iter().copied())
            .collect(),
        singular_vertices: pieces
            .iter()
            .flat_map(|p| p.singular_vertices.iter().copied())
            .collect(),
        regions: polygons.len(),
        polygons,
        area: area.value(),
        perimeter: perimeter.value(),
        holes,
        betti,
    };
    shape.triangles.sort_unstable();
    shape.regular_edges.sort_unstable();
    shape.singular_edges.sort_unstable();
    shape.singular_vertices.sort_unstable();
    for p in &pieces {
        coordinates.extend(p.singular_points.iter().copied());
    }
    let mut duplicates: Vec<Vec<u32>> = pieces
        .iter()
        .flat_map(|p| p.duplicates.iter().cloned())
        .collect();
    duplicates.sort_unstable();
    Ok(Merged {
        shape,
        points: coordinates,
        unique_points: pieces.iter().map(|p| p.unique_points).sum(),
        counts: pieces.iter().fold([0; 3], |s, p| {
            [s[0] + p.counts[0], s[1] + p.counts[1], s[2] + p.counts[2]]
        }),
        duplicates,
    })
}

/// Each boundary edge's successor on its ring: at a vertex with one leaving edge, that one;
/// at a pinch, the leaving edge of the same region met first turning counter-clockwise from
/// the arrival (the rule of `polygons`, on directions alone).
fn successors(ends: &[[u32; 2]], region: &[u32], point: &impl Fn(u32) -> [f64; 2]) -> Vec<u32> {
    let mut leaving: Vec<(u32, u32)> = ends
        .iter()
        .enumerate()
        .map(|(i, e)| (e[0], i as u32))
        .collect();
    leaving.sort_unstable();
    let leaving_from = |v: u32| {
        let start = leaving.partition_point(|&(x, _)| x < v);
        let len = leaving[start..]
            .iter()
            .take_while(|&&(x, _)| x == v)
            .count();
        &leaving[start..start + len]
    };
    (0..ends.len())
        .map(|i| {
            let [u, v] = ends[i];
            let out = leaving_from(v);
            if out.len() == 1 {
                return out[0].1;
            }
            let (pv, pu) = (point(v), point(u));
            // The counter-clockwise angle from v→u to v→w, as (half, then exact order).
            let half = |w: [f64; 2]| {
                let o = orientation(pv, pu, w);
                if o > 0.0 {
                    0
                } else if o < 0.0 {
                    2
                } else {
                    1 // opposite to u (the same direction cannot leave a simple ring)
                }
            };
            out.iter()
                .map(|&(_, j)| j)
                .filter(|&j| region[j as usize] == region[i])
                .min_by(|&a, &b| {
                    let (pa, pb) = (point(ends[a as usize][1]), point(ends[b as usize][1]));
                    half(pa).cmp(&half(pb)).then_with(|| {
                        let o = orientation(pv, pa, pb);
                        0.0f64.partial_cmp(&o).unwrap_or(std::cmp::Ordering::Equal)
                    })
                })
                .unwrap_or(NONE)
        })
        .collect()
}

/// b₀ from the components of the complex — the regions, joined where they share a vertex,
/// and in GENERAL mode the singular edges and vertices — and b₁ from the Euler
/// characteristic (V − E + T = b₀ − b₁).
fn betti(pieces: &[TilePieces], ends: &[[u32; 2]], region: &[u32], regions: usize) -> [usize; 2] {
    let mut node_of: HashMap<u32, u32> = HashMap::new();
    let node = |v: u32, node_of: &mut HashMap<u32, u32>| {
        let next = (regions + node_of.len()) as u32;
        *node_of.entry(v).or_insert(next)
    };
    let mut pairs = Vec::new();
    for (e, &r) in ends.iter().zip(region) {
        pairs.push((node(e[0], &mut node_of), r));
    }
    for p in pieces {
        for &[a, b] in &p.singular_edges {
            let (a, b) = (node(a, &mut node_of), node(b, &mut node_of));
            pairs.push((a, b));
        }
        for &v in &p.singular_vertices {
            node(v, &mut node_of);
        }
    }
    let mut sets = DisjointSets::new(regions + node_of.len());
    let mut b0 = regions + node_of.len();
    for (a, b) in pairs {
        if sets.union(a, b).is_some() {
            b0 -= 1;
        }
    }
    let [v, e, t] = pieces.iter().fold([0u64; 3], |s, p| {
        [s[0] + p.counts[0], s[1] + p.counts[1], s[2] + p.counts[2]]
    });
    // (Consistent pieces never make it negative: b₁ ≥ 0.)
    let b1 = (b0 as u64 + e).saturating_sub(v + t) as usize;
    [b0, b1]
}

/// The shape of `points` at `alpha`, computed tile by tile in memory (cells of side
/// `tile_size`, each with its halo) and merged: the polygons, regions, holes and Betti numbers
/// of [`AlphaShape::at`], the lists sorted. An infinite α is refused (its halo is everything).
///
/// ```
/// use alphashade_core::{tiles::tiled_shape, Alpha, AlphaShape, Mode};
/// let points = alphashade_core::generate::annulus(3000, 0.5, 1.0, 2);
/// let alpha = Alpha::radius(0.06).unwrap();
/// let tiled = tiled_shape(&points, alpha, Mode::General, 0.3).unwrap();
/// let whole = AlphaShape::new(&points).unwrap().at(alpha, Mode::General);
/// assert_eq!((tiled.polygons, tiled.betti), (whole.polygons, whole.betti));
/// ```
pub fn tiled_shape(points: &[[f64; 2]], alpha: Alpha, mode: Mode, tile_size: f64) -> Result<Shape> {
    if alpha.is_infinite() {
        return Err(Error::Tiles(
            "an infinite α's halo is every point: compute it on one machine".into(),
        ));
    }
    if let Some(i) = points
        .iter()
        .position(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        let value = if points[i][0].is_finite() {
            points[i][1]
        } else {
            points[i][0]
        };
        return Err(Error::NonFinite {
            source_name: "<points>".into(),
            line: i + 1,
            value,
        });
    }
    let grid = TileGrid::over(points, tile_size)?;
    let margin = grid.margin(alpha.as_radius());
    grid.check_copies(margin)?;
    let mut pieces = Vec::new();
    for (cell, ids) in grid.split(points, margin) {
        let tile: Vec<[f64; 2]> = ids.iter().map(|&i| points[i as usize]).collect();
        pieces.extend(tile_pieces(
            &tile,
            &ids,
            &grid,
            cell,
            margin,
            &[alpha],
            mode,
        )?);
    }
    Ok(merge(pieces)?.shape)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The exact centre is the f64 one where both are good, and is taken for slivers, whose
    /// f64 determinant cancels: every corner order gives the same bits.
    #[test]
    fn circumcentres_are_the_same_bits_in_every_tile() {
        let right = [(0, [0.0, 0.0]), (1, [1.0, 0.0]), (2, [0.0, 1.0])];
        assert_eq!(circumcentre(right), [0.5, 0.5]);
        assert_eq!(
            exact_circumcentre([0.0, 0.0], [1.0, 0.0], [0.0, 1.0]),
            [0.5, 0.5]
        );
        // Nearly collinear far from the origin: the f64 determinant is mostly rounding.
        let (a, b, c) = (
            [1e6, 1e6],
            [1e6 + 1.0, 1e6 + 1.0],
            [1e6 + 2.0, 1e6 + 2.0 + 1e-9],
        );
        let centre = circumcentre([(0, a), (1, b), (2, c)]);
        assert_eq!(centre, exact_circumcentre(a, b, c));
        assert!(centre.iter().all(|v| v.is_finite()));
        // Equidistant from the corners to within the rounding of the result.
        let d = |p: [f64; 2]| crate::geometry::squared_distance(centre, p).sqrt();
        assert!((d(a) - d(c)).abs() <= 1e-6 * d(a), "{} vs {}", d(a), d(c));
        for order in [[0, 1, 2], [2, 0, 1], [1, 2, 0], [2, 1, 0]] {
            let corners = order.map(|k| (k as u32, [a, b, c][k]));
            assert_eq!(circumcentre(corners), centre);
        }
    }
}
