"""The Python analyze overhead over the C++ analysis on 100,000 poses.

    PYTHONPATH=build/python /usr/bin/python3 experiments/bench_python_analyze.py [N] [repeats]

Times graspscore.analyze (the array checks and conversion in, the analysis, the arrays out) and
the C++ AnalyzeGrasps alone on the same poses (graspscore._analyze_seconds), alternating, and
prints the medians and their ratio.
"""
import statistics
import sys
import time

import numpy as np

import graspscore as gs
from graspscore import _graspscore as _core


def random_poses(n, rng):
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    R = np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], axis=1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], axis=1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], axis=1),
    ], axis=1)
    poses = np.zeros((n, 4, 4))
    poses[:, :3, :3] = R
    poses[:, :3, 3] = rng.uniform([0.0, -0.03, 0.0], [0.33, 0.03, 0.04], size=(n, 3))
    poses[:, 3, 3] = 1.0
    return poses


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 100_000
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    hammer = gs.load_object("hammer")
    poses = random_poses(n, np.random.default_rng(1))
    python_s, cpp_s = [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        a = gs.analyze(hammer, poses)
        _ = (a.lift_torques, a.lift_margins, a.lift_stable, a.slide_margins, a.clusters, a.rank_lift)
        python_s.append(time.perf_counter() - t0)
        cpp_s.append(_core._analyze_seconds(hammer, poses))
    p, c = statistics.median(python_s), statistics.median(cpp_s)
    print(f"{n} poses, {repeats} runs: Python analyze (arrays in and out) median {p:.3f} s, "
          f"C++ AnalyzeGrasps median {c:.3f} s, overhead {100 * (p / c - 1):.1f} %")


if __name__ == "__main__":
    main()
