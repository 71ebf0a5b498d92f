"""The tiled path (alphashade.tiles: the tile kernel and the merge, run in this process) on
every golden case: the golden's regions, holes, Betti numbers and simplices, and exactly one
machine's polygons, with one tile, several, and tiles smaller than the radius."""

from __future__ import annotations

import json

import numpy as np
import pytest

import alphashade
from alphashade import tiles

from conftest import CASES, load_points
from test_goldens import index_set, rel_close


def tile_sizes(points: np.ndarray, radius: float) -> list[float]:
    span = float(np.ptp(points, axis=0).max()) if len(points) > 1 else 0.0
    sizes = [2.0 * max(span, 1e-300), span / 3.0]
    if len(points) <= 20_000 and radius > 0:
        sizes.append(0.9 * radius)
    return [s for s in sizes if s > 0 and np.ceil(span / s) ** 2 <= 900]


@pytest.mark.parametrize("case", CASES, ids=[c["case"] for c in CASES])
def test_tiled_golden(case: dict) -> None:
    points = load_points(case["dataset"])
    whole = json.loads(alphashade.AlphaShape(points, backend="cpu").shape(case["R"], mode=case["mode"]).to_json())
    for size in tile_sizes(points, case["R"]):
        what = f"{case['case']} in tiles of {size}"
        shape = tiles.tiled_alpha_shape(points, case["R"], tile_size=size, mode=case["mode"])
        assert (shape.regions, shape.holes) == (case["regions"], case["counts"]["holes"]), what
        assert list(shape.betti) == case["betti"], what
        for name, arity in (
            ("triangles", 3),
            ("regular_edges", 2),
            ("singular_edges", 2),
            ("singular_vertices", 1),
        ):
            ours = getattr(shape, name).tolist()
            assert index_set(ours, arity) == index_set(case[name], arity), f"{what}: {name}"
            assert len(ours) == len(case[name]), f"{what}: {name} repeated"
        assert rel_close(shape.area, case["area"]) and rel_close(shape.perimeter, case["perimeter"]), what
        rings = [(p["exterior"], p["holes"]) for p in whole["polygons"]]
        assert shape.rings == rings, f"{what}: polygons"
        for polygon, (exterior, _) in zip(shape.polygons, rings):
            assert polygon.is_valid
            assert np.array_equal(np.asarray(polygon.exterior.coords)[:-1], points[exterior])


def test_several_radii_share_the_tiles_and_a_geodataframe() -> None:
    points = load_points("annulus_2e4")
    radii = [0.01, 0.02, 0.05]
    shapes = tiles.tiled_alpha_shape(points, radii, tile_size=0.5, mode="general")
    family = alphashade.AlphaShape(points, backend="cpu")
    for r, shape in zip(radii, shapes):
        one = family.shape(r, mode="general")
        assert (shape.regions, shape.holes, shape.betti) == (one.regions, one.holes, one.betti)
        assert shape.geometry.equals(one.geometry)
    frame = shapes[1].to_geodataframe()
    assert list(frame.columns) == ["region", "area", "perimeter", "holes", "radius", "geometry"]
    assert len(frame) == shapes[1].regions
    assert abs(frame["area"].sum() - shapes[1].area) <= 1e-9 * shapes[1].area


def test_what_the_tiles_refuse() -> None:
    points = load_points("uniform_1e3")
    bounds = tiles.grid_bounds(points)
    with pytest.raises(ValueError, match="not finite"):
        tiles.grid_bounds(np.array([[0.0, 0.0], [np.nan, 1.0]]))
    with pytest.raises(ValueError, match="positive finite"):
        tiles.margin(bounds, 0.0, 0.1)
    with pytest.raises(ValueError, match="infinite"):
        tiles.margin(bounds, 0.5, float("inf"))
    with pytest.raises(ValueError, match="choose tiles larger"):
        tiles.assignment(points, bounds, 1e-4, tiles.margin(bounds, 1e-4, 0.05))
    thin = tiles.margin(bounds, 0.5, 0.01)
    rows = tiles.assignment(points, bounds, 0.5, thin)
    members = rows[(rows[:, 1] == 0) & (rows[:, 2] == 0), 0]
    with pytest.raises(ValueError, match="needs a halo"):
        tiles.pieces(points[members], members, bounds, 0.5, (0, 0), thin, [0.05])
    # A missing tile: an interior edge seen from one side.
    halo = tiles.margin(bounds, 0.5, 0.05)
    rows = tiles.assignment(points, bounds, 0.5, halo)
    kept = []
    for cell in {(int(c), int(r)) for c, r in rows[:, 1:]} - {(0, 0)}:
        members = rows[(rows[:, 1] == cell[0]) & (rows[:, 2] == cell[1]), 0]
        kept += tiles.pieces(points[members], members, bounds, 0.5, cell, halo, [0.05])
    with pytest.raises(ValueError, match="seen from 1 side"):
        tiles.merge(kept)
    with pytest.raises(ValueError, match="tile pieces without"):
        tiles.merge([{"cell": (0, 0)}])


def test_empty_arrays_and_pieces_sent_between_processes() -> None:
    import pickle

    with pytest.raises(ValueError):
        alphashade.AlphaShape(np.empty((0, 2)))
    points = load_points("uniform_1e3")
    bounds = tiles.grid_bounds(points)
    assert tiles.assignment(np.empty((0, 2)), bounds, 0.5, 0.1).shape == (0, 3)
    # Pieces as another process gets them (pickled; empty arrays' data need not be aligned).
    halo = tiles.margin(bounds, 0.25, 0.02)
    rows = tiles.assignment(points, bounds, 0.25, halo)
    sent = []
    for cell in sorted({(int(c), int(r)) for c, r in rows[:, 1:]}):
        members = rows[(rows[:, 1] == cell[0]) & (rows[:, 2] == cell[1]), 0]
        for p in tiles.pieces(points[members], members, bounds, 0.25, cell, halo, [0.02], "general"):
            sent.append(pickle.loads(pickle.dumps(p)))
    shape = tiles.merge(sent)
    whole = alphashade.AlphaShape(points, backend="cpu").shape(0.02, mode="general")
    assert (shape.regions, shape.holes, shape.betti) == (whole.regions, whole.holes, whole.betti)
