"""The body of scripts/bench-dask (see there): the one-machine α-shape and the Dask path, side by side."""
import hashlib, json, os, resource, subprocess, sys, time
import numpy as np, pandas as pd

#: The most points the one-machine side is run on (it holds about 0.8 GB per 10⁶ here).
ONE_MACHINE_POINTS = 20_000_000


def ring_hash(rings):
    digest = hashlib.sha256()
    for ring in sorted(np.ascontiguousarray(r, dtype=np.float64).tobytes() for r in rings):
        digest.update(ring)
    return digest.hexdigest()[:16]

# One machine, in a process of its own (its peak memory is its own).
ONE = r"""
import hashlib, json, resource, sys, time
import numpy as np, pandas as pd, alphashade
# The same work as the Dask path's: read the files, the shape, its polygons as geometry.
start = time.perf_counter()
points = np.concatenate([pd.read_parquet(f).to_numpy() for f in sys.argv[2:]])
shape = alphashade.AlphaShape(points, backend="cpu").shape(float(sys.argv[1]))
geometry = shape.geometry
seconds = time.perf_counter() - start
doc = json.loads(shape.to_json())
rings = [points[r] for p in doc["polygons"] for r in [p["exterior"], *p["holes"]]]
digest = hashlib.sha256()
for ring in sorted(np.ascontiguousarray(r, dtype=np.float64).tobytes() for r in rings):
    digest.update(ring)
print(json.dumps({"seconds": seconds, "peak_kb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, "hash": digest.hexdigest()[:16]}))
"""

def one_machine(radius, files):
    out = subprocess.run([sys.executable, "-c", ONE, repr(float(radius)), *files], check=True, capture_output=True, text=True)
    r = json.loads(out.stdout)
    return r["seconds"], r["peak_kb"], r["hash"]

import alphashade.dask
from dask.distributed import Client, LocalCluster

def on_dask(client, files, radius, tile):
    start = time.perf_counter()
    regions = alphashade.dask.alpha_shape(files, radius, tile_size=tile, client=client)
    seconds = time.perf_counter() - start
    rings = []
    for polygon in regions.geometry:
        rings.append(np.asarray(polygon.exterior.coords)[:-1])
        rings.extend(np.asarray(h.coords)[:-1] for h in polygon.interiors)
    return seconds, ring_hash(rings)

def main():
    n, runs, workers, data = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    tiles = [None if t == "auto" else float(t) for t in sys.argv[5:]] or [None]
    radius = 1.5 / np.sqrt(n)  # about one hole per hundred points: a shape with many rings
    files = [os.path.join(data, f"part{k:03}.parquet") for k in range(max(1, n // 1_000_000))]
    if not all(os.path.exists(f) for f in files):
        rng = np.random.default_rng(7)
        for f, part in zip(files, np.array_split(np.arange(n), len(files))):
            xy = rng.random((len(part), 2))
            pd.DataFrame({"x": xy[:, 0], "y": xy[:, 1]}).to_parquet(f)
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                           dashboard_address=None, memory_limit=0)
    client = Client(cluster)
    ones, dasks, hashes = [], {t: [] for t in tiles}, set()
    for k in range(runs):
        if n <= ONE_MACHINE_POINTS:
            s, peak, h = one_machine(radius, files)
            ones.append(s); hashes.add(h)
            print(f"run {k + 1}: one machine {s:.2f} s (peak {peak / 1e6:.2f} GB)", flush=True)
        for t in tiles:
            s, h = on_dask(client, files, radius, t)
            dasks[t].append(s); hashes.add(h)
            print(f"run {k + 1}: dask, {workers} workers, tile {t or 'auto'}: {s:.2f} s", flush=True)
    peaks = client.run(lambda: resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
    client.close(); cluster.close()
    print(f"{n} points, radius {radius:.3g}; ring hash {', '.join(sorted(hashes))}")
    for t in tiles:
        if ones:
            print(f"dask/one machine (tile {t or 'auto'}): {np.median(dasks[t]) / np.median(ones):.2f}x "
                  f"({np.median(dasks[t]):.2f} s / {np.median(ones):.2f} s)")
        else:
            print(f"dask (tile {t or 'auto'}): {np.median(dasks[t]):.2f} s (one machine: more than it holds)")
    print("worker peaks: " + ", ".join(f"{kb / 1e6:.2f} GB" for kb in peaks.values()))
    if len(hashes) != 1:
        sys.exit("the polygons differ")


if __name__ == "__main__":
    main()
