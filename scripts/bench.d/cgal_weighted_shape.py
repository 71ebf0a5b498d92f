"""The weighted α-shape of an `x y w` file with CGAL's Weighted_alpha_shape_2 (through CGAL's
Python bindings): read, build, classify at A, count the interior triangles and the boundary
edges — what `alphashade shape --weights` reports, without writing the lists.

    python cgal_weighted_shape.py POINTS A
"""
import sys

from CGAL.CGAL_Alpha_shape_2 import INTERIOR, REGULARIZED, Weighted_alpha_shape_2
from CGAL.CGAL_Kernel import Point_2, Weighted_point_2

points = []
with open(sys.argv[1]) as f:
    next(f)  # the header
    for line in f:
        x, y, w = line.split()
        points.append(Weighted_point_2(Point_2(float(x), float(y)), float(w)))
shape = Weighted_alpha_shape_2(points, 0.0, REGULARIZED)
shape.set_alpha(float(sys.argv[2]))
interior = sum(1 for face in shape.finite_faces() if shape.classify(face) == INTERIOR)
boundary = sum(1 for _ in shape.alpha_shape_edges())
print(interior, boundary)
