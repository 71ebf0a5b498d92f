"""The whole α-filtration of a point file and its persistence with GUDHI's AlphaComplex:
what `alphashade spectrum` computes (its values and persistence pairs).

    python gudhi_spectrum.py POINTS
"""
import sys

import gudhi
import numpy

points = numpy.loadtxt(sys.argv[1])
tree = gudhi.AlphaComplex(points=points).create_simplex_tree()
pairs = tree.persistence()
print(tree.num_simplices(), len(pairs))
