"""The whole weighted α-filtration of an `x y w` file and its persistence with GUDHI's
AlphaComplex (weights, exact values): what `alphashade spectrum --weights` computes.

    python gudhi_weighted_spectrum.py POINTS
"""
import sys

import gudhi
import numpy

data = numpy.loadtxt(sys.argv[1], skiprows=1)
complex_ = gudhi.AlphaComplex(points=data[:, :2], weights=data[:, 2], precision="exact")
tree = complex_.create_simplex_tree()
pairs = tree.persistence()
print(tree.num_simplices(), len(pairs))
