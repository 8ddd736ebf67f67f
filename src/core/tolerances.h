// Every rounding tolerance of the walk, in one place, each derived from the roundings it covers.
//
// Notation (pbrt-v4's): u = eps/2 is float's unit roundoff, and gamma(n) = n*u / (1 - n*u) bounds the
// relative error of a result that went through n roundings. The triangle test itself needs none of these:
// it is exact in its decisions (cell_triangles.h). The walk and the box only decide which cells to test,
// so each tolerance below errs on the side of testing one cell more.
#pragma once

#include <limits>

namespace hfe::detail {

constexpr float kUnitRoundoff = 0.5f * std::numeric_limits<float>::epsilon();
constexpr float gamma(int n) { return (float(n) * kUnitRoundoff) / (1.0f - float(n) * kUnitRoundoff); }

// Two grid crossings that are one (the ray passes through a grid vertex), relative to t: 64 eps = 128u.
// A crossing is t = (line - o) * (1/d), with line = x0 + k*dx: two roundings in the line, one in the
// difference, one in the reciprocal and one in the product, so |dt| <= gamma(5) * (|line| + |o|) / |d|.
// Relative to t that is gamma(5) * R with R = (|line| + |o|) / |line - o|, the ratio of the coordinates'
// size to the distance travelled. 128u covers two such crossings up to R of about 12: a ray that starts
// within a dozen grid-widths of the terrain (far placements: agreement's FarFromOrigin, 1e6 away, and the
// watertight test's vertex rays measure it). Beyond that a near-tie is stepped one way only; the corner
// cell it skips is then one the ray misses by more than rounding.
constexpr float kCornerTie = 64.0f * std::numeric_limits<float>::epsilon();
static_assert(kCornerTie >= 2.0f * gamma(5) * 12.0f, "kCornerTie covers two crossings at R = 12");

// Padding of the height-range and box tests, relative: 1024 eps = 2048u. The ray's height over a cell,
// z = oz + t*dz, is two roundings (gamma(2) of |oz| + |t*dz|) at a t that is itself a crossing, off by
// gamma(5) * R as above, which moves z by |dz| * dt. 2048u covers gamma(7) * R up to R of about 290, so
// the range tests stay conservative far beyond where kCornerTie does. It only culls: a generous pad costs
// a few triangle tests (measured: none visible in hf_bench), a tight one could lose a hit.
constexpr float kRangePad = 1024.0f * std::numeric_limits<float>::epsilon();
static_assert(kRangePad >= gamma(7) * 290.0f, "kRangePad covers gamma(7) at R = 290");

// A ray with no motion along an axis lies on grid line `line` if |p - line| <= this * max(|p|, dx):
// p = o exactly (no motion), and the line has two roundings, gamma(2) * |line|; 4 eps = 8u covers it
// almost four times over, and the floor of dx keeps a line at 0 from needing an exact hit.
constexpr float kOnLine = 4.0f * std::numeric_limits<float>::epsilon();
static_assert(kOnLine >= 3.0f * gamma(2), "kOnLine covers a line's rounding three times over, at least");

// How far the cell test's projection moves a vertex along x or y, relative to gamma(3)'s factor there,
// |a_x| + |d_x / d_kz| |a_kz| (cell_triangles.h): 8 eps = 16u is over five times gamma(3). A triangle's
// footprint padded by it holds every point the exact inside test can accept, and its ends stay within the
// brute force's rounding.
constexpr float kProjectionMove = 8.0f * std::numeric_limits<float>::epsilon();
static_assert(kProjectionMove >= 5.0f * gamma(3), "kProjectionMove covers the projection five times over");

// And what no relative bound covers: sx = d_kx / d_kz and sx a_kz can fall below float's normal range and
// round to a multiple of 2^-149, absolutely (a ray with a subnormal y motion has sx = 0: fuzz_geometry).
// Each is off by up to 2^-150, which moves the vertex by 2^-150 (|a_kz| + 1); this is twice that.
constexpr double kProjectionUnderflow = 0x1p-149;

// Widening of the box Embree culls with, relative to each coordinate, plus the smallest normal float so
// a coordinate at 0 widens too: 8 eps = 16u. Embree's default (non-robust) slab test rounds its
// subtraction, its refined reciprocal and its product, gamma(3) and about one more ulp for the
// reciprocal's refinement, gamma(4) in all; 16u is almost four times that. The walk clips to the exact box
// itself, so widening changes no hit, it only keeps Embree from dropping a ray that touches the edge.
constexpr float kBoxWiden = 8.0f * std::numeric_limits<float>::epsilon();
static_assert(kBoxWiden >= 3.0f * gamma(4), "kBoxWiden covers Embree's slab test three times over, at least");

}  // namespace hfe::detail
