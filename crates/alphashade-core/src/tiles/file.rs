//! A point file's α-shapes tile by tile, out of core: the points are read twice and never
//! held together — once for the bounding box and the count, once to copy each point (with
//! its index) into the spill file of every tile it belongs to — and then each tile is read
//! back, run through [`tile_pieces`] and dropped. What stays in memory is the merge's input:
//! the boundary, the crossings and the counts (and the simplex lists, when asked for).

use std::collections::HashMap;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use super::{merge, tile_pieces, Cell, Merged, TileGrid, TilePieces};
use crate::alpha::Alpha;
use crate::classification::Mode;
use crate::error::{Error, Result};
use crate::io::read::{read_blocks, InputFormat, ReadOptions};
use crate::io::Crs;

/// Points a tile is made to hold, about, when the size is chosen from the data.
pub const TILE_POINTS: f64 = (1 << 20) as f64;

/// The most cells a file is cut into (each has a spill buffer and a file).
pub const MAX_FILE_CELLS: u64 = 1 << 16;

/// The most points (with its halo) a tile may hold: what one triangulation of the kernel
/// takes at once, about 6.6 GB.
pub const MAX_TILE_POINTS: usize = 20_000_000;

/// Memory the spill buffers share, in bytes.
const SPILL_BUFFERS_BYTES: usize = 256 << 20;

/// A spilled point: its index (u32) and coordinates (two f64), little-endian.
const RECORD_BYTES: usize = 20;

/// The side of a file's tiles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TileSize {
    /// From the data: about [`TILE_POINTS`] points a tile where they are spread evenly over
    /// their bounding box, and at least 8 times the largest radius (so a halo of 3r copies
    /// a point into few tiles).
    Auto,
    /// Cells of this side.
    Side(f64),
}

/// How a file is read and tiled.
#[derive(Debug, Clone)]
pub struct FileTiling<'a> {
    /// The format (`None`: from the extension).
    pub format: Option<InputFormat>,
    /// The reader's options (weights are refused).
    pub options: &'a ReadOptions,
    /// The tiles' side.
    pub size: TileSize,
    /// Where the spill files go (`None`: the system's temporary directory); a directory of
    /// its own is made there and removed at the end, whatever happens.
    pub spill_dir: Option<&'a Path>,
    /// Keep the triangle lists for the merged shapes (a document that lists them); without,
    /// each [`Merged::shape`]'s `triangles` is empty and memory holds only the boundary.
    pub keep_triangles: bool,
}

/// A file's shapes, one per α, and what a document about them says besides.
#[derive(Debug, Clone)]
pub struct FileShapes {
    /// The merged shape of each α, in the order given.
    pub shapes: Vec<Merged>,
    /// The points read.
    pub input_points: usize,
    /// The file's CRS (or the stated one).
    pub crs: Option<Crs>,
    /// The grid the points were cut by.
    pub grid: TileGrid,
    /// Bytes written to the spill files (points × the tiles holding each × 20).
    pub spilled_bytes: u64,
}

/// The α-shapes of the points of `path` at each of `alphas`, tile by tile: the polygons,
/// regions, holes and Betti numbers one machine computes from the whole file, the simplex
/// lists sorted. `progress` is told what is being done.
///
/// ```
/// use alphashade_core::io::read::ReadOptions;
/// use alphashade_core::tiles::file::{shapes_of_file, FileTiling, TileSize};
/// use alphashade_core::{Alpha, AlphaShape, Mode};
/// let points = alphashade_core::generate::annulus(3000, 0.5, 1.0, 4);
/// let path = std::env::temp_dir().join(format!("alphashade-doc-tiled-{}.csv", std::process::id()));
/// let text: String = points.iter().map(|p| format!("{} {}\n", p[0], p[1])).collect();
/// std::fs::write(&path, text).unwrap();
/// let read = alphashade_core::io::read::read_points_file(&path).unwrap();
/// let alpha = Alpha::radius(0.08).unwrap();
/// let options = ReadOptions::default();
/// let tiling = FileTiling { format: None, options: &options, size: TileSize::Side(0.4), spill_dir: None, keep_triangles: true };
/// let tiled = shapes_of_file(&path, &[alpha], Mode::Regularized, &tiling, &mut |_| {}).unwrap();
/// let whole = AlphaShape::new(&read).unwrap().at(alpha, Mode::Regularized);
/// assert_eq!(tiled.shapes[0].shape.polygons, whole.polygons);
/// assert_eq!(tiled.shapes[0].shape.triangles.len(), whole.triangles.len());
/// assert_eq!((tiled.input_points, tiled.grid.columns()), (3000, 5));
/// std::fs::remove_file(&path).unwrap();
/// ```
pub fn shapes_of_file(
    path: &Path,
    alphas: &[Alpha],
    mode: Mode,
    tiling: &FileTiling<'_>,
    progress: &mut dyn FnMut(String),
) -> Result<FileShapes> {
    let name = path.display().to_string();
    if alphas.is_empty() {
        return Err(Error::Usage("tiles: no α asked for".into()));
    }
    if let Some(a) = alphas.iter().find(|a| a.is_infinite()) {
        return Err(Error::Tiles(format!(
            "α of radius {}: an infinite α's halo is every point: compute it on one machine",
            a.as_radius()
        )));
    }
    let radius = alphas.iter().map(|a| a.as_radius()).fold(0.0, f64::max);
    // First pass: the bounding box and the count.
    progress(format!("{name}: reading the bounds"));
    let (mut min, mut max, mut count) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2], 0usize);
    let crs = read_blocks(path, tiling.format, tiling.options, &mut |block| {
        for p in block {
            for k in 0..2 {
                min[k] = min[k].min(p[k]);
                max[k] = max[k].max(p[k]);
            }
        }
        count += block.len();
        Ok(())
    })?;
    let size = match tiling.size {
        TileSize::Side(side) => side,
        TileSize::Auto => auto_side(min, max, count, radius),
    };
    let grid = TileGrid::new(min, max, size)?;
    let cells = u64::from(grid.columns()) * u64::from(grid.rows());
    if cells > MAX_FILE_CELLS {
        return Err(Error::Tiles(format!(
            "tiles of size {size}: {} × {} cells, more than {MAX_FILE_CELLS} for one file: \
             choose larger tiles",
            grid.columns(),
            grid.rows()
        )));
    }
    let margin = grid.margin(radius);
    grid.check_copies(margin)?;
    // Second pass: every point into the spill file of each tile that holds it.
    progress(format!(
        "{name}: {count} points into {} × {} tiles",
        grid.columns(),
        grid.rows()
    ));
    let mut spill = Spill::new(tiling.spill_dir, cells as usize)?;
    let mut index = 0usize;
    read_blocks(path, tiling.format, tiling.options, &mut |block| {
        for &p in block {
            if index >= count || (0..2).any(|k| p[k] < min[k] || p[k] > max[k]) {
                return Err(changed(&name));
            }
            for cell in grid.tiles_of(p, margin) {
                spill.push(cell_index(&grid, cell), index as u32, p)?;
            }
            index += 1;
        }
        Ok(())
    })?;
    if index != count {
        return Err(changed(&name));
    }
    // Each tile read back, its pieces kept, its points dropped.
    let mut pieces: Vec<Vec<TilePieces>> = alphas.iter().map(|_| Vec::new()).collect();
    for (k, cell) in grid.cells().enumerate() {
        progress(format!("{name}: tile {} of {cells}", k + 1));
        let held = spill.len(cell_index(&grid, cell))?;
        if held > MAX_TILE_POINTS as u64 {
            return Err(Error::Tiles(format!(
                "tile {:?} holds {held} points with its halo, more than the {MAX_TILE_POINTS} \
                 a tile may: the points are not spread evenly; choose smaller tiles (a side \
                 below {})",
                (cell.column, cell.row),
                grid.size()
            )));
        }
        let (points, ids) = spill.take(cell_index(&grid, cell))?;
        let tile = tile_pieces(&points, &ids, &grid, cell, margin, alphas, mode)?;
        for (list, mut p) in pieces.iter_mut().zip(tile) {
            if !tiling.keep_triangles {
                p.triangles = Vec::new();
            }
            list.push(p);
        }
    }
    progress(format!("{name}: merging"));
    let shapes = pieces.into_iter().map(merge).collect::<Result<Vec<_>>>()?;
    Ok(FileShapes {
        shapes,
        input_points: count,
        crs,
        grid,
        spilled_bytes: spill.bytes,
    })
}

/// The tile side chosen from the data (see [`TileSize::Auto`]).
fn auto_side(min: [f64; 2], max: [f64; 2], count: usize, radius: f64) -> f64 {
    let (width, height) = (max[0] - min[0], max[1] - min[1]);
    let share = (TILE_POINTS / count.max(1) as f64).min(1.0);
    let even = match width * height > 0.0 {
        true => (width * height * share).sqrt(),
        // On a line: cut its length.
        false => width.max(height) * share,
    };
    let side = even.max(8.0 * radius);
    match side > 0.0 && side.is_finite() {
        true => side,
        false => 1.0, // one position: any side is one tile
    }
}

fn changed(name: &str) -> Error {
    Error::Usage(format!(
        "{name}: the file changed between its two readings: tile a file nothing writes to"
    ))
}

fn cell_index(grid: &TileGrid, cell: Cell) -> usize {
    cell.row as usize * grid.columns() as usize + cell.column as usize
}

/// The tiles' spill files: a buffer a tile, appended to its file when full.
struct Spill {
    dir: tempfile::TempDir,
    buffers: HashMap<usize, Vec<u8>>,
    flush_at: usize,
    bytes: u64,
}

impl Spill {
    fn new(parent: Option<&Path>, cells: usize) -> Result<Spill> {
        let parent: PathBuf = parent.map_or_else(std::env::temp_dir, Path::to_path_buf);
        let dir = tempfile::Builder::new()
            .prefix("alphashade-tiles-")
            .tempdir_in(&parent)
            .map_err(|e| Error::io(&parent, e))?;
        // (At least 128 records a buffer: at most MAX_FILE_CELLS · 2.5 KiB in all.)
        let records = (SPILL_BUFFERS_BYTES / cells.max(1) / RECORD_BYTES).clamp(128, 1 << 16);
        Ok(Spill {
            dir,
            buffers: HashMap::new(),
            flush_at: records * RECORD_BYTES,
            bytes: 0,
        })
    }

    fn path(&self, tile: usize) -> PathBuf {
        self.dir.path().join(format!("{tile}.tile"))
    }

    fn push(&mut self, tile: usize, id: u32, p: [f64; 2]) -> Result<()> {
        let flush_at = self.flush_at;
        let buffer = self
            .buffers
            .entry(tile)
            .or_insert_with(|| Vec::with_capacity(flush_at));
        buffer.extend_from_slice(&id.to_le_bytes());
        buffer.extend_from_slice(&p[0].to_le_bytes());
        buffer.extend_from_slice(&p[1].to_le_bytes());
        self.bytes += RECORD_BYTES as u64;
        if buffer.len() >= self.flush_at {
            let full = std::mem::replace(buffer, Vec::with_capacity(flush_at));
            self.append(tile, &full)?;
        }
        Ok(())
    }

    /// Appends to a tile's file, opened for the write alone (a file a tile would need more
    /// open files than a process has).
    fn append(&self, tile: usize, bytes: &[u8]) -> Result<()> {
        let path = self.path(tile);
        let mut file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .map_err(|e| Error::io(&path, e))?;
        file.write_all(bytes).map_err(|e| Error::io(&path, e))
    }

    /// How many points a tile holds (spilled and buffered).
    fn len(&self, tile: usize) -> Result<u64> {
        let path = self.path(tile);
        let spilled = match std::fs::metadata(&path) {
            Ok(m) => m.len(),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => 0,
            Err(e) => return Err(Error::io(&path, e)),
        };
        let buffered = self.buffers.get(&tile).map_or(0, |b| b.len() as u64);
        Ok((spilled + buffered) / RECORD_BYTES as u64)
    }

    /// A tile's points and their indices, in the order spilled; its file is removed.
    fn take(&mut self, tile: usize) -> Result<(Vec<[f64; 2]>, Vec<u32>)> {
        let path = self.path(tile);
        let mut bytes = match std::fs::File::open(&path) {
            Ok(mut file) => {
                let mut bytes = Vec::new();
                file.read_to_end(&mut bytes)
                    .map_err(|e| Error::io(&path, e))?;
                std::fs::remove_file(&path).map_err(|e| Error::io(&path, e))?;
                bytes
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Vec::new(),
            Err(e) => return Err(Error::io(&path, e)),
        };
        bytes.extend(self.buffers.remove(&tile).unwrap_or_default());
        let records = bytes.chunks_exact(RECORD_BYTES);
        let field =
            |r: &[u8], at: usize| f64::from_le_bytes(r[at..at + 8].try_into().unwrap_or_default());
        let ids = records
            .clone()
            .map(|r| u32::from_le_bytes(r[..4].try_into().unwrap_or_default()))
            .collect();
        let points = records.map(|r| [field(r, 4), field(r, 12)]).collect();
        Ok((points, ids))
    }
}
