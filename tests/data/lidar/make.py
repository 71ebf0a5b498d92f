"""Makes the LAS/LAZ test files from examples/data/letter_a.txt with laspy (not alphashade).

    python -m venv venv && venv/bin/pip install laspy==2.7.0 lazrs numpy
    venv/bin/python tests/data/lidar/make.py

letter_a_utm.laz  LAS 1.4, point format 6, LAZ (lazrs), the CRS as a WKT VLR (EPSG:25832)
letter_a_utm.las  LAS 1.2, point format 1, the CRS as GeoTIFF keys (ProjectedCSTypeGeoKey 25832)
letter_a_utm.txt  the same points as laspy reads them back: x y classification, one per line
cgal_fin.laz      tests/data/cgal_fin.txt (integer points: scale 1, exact), LAS 1.2, point
                  format 0, LAZ, no CRS: its shapes are the CGAL goldens of cgal_fin

The letter's unit square becomes 1 km in ETRS89 / UTM zone 32N, stored in millimetres.
Classifications cycle 2 (ground), 6 (building), 1 (unclassified).
"""
import pathlib

import laspy
import numpy as np

here = pathlib.Path(__file__).resolve().parent
root = here.parents[2]
unit = np.loadtxt(root / "examples/data/letter_a.txt")
x = 500000.0 + 1000.0 * unit[:, 0]
y = 5500000.0 + 1000.0 * unit[:, 1]
classes = np.array([2, 6, 1], dtype=np.uint8)[np.arange(len(x)) % 3]

WKT_25832 = (
    'PROJCS["ETRS89 / UTM zone 32N",GEOGCS["ETRS89",DATUM["European_Terrestrial_Reference_System_1989",'
    'SPHEROID["GRS 1980",6378137,298.257222101,AUTHORITY["EPSG","7019"]],AUTHORITY["EPSG","6258"]],'
    'PRIMEM["Greenwich",0,AUTHORITY["EPSG","8901"]],UNIT["degree",0.0174532925199433,AUTHORITY["EPSG","9122"]],'
    'AUTHORITY["EPSG","4258"]],PROJECTION["Transverse_Mercator"],PARAMETER["latitude_of_origin",0],'
    'PARAMETER["central_meridian",9],PARAMETER["scale_factor",0.9996],PARAMETER["false_easting",500000],'
    'PARAMETER["false_northing",0],UNIT["metre",1,AUTHORITY["EPSG","9001"]],AXIS["Easting",EAST],'
    'AXIS["Northing",NORTH],AUTHORITY["EPSG","25832"]]'
)


def write(path, version, point_format, vlr, compressed):
    header = laspy.LasHeader(version=version, point_format=point_format)
    header.scales = np.array([0.001, 0.001, 0.001])
    header.offsets = np.array([500000.0, 5500000.0, 0.0])
    if point_format >= 6:
        header.global_encoding.wkt = True
    header.vlrs.append(vlr)
    las = laspy.LasData(header)
    las.x, las.y, las.z = x, y, np.zeros_like(x)
    las.classification = classes
    if compressed:
        las.write(str(path), laz_backend=laspy.LazBackend.Lazrs)
    else:
        las.write(str(path))


write(here / "letter_a_utm.laz", "1.4", 6,
      laspy.vlrs.known.WktCoordinateSystemVlr(WKT_25832), compressed=True)
keys = laspy.vlrs.known.GeoKeyDirectoryVlr()
keys.parse_record_data(np.array(
    [1, 1, 0, 3,          # version 1.1.0, three keys
     1024, 0, 1, 1,       # GTModelTypeGeoKey: projected
     1025, 0, 1, 1,       # GTRasterTypeGeoKey: pixel is area
     3072, 0, 1, 25832],  # ProjectedCSTypeGeoKey: EPSG 25832
    dtype="<u2").tobytes())
write(here / "letter_a_utm.las", "1.2", 1, keys, compressed=False)

back = laspy.read(str(here / "letter_a_utm.laz"))
with open(here / "letter_a_utm.txt", "w") as f:
    for xi, yi, c in zip(np.asarray(back.x), np.asarray(back.y), np.asarray(back.classification)):
        f.write(f"{float(xi)!r} {float(yi)!r} {int(c)}\n")
plain = laspy.read(str(here / "letter_a_utm.las"))
assert np.array_equal(np.asarray(plain.x), np.asarray(back.x))
assert np.array_equal(np.asarray(plain.y), np.asarray(back.y))

fin = np.loadtxt(root / "tests/data/cgal_fin.txt")
assert np.array_equal(fin, np.round(fin))
header = laspy.LasHeader(version="1.2", point_format=0)
header.scales = np.array([1.0, 1.0, 1.0])
header.offsets = np.array([0.0, 0.0, 0.0])
las = laspy.LasData(header)
las.x, las.y, las.z = fin[:, 0], fin[:, 1], np.zeros(len(fin))
las.write(str(here / "cgal_fin.laz"), laz_backend=laspy.LazBackend.Lazrs)
assert np.array_equal(np.asarray(laspy.read(str(here / "cgal_fin.laz")).x), fin[:, 0])
