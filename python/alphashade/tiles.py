"""The α-shape from tiles: each cell of a grid computed from its own points and a halo of its
neighbours', the pieces merged into the polygons one machine computes (the proof of the halo
and the ownership rules: docs/TILES.md in the repository).

The three steps are pure functions of NumPy arrays, so they run wherever the points are:
:func:`assignment` says which tiles hold each point, :func:`pieces` is the tile kernel, and
:func:`merge` joins the pieces of every tile at one radius. :func:`tiled_alpha_shape` runs
them in this process.

>>> import numpy as np
>>> from alphashade import tiles
>>> rng = np.random.default_rng(1)
>>> points = rng.random((3000, 2))
>>> shape = tiles.tiled_alpha_shape(points, 0.03, tile_size=0.25)
>>> whole = __import__("alphashade").alpha_shape(points, 0.03)
>>> shape.geometry.equals(whole) and shape.regions == len(getattr(whole, "geoms", [whole]))
True
"""

from __future__ import annotations

from typing import Any, Iterable, Optional, Sequence, Union

import numpy as np
import shapely

from . import _alphashade as _native

Bounds = tuple[tuple[float, float], tuple[float, float]]


def _native_array(values: Any, dtype: Any) -> np.ndarray:
    """C-contiguous and aligned, as the engine reads arrays (an array another process sent may
    be neither)."""
    return np.require(values, dtype=dtype, requirements=("C", "A"))


def grid_bounds(points: Any) -> Bounds:
    """The bounding box of an (N, 2) array, as the grid takes it."""
    xy = np.asarray(points, dtype=np.float64)
    if xy.ndim != 2 or xy.shape[1] != 2 or len(xy) == 0:
        raise ValueError(f"points must be a non-empty (N, 2) array, not {xy.shape}")
    if not np.isfinite(xy).all():
        row = int(np.argwhere(~np.isfinite(xy))[0][0])
        raise ValueError(f"point {row} ({xy[row].tolist()}) is not finite")
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    return ((float(lo[0]), float(lo[1])), (float(hi[0]), float(hi[1])))


def margin(bounds: Bounds, tile_size: float, radius: float) -> float:
    """The halo width that makes every tile exact at `radius` (3r and rounding room)."""
    return _native.tile_margin(bounds, float(tile_size), float(radius))


def assignment(points: Any, bounds: Bounds, tile_size: float, halo: float) -> np.ndarray:
    """Which tiles hold each point: a (K, 3) int64 array of (row of `points`, column, row of
    the grid) — a point in its own cell's tile and in every halo of width `halo` it reaches."""
    xy = _native_array(points, np.float64)
    return _native.tile_assignment(xy, bounds, float(tile_size), float(halo))


def pieces(
    points: Any,
    ids: Any,
    bounds: Bounds,
    tile_size: float,
    cell: tuple[int, int],
    halo: float,
    radii: Sequence[float],
    mode: str = "regularized",
) -> list[dict]:
    """The tile kernel: what cell `cell` owns at each radius, from its tile's points (its own
    and its halo's) with their global indices `ids` — one dict of NumPy arrays a radius."""
    xy = _native_array(points, np.float64)
    index = np.asarray(ids)
    if index.size and (index.min() < 0 or index.max() > np.iinfo(np.uint32).max):
        raise ValueError("global indices must lie in 0 … 2³² − 1")
    return _native.tile_pieces(
        xy,
        _native_array(index, np.uint32),
        bounds,
        float(tile_size),
        (int(cell[0]), int(cell[1])),
        float(halo),
        [float(r) for r in radii],
        mode,
    )


class TiledShape:
    """The α-shape merged from tiles: its polygons (shapely), regions, holes, Betti numbers,
    area and perimeter, and its simplices as sorted arrays of global indices."""

    def __init__(self, merged: dict) -> None:
        self._merged = merged
        self.radius: float = merged["radius"]
        self.mode: str = merged["mode"]
        self.regions: int = merged["regions"]
        self.holes: int = merged["holes"]
        self.betti: tuple[int, int] = tuple(merged["betti"])
        self.area: float = merged["area"]
        self.perimeter: float = merged["perimeter"]
        self.triangles: np.ndarray = merged["triangles"]
        self.regular_edges: np.ndarray = merged["regular_edges"]
        self.singular_edges: np.ndarray = merged["singular_edges"]
        self.singular_vertices: np.ndarray = merged["singular_vertices"]
        #: Each polygon's rings as global indices: (exterior, [holes]).
        self.rings: list[tuple[list[int], list[list[int]]]] = [
            (ext[0].tolist(), [h[0].tolist() for h in holes]) for ext, holes in merged["polygons"]
        ]
        #: One shapely Polygon per region, in the canonical order.
        self.polygons: list[Any] = [
            shapely.Polygon(ext[1], [h[1] for h in holes]) for ext, holes in merged["polygons"]
        ]

    @property
    def geometry(self) -> Any:
        """A shapely Polygon (one region) or MultiPolygon."""
        if len(self.polygons) == 1:
            return self.polygons[0]
        return shapely.MultiPolygon(self.polygons)

    def to_geodataframe(self, crs: Any = None) -> Any:
        """One row per region: its polygon, area, perimeter and holes (GeoPandas)."""
        import geopandas

        return geopandas.GeoDataFrame(
            {
                "region": np.arange(len(self.polygons)),
                "area": [p.area for p in self.polygons],
                "perimeter": [p.length for p in self.polygons],
                "holes": [len(p.interiors) for p in self.polygons],
                "radius": self.radius,
            },
            geometry=self.polygons,
            crs=crs,
        )

    def __repr__(self) -> str:
        return (
            f"TiledShape(radius={self.radius}, mode={self.mode!r}, regions={self.regions}, "
            f"holes={self.holes}, betti={self.betti})"
        )


def merge(tile_pieces: Iterable[dict]) -> TiledShape:
    """Joins every tile's pieces at one radius into the shape one machine computes (an
    interior edge seen from one side only — a missing tile — is a ValueError)."""
    aligned = [
        {k: _native_array(v, v.dtype) if isinstance(v, np.ndarray) else v for k, v in p.items()}
        if isinstance(p, dict)
        else p
        for p in tile_pieces
    ]
    return TiledShape(_native.merge_tiles(aligned))


def tiled_alpha_shape(
    points: Any,
    radius: Union[float, Sequence[float]],
    *,
    tile_size: float,
    mode: str = "regularized",
) -> Union[TiledShape, list[TiledShape]]:
    """The α-shape of `points` at `radius` (or at each of several radii, sharing the tiles)
    computed tile by tile in this process and merged."""
    xy = _native_array(points, np.float64)
    bounds = grid_bounds(xy)
    radii = [float(radius)] if np.ndim(radius) == 0 else [float(r) for r in radius]
    if not radii:
        raise ValueError("no radius given")
    halo = max(margin(bounds, tile_size, r) for r in radii)
    rows = assignment(xy, bounds, tile_size, halo)
    by_radius: list[list[dict]] = [[] for _ in radii]
    order = np.lexsort((rows[:, 2], rows[:, 1]))
    rows = rows[order]
    starts = np.flatnonzero(np.r_[True, np.any(np.diff(rows[:, 1:], axis=0) != 0, axis=1)])
    for k, start in enumerate(starts):
        end = starts[k + 1] if k + 1 < len(starts) else len(rows)
        members = rows[start:end, 0]
        cell = (int(rows[start, 1]), int(rows[start, 2]))
        for i, p in enumerate(pieces(xy[members], members, bounds, tile_size, cell, halo, radii, mode)):
            by_radius[i].append(p)
    shapes = [merge(p) for p in by_radius]
    return shapes[0] if np.ndim(radius) == 0 else shapes
