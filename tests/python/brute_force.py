"""A double-precision numpy oracle for heightfield rays, and the ray sets of the agreement tests.

The oracle tests every triangle of pbrt's split (as hfe::newTriangleGeometry numbers them) in float64 by
Cramer's rule, both sides, independently of Embree and of the DDA. The vertices are the float32 values
both geometries use, x0 + float32(i) * dx evaluated in float32, so only the arithmetic differs.

classify_intersect / classify_occluded accept an answer of the library when it is what a correctly
rounded float test could give: exact agreement (t within a relative 1e-4, same primitive), or, where the
ray passes within rounding of a triangle's border or of its segment's ends, any of the answers that
rounding allows. Everything else is a mismatch.
"""
import numpy as np

FLOAT_EPS = 2.0 ** -24
T_RTOL = 1e-4     # t: relative to the ray's scale (distance through the box, in t units)
EDGE_TOL = 1e-5   # barycentric slack at triangle borders (at least; more where rounding is larger)
UV_ATOL = 1e-3
NORMAL_ATOL = 1e-5


class Grid:
    """The surface as the library sees it: float32 vertices, double arithmetic."""

    def __init__(self, heights, x0, y0, dx, dy):
        h = np.asarray(heights, dtype=np.float32)
        self.ny, self.nx = h.shape
        xs = np.float32(x0) + np.arange(self.nx, dtype=np.float32) * np.float32(dx)
        ys = np.float32(y0) + np.arange(self.ny, dtype=np.float32) * np.float32(dy)
        self.xs, self.ys, self.h = xs, ys, h
        X, Y = np.meshgrid(xs.astype(np.float64), ys.astype(np.float64))
        V = np.stack([X, Y, h.astype(np.float64)], axis=-1)  # V[j, i]
        a, b = V[:-1, :-1], V[:-1, 1:]   # v(i,j), v(i+1,j)
        c, d = V[1:, 1:], V[1:, :-1]     # v(i+1,j+1), v(i,j+1)
        # prim = 2*(j*(nx-1) + i) + k; k=0: (a, b, c), k=1: (a, c, d)
        v0 = np.stack([a, a], axis=2).reshape(-1, 3)
        v1 = np.stack([b, c], axis=2).reshape(-1, 3)
        v2 = np.stack([c, d], axis=2).reshape(-1, 3)
        self.v0, self.v1, self.v2 = v0, v1, v2
        self.e1, self.e2 = v1 - v0, v2 - v0
        self.n = np.cross(self.e1, self.e2)
        self.emax = np.maximum.reduce([np.linalg.norm(self.e1, axis=1), np.linalg.norm(self.e2, axis=1),
                                       np.linalg.norm(v2 - v1, axis=1)])
        self.lo = np.array([xs.min(), ys.min(), h.min()], dtype=np.float64)
        self.hi = np.array([xs.max(), ys.max(), h.max()], dtype=np.float64)
        self.centre = 0.5 * (self.lo + self.hi)
        ext = self.hi - self.lo
        self.L = float(max(ext[0], ext[1]))  # horizontal size
        self.H = float(max(ext[2], 0.05 * self.L))  # height range, or a little for a flat field

    @property
    def triangle_count(self):
        return self.v0.shape[0]

    def unit_normal(self, prim):
        n = self.n[prim]
        return n / np.linalg.norm(n, axis=-1, keepdims=True)

    def surface_height(self, x, y):
        """The height of the triangle surface at (x, y) (inside the grid), pbrt's split."""
        fx = (np.asarray(x, np.float64) - self.xs[0]) / (float(self.xs[1]) - float(self.xs[0]))
        fy = (np.asarray(y, np.float64) - self.ys[0]) / (float(self.ys[1]) - float(self.ys[0]))
        i = np.clip(np.floor(fx).astype(int), 0, self.nx - 2)
        j = np.clip(np.floor(fy).astype(int), 0, self.ny - 2)
        u, v = fx - i, fy - j
        h = self.h.astype(np.float64)
        a, b, c, d = h[j, i], h[j, i + 1], h[j + 1, i + 1], h[j + 1, i]
        lower = u >= v  # k = 0: a + u (b - a) + v (c - b)
        return np.where(lower, a + u * (b - a) + v * (c - b), a + u * (c - d) + v * (d - a))


def _plane(grid, O, D, prims=None):
    """Ray (rows of O, D) against triangles: all of them (R, T), or one a ray (prims: (R,))."""
    if prims is None:
        v0, e1, e2, n, emax = grid.v0.T[:, None], grid.e1.T[:, None], grid.e2.T[:, None], grid.n.T[:, None], grid.emax[None]
        O, D = O.T[:, :, None], D.T[:, :, None]
    else:
        v0, e1, e2, n, emax = grid.v0[prims].T, grid.e1[prims].T, grid.e2[prims].T, grid.n[prims].T, grid.emax[prims]
        O, D = O.T, D.T
    # Component-wise (x, y, z first): C = v0 - O, r = D x C; Cramer's rule.
    cx, cy, cz = v0[0] - O[0], v0[1] - O[1], v0[2] - O[2]
    rx, ry, rz = D[1] * cz - D[2] * cy, D[2] * cx - D[0] * cz, D[0] * cy - D[1] * cx
    den = D[0] * n[0] + D[1] * n[1] + D[2] * n[2]
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / den
        u = -(rx * e2[0] + ry * e2[1] + rz * e2[2]) * inv
        v = (rx * e1[0] + ry * e1[1] + rz * e1[2]) * inv
        t = (cx * n[0] + cy * n[1] + cz * n[2]) * inv
        dl = np.sqrt(D[0] ** 2 + D[1] ** 2 + D[2] ** 2)
        bary_round = FLOAT_EPS * (1 + dl * np.sqrt(cx * cx + cy * cy + cz * cz) * emax * np.abs(inv))
        valid = den != 0
        minbary = np.where(valid, np.minimum(np.minimum(u, v), 1 - u - v), -np.inf)
        t = np.where(valid, t, np.nan)
    return t, u, v, minbary, bary_round


def ray_scale(grid, O, D):
    """The t scale of each ray: its distance to the box centre plus the box size, in t units."""
    return (np.linalg.norm(O - grid.centre, axis=1) + grid.L + grid.H) / np.linalg.norm(D, axis=1)


def brute_force(grid, origins, directions, tnear, tfar):
    """For each ray (float32 values, traced in double): the nearest strict hit (edges inclusive, t in
    [tnear, tfar], lower prim on a tie), the nearest robust hit (further than the slack from every
    border and from the segment's ends) and whether any loose hit (within the slack) exists."""
    O = np.asarray(origins, np.float32).astype(np.float64)
    D = np.asarray(directions, np.float32).astype(np.float64)
    n = O.shape[0]
    tn = np.broadcast_to(np.asarray(tnear, np.float32).astype(np.float64), (n,))
    tf = np.broadcast_to(np.asarray(tfar, np.float32).astype(np.float64), (n,))
    ttol = T_RTOL * ray_scale(grid, O, D)
    out = {k: np.full(n, np.inf) for k in ("t", "t_robust", "t_loose")}
    out["prim"] = np.full(n, 0xFFFFFFFF, dtype=np.int64)
    out["u"] = np.zeros(n)
    out["v"] = np.zeros(n)
    out["minbary"] = np.zeros(n)
    out["ttol"] = ttol
    T = grid.triangle_count
    chunk = max(1, 200000 // T)
    for s in range(0, n, chunk):
        e = min(n, s + chunk)
        t, u, v, mb, br = _plane(grid, O[s:e], D[s:e])
        slack = np.maximum(EDGE_TOL, 16 * br)
        lo, hi, tt = tn[s:e, None], tf[s:e, None], ttol[s:e, None]
        with np.errstate(invalid="ignore"):
            strict = (mb >= 0) & (t >= lo) & (t <= hi)
            robust = (mb >= slack) & (t >= lo + tt) & (t <= hi - tt)
            loose = (mb >= -slack) & (t >= lo - tt) & (t <= hi + tt)
        ts = np.where(strict, t, np.inf)
        k = np.argmin(ts, axis=1)
        rows = np.arange(e - s)
        best = ts[rows, k]
        hit = np.isfinite(best)
        out["t"][s:e] = best
        out["prim"][s:e] = np.where(hit, k, 0xFFFFFFFF)
        out["u"][s:e] = np.where(hit, u[rows, k], 0)
        out["v"][s:e] = np.where(hit, v[rows, k], 0)
        out["minbary"][s:e] = np.where(hit, mb[rows, k], 0)
        out["t_robust"][s:e] = np.min(np.where(robust, t, np.inf), axis=1)
        out["t_loose"][s:e] = np.min(np.where(loose, t, np.inf), axis=1)
    return out


def classify_intersect(grid, origins, directions, tnear, tfar, hits, bf=None):
    """Compares Hits with the oracle. Returns a dict of counts and the worst errors; 'mismatch' must be 0."""
    with np.errstate(invalid="ignore"):  # inf - inf on rays that both miss
        return _classify_intersect(grid, origins, directions, tnear, tfar, hits, bf)


def _classify_intersect(grid, origins, directions, tnear, tfar, hits, bf):
    O = np.asarray(origins, np.float32).astype(np.float64)
    D = np.asarray(directions, np.float32).astype(np.float64)
    n = O.shape[0]
    tn = np.broadcast_to(np.asarray(tnear, np.float32).astype(np.float64), (n,))
    tf = np.broadcast_to(np.asarray(tfar, np.float32).astype(np.float64), (n,))
    if bf is None:
        bf = brute_force(grid, origins, directions, tnear, tfar)
    ttol = bf["ttol"]
    t = hits.t.astype(np.float64)
    prim = hits.prim_id.astype(np.int64)
    dda_hit = np.isfinite(t)
    bf_hit = np.isfinite(bf["t"])
    if np.any(dda_hit != (prim != 0xFFFFFFFF)):
        raise AssertionError("t and prim_id disagree about which rays hit")

    # The library's own hit, re-tested in double on the triangle it names.
    safe = np.where(dda_hit, prim, 0)
    pt, pu, pv, pmb, pbr = _plane(grid, O, D, safe)
    slack = np.maximum(EDGE_TOL, 16 * pbr)
    with np.errstate(invalid="ignore"):
        dda_valid = (dda_hit & (pmb >= -slack) & (np.abs(pt - t) <= ttol)
                     & (t >= tn - ttol) & (t <= tf + ttol))
    agree = dda_hit & bf_hit & (prim == bf["prim"]) & (np.abs(t - bf["t"]) <= ttol)
    agree |= ~dda_hit & ~bf_hit
    # What rounding allows, where the two differ. "At an edge": within the barycentric slack of a
    # triangle's border, or within the t tolerance of the segment's ends.
    bprim = np.where(bf_hit, bf["prim"], 0)
    _, _, _, _, bbr = _plane(grid, O, D, bprim)
    with np.errstate(invalid="ignore"):
        at_end_bf = (np.abs(bf["t"] - tn) <= ttol) | (np.abs(bf["t"] - tf) <= ttol)
        at_end_dda = (np.abs(t - tn) <= ttol) | (np.abs(t - tf) <= ttol)
    bf_edge = bf_hit & ((bf["minbary"] <= np.maximum(EDGE_TOL, 16 * bbr)) | at_end_bf)
    dda_edge = dda_hit & ((pmb <= slack) | at_end_dda)
    same_t = np.abs(t - bf["t"]) <= ttol
    # - another triangle at the same t: only where the oracle's hit is at an edge (shared edges, vertices);
    other_prim = dda_valid & bf_hit & (prim != bf["prim"]) & same_t & bf_edge
    # - a nearer hit than the oracle's: only one at an edge of its own triangle (a graze the oracle misses);
    nearer = dda_valid & dda_edge & (t < bf["t"] - ttol) & (t >= bf["t_loose"] - ttol)
    # - a farther hit: only past oracle hits that are all at an edge (no robust hit before it);
    farther = dda_valid & bf_edge & (t > bf["t"] + ttol) & (t <= bf["t_robust"] + ttol)
    # - a miss: only if every oracle hit is at an edge.
    allowed_miss = ~dda_hit & bf_hit & ~np.isfinite(bf["t_robust"])
    grazing = ~agree & (other_prim | nearer | farther | allowed_miss)
    mismatch = ~agree & ~grazing

    same = agree & dda_hit
    res = {"rays": n, "hits": int(bf_hit.sum()), "dda_hits": int(dda_hit.sum()), "agree": int(agree.sum()),
           "grazing": int(grazing.sum()), "mismatch": int(mismatch.sum()), "mismatch_rays": np.nonzero(mismatch)[0]}
    # On the rays that agree on the triangle: t, u, v and the unit normal.
    # Relative to t, with a floor of 1% of the ray's scale: a hit just off the origin has the absolute
    # rounding of the origin's coordinates, not a relative one.
    tref = np.maximum(bf["t"], 0.01 * T_RTOL ** -1 * ttol)
    res["max_rel_dt"] = float(np.max((np.abs(t - bf["t"]) / tref)[same], initial=0))
    duv = np.maximum(np.abs(hits.uv[:, 0] - bf["u"]), np.abs(hits.uv[:, 1] - bf["v"]))
    res["max_duv"] = float(np.max(duv[same], initial=0))
    res["uv_bad"] = int(np.sum(duv[same] > UV_ATOL))
    nref = grid.unit_normal(safe)
    dn = np.max(np.abs(hits.normal.astype(np.float64) - nref), axis=1)
    res["max_dnormal"] = float(np.max(dn[dda_hit], initial=0))
    res["normal_bad"] = int(np.sum(dn[dda_hit] > NORMAL_ATOL))
    miss_fields_bad = (~dda_hit) & ((np.abs(hits.uv).sum(axis=1) != 0) | (np.abs(hits.normal).sum(axis=1) != 0))
    res["miss_fields_bad"] = int(miss_fields_bad.sum())
    return res


def classify_occluded(grid, origins, directions, tnear, tfar, occluded, bf=None):
    if bf is None:
        bf = brute_force(grid, origins, directions, tnear, tfar)
    occ = np.asarray(occluded, bool)
    must = np.isfinite(bf["t_robust"])
    may = np.isfinite(bf["t_loose"]) | np.isfinite(bf["t"])
    agree = occ == np.isfinite(bf["t"])
    mismatch = (must & ~occ) | (~may & occ)
    grazing = ~agree & ~mismatch
    return {"rays": occ.size, "occluded": int(np.isfinite(bf["t"]).sum()), "agree": int(agree.sum()),
            "grazing": int(grazing.sum()), "mismatch": int(mismatch.sum()), "mismatch_rays": np.nonzero(mismatch)[0]}


# ---- ray sets (deterministic in grid, count, seed); float32 arrays, as traced ---------------------------

def _sphere(rng, n):
    z = rng.uniform(-1, 1, n)
    phi = rng.uniform(0, 2 * np.pi, n)
    s = np.sqrt(1 - z * z)
    return np.stack([s * np.cos(phi), s * np.sin(phi), z], axis=1)


def _f32(o, d, tnear=0.0, tfar=np.inf):
    n = len(o)
    return (np.asarray(o, np.float32), np.asarray(d, np.float32),
            np.broadcast_to(np.float32(tnear), (n,)).copy() if np.ndim(tnear) == 0 else np.asarray(tnear, np.float32),
            np.broadcast_to(np.float32(tfar), (n,)).copy() if np.ndim(tfar) == 0 else np.asarray(tfar, np.float32))


def _pinhole(eye, target, fov_deg, n, rng):
    f = target - eye
    f /= np.linalg.norm(f)
    r = np.cross(f, [0.0, 0.0, 1.0])
    r /= np.linalg.norm(r)
    up = np.cross(r, f)
    s = np.tan(np.radians(fov_deg) / 2)
    a, b = rng.uniform(-s, s, n), rng.uniform(-s, s, n)
    d = f[None] + a[:, None] * r[None] + b[:, None] * up[None]
    return _f32(np.broadcast_to(eye, (n, 3)), d)


def camera_rays(g, n, seed):
    rng = np.random.default_rng(seed)
    dist, elev = g.L, np.radians(12)
    eye = g.centre + np.array([-0.8 * dist, -0.6 * dist, (g.hi[2] - g.lo[2]) * 0.5 + np.tan(elev) * dist])
    return _pinhole(eye, g.centre, 55, n, rng)


def top_down_rays(g, n, seed):
    rng = np.random.default_rng(seed)
    eye = g.centre + np.array([0.05 * g.L, -0.03 * g.L, (g.hi[2] - g.lo[2]) * 0.5 + 1.5 * g.L])
    return _pinhole(eye, g.centre, 42, n, rng)


def grazing_rays(g, n, seed):
    rng = np.random.default_rng(seed)
    phi = rng.uniform(0, 2 * np.pi, n)
    elev = np.radians(rng.uniform(1, 3, n)) * rng.choice([-1, 1], n)
    d = np.stack([np.cos(phi) * np.cos(elev), np.sin(phi) * np.cos(elev), np.sin(elev)], axis=1)
    p = g.lo + rng.uniform(0, 1, (n, 3)) * (g.hi - g.lo)
    return _f32(p - 1.5 * g.L * d, d)


def random_rays(g, n, seed):
    rng = np.random.default_rng(seed)
    ext = g.hi - g.lo
    o = g.centre + rng.uniform(-1, 1, (n, 3)) * np.array([ext[0], ext[1], g.H])
    d = _sphere(rng, n) * (10.0 ** rng.uniform(-1, 1, n))[:, None]
    return _f32(o, d)


def axis_parallel_rays(g, n, seed):
    """One or two direction components exactly +0 or -0."""
    rng = np.random.default_rng(seed)
    ext = g.hi - g.lo
    d = _sphere(rng, n)
    flip = (d[:, 2] > 0) & (rng.uniform(0, 1, n) < 0.8)
    d[flip, 2] *= -1
    o = g.centre + rng.uniform(-0.6, 0.6, (n, 3)) * ext
    o[:, 2] = g.hi[2] + rng.uniform(0.01, 0.5, n) * g.H
    o[:, :2] -= 0.5 * g.L * d[:, :2]
    horiz = g.lo[2] - 0.1 * g.H + rng.uniform(0, 1, n) * (ext[2] + 0.2 * g.H)
    zero = lambda: rng.choice([0.0, -0.0], n)  # noqa: E731
    kind = rng.integers(0, 5, n)
    d[kind == 0, 0] = zero()[kind == 0]
    d[kind == 1, 1] = zero()[kind == 1]
    for k, comps in ((2, [2]), (3, [1, 2]), (4, [0, 2])):
        m = kind == k
        for c in comps:
            d[m, c] = zero()[m]
        o[m, 2] = horiz[m]
    return _f32(o, d)


def vertical_rays(g, n, seed):
    """Straight down and straight up, direction (+-0, +-0, +-s)."""
    rng = np.random.default_rng(seed)
    ext = g.hi - g.lo
    down = rng.uniform(0, 1, n) < 0.75
    o = np.empty((n, 3))
    o[:, :2] = g.centre[:2] + rng.uniform(-0.55, 0.55, (n, 2)) * ext[:2]
    o[:, 2] = np.where(down, g.hi[2] + rng.uniform(0.01, 1, n) * g.H, g.lo[2] - rng.uniform(0.01, 1, n) * g.H)
    d = np.zeros((n, 3))
    d[:, 0] = rng.choice([0.0, -0.0], n)
    d[:, 1] = rng.choice([0.0, -0.0], n)
    d[:, 2] = np.where(down, -1.0, 1.0) * 10.0 ** rng.uniform(-1, 1, n)
    return _f32(o, d)


def vertex_rays(g, n, seed):
    """Aimed exactly at sample positions (the float vertex minus the float origin)."""
    rng = np.random.default_rng(seed)
    i, j = rng.integers(0, g.nx, n), rng.integers(0, g.ny, n)
    v = np.stack([g.xs[i], g.ys[j], g.h[j, i]], axis=1).astype(np.float32)
    d = _sphere(rng, n)
    d[:, 2] = np.where((d[:, 2] < 0) & (rng.uniform(0, 1, n) < 0.8), -d[:, 2], d[:, 2])
    o = (v + rng.uniform(0.05, 0.7, n)[:, None] * g.L * d).astype(np.float32)
    return _f32(o, v - o)


def grid_line_rays(g, n, seed):
    """Along the grid lines x = x_i or y = y_j (that direction component +-0) and the cells' diagonals."""
    rng = np.random.default_rng(seed)
    ext = g.hi - g.lo
    kind = rng.integers(0, 3, n)
    slope = np.tan(np.radians(rng.uniform(2, 60, n)))
    s = rng.choice([-1.0, 1.0], n)
    zs = g.hi[2] + rng.uniform(0, 0.5, n) * g.H
    i, j = rng.integers(0, g.nx, n), rng.integers(0, g.ny, n)
    dz = -slope * g.H / g.L
    o = np.empty((n, 3))
    d = np.empty((n, 3))
    m = kind == 0
    o[m] = np.stack([g.xs[i], g.centre[1] - s * 0.6 * ext[1], zs], axis=1)[m]
    d[m] = np.stack([rng.choice([0.0, -0.0], n), s, dz], axis=1)[m]
    m = kind == 1
    o[m] = np.stack([g.centre[0] - s * 0.6 * ext[0], g.ys[j], zs], axis=1)[m]
    d[m] = np.stack([s, rng.choice([0.0, -0.0], n), dz], axis=1)[m]
    m = kind == 2
    ddx, ddy = float(g.xs[1] - g.xs[0]), float(g.ys[1] - g.ys[0])
    o[m] = np.stack([g.xs[i], g.ys[j], zs], axis=1)[m]
    d[m] = np.stack([s * ddx, s * ddy, dz * np.hypot(ddx, ddy)], axis=1)[m]
    return _f32(o, d)


def inside_rays(g, n, seed):
    """Origins inside the box, above and below the surface, random directions."""
    rng = np.random.default_rng(seed)
    o = g.lo + rng.uniform(0, 1, (n, 3)) * (g.hi - g.lo)
    return _f32(o, _sphere(rng, n))


def below_surface_rays(g, n, seed):
    """Origins strictly below the surface, directions mostly upwards."""
    rng = np.random.default_rng(seed)
    ext = g.hi - g.lo
    x = g.lo[0] + rng.uniform(0.001, 0.999, 2 * n) * ext[0]
    y = g.lo[1] + rng.uniform(0.001, 0.999, 2 * n) * ext[1]
    o = np.stack([x, y, g.surface_height(x, y) - rng.uniform(0.001, 0.3, 2 * n) * g.H], axis=1).astype(np.float32)
    o = o[o[:, 2].astype(np.float64) < g.surface_height(o[:, 0], o[:, 1])][:n]
    d = _sphere(rng, len(o))
    d[:, 2] = np.where((d[:, 2] < 0) & (rng.uniform(0, 1, len(o)) < 0.8), -d[:, 2], d[:, 2])
    return _f32(o, d)


def segment_rays(g, n, seed):
    """Random and camera rays with tnear > 0 and a finite tfar: segments that end before and after hits."""
    rng = np.random.default_rng(seed)
    o1, d1, _, _ = random_rays(g, n // 2, seed + 1)
    o2, d2, _, _ = camera_rays(g, n - n // 2, seed + 2)
    o, d = np.concatenate([o1, o2]), np.concatenate([d1, d2])
    diag = np.linalg.norm(g.hi - g.lo) + g.H
    lt = 2 * diag / np.linalg.norm(d.astype(np.float64), axis=1)
    tnear = rng.uniform(0, 0.6, n) * lt
    tfar = tnear + rng.uniform(0, 1, n) * lt
    return _f32(o, d, tnear, tfar)


def shadow_rays(g, primary, light):
    """From the oracle's hits of primary rays (off the surface by a little more than rounding) to a point
    light; tnear = 1e-4 and tfar = 1 - 1e-4 keep the segment off its own surface and short of the light."""
    o, d, tn, tf = primary
    bf = brute_force(g, o, d, tn, tf)
    hit = np.isfinite(bf["t"])
    O, D = o[hit].astype(np.float64), d[hit].astype(np.float64)
    p = O + bf["t"][hit, None] * D
    nrm = g.unit_normal(bf["prim"][hit])
    nrm = np.where(np.sum(nrm * D, axis=1, keepdims=True) > 0, -nrm, nrm)
    off = 64 * FLOAT_EPS * (np.max(np.abs(p), axis=1) + bf["t"][hit] * np.linalg.norm(D, axis=1))
    so = p + off[:, None] * nrm
    return _f32(so, np.asarray(light, np.float64)[None] - so, 1e-4, 1 - 1e-4)
