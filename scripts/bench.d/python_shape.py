"""One whole process for the Python package: read N uniform points (.npy), make the
α-shape as a shapely geometry. Usage: python_shape.py POINTS.npy RADIUS."""
import sys

import numpy as np

import alphashade

geometry = alphashade.alpha_shape(np.load(sys.argv[1]), float(sys.argv[2]), backend="cpu")
assert geometry.area > 0
