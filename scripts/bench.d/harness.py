"""Times whole commands: A and B in turn (A B A B …) after a warm-up each, so that the ratio
is taken pair by pair while the machine's speed drifts; the wall time and the peak resident
memory of each child come from the operating system (wait4)."""
import json
import os
import statistics
import subprocess
import sys
import time


def run(command):
    start = time.monotonic()
    child = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(child.pid, 0)
    wall = time.monotonic() - start
    if status != 0:
        sys.exit(f"failed ({status}): {' '.join(command)}")
    return wall, usage.ru_maxrss / 1024.0  # KiB → MiB


def pairs(a, b, runs):
    run(a)
    run(b)
    walls_a, walls_b, peaks_a, peaks_b, ratios = [], [], [], [], []
    for _ in range(runs):
        wa, pa = run(a)
        wb, pb = run(b)
        walls_a.append(wa)
        walls_b.append(wb)
        peaks_a.append(pa)
        peaks_b.append(pb)
        ratios.append(wa / wb)
    med = statistics.median
    return {
        "a_wall": med(walls_a), "b_wall": med(walls_b),
        "a_peak": max(peaks_a), "b_peak": max(peaks_b),
        "ratio": med(ratios), "ratio_min": min(ratios), "ratio_max": max(ratios),
        "runs": runs,
    }


if __name__ == "__main__":
    spec = json.loads(sys.argv[1])
    print(json.dumps(pairs(spec["a"], spec["b"], spec["runs"])))
