"""In-process comparisons for the Python package: two callables on the same points, in
turn (A B A B …) after a warm-up each; the medians of the wall times and the range of the
pair-by-pair ratio, as JSON. (Whole processes would time the imports: at 10³ points those
are most of it.)

Usage: python_vs.py TASK POINTS RUNS, TASK one of alphashape, concave_hull, optimizealpha
(optimizealpha: one run each, the package's bisection makes about a thousand shapes)."""
import json
import statistics
import subprocess
import sys
import time

import numpy as np
import shapely

import alphashade
from alphashade import compat


def timed(f):
    start = time.perf_counter()
    f()
    return time.perf_counter() - start


def pairs(a, b, runs, warm=True):
    if warm:
        a(), b()
    walls_a, walls_b, ratios = [], [], []
    for _ in range(runs):
        wa, wb = timed(a), timed(b)
        walls_a.append(wa)
        walls_b.append(wb)
        ratios.append(wa / wb)
    med = statistics.median
    return {"a_wall": med(walls_a), "b_wall": med(walls_b), "ratio": med(ratios),
            "ratio_min": min(ratios), "ratio_max": max(ratios), "runs": runs}


def package_bisection(points):
    """The alphashape package's optimizealpha loop (1.3.1: bisection from [0, max double],
    a full alphashape per step), with its own alphashape and test: its optimizealpha
    iterates over a MultiPoint, which shapely 2 refuses. Its stopping rule, a gap of 2 ε,
    is never met by an α above 2 (the doubles there are further apart): the package runs
    on to max_iterations=10000 shapes. Here the loop stops at the first step that cannot
    move (the bounds adjacent doubles), where the package's answer is already fixed.
    Returns (α, steps)."""
    import alphashape as package
    cloud = shapely.points(points)

    def ok(alpha):
        polygon = package.alphashape(points, alpha)
        return polygon.geom_type == "Polygon" and bool(shapely.intersects(polygon, cloud).all())

    lower, upper = 0.0, sys.float_info.max
    if ok(upper):
        return 0.0, 1
    steps = 0
    while (upper - lower) > np.finfo(float).eps * 2:
        middle = (upper + lower) * 0.5
        if middle in (lower, upper):
            break
        lower, upper = (middle, upper) if ok(middle) else (lower, middle)
        steps += 1
    return lower, steps


task, n, runs = sys.argv[1], int(float(sys.argv[2])), int(sys.argv[3])
points = np.random.default_rng(7).random((n, 2))
radius = float(1.5 / np.sqrt(n))  # a few mean spacings: one region with holes
if task == "cli":
    cli, data = sys.argv[4], sys.argv[5]
    npy = f"{data}/u{n}.npy"
    command = [cli, "shape", f"{data}/u{n}.txt", "--alpha", repr(radius), "--format", "geojson",
               "--backend", "cpu", "-q", "-o", f"{data}/out/one.geojson"]
    result = pairs(lambda: alphashade.alpha_shape(np.load(npy), radius, backend="cpu"),
                   lambda: subprocess.run(command, check=True), runs)
    imports = [sys.executable, "-c", "import numpy, shapely, alphashade"]
    result["imports_wall"] = statistics.median(
        timed(lambda: subprocess.run(imports, check=True)) for _ in range(runs))
    result["area_ours"] = alphashade.alpha_shape(np.load(npy), radius, backend="cpu").area
elif task == "alphashape":
    import alphashape as package
    result = pairs(lambda: compat.alphashape(points, 1 / radius),
                   lambda: package.alphashape(points, 1 / radius), runs)
    ours, theirs = compat.alphashape(points, 1 / radius), package.alphashape(points, 1 / radius)
    result["area_ours"], result["area_theirs"] = ours.area, theirs.area
elif task == "concave_hull":
    cloud = shapely.MultiPoint(points)
    result = pairs(lambda: alphashade.alpha_shape(points, radius),
                   lambda: shapely.concave_hull(cloud, ratio=0.05), runs)
    result["area_ours"] = alphashade.alpha_shape(points, radius).area
    result["area_theirs"] = shapely.concave_hull(cloud, ratio=0.05).area
elif task == "optimizealpha":
    # The package's bisection makes up to ten thousand shapes: one run each, no warm-up,
    # the answers kept from the timed calls.
    answers = {}
    result = pairs(lambda: answers.update(ours=compat.optimizealpha(points)),
                   lambda: answers.update(theirs=package_bisection(points)), 1, warm=False)
    result["alpha_ours"] = answers["ours"]
    result["alpha_theirs"], result["steps_theirs"] = answers["theirs"]
else:
    sys.exit(f"unknown task {task}")
result["points"], result["radius"] = n, radius
print(json.dumps(result))
