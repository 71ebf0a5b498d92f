"""A drop-in for the ``alphashape`` package: ``from alphashade.compat import alphashape``.

The package's meaning, kept: ``alpha`` is 1/r, a Delaunay triangle is kept when its
circumradius is *strictly* below ``1/alpha``, and the result is the union of the kept
triangles; ``alpha <= 0`` or fewer than four points give the convex hull (a Point,
LineString or Polygon); ``alpha=None`` optimises it; a GeoDataFrame with a CRS gives a
one-row GeoDataFrame in that CRS. The same inputs are taken (pairs, arrays, a MultiPoint, a
GeoSeries or GeoDataFrame of points).

What differs, on purpose:

- **Holes are kept.** The package builds its polygon with ``polygonize`` over the boundary
  edges, which also turns every hole into a face and fills it; here a hole stays a hole.
  (``shapely.Polygon(p.exterior)`` fills them, for the package's result.)
- **Exact and immediate.** Circumradii are compared exactly (not through a linear solve),
  and :func:`optimizealpha` reads its answer off the filtration instead of bisecting. Its
  "every point" means every point on a triangle of the shape (CGAL's definition); the
  package's test also passes a point inside a hole that its polygonize fills, so where a
  point lies in a hole the package's bisection can end at a larger α.
- Collinear points (no triangle) give an empty GeometryCollection, where the package's
  Delaunay raises; a callable ``alpha`` is refused (TypeError).
"""

from __future__ import annotations

import logging
import sys
from typing import Any

import numpy as np
import shapely

from . import AlphaShape, _coordinates, _is_geopandas, _real, _wrap

__all__ = ["alphashape", "optimizealpha"]


def _inputs(points: Any) -> tuple[np.ndarray, Any, bool]:
    """Coordinates, the CRS, and whether the result goes back as a GeoDataFrame (the
    package returns one only for a GeoDataFrame with a CRS)."""
    kind = _is_geopandas(points)
    xy, crs, _ = _coordinates(points)
    return xy, crs, kind == "frame" and bool(crs)


def _as_frame(geometry: Any, crs: Any, frame: bool) -> Any:
    return _wrap(geometry, crs, "frame" if frame else None, {})


def _strict_radius(family: AlphaShape, bound: float) -> float | None:
    """The largest critical radius strictly below ``bound``: the shape there holds exactly
    the triangles whose circumradius is below ``bound``."""
    radii = family.spectrum("regularized")
    below = int(np.searchsorted(radii, bound, side="left"))
    return float(radii[below - 1]) if below > 0 else None


def alphashape(points: Any, alpha: float | None = None) -> Any:
    """The ``alphashape`` package's ``alphashape(points, alpha)``, exact, holes kept.

    >>> from alphashade.compat import alphashape
    >>> square = [(0, 0), (1, 0), (1, 1), (0, 1), (0.5, 0.5)]
    >>> alphashape(square, 1.5).wkt           # circumradius 0.5 < 1/1.5
    'POLYGON ((0 0, 1 0, 1 1, 0 1, 0 0))'
    >>> alphashape(square, 2.0).is_empty      # 0.5 is not below 1/2
    True
    >>> alphashape(square[:3], 5).geom_type   # fewer than four points: the hull
    'Polygon'
    """
    if callable(alpha):
        raise TypeError("a callable alpha (one per simplex) is not supported: give a number")
    if alpha is not None:
        alpha = _real(alpha, "alpha")
    xy, crs, frame = _inputs(points)
    if len(xy) < 4 or (alpha is not None and alpha <= 0):
        return _as_frame(shapely.MultiPoint(xy).convex_hull, crs, frame)
    family = AlphaShape(xy, backend="cpu")
    if alpha is None:
        alpha = _optimal(family, 0.0, sys.float_info.max, silent=True)
        if alpha <= 0:
            return _as_frame(shapely.MultiPoint(xy).convex_hull, crs, frame)
    radius = _strict_radius(family, 1.0 / alpha)
    if radius is None:
        return _as_frame(shapely.GeometryCollection(), crs, frame)
    geometry = family.shape(radius).geometry
    if geometry.is_empty:
        geometry = shapely.GeometryCollection()
    return _as_frame(geometry, crs, frame)


def _optimal(family: AlphaShape, lower: float, upper: float, silent: bool) -> float:
    one_region = family.optimal_alpha().one_region
    if one_region is None:
        return lower
    # The supremum of the α whose shape is one polygon over every point is 1/one_region,
    # where that triangle just leaves the shape (strictly below): the largest double whose
    # inverse is above one_region still keeps it.
    best = 1.0 / one_region
    while best > 0 and not (1.0 / best > one_region):
        best = float(np.nextafter(best, 0.0))
    if best >= upper:
        if not silent:
            logging.error("the max float value does not bound the alpha parameter solution")
        return 0.0
    return max(best, lower)


def optimizealpha(
    points: Any,
    max_iterations: int = 10000,
    lower: float = 0.0,
    upper: float = sys.float_info.max,
    silent: bool = False,
) -> float:
    """The ``alphashape`` package's ``optimizealpha``: the largest ``alpha`` whose shape is
    one polygon touching every point — exact, from the filtration, with no bisection.

    That is just below ``1/r*``, where ``r*`` is the smallest radius at which every point
    lies on a triangle of the shape and the triangles form one region
    (:meth:`alphashade.AlphaShape.optimal_alpha`'s ``one_region``): the largest double
    ``a`` with ``1/a > r*``, so that ``alphashape(points, a)`` is that polygon. (The
    package's bisection tests "the polygon intersects every point" on a shape with its
    holes filled, which a point inside a hole passes: there its answer can be larger.) Where no
    radius gives one region (collinear points), ``lower``, as the package's bisection
    ends; where ``upper`` is below the answer, 0 (the package's "does not bound" case).
    ``max_iterations`` is accepted and unused.

    >>> import shapely
    >>> from alphashade.compat import alphashape, optimizealpha
    >>> points = [(0, 0), (2, 0), (1, 1.5), (1, 0.5), (3, 1)]
    >>> def one_polygon_over_all(g):
    ...     return g.geom_type == "Polygon" and all(g.intersects(shapely.Point(p)) for p in points)
    >>> a = optimizealpha(points)
    >>> one_polygon_over_all(alphashape(points, a))
    True
    >>> one_polygon_over_all(alphashape(points, a * 1.000001))   # (3, 1) is left out
    False
    """
    assert lower >= 0, "The lower bounds must be at least 0"
    assert upper <= sys.float_info.max, (
        f"The upper bounds must be less than or equal to {sys.float_info.max} on your system"
    )
    xy, _, _ = _inputs(points)
    return _optimal(AlphaShape(xy, backend="cpu"), float(lower), float(upper), silent)
