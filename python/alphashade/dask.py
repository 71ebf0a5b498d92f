"""The α-shape of more points than one machine holds, on a Dask cluster: the points are cut
into tiles (a cell and a halo of its neighbours' points, docs/TILES.md), the tile kernel runs
on the workers, and the pieces — the owned simplices and the boundary — are merged here into
the polygons one machine computes.

>>> import numpy as np, pandas as pd, dask.dataframe as dd
>>> from dask.distributed import Client
>>> import alphashade, alphashade.dask
>>> points = np.random.default_rng(3).random((4000, 2))
>>> frame = dd.from_pandas(pd.DataFrame(points, columns=["x", "y"]), npartitions=4)
>>> with Client(processes=False, n_workers=1, threads_per_worker=2) as client:
...     regions = alphashade.dask.alpha_shape(frame, 0.03, tile_size=0.25, client=client)
>>> whole = alphashade.AlphaShape(points).shape(0.03)
>>> bool(regions.union_all().equals(whole.geometry)), len(regions) == whole.regions
(True, True)
"""

from __future__ import annotations

import os
from typing import Any, Optional, Sequence, Union

import numpy as np
import pandas as pd

from . import _alphashade, _mode, tiles

#: Points a tile (its cell and its halo) may hold at most by default: what one worker
#: triangulates at once, about 3.3 GB a 10⁷ points.
MAX_TILE_POINTS = 10_000_000


#: The suffixes of the files the workers read.
_PARQUET, _TEXT, _LIDAR = (".parquet", ".pq"), (".csv", ".txt", ".xyz", ".tsv"), (".las", ".laz")


def _first_line(path: str) -> str:
    """The first line of a text file that is not blank or a `#` comment."""
    with open(path, encoding="utf-8-sig") as f:
        for line in f:
            if line.strip() and not line.lstrip().startswith("#"):
                return line.strip()
    return ""


def _is_number(field: str) -> bool:
    try:
        float(field)
        return True
    except ValueError:
        return False


def _read_text(path: str, x: str, y: str) -> pd.DataFrame:
    """Delimited text: the delimiter from the first line (`;`, else a tab, else `,`, else
    white space); a header names the columns, and a first line of numbers alone (an `.xyz`
    file, usually) means no header: x and y are the first two columns."""
    line = _first_line(path)
    sep = next((s for s in (";", "\t", ",") if s in line), r"\s+")
    fields = line.split(sep) if sep != r"\s+" else line.split()
    if fields and all(_is_number(f.strip()) for f in fields):
        if len(fields) < 2:
            raise ValueError(f"its first line {line!r} has fewer than two numbers")
        if (x, y) != ("x", "y"):
            raise ValueError(f"it has no header to find the columns {x!r} and {y!r} in: x and y are its first two columns")
        frame = pd.read_csv(path, sep=sep, header=None, usecols=[0, 1], comment="#", skip_blank_lines=True)
        return frame.set_axis([x, y], axis=1)
    return pd.read_csv(path, sep=sep, usecols=[x, y], comment="#")


def _read_file(path: str, x: str, y: str) -> pd.DataFrame:
    """One input file's x and y columns (Parquet, delimited text, LAS/LAZ by alphashade's own
    reader), read on a worker; any failure names the file."""
    try:
        suffix = os.path.splitext(path)[1].lower()
        if suffix in _PARQUET:
            frame = pd.read_parquet(path, columns=[x, y])
        elif suffix in _TEXT:
            frame = _read_text(path, x, y)
        elif suffix in _LIDAR:
            xy, _crs = _alphashade.read_points(path)
            frame = pd.DataFrame(xy, columns=[x, y])
        else:
            raise ValueError(f"not a Parquet, delimited text or LAS/LAZ file (by its extension {suffix!r})")
        xy = frame[[x, y]].astype(np.float64)
    except Exception as e:  # noqa: BLE001 — every reader's error, with the file named
        raise ValueError(f"{path}: {e}") from None
    bad = ~np.isfinite(xy.to_numpy()).all(axis=1)
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        raise ValueError(f"{path}: row {row + 1} has a coordinate that is not a finite number")
    return xy.rename(columns={x: "x", y: "y"}).reset_index(drop=True)


def _frame(points: Any, x: str, y: str) -> Any:
    import dask.dataframe as dd

    if isinstance(points, (list, tuple)) and all(isinstance(p, (str, os.PathLike)) for p in points):
        if not points:
            raise ValueError("no input file")
        paths = [os.fspath(p) for p in points]
        meta = pd.DataFrame({"x": pd.Series(dtype=np.float64), "y": pd.Series(dtype=np.float64)})
        return dd.from_map(_read_file, paths, x=x, y=y, meta=meta, enforce_metadata=False)
    if isinstance(points, dd.DataFrame):
        missing = [c for c in (x, y) if c not in points.columns]
        if missing:
            raise ValueError(f"the frame has no column {missing[0]!r} (columns: {list(points.columns)})")
        return points[[x, y]].astype(np.float64).rename(columns={x: "x", y: "y"})
    raise TypeError("points: a dask DataFrame with x and y columns, or a list of file paths")


def _explode(part: pd.DataFrame, first_id: int, bounds: tiles.Bounds, tile_size: float, halo: float) -> pd.DataFrame:
    """A partition's points, once for every tile that holds one (its cell's, and each halo it
    falls in), with their global indices: 28 bytes a row (the tile as column · 2³² + row, the
    index, x and y), what the shuffle moves."""
    xy = np.require(part[["x", "y"]].to_numpy(dtype=np.float64), requirements=("C", "A"))
    if not np.isfinite(xy).all():
        row = int(np.flatnonzero(~np.isfinite(xy).all(axis=1))[0])
        raise ValueError(f"point {first_id + row} ({xy[row].tolist()}) is not finite")
    rows = tiles.assignment(xy, bounds, tile_size, halo)
    return pd.DataFrame(
        {
            "tile": rows[:, 1].astype(np.int64) * _TILE + rows[:, 2],
            "id": (first_id + rows[:, 0]).astype(np.uint32),
            "x": xy[rows[:, 0], 0],
            "y": xy[rows[:, 0], 1],
        }
    )


#: A tile's key in the shuffle: column · _TILE + row.
_TILE = 1 << 32


def _cell(key: int) -> tuple[int, int]:
    """The (column, row) of a tile's key."""
    return int(key) // _TILE, int(key) % _TILE


def _tile_sizes(exploded: pd.DataFrame) -> dict[tuple[int, int], int]:
    """How many rows of an exploded partition go to each tile."""
    counts = exploded.groupby("tile").size()
    return {_cell(t): int(n) for t, n in counts.items()}


def _kernel(
    part: pd.DataFrame,
    bounds: tiles.Bounds,
    tile_size: float,
    halo: float,
    radii: Sequence[float],
    mode: str,
    max_tile_points: int,
) -> list[tuple[tuple[int, int], int, list[dict]]]:
    """The tile kernel on every tile of a shuffled partition (each tile whole in it): for
    each tile, its cell, its point count and its pieces at every radius — without the
    triangle lists, which stay here (the merge needs the boundary, the crossings and the
    counts; the client then holds no more than those)."""
    out = []
    for key, tile in part.groupby("tile", sort=True):
        cell = _cell(key)
        if len(tile) > max_tile_points:
            raise ValueError(
                f"tile {cell} holds {len(tile)} points with its halo, more than the "
                f"budget of {max_tile_points}: choose a smaller tile size (or a larger budget)"
            )
        xy = tile[["x", "y"]].to_numpy(dtype=np.float64)
        ids = tile["id"].to_numpy()
        pieces = tiles.pieces(xy, ids, bounds, tile_size, cell, halo, radii, mode)
        for p in pieces:
            p["triangles"] = np.empty((0, 3), dtype=np.uint32)
        out.append((cell, len(tile), pieces))
    return out


def _tile_size(count: int, bounds: tiles.Bounds, radius: float, target: int) -> float:
    """A tile side from the data: about `target` points a tile if they were spread evenly, and
    never below 8 radii (where the halo would outweigh the cell)."""
    (x0, y0), (x1, y1) = bounds
    area = max((x1 - x0) * (y1 - y0), 1e-300)
    side = float(np.sqrt(area * target / max(count, 1)))
    return max(side, 8.0 * radius, max(x1 - x0, y1 - y0) / 65_536, 1e-300)


def alpha_shape(
    points: Any,
    radius: Union[float, Sequence[float]],
    *,
    tile_size: Optional[float] = None,
    client: Any = None,
    mode: str = "regularized",
    out: Optional[str] = None,
    x: str = "x",
    y: str = "y",
    max_tile_points: int = MAX_TILE_POINTS,
    crs: Any = None,
) -> Any:
    """The α-shape of `points` at `radius` (or at each of several radii, sharing one tiling),
    exact, as a GeoDataFrame with one row per region (its polygon, area, perimeter, holes and
    the radius); with `out=`, written as GeoParquet (all radii in one file) and None returned.

    `points` is a dask DataFrame with `x` and `y` columns, or a list of file paths (Parquet,
    CSV or other delimited text — a header names the columns, a file of numbers alone has x
    and y first —, LAS/LAZ) read on the workers. `tile_size` defaults to one chosen from
    the data (about a million points a tile); a tile whose points and halo exceed
    `max_tile_points` is refused. `client` defaults to the current Dask client. `crs` (anything
    GeoPandas takes: `"EPSG:25832"`, a pyproj CRS) is the points' CRS, put on the result (the
    files' own, a LAS header's included, are not read for it).
    """
    import dask
    import geopandas

    radii = [float(radius)] if np.ndim(radius) == 0 else [float(r) for r in radius]
    if not radii:
        raise ValueError("no radius given")
    if any(not np.isfinite(r) or r < 0 for r in radii):
        raise ValueError(f"radii must be finite and non-negative, got {radii}")
    mode = _mode(mode)
    frame = _frame(points, x, y)
    if client is None:
        from dask.distributed import get_client

        client = get_client()
    counts, lows, highs = dask.compute(
        frame.map_partitions(len), frame.min(), frame.max(), scheduler=client.get
    )
    counts = np.asarray(counts, dtype=np.int64)
    total = int(counts.sum())
    if total == 0:
        raise ValueError("no points")
    if total > np.iinfo(np.uint32).max:
        raise ValueError(f"{total} points: global indices are 32-bit (at most {np.iinfo(np.uint32).max})")
    bounds = ((float(lows["x"]), float(lows["y"])), (float(highs["x"]), float(highs["y"])))
    if tile_size is None:
        tile_size = _tile_size(total, bounds, max(radii), 1_000_000)
    halo = max(tiles.margin(bounds, tile_size, r) for r in radii)
    firsts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    parts = frame.to_delayed()
    meta = pd.DataFrame(
        {
            "tile": pd.Series(dtype=np.int64),
            "id": pd.Series(dtype=np.uint32),
            "x": pd.Series(dtype=np.float64),
            "y": pd.Series(dtype=np.float64),
        }
    )
    import dask.dataframe as dd

    pieces_of_parts = [dask.delayed(_explode)(p, int(f), bounds, tile_size, halo) for p, f in zip(parts, firsts)]
    exploded = dd.from_delayed(pieces_of_parts, meta=meta, verify_meta=False)
    # Partitions of about two million rows (the points with their halo copies), at most one a
    # tile.
    (x0, y0), (x1, y1) = bounds
    cells = int(np.ceil(max(x1 - x0, tile_size) / tile_size) * np.ceil(max(y1 - y0, tile_size) / tile_size))
    copies = min(((tile_size + 2 * halo) / tile_size) ** 2, cells)
    npartitions = int(np.clip(np.ceil(total * copies / 2e6), exploded.npartitions, max(cells, 1)))
    # Every tile's rows in one partition.
    shuffled = exploded.shuffle(on="tile", npartitions=npartitions)
    kernels = [
        dask.delayed(_kernel)(p, bounds, tile_size, halo, radii, mode, max_tile_points)
        for p in shuffled.to_delayed()
    ]
    # Each tile's rows counted beside the shuffle (one graph: the partitions are exploded
    # once), so that a tile lost or repeated on the way is an error, not a missing region.
    sizes = [dask.delayed(_tile_sizes)(p) for p in pieces_of_parts]
    computed = client.compute([*kernels, *sizes], sync=True)
    results, part_sizes = computed[: len(kernels)], computed[len(kernels) :]
    seen = {cell: count for part in results for cell, count, _ in part}
    expected: dict[tuple[int, int], int] = {}
    for part in part_sizes:
        for cell, n in part.items():
            expected[cell] = expected.get(cell, 0) + n
    if seen != expected or sum(len(part) for part in results) != len(seen):
        raise RuntimeError(
            f"the tiles that came back ({len(seen)}) are not the {len(expected)} the points "
            "were cut into: a task's result was lost or repeated"
        )
    per_tile = [pieces for part in results for _, _, pieces in part]
    frames = []
    for k, r in enumerate(radii):
        shape = tiles.merge([tile[k] for tile in per_tile])
        frames.append(shape.to_geodataframe())
    result = geopandas.GeoDataFrame(pd.concat(frames, ignore_index=True), geometry="geometry", crs=crs)
    if out is not None:
        result.to_parquet(out)
        return None
    return result
