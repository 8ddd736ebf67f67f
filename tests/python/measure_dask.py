"""hfembree.dask's cost and scaling, measured side by side (issue 22): the sky-view factor over a grid of
tiles, one process on one core (the one-machine call) against dask with 1 and 2 worker processes of one
core each, in interleaved rounds (medians); then the horizon on a synthetic 4 x 4 SRTM-1 mosaic (14401²),
where the triangle mesh cannot go, with its peak memory. Markdown on stdout.

    PYTHONPATH=build/python python3 tests/python/measure_dask.py [--dem ../shared/dem/N44W072.hgt]

Each worker and this process are pinned to one core (os.sched_setaffinity before their first analysis, so
that TBB's arena is that core): then 2 workers on this 2-core machine can be compared with 1.
"""
import argparse
import os
import pathlib
import resource
import statistics
import sys
import tempfile
import time

os.sched_setaffinity(0, {0})  # before hfembree starts TBB in this process

import dask.array as da  # noqa: E402
import numpy as np  # noqa: E402
from dask.distributed import Client, LocalCluster  # noqa: E402

import hfembree  # noqa: E402
import hfembree.dask as hd  # noqa: E402


def default_dem():
    shared = os.environ.get("HFE_SHARED_DIR") or pathlib.Path(__file__).resolve().parents[3] / "shared"
    return pathlib.Path(shared) / "dem" / "N44W072.hgt"


def pin(index):
    os.sched_setaffinity(0, {index})
    return os.getpid()


def peak_rss_mib():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def cluster(workers):
    cl = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)
    client = Client(cl)
    for k, address in enumerate(sorted(client.scheduler_info()["workers"])):
        client.run(pin, k % os.cpu_count(), workers=[address])
    return cl, client


def measure_tiles(args):
    tile = hfembree.load(str(args.dem), voids="interpolate")
    h = np.array(tile.heights)
    # A 2 x 2 grid of tiles of N44W072 and its mirror images: seamless, 2402², chunks of 1201².
    grid = np.block([[h, h[:, ::-1]], [h[::-1], h[::-1, ::-1]]])
    dx, dy = float(tile.dx), float(tile.dy)
    az = np.linspace(0, 2 * np.pi, args.azimuths, endpoint=False)
    reach = args.max_distance
    heights = da.from_array(grid, chunks=(h.shape[0], h.shape[1]))
    clusters = {n: cluster(n) for n in (1, 2)}
    times = {"one process": [], "dask, 1 worker": [], "dask, 2 workers": []}
    results = {}
    for r in range(args.rounds):
        order = list(times)
        order = order[r % len(order):] + order[:r % len(order)]
        for name in order:
            t = time.perf_counter()
            if name == "one process":
                results[name] = hfembree.sky_view_factor(hfembree.Heightfield(grid, dx=dx, dy=dy), az,
                                                         max_distance=reach)
            else:
                client = clusters[1 if "1" in name else 2][1]
                results[name] = client.compute(hd.sky_view_factor(heights, az, max_distance=reach, dx=dx,
                                                                  dy=dy)).result()
            times[name].append(time.perf_counter() - t)
    worker_rss = {n: max(c.run(peak_rss_mib).values()) for n, (_, c) in clusters.items()}
    for cl, c in clusters.values():
        c.close()
        cl.close()
    base = statistics.median(times["one process"])
    samples = grid.size
    hy, hx = hd.halo(reach, dx, dy)
    print(f"## Sky-view factor, {grid.shape[1]}² in 4 tiles of {h.shape[1]}², {args.azimuths} azimuths, "
          f"reach {reach:g} m (halo {hx} x {hy} samples), {args.rounds} rounds\n")
    print("| run | cores | median s | Mqueries/s | over one process | peak RSS MiB | max diff from one process |")
    print("|---|---|---|---|---|---|---|")
    for name, ts in times.items():
        m = statistics.median(ts)
        cores = 2 if "2" in name else 1
        rss = peak_rss_mib() if name == "one process" else worker_rss[cores]
        diff = float(np.max(np.abs(results[name] - results["one process"])))
        print(f"| {name} | {cores} | {m:.2f} | {samples * args.azimuths / m / 1e6:.3f} | {base / m:.3f} | "
              f"{rss:.0f}{' (a worker)' if name != 'one process' else ''} | {diff:.1e} |")
    one, two = statistics.median(times["dask, 1 worker"]), statistics.median(times["dask, 2 workers"])
    print(f"\n- 2 workers over 1: **{one / two:.2f}x**; dask's overhead on one worker: "
          f"**{(one / base - 1) * 100:+.1f} %** a tile of {h.shape[1]}² (rounds: "
          + "; ".join(f"{k} {', '.join(f'{t:.2f}' for t in v)}" for k, v in times.items()) + ")\n")


def measure_mosaic(args):
    n, tiles = 3601, 4
    rng = np.random.default_rng(7)
    folder = pathlib.Path(tempfile.mkdtemp(prefix="hfe-mosaic-"))
    paths = []
    try:
        base = np.cumsum(np.cumsum(rng.normal(0, 2, (n, n)), 0), 1)
        base = (base - base.min()) / (base.max() - base.min()) * 3000
        for a in range(tiles):
            for b in range(tiles):
                # Each tile a mirrored copy of one fBm-like field, so neighbours meet at a shared edge.
                t = base[:: (1 if a % 2 == 0 else -1), :: (1 if b % 2 == 0 else -1)].astype(">i2")
                p = folder / f"N{40 + a:02d}E{10 + b:03d}.hgt"
                t[::-1].tofile(p)
                paths.append(p)
        heights, placement = hd.srtm_mosaic(paths)
        t = time.perf_counter()
        grid = heights.compute(scheduler="threads")  # no cluster: this process reads the tiles
        hf = hfembree.Heightfield(grid, **placement)
        del grid
        build = time.perf_counter() - t
        az = np.linspace(0, 2 * np.pi, args.azimuths, endpoint=False)
        xs = rng.uniform(0, (hf.nx - 1) * hf.dx, args.points)
        ys = rng.uniform(0, (hf.ny - 1) * hf.dy, args.points)
        t = time.perf_counter()
        hfembree.horizon(hf, az, points=np.stack([xs, ys], 1), max_distance=args.max_distance)
        seconds = time.perf_counter() - t
        window = (hf.nx // 2, hf.ny // 2, 300, 300)
        svf_seconds = {}
        for reach in (args.max_distance, 20e3):
            t = time.perf_counter()
            hfembree.sky_view_factor(hf, az, max_distance=reach, window=window)
            svf_seconds[reach] = time.perf_counter() - t
        print(f"## A 4 x 4 SRTM-1 mosaic, {hf.nx}² ({hf.nx * hf.ny / 1e6:.0f} million samples), one process, "
              f"one core\n")
        print(f"- loaded and built in {build:.1f} s; held: {hf.memory_bytes / 2**20:.0f} MiB "
              f"({hf.memory_bytes / (hf.nx * hf.ny):.2f} bytes a sample); peak RSS {peak_rss_mib():.0f} MiB")
        print(f"- horizon from {args.points} random points, {args.azimuths} azimuths, reach "
              f"{args.max_distance:g} m: {seconds:.2f} s, {args.points * args.azimuths / seconds / 1e6:.3f} "
              f"Mqueries/s")
        for reach, sec in svf_seconds.items():
            print(f"- sky-view factor of a 300² window in the middle, {args.azimuths} azimuths, reach {reach:g} m: "
                  f"{sec:.2f} s, {300 * 300 * args.azimuths / sec / 1e6:.3f} Mqueries/s")
    finally:
        for p in paths:
            p.unlink()
        folder.rmdir()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dem", type=pathlib.Path, default=default_dem())
    ap.add_argument("--azimuths", type=int, default=8)
    ap.add_argument("--max-distance", type=float, default=3000.0)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--points", type=int, default=20000)
    ap.add_argument("--skip-tiles", action="store_true")
    ap.add_argument("--skip-mosaic", action="store_true")
    args = ap.parse_args()
    if not args.dem.is_file():
        sys.exit(f"measure_dask.py: {args.dem}: no such file (--dem)")
    print(f"Machine: {os.cpu_count()} cores; {' '.join(os.uname()[2:4])}\n")
    if not args.skip_tiles:
        measure_tiles(args)
    if not args.skip_mosaic:
        measure_mosaic(args)


if __name__ == "__main__":
    main()
