"""Exact 2-D α-shapes and the whole α-filtration of a point set.

NumPy in, shapely (or GeoPandas, with its CRS) out; the engine is the alphashade Rust
library: exact predicates, the same shapes as CGAL and GUDHI, every α answered from one
triangulation.

The α parameter is the **radius** ``r`` of the empty disk (a triangle is in the shape when
its circumradius is at most ``r``); give it in another convention with ``squared=`` (r²,
CGAL and GUDHI), ``inverse=`` (1/r, the ``alphashape`` package) or ``inverse_squared=``
(1/r², BurstTriangulator) instead.

>>> import numpy as np, alphashade
>>> square = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5]])
>>> alphashade.alpha_shape(square, 1.0).area
1.0
>>> family = alphashade.AlphaShape(square)
>>> shape = family.shape(1.0)
>>> (shape.regions, shape.holes, len(shape.triangles))
(1, 0, 4)
>>> family.spectrum()            # the radii at which the shape changes
array([0.5])
"""

from __future__ import annotations

from typing import Any, NamedTuple, Optional, Sequence

import numpy as np
import shapely
from shapely import GeometryType

from . import _alphashade
from ._alphashade import __version__

__all__ = [
    "alpha_shape",
    "AlphaShape",
    "Shape",
    "OptimalAlpha",
    "BettiCurve",
    "DiskUnion",
    "Mesh",
    "__version__",
]

_CONVENTIONS = ("radius", "squared", "inverse", "inverse_squared")
_MODES = ("regularized", "general")


class OptimalAlpha(NamedTuple):
    """The automatic radii (None where there is none, e.g. collinear points)."""

    #: The smallest radius at which every point lies on a triangle of the shape.
    all_points: Optional[float]
    #: The smallest radius, from ``all_points`` on, at which the shape is one region.
    one_region: Optional[float]


class BettiCurve(NamedTuple):
    """The Betti numbers of the GENERAL filtration where they change, ascending."""

    radius: np.ndarray
    b0: np.ndarray
    b1: np.ndarray


class DiskUnion(NamedTuple):
    """The union of the disks of one radius around the points, measured exactly."""

    radius: float
    area: float
    perimeter: float
    #: Distinct points (duplicates are one disk).
    disks: int
    #: Edges and triangles of the α-complex at that radius.
    edges: int
    triangles: int


class Mesh(NamedTuple):
    """A regularized shape's triangles as a mesh."""

    #: (V, 2) vertex positions.
    vertices: np.ndarray
    #: (T, 3) counter-clockwise triangles, indices into ``vertices``.
    triangles: np.ndarray
    #: (T,) each triangle's region, ``0 .. regions``.
    regions: np.ndarray
    #: (V,) each vertex's index in the input points.
    input_indices: np.ndarray


def _real(value: Any, name: str) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(
        value, (int, float, np.integer, np.floating)
    ):
        raise TypeError(f"{name} must be a real number, not {type(value).__name__}")
    return float(value)


def _alpha(
    radius: Any, squared: Any, inverse: Any, inverse_squared: Any
) -> Optional[tuple[str, float]]:
    """The one α given, as (convention, value); None when none is."""
    given = [
        (name, value)
        for name, value in zip(_CONVENTIONS, (radius, squared, inverse, inverse_squared))
        if value is not None
    ]
    if len(given) > 1:
        names = ", ".join(f"{n}=" for n, _ in given)
        raise TypeError(f"give one of radius=, squared=, inverse=, inverse_squared= (got {names})")
    if not given:
        return None
    name, value = given[0]
    return name, _real(value, name)


def _mode(mode: Any) -> str:
    if mode not in _MODES:
        raise ValueError(f'mode must be "regularized" or "general", not {mode!r}')
    return mode


def _is_geopandas(points: Any) -> Optional[str]:
    """"frame" or "series" for a GeoDataFrame or GeoSeries (without importing geopandas)."""
    for cls in type(points).__mro__:
        if cls.__module__.startswith("geopandas"):
            if cls.__name__ == "GeoDataFrame":
                return "frame"
            if cls.__name__ == "GeoSeries":
                return "series"
    return None


def _point_coordinates(geometries: np.ndarray, what: str) -> np.ndarray:
    types = shapely.get_type_id(geometries)
    if not (types == GeometryType.POINT).all():
        bad = geometries[types != GeometryType.POINT][0]
        kind = "a missing geometry" if bad is None else bad.geom_type
        raise TypeError(f"{what} must hold points only, but it holds {kind}")
    if shapely.is_empty(geometries).any():
        raise ValueError(f"{what} holds an empty point")
    return shapely.get_coordinates(geometries)


def _coordinates(points: Any) -> tuple[np.ndarray, Any, Optional[str]]:
    """The (N, 2) float64 C-contiguous coordinates of `points`, their CRS, and which
    GeoPandas type they came as (None for the others)."""
    crs = None
    kind = _is_geopandas(points)
    if kind is not None:
        crs = points.crs
        series = points.geometry if kind == "frame" else points
        xy = _point_coordinates(np.asarray(series.values, dtype=object), f"the Geo{kind.title()}")
    elif isinstance(points, shapely.Geometry):
        if points.geom_type not in ("MultiPoint", "Point"):
            raise TypeError(f"points must be points, not a {points.geom_type}")
        xy = shapely.get_coordinates(points)
    else:
        if isinstance(points, (list, tuple)) and points and isinstance(points[0], shapely.Geometry):
            points = np.array(points, dtype=object)
        try:
            array = np.asarray(points)
        except ValueError:  # rows of different lengths
            raise ValueError("points must be an (N, 2) array of x, y, not rows of different shapes") from None
        if array.dtype == object and array.ndim == 1 and array.size and isinstance(
            array.flat[0], shapely.Geometry
        ):
            xy = _point_coordinates(array, "the array of geometries")
        elif array.dtype.kind in "fiu":
            xy = array
        elif array.dtype == object:
            try:
                xy = array.astype(np.float64)
            except (TypeError, ValueError) as e:
                raise TypeError(f"points must be numbers: {e}") from None
        else:
            raise TypeError(f"points must be real numbers, not {array.dtype} values")
    # C-contiguous and aligned, as the engine reads arrays.
    xy = np.require(xy, dtype=np.float64, requirements=("C", "A"))
    if xy.size == 0:
        raise ValueError("no points")
    if xy.ndim != 2 or xy.shape[1] != 2:
        raise ValueError(f"points must be an (N, 2) array of x, y; got shape {xy.shape}")
    finite = np.isfinite(xy).all(axis=1)
    if not finite.all():
        row = int(np.flatnonzero(~finite)[0])
        raise ValueError(f"point {row} has a NaN or infinite coordinate: {xy[row].tolist()}")
    return xy, crs, kind


def _wrap(geometry: Any, crs: Any, kind: Optional[str], columns: dict[str, list]) -> Any:
    """The geometry as the caller's GeoPandas type came in (one row, the same CRS)."""
    if kind is None:
        return geometry
    import geopandas

    if kind == "series":
        return geopandas.GeoSeries([geometry], crs=crs)
    return geopandas.GeoDataFrame(columns, geometry=[geometry], crs=crs)


class Shape:
    """The α-shape at one α: its polygons, its simplices (as input indices) and measures.

    >>> import numpy as np, alphashade
    >>> points = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5]])
    >>> shape = alphashade.AlphaShape(points).shape(1.0)
    >>> shape.geometry.wkt
    'POLYGON ((0 0, 1 0, 1 1, 0 1, 0 0))'
    >>> sorted(map(tuple, shape.regular_edges.tolist()))   # the centre is inside
    [(0, 1), (1, 2), (2, 3), (3, 0)]
    """

    def __init__(self, native: Any, crs: Any = None) -> None:
        self._native = native
        self._geometry: Any = None
        #: The points' CRS, when they came with one (GeoPandas).
        self.crs = crs

    radius = property(lambda self: self._native.radius, doc="The α as a radius.")
    squared = property(lambda self: self._native.squared, doc="The α as a squared radius.")
    mode = property(lambda self: self._native.mode, doc='"regularized" or "general".')
    area = property(lambda self: self._native.area, doc="Σ of the interior triangles' areas.")
    perimeter = property(lambda self: self._native.perimeter, doc="Σ of the regular edges' lengths.")
    regions = property(lambda self: self._native.regions, doc="Edge-connected pieces (polygons).")
    holes = property(lambda self: self._native.holes, doc="Holes of the polygons.")
    betti = property(lambda self: self._native.betti, doc="(b0, b1) of the complex.")
    triangles = property(
        lambda self: self._native.triangles, doc="(T, 3) interior triangles, counter-clockwise."
    )
    regular_edges = property(
        lambda self: self._native.regular_edges,
        doc="(E, 2) boundary edges, the interior on their left.",
    )
    singular_edges = property(
        lambda self: self._native.singular_edges, doc="(E, 2) edges on no triangle (GENERAL)."
    )
    singular_vertices = property(
        lambda self: self._native.singular_vertices, doc="(V,) points on no edge (GENERAL)."
    )

    @property
    def geometry(self) -> Any:
        """A valid shapely Polygon (one region) or MultiPolygon, holes kept."""
        if self._geometry is None:
            coords, rings, polygons = self._native.ragged()
            count = len(polygons) - 1
            if count == 0:
                self._geometry = shapely.MultiPolygon()
            elif count == 1:
                self._geometry = shapely.from_ragged_array(
                    GeometryType.POLYGON, coords, (rings, polygons)
                )[0]
            else:
                parts = np.array([0, count], dtype=np.int64)
                self._geometry = shapely.from_ragged_array(
                    GeometryType.MULTIPOLYGON, coords, (rings, polygons, parts)
                )[0]
        return self._geometry

    def to_json(self) -> str:
        """The command line's JSON document (``alphashade shape --format json``)."""
        return self._native.to_json()

    def to_geojson(self, explode: bool = False) -> str:
        """A GeoJSON FeatureCollection; ``explode``: one feature per region."""
        return self._native.to_geojson(bool(explode))

    def __repr__(self) -> str:
        return (
            f"<Shape radius={self.radius!r} mode={self.mode} regions={self.regions} "
            f"holes={self.holes} area={self.area!r}>"
        )


class AlphaShape:
    """The α-filtration of a point set: built once, then any α is a cheap query.

    ``points``: an (N, 2) array-like (float64 C-contiguous arrays are read in place), a
    list of pairs, a shapely MultiPoint or sequence of Points, a GeoSeries or GeoDataFrame
    of points. ``backend``: "cpu" (the exact reference), "gpu" (the WGSL pipeline;
    RuntimeError without an adapter) or "auto" (a hardware GPU from 100 000 points, else
    the CPU; a GPU that fails later is answered by the CPU, with a RuntimeWarning), as the
    command line's ``--backend``. Results are identical on both.

    >>> import alphashade
    >>> family = alphashade.AlphaShape([(0, 0), (1, 0), (1, 1), (0, 1), (0.5, 0.5)])
    >>> [s.regions for s in family.shapes([0.4, 1.0])]   # every triangle's radius is 0.5
    [0, 1]
    >>> family.optimal_alpha()
    OptimalAlpha(all_points=0.5, one_region=0.5)
    """

    def __init__(self, points: Any, backend: str = "auto") -> None:
        xy, crs, _ = _coordinates(points)
        self._native = _alphashade.Family(xy, backend)
        #: The points' CRS, when they came with one (GeoPandas).
        self.crs = crs

    backend = property(lambda self: self._native.backend, doc='"cpu" or "gpu".')
    adapter = property(lambda self: self._native.adapter, doc="The GPU adapter, or None.")
    input_points = property(lambda self: self._native.input_points)
    unique_points = property(lambda self: self._native.unique_points)

    def _resolve(
        self, radius: Any, squared: Any, inverse: Any, inverse_squared: Any
    ) -> tuple[str, float]:
        alpha = _alpha(radius, squared, inverse, inverse_squared)
        if alpha is not None:
            return alpha
        one_region = self.optimal_alpha().one_region
        if one_region is None:
            raise ValueError(
                "no radius makes these points one region (they have no triangle: "
                "collinear, or fewer than three distinct points); give radius="
            )
        return "radius", one_region

    def shape(
        self,
        radius: Optional[float] = None,
        *,
        squared: Optional[float] = None,
        inverse: Optional[float] = None,
        inverse_squared: Optional[float] = None,
        mode: str = "regularized",
    ) -> Shape:
        """The shape at one α (None: the smallest radius with one region)."""
        kind, value = self._resolve(radius, squared, inverse, inverse_squared)
        return Shape(self._native.shape(kind, value, _mode(mode)), self.crs)

    def shapes(
        self, radii: Sequence[float], *, mode: str = "regularized", convention: str = "radius"
    ) -> list[Shape]:
        """The shapes at several α, made together (cheaper than one at a time)."""
        if convention not in _CONVENTIONS:
            raise ValueError(f"convention must be one of {', '.join(_CONVENTIONS)}")
        values = np.asarray(radii)
        if values.ndim != 1 or values.dtype.kind not in "fiu":
            raise TypeError("radii must be a sequence of real numbers")
        alphas = [(convention, float(v)) for v in values]
        return [Shape(s, self.crs) for s in self._native.shapes(alphas, _mode(mode))]

    def spectrum(self, mode: str = "regularized") -> np.ndarray:
        """The ascending distinct radii at which the shape in ``mode`` changes."""
        return self._native.spectrum(_mode(mode))

    def persistence(self) -> np.ndarray:
        """(K, 3) rows of (dimension, birth, death) radii; death inf: never dies."""
        return self._native.persistence()

    def betti_curve(self) -> BettiCurve:
        """b0 and b1 of the GENERAL filtration at each radius where they change."""
        rows = self._native.betti_curve()
        return BettiCurve(rows[:, 0], rows[:, 1].astype(np.int64), rows[:, 2].astype(np.int64))

    def optimal_alpha(self) -> OptimalAlpha:
        """The smallest radius covering every point, and the smallest with one region."""
        return OptimalAlpha(*self._native.optimal_alpha())

    def regions_of(
        self,
        xy: Any,
        radius: Optional[float] = None,
        *,
        squared: Optional[float] = None,
        inverse: Optional[float] = None,
        inverse_squared: Optional[float] = None,
        mode: str = "regularized",
    ) -> np.ndarray:
        """For each query point, the index of the shape's polygon holding it, or -1."""
        kind, value = self._resolve(radius, squared, inverse, inverse_squared)
        queries, _, _ = _coordinates(xy)
        return self._native.contains(kind, value, _mode(mode), queries)

    def contains(self, xy: Any, radius: Optional[float] = None, **alpha: Any) -> np.ndarray:
        """For each query point, whether the shape holds it (boundary included)."""
        return self.regions_of(xy, radius, **alpha) >= 0

    def union_of_disks(
        self,
        radius: Optional[float] = None,
        *,
        squared: Optional[float] = None,
        inverse: Optional[float] = None,
        inverse_squared: Optional[float] = None,
    ) -> DiskUnion:
        """Area and perimeter of the union of the disks of that radius, exactly."""
        alpha = _alpha(radius, squared, inverse, inverse_squared)
        if alpha is None:
            raise TypeError("give the disks' radius")
        return DiskUnion(*self._native.union_of_disks(*alpha))

    def mesh(
        self,
        radius: Optional[float] = None,
        *,
        squared: Optional[float] = None,
        inverse: Optional[float] = None,
        inverse_squared: Optional[float] = None,
        protect_points: bool = False,
        prevent_windmills: bool = False,
        largest_region_only: bool = False,
    ) -> Mesh:
        """The regularized shape as a triangle mesh (BurstTriangulator's options)."""
        kind, value = self._resolve(radius, squared, inverse, inverse_squared)
        return Mesh(
            *self._native.mesh(
                kind, value, bool(protect_points), bool(prevent_windmills), bool(largest_region_only)
            )
        )


def alpha_shape(
    points: Any,
    radius: Optional[float] = None,
    *,
    squared: Optional[float] = None,
    inverse: Optional[float] = None,
    inverse_squared: Optional[float] = None,
    mode: str = "regularized",
    backend: str = "auto",
) -> Any:
    """The α-shape of ``points`` as a valid shapely Polygon or MultiPolygon, holes kept.

    ``radius=None`` (and no other convention) takes the smallest radius at which the shape
    covers every point in one region. A GeoSeries of points gives a one-row GeoSeries, a
    GeoDataFrame a one-row GeoDataFrame (with the radius, area, perimeter, regions and
    holes), in the same CRS.

    >>> import numpy as np, alphashade
    >>> ring = [(np.cos(t), np.sin(t)) for t in np.linspace(0, 2 * np.pi, 40, endpoint=False)]
    >>> donut = alphashade.alpha_shape(ring + [(0.5 * x, 0.5 * y) for x, y in ring], 0.3)
    >>> (donut.geom_type, len(donut.interiors), donut.is_valid)
    ('Polygon', 1, True)
    """
    xy, crs, kind = _coordinates(points)
    family = AlphaShape(xy, backend)
    shape = family.shape(radius, squared=squared, inverse=inverse, inverse_squared=inverse_squared, mode=mode)
    columns = {
        "radius": [shape.radius],
        "area": [shape.area],
        "perimeter": [shape.perimeter],
        "regions": [shape.regions],
        "holes": [shape.holes],
    }
    return _wrap(shape.geometry, crs, kind, columns)
