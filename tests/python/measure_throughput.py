#!/usr/bin/env python3
"""Rays per second from Python against C++ for the same rays on the same DEM, and the memory held against
a triangle mesh. A measurement, not a test: it prints figures and never fails on them.

    PYTHONPATH=build/python python3 tests/python/measure_throughput.py [--dem ../shared/dem/N44W072.hgt]
        [--cpp build/python/hfe_throughput_cpp] [--rays 1000000] [--rounds 3] [--repeats 3]

Two ray sets of --rays rays each: "camera" (a pinhole from outside the tile, 12 degrees down, as hf_bench's
camera set; intersect) and "sun" (from random samples towards a sun 8 degrees high, as
examples/python/shadows.py; occluded). Each is written once to a file; hfe_throughput_cpp traces the file
with a plain C++ loop (rtcIntersect1/rtcOccluded1 in a tbb::parallel_for, results into arrays), and
Python times the whole hf.intersect()/hf.occluded() call: argument checks, result arrays, tracing. The
rounds interleave the two so that load from other work hits both alike; each figure is the median of all
timed passes (one untimed pass first).
"""
import argparse
import json
import os
import pathlib
import platform
import subprocess
import sys
import tempfile
import time

import numpy as np

import hfembree


def cpu_name():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def camera_rays(hf, n, rng):
    lo, hi = hf.bounds
    c = 0.5 * (lo + hi)
    L = max(hi[0] - lo[0], hi[1] - lo[1])
    eye = c + np.array([-0.8 * L, -0.6 * L, 0.5 * (hi[2] - lo[2]) + np.tan(np.radians(12)) * L])
    f = (c - eye) / np.linalg.norm(c - eye)
    r = np.cross(f, [0, 0, 1.0])
    r /= np.linalg.norm(r)
    up = np.cross(r, f)
    s = np.tan(np.radians(55) / 2)
    a, b = rng.uniform(-s, s, n), rng.uniform(-s, s, n)
    d = f[None] + a[:, None] * r[None] + b[:, None] * up[None]
    return np.broadcast_to(eye, (n, 3)).astype(np.float32), d.astype(np.float32)


def sun_rays(hf, n, rng, azimuth=225.0, elevation=8.0):
    i, j = rng.integers(0, hf.nx, n), rng.integers(0, hf.ny, n)
    x = np.float32(hf.x0) + i.astype(np.float32) * np.float32(hf.dx)
    y = np.float32(hf.y0) + j.astype(np.float32) * np.float32(hf.dy)
    z = hf.heights[j, i] + np.float32(0.01 * min(hf.dx, hf.dy))
    az, el = np.radians(azimuth), np.radians(elevation)
    d = np.array([np.sin(az) * np.cos(el), np.cos(az) * np.cos(el), np.sin(el)], np.float32)
    return np.stack([x, y, z], axis=1).astype(np.float32), np.broadcast_to(d, (n, 3)).copy()


def time_python(fn, repeats):
    rates = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        n = len(fn())
        rates.append(n / (time.perf_counter() - t0))
    return rates


def main():
    here = pathlib.Path(__file__).resolve()
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    shared = pathlib.Path(os.environ.get("HFE_SHARED_DIR") or here.parents[2].parent / "shared")
    p.add_argument("--dem", default=str(shared / "dem" / "N44W072.hgt"))
    p.add_argument("--cpp", default=None, help="hfe_throughput_cpp (default: beside the module's package)")
    p.add_argument("--rays", type=int, default=1_000_000)
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--seed", type=int, default=1)
    a = p.parse_args()
    cpp = pathlib.Path(a.cpp) if a.cpp else pathlib.Path(hfembree.__file__).resolve().parents[1] / "hfe_throughput_cpp"
    if not cpp.exists():
        sys.exit(f"no C++ program at {cpp}: build the target hfe_throughput_cpp or pass --cpp")

    hf = hfembree.load(a.dem, voids="interpolate")
    rng = np.random.default_rng(a.seed)
    sets = {"camera": ("intersect",) + camera_rays(hf, a.rays, rng),
            "sun": ("occluded",) + sun_rays(hf, a.rays, rng)}
    load = os.getloadavg()
    print(f"{cpu_name()}, {os.cpu_count()} cores; load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")
    print(f"{a.dem}: {hf.nx}x{hf.ny} samples; {a.rays} rays a set; {a.rounds} rounds x {a.repeats} passes")
    print(f"{'rays':8} {'query':10} {'hits':>9} {'C++ Mrays/s':>12} {'Python f32':>11} {'Python f64':>11} {'C++/Py':>7}")
    with tempfile.TemporaryDirectory() as tmp:
        for name, (query, o, d) in sets.items():
            path = pathlib.Path(tmp) / f"{name}.f32"
            rec = np.zeros((a.rays, 8), np.float32)
            rec[:, 0:3], rec[:, 3:6], rec[:, 6], rec[:, 7] = o, d, 0, np.inf
            rec.astype("<f4").tofile(path)
            o64, d64 = o.astype(np.float64), d.astype(np.float64)
            f32 = (lambda: hf.intersect(o, d)) if query == "intersect" else (lambda: hf.occluded(o, d))
            f64 = (lambda: hf.intersect(o64, d64)) if query == "intersect" else (lambda: hf.occluded(o64, d64))
            result = f32()
            hits = int(np.sum(result.hit if query == "intersect" else result))
            f64()
            c_rates, p32, p64 = [], [], []
            for _ in range(a.rounds):
                out = subprocess.run([str(cpp), a.dem, str(path), query, str(a.repeats), "--voids", "interpolate"],
                                     capture_output=True, text=True, check=True)
                r = json.loads(out.stdout)
                if r["hits"] != hits:
                    print(f"  note: C++ counted {r['hits']} hits, Python {hits}")
                c_rates += r["rates"]
                p32 += time_python(f32, a.repeats)
                p64 += time_python(f64, a.repeats)
            c, q32, q64 = (float(np.median(x)) / 1e6 for x in (c_rates, p32, p64))
            print(f"{name:8} {query:10} {hits:9d} {c:12.2f} {q32:11.2f} {q64:11.2f} {c / q32:7.3f}")
    mesh = hf.mesh_memory_bytes()
    samples = hf.nx * hf.ny
    print(f"memory: Heightfield.memory_bytes {hf.memory_bytes / 2**20:.1f} MiB ({hf.memory_bytes / samples:.1f} B/sample); "
          f"the same surface as an Embree triangle mesh {mesh / 2**20:.1f} MiB ({mesh / samples:.1f} B/sample), "
          f"x{mesh / hf.memory_bytes:.1f}")


if __name__ == "__main__":
    main()
