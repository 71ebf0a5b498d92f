"""The Python API: every input type, the α conventions, the GeoPandas round trip with its
CRS, the queries, meshes and documents; and the bad inputs, each a clear ValueError or
TypeError."""

from __future__ import annotations

import json

import numpy as np
import pytest
import shapely

import alphashade

from conftest import load_points

SQUARE = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5]], dtype=np.float64)


def donut(n: int = 60) -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    ring = np.column_stack((np.cos(t), np.sin(t)))
    return np.vstack((ring, 0.6 * ring))


def test_every_input_type_gives_the_same_shape() -> None:
    expected = alphashade.alpha_shape(SQUARE, 1.0)
    assert expected.equals(shapely.Polygon([(0, 0), (1, 0), (1, 1), (0, 1)]))
    inputs = [
        SQUARE.tolist(),
        [tuple(p) for p in SQUARE],
        SQUARE.astype(np.float32),
        np.asfortranarray(SQUARE),
        SQUARE[::1, :],
        shapely.MultiPoint(SQUARE),
        shapely.points(SQUARE),
        list(shapely.points(SQUARE)),
    ]
    for points in inputs:
        got = alphashade.alpha_shape(points, 1.0)
        assert got.equals(expected), type(points)
    assert alphashade.alpha_shape((SQUARE * 2).astype(np.int64), 2.0).area == 4.0


def test_conventions_are_one_alpha() -> None:
    family = alphashade.AlphaShape(donut())
    r = 0.3
    docs = {
        json.loads(family.shape(**{name: value}).to_json())["alpha"]["radius"]
        for name, value in (
            ("radius", r),
            ("squared", r * r),
            ("inverse", 1 / r),
            ("inverse_squared", 1 / (r * r)),
        )
    }
    assert len(docs) <= 2  # the same radius, up to the conversion's rounding
    shapes = [
        family.shape(radius=r).to_json(),
        family.shape(squared=r * r).to_json(),
    ]
    assert json.loads(shapes[0])["triangles"] == json.loads(shapes[1])["triangles"]
    with pytest.raises(TypeError, match="one of"):
        family.shape(radius=1.0, squared=1.0)
    with pytest.raises(TypeError, match="real number"):
        family.shape("1.0")
    with pytest.raises(ValueError):
        family.shape(-1.0)
    with pytest.raises(ValueError, match="mode"):
        family.shape(1.0, mode="solid")


def test_holes_are_kept_and_radius_none_is_one_region() -> None:
    shape = alphashade.alpha_shape(donut(), 0.3)
    assert shape.geom_type == "Polygon" and len(shape.interiors) == 1 and shape.is_valid
    family = alphashade.AlphaShape(donut())
    one = family.optimal_alpha().one_region
    auto = alphashade.alpha_shape(donut())
    assert auto.equals(family.shape(one).geometry)
    assert family.shape().regions == 1
    # Below it, not one region over every point.
    below = family.spectrum()[np.searchsorted(family.spectrum(), one) - 1]
    smaller = family.shape(below)
    assert smaller.regions != 1 or len(np.unique(smaller.triangles)) < len(donut())


def test_geopandas_in_a_projected_crs() -> None:
    geopandas = pytest.importorskip("geopandas")
    points = load_points("cgal_fin") + [500000.0, 5500000.0]
    frame = geopandas.GeoDataFrame(
        {"id": np.arange(len(points))},
        geometry=geopandas.points_from_xy(points[:, 0], points[:, 1]),
        crs="EPSG:25832",
    )
    out = alphashade.alpha_shape(frame, 30.0)
    assert isinstance(out, geopandas.GeoDataFrame) and len(out) == 1
    assert out.crs == frame.crs and out.crs.to_epsg() == 25832
    shape = alphashade.AlphaShape(points).shape(30.0)
    assert out.geometry.iloc[0].equals(shape.geometry)
    assert out["regions"].iloc[0] == shape.regions and out["area"].iloc[0] == shape.area
    series = alphashade.alpha_shape(frame.geometry, 30.0)
    assert isinstance(series, geopandas.GeoSeries) and series.crs == frame.crs
    assert alphashade.AlphaShape(frame).crs == frame.crs
    # A GeoSeries of polygons is refused.
    polygons = geopandas.GeoSeries([shapely.box(0, 0, 1, 1)] * 4)
    with pytest.raises(TypeError, match="points only"):
        alphashade.alpha_shape(polygons, 1.0)


@pytest.mark.parametrize(
    "points, error, message",
    [
        (np.array([[0, 0], [1, np.nan], [0, 1]]), ValueError, "point 1 has a NaN"),
        (np.array([[0, 0], [1, np.inf], [0, 1]]), ValueError, "infinite"),
        (np.zeros((5, 3)), ValueError, r"\(N, 2\)"),
        (np.zeros(4), ValueError, r"\(N, 2\)"),
        (np.zeros((0, 2)), ValueError, "no points"),
        ([], ValueError, "no points"),
        ([["a", "b"], ["c", "d"], ["e", "f"]], TypeError, "real numbers"),
        ([[0, 0], [1, "x"], [0, 1]], TypeError, "real numbers"),
        (np.array([[1 + 1j, 0], [0, 1], [1, 1]]), TypeError, "real numbers"),
        ([[0, 0], [1, 0, 2], [0, 1]], ValueError, "rows of different shapes"),
        (shapely.LineString([(0, 0), (1, 1)]), TypeError, "points"),
        ([shapely.Point(0, 0), shapely.box(0, 0, 1, 1)], TypeError, "points only"),
        ("points.csv", TypeError, "real numbers"),
    ],
)
def test_bad_inputs(points, error, message) -> None:
    with pytest.raises(error, match=message):
        alphashade.alpha_shape(points, 1.0)
    with pytest.raises(error, match=message):
        alphashade.AlphaShape(points)


def test_bad_backend_and_collinear_points() -> None:
    for call in (alphashade.AlphaShape, alphashade.alpha_shape):
        with pytest.raises(ValueError, match='the backend is "auto", "cpu" or "gpu", not "cuda"'):
            call(SQUARE, backend="cuda")
    line = np.column_stack((np.arange(10.0), np.zeros(10)))
    family = alphashade.AlphaShape(line)
    assert family.shape(100.0).geometry.is_empty
    assert family.shape(100.0, mode="general").singular_edges.shape == (9, 2)
    with pytest.raises(ValueError, match="one region"):
        alphashade.alpha_shape(line)


def test_queries_meshes_disks_and_documents() -> None:
    family = alphashade.AlphaShape(donut())
    shape = family.shape(0.3)
    queries = np.array([[0.8, 0.0], [0.0, 0.0], [5.0, 5.0], [0.0, -0.8]])
    inside = family.contains(queries, 0.3)
    assert inside.tolist() == [True, False, False, True]
    assert inside.tolist() == shapely.intersects(shape.geometry, shapely.points(queries)).tolist()
    assert family.regions_of(queries, 0.3).tolist() == [0, -1, -1, 0]
    mesh = family.mesh(0.3)
    assert mesh.triangles.shape == shape.triangles.shape
    assert np.allclose(shapely.union_all(shapely.polygons(mesh.vertices[mesh.triangles])).area, shape.area)
    assert set(mesh.regions.tolist()) == {0}
    assert (donut()[mesh.input_indices] == mesh.vertices).all()
    one = family.mesh(0.3, largest_region_only=True, prevent_windmills=True, protect_points=False)
    assert len(one.triangles) <= len(mesh.triangles)
    disks = family.union_of_disks(0.01)
    assert disks.radius == 0.01 and disks.edges == 0 and disks.disks == len(donut())
    assert abs(disks.area - len(donut()) * np.pi * 1e-4) < 1e-12
    doc = json.loads(shape.to_json())
    assert doc["regions"] == 1 and doc["holes"] == 1 and doc["backend"] == "cpu"
    geojson = json.loads(shape.to_geojson())
    assert geojson["type"] == "FeatureCollection"
    exploded = json.loads(shape.to_geojson(explode=True))
    assert [f["properties"]["part"] for f in exploded["features"]] == ["region"]
    pairs = family.persistence()
    assert pairs.shape[1] == 3 and set(np.unique(pairs[:, 0])) <= {0.0, 1.0}
    assert np.isinf(pairs[:, 2]).sum() == 1
    assert "regions=1" in repr(shape)
