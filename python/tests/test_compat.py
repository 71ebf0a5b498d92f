"""alphashade.compat against the `alphashape` package's rule, written here in NumPy and
SciPy (a triangle of the Delaunay triangulation kept when its circumradius is strictly
below 1/alpha; the union of the kept ones), and against the package itself (pinned in
requirements-test.txt), whose polygonize fills holes: compared with the holes filled."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from scipy.spatial import Delaunay

from alphashade.compat import alphashape, optimizealpha

from conftest import load_points

# The open data sets without cocircular ties (where two Delaunay triangulations may
# differ), at a few α each.
DATASETS = {
    "uniform_1e3": [0.5, 5.0, 20.0, 40.0],
    "cgal_fin": [1 / 80, 1 / 30, 1 / 15.6],
    "annulus_2e4": [1 / 0.02, 1 / 0.0063521],
}


def rule(points: np.ndarray, alpha: float) -> shapely.Geometry:
    """The package's rule, independently: circumradii from the side lengths."""
    tri = Delaunay(points).simplices
    a, b, c = (points[tri[:, k]] for k in range(3))
    la, lb, lc = (np.linalg.norm(u - v, axis=1) for u, v in ((b, c), (c, a), (a, b)))
    cross = (b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0]
    with np.errstate(divide="ignore"):
        radius = la * lb * lc / (2 * np.abs(cross))
    kept = tri[radius < 1.0 / alpha]
    return shapely.union_all(shapely.polygons(points[kept]))


def fill(g: shapely.Geometry) -> shapely.Geometry:
    parts = getattr(g, "geoms", [g])
    return shapely.union_all([shapely.Polygon(p.exterior) for p in parts if not p.is_empty])


def same(a: shapely.Geometry, b: shapely.Geometry) -> bool:
    scale = max(a.area, b.area, 1e-300)
    return a.symmetric_difference(b).area <= 1e-9 * scale


@pytest.mark.parametrize("dataset", sorted(DATASETS))
def test_the_rule(dataset: str) -> None:
    points = load_points(dataset)
    for alpha in DATASETS[dataset]:
        ours = alphashape(points, alpha)
        assert ours.is_valid
        assert same(ours, rule(points, alpha)), f"{dataset} alpha={alpha}"


def test_the_package_itself() -> None:
    package = pytest.importorskip("alphashape")
    points = load_points("uniform_1e3")
    for alpha in (5.0, 20.0):
        theirs = package.alphashape(points, alpha)
        ours = alphashape(points, alpha)
        assert ours.geom_type == theirs.geom_type or ours.geom_type in ("Polygon", "MultiPolygon")
        assert same(fill(ours), fill(theirs)), f"alpha={alpha}"
    # Fewer than four points, α ≤ 0: the convex hull, as the package gives it.
    for few, alpha in ((points[:1], 3.0), (points[:2], 3.0), (points[:3], 3.0), (points, 0.0)):
        theirs = package.alphashape(few, alpha)
        ours = alphashape(few, alpha)
        assert ours.geom_type == theirs.geom_type and ours.equals(theirs)
    # optimizealpha: the package's bisection (its own loop does not run on shapely 2:
    # it iterates over a MultiPoint), with its own alphashape, ends at the same supremum.
    small = points[:60]

    def one_polygon_over_all(alpha: float) -> bool:
        polygon = package.alphashape(small, alpha)
        return polygon.geom_type == "Polygon" and bool(
            shapely.intersects(polygon, shapely.points(small)).all()
        )

    lower, upper = 0.0, 1e6
    while upper - lower > 1e-9 * upper:
        middle = 0.5 * (lower + upper)
        lower, upper = (middle, upper) if one_polygon_over_all(middle) else (lower, middle)
    # Every point on a triangle is stricter than the package's test (a point inside a hole
    # it fills passes there): the same α where no point is in a hole, else a smaller one,
    # and the package's test holds at it.
    ours = optimizealpha(small)
    assert one_polygon_over_all(ours)
    assert ours <= lower * (1 + 1e-8), (ours, lower)


def test_optimizealpha_is_exact() -> None:
    for dataset in ("uniform_1e3", "cgal_fin"):
        points = load_points(dataset)
        best = optimizealpha(points)
        shape = alphashape(points, best)
        assert shape.geom_type == "Polygon"
        assert shapely.intersects(shape, shapely.points(points)).all()
        # A hair more and the critical triangle is out: no longer one polygon over all.
        beyond = alphashape(points, best * (1 + 1e-9))
        covers = beyond.geom_type == "Polygon" and shapely.intersects(beyond, shapely.points(points)).all()
        assert not covers
    line = np.column_stack((np.arange(10.0), np.zeros(10)))
    assert optimizealpha(line) == 0.0
    assert alphashape(line, 1.0).is_empty


def test_geodataframe_round_trip() -> None:
    geopandas = pytest.importorskip("geopandas")
    points = load_points("cgal_fin")
    frame = geopandas.GeoDataFrame(
        geometry=geopandas.points_from_xy(points[:, 0], points[:, 1]), crs="EPSG:3857"
    )
    out = alphashape(frame, 1 / 30)
    assert isinstance(out, geopandas.GeoDataFrame) and out.crs == frame.crs
    assert same(out.geometry.iloc[0], alphashape(points, 1 / 30))
    with pytest.raises(TypeError, match="callable"):
        alphashape(points, lambda i, r: 1.0)
