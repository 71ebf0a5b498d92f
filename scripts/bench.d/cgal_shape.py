"""The α-shape of a point file with CGAL's Alpha_shape_2 (through CGAL's Python bindings):
read, build at the radius given (CGAL takes its square), count the interior triangles and
the boundary edges — what `alphashade shape` reports, without writing the lists.

    python cgal_shape.py POINTS RADIUS
"""
import sys

from CGAL.CGAL_Alpha_shape_2 import INTERIOR, REGULARIZED, Alpha_shape_2
from CGAL.CGAL_Kernel import Point_2

points = []
with open(sys.argv[1]) as f:
    for line in f:
        x, y = line.split()
        points.append(Point_2(float(x), float(y)))
shape = Alpha_shape_2(points, 0.0, REGULARIZED)
shape.set_alpha(float(sys.argv[2]) ** 2)
interior = sum(1 for face in shape.finite_faces() if shape.classify(face) == INTERIOR)
boundary = sum(1 for _ in shape.alpha_shape_edges())
print(interior, boundary)
