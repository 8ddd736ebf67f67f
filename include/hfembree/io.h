// hfembree_io: heightfield files in and out (pbrt heightfields, greyscale images and GeoTIFFs through
// OpenImageIO, SRTM .hgt tiles and mosaics of them, raw float32, and hfembree's own binary .hfe), as a
// HeightGrid that makes an hfe::Heightfield.
//
// Orientation. A HeightGrid stores heights[j*nx + i] for sample (i, j) at (x0 + i*dx, y0 + j*dy), as the
// core does.
//   - pbrt files keep pbrt's order: Pz[j*nu + i] is sample (i, j); placement is the unit square
//     (dx = 1/(nu-1), dy = 1/(nv-1)), as pbrt places its heightfield before the shape's transform.
//   - Every raster format (images, GeoTIFF, .hgt, raw) has row 0 at the north edge and column 0 at the
//     west edge. Column c becomes i = c, raster row r becomes j = ny-1-r: +x is east, +y is north, and a
//     map viewed from above (+z up) reads as the image does. Writers do the reverse.
//   - .hfe files hold the grid as it is: rows j = 0 (south) first, and the placement.
//
// Units and placement of rasters. Heights are value * heightScale + heightOffset (default 1 and 0), where
// "value" is the stored number: integer images give their integer (0..255, 0..65535, int16 as is; not
// normalised to [0, 1]); float images give their float. The origin is (0, 0), the south-west sample.
// The spacing is options.spacing if given, else 1 (one unit per sample) except for SRTM: .hgt tiles use
// metres, the arc spacing on a sphere of radius 6371008.8 m (3" = 92.66 m north-south for SRTM-3, 1" =
// 30.89 m for SRTM-1), east-west times cos(latitude of the tile centre) taken from the standard file name
// (N22W160.hgt: 22.5 deg); a file name without a latitude keeps dx = dy. SRTM heights are metres.
// GeoTIFF georeferencing is not read (OpenImageIO does not expose it): give the spacing.
//
// 16-bit samples. Where the source stores integers (SRTM and int16 images, 8/16-bit PNG, uint16 TIFF,
// any integer image) whose values span at most 65536 steps, the grid also carries them as uint16:
// samples16[j*nx + i] = q = value - base, with base = 0 when every value lies in 0..65535 (PNG and uint16
// TIFF as stored) and the smallest value otherwise (SRTM's int16), and quantization = {base * heightScale
// + heightOffset, heightScale}. The grid's height is then the core's 16-bit height, offset + scale * q in
// float, and `heights` holds exactly those floats (for unsigned sources, and SRTM with the default
// scale, the same numbers value * scale + offset gives). makeHeightfield builds a 16-bit
// hfe::Heightfield from them (2 bytes a sample instead of 4) without passing through floats. A source
// that does not fit (wider integer range, float data, a negative or zero heightScale, a constant void
// fill that is no value's height) gives float heights alone.
//
// Voids. SRTM no-data (-32768) and the same value in int16 images are voids. By default a void is an
// error naming how many there are and the first one; VoidPolicy::Constant fills them with voidFill, and
// VoidPolicy::Interpolate fills each void region from its edge inwards, every pass giving each void sample
// that touches known ones the mean of its known 8-neighbours (what GIS users know as "fill no-data by
// interpolation from the edges"; smooth enough for rendering, not a survey-grade surface). A grid with
// 16-bit samples rounds each filled value to the nearest step, so that it stays 16-bit.
//
// Errors are hfe::Error with the file name (and the line for pbrt files): missing or unreadable file,
// wrong sizes or sample counts, NaN or infinite heights (naming the sample), voids.
//
// Costs, for N samples (measured figures in the README): loading keeps the grid, 4 bytes a sample of
// float heights plus 2 for 16-bit samples (RasterOptions::floatHeights = false drops the 4 where the grid
// is 16-bit), and the rasters' decoding buffers (4-5 bytes a sample) while it loads; makeHeightfield
// copies the samples into the core's Heightfield. .hfe is read with one read() into the grid (no
// per-sample parsing), the other formats decode sample by sample.
#pragma once

#include <hfembree/hfembree.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hfe::io {

struct HeightGrid {
  uint32_t nx = 0, ny = 0;
  // heights[j*nx + i]. Empty only for a 16-bit grid loaded with RasterOptions::floatHeights = false.
  std::vector<float> heights;
  Placement placement;
  // 16-bit samples (see "16-bit samples" above), or empty: samples16[j*nx + i] = q, height = offset +
  // scale * q as the core evaluates it. Where both are filled they agree; a caller that changes one
  // changes (or clears) the other.
  std::vector<uint16_t> samples16;
  Quantization quantization;

  bool is16Bit() const { return !samples16.empty(); }
  // The height of sample (i, j): from heights, or from the 16-bit samples when there are no floats.
  // Out of line, as the core's 16-bit heights: compiled without FMA contraction, whatever the caller's
  // flags, so it gives the core's floats bit for bit.
  float height(uint32_t i, uint32_t j) const;
};

// Which samples makeHeightfield gives the core.
enum class HeightStorage {
  // The grid's float heights if it has them, else its 16-bit samples (a grid loaded with
  // RasterOptions::floatHeights = false from a 16-bit source): a grid keeps what it holds.
  Auto,
  // Float heights (from the 16-bit samples when the grid has no floats).
  Float,
  // 16-bit, exactly: the grid's 16-bit samples; a grid of float heights alone must be offset + step*n
  // for integers n in [0, 65535], with offset the lowest height and step the smallest difference
  // between two of its heights (1 if flat); hfe::Error names the first height that is not (or says that
  // it holds more than 65536 distinct heights).
  Uint16,
  // 16-bit, lossy on purpose: the grid's 16-bit samples, or float heights quantized by
  // hfe::quantizeHeightsLossy (offset = min, scale = (max-min)/65535, nearest step).
  Uint16Lossy,
};

// The core's heightfield of a grid (copies the samples; validates as the core does). maxError, if
// given, receives the largest |quantized - float| height difference (0 unless Uint16Lossy quantized).
Heightfield makeHeightfield(const HeightGrid& grid, HeightStorage storage = HeightStorage::Auto,
                            float* maxError = nullptr);

// Multiplies every height by factor (finite, > 0). A 16-bit grid stays 16-bit: its quantization becomes
// {offset*factor, scale*factor}, and its float heights (if any) that quantization's heights. Error if a
// height overflows.
void scaleHeights(HeightGrid& grid, float factor);

// The unit-square placement pbrt gives an nx x ny heightfield (the core's default placement).
Placement unitSquarePlacement(uint32_t nx, uint32_t ny);

// --- pbrt: Shape "heightfield" / "heightfield2" with "integer nu", "integer nv", "float Pz" -------------

// The first Shape "heightfield"/"heightfield2" of a pbrt file such as the CS348B land.pbrt (other
// directives are skipped; transforms and includes are the scene parser's business). Error if it has none.
HeightGrid loadPbrtHeightfield(const std::string& path);

// Writes Shape "<shapeName>" "integer nu" [nx] "integer nv" [ny] "float Pz" [...] with one grid row per
// line, each value the shortest text that reads back as the same float. The placement is not written
// (pbrt's heightfield is the unit square). comment, if not empty, goes first as '#' lines.
void writePbrtHeightfield(const std::string& path, const HeightGrid& grid, const std::string& comment = "",
                          const std::string& shapeName = "heightfield");

// --- Rasters ------------------------------------------------------------------------------------------

enum class VoidPolicy { Error, Constant, Interpolate };

struct RasterOptions {
  // height = value * heightScale + heightOffset. Unset: 1 and 0, or for a PNG written by writePng16
  // the scale and offset it recorded.
  std::optional<float> heightScale, heightOffset;
  std::optional<float> spacing;  // dx = dy; unset: 1, or metres for SRTM (see above)
  int channel = 0;               // images with several channels: which one (the Grand Canyon PNG: R = G = B)
  VoidPolicy voids = VoidPolicy::Error;
  float voidFill = 0;  // VoidPolicy::Constant: the height a void gets (after scaling)
  // Also give a 16-bit grid its float heights. Off: a 16-bit source's grid holds samples16 alone (2
  // instead of 6 bytes a sample), and makeHeightfield builds a 16-bit Heightfield; other sources still
  // give floats. Applies to every loader, .hfe included.
  bool floatHeights = true;
};

// A greyscale image read through OpenImageIO: 8/16-bit PNG, int16/uint16/float TIFF and GeoTIFF, EXR, ...
HeightGrid loadImageHeightfield(const std::string& path, const RasterOptions& options = {});

// An SRTM .hgt tile: big-endian int16, 1201x1201 (SRTM-3) or 3601x3601 (SRTM-1), told apart by the size.
HeightGrid loadSrtmHgt(const std::string& path, const RasterOptions& options = {});

// The standard name of the SRTM tile whose south-west corner is at (latitude, longitude) in whole
// degrees: srtmTileName(44, -72) = "N44W072.hgt", srtmTileName(-16, 166) = "S16E166.hgt".
std::string srtmTileName(int latitude, int longitude);

// A latitude/longitude box in degrees: south < north in [-90, 90], west < east in [-180, 180] (a box
// across the antimeridian is not supported).
struct LatLonBox {
  double south = 0, west = 0, north = 0, east = 0;
};

// The SRTM tiles of folder that cover box, as one grid: every tile named by its south-west corner
// (srtmTileName; a lower-case name is found too), all of one size (1201 or 3601 a side). Adjacent tiles
// share their edge rows and columns, so a mosaic of a x b tiles of side n has (a*(n-1)+1) x (b*(n-1)+1)
// samples; where two tiles give a shared sample, the southern (then western) tile's value is kept unless
// it is a void. A box that is not whole degrees is widened to the enclosing samples. Voids follow
// options.voids over the whole mosaic (interpolation fills across tile edges). Placement and units are
// loadSrtmHgt's: origin (0, 0) at the south-west sample, metres with the east-west spacing at the
// latitude of the box's centre, so that a one-tile box gives exactly loadSrtmHgt's grid. Errors name the
// missing tile's file name, a tile whose size differs from the first's (both sizes), a tile that is not
// an SRTM tile, a box that is empty or out of range, and a mosaic past the core's limits (hfe::kMaxSide,
// hfe::kMaxSamples), checked before any tile is read.
HeightGrid loadSrtmMosaic(const std::string& folder, const LatLonBox& box, const RasterOptions& options = {});

// Little-endian float32, nx*ny samples in raster order (row 0 north), no header: the file size must be
// exactly 4*nx*ny bytes.
HeightGrid loadRawFloat32(const std::string& path, uint32_t nx, uint32_t ny, const RasterOptions& options = {});

// --- hfembree's binary grid (.hfe) ---------------------------------------------------------------------
//
// Little-endian, a 64-byte header then the samples, in the grid's own order (heights[j*nx + i], row j = 0
// first), so reading is a straight copy into the grid, with no per-sample parsing:
//   offset  0: magic "HFEGRID" and a zero byte      offset 32: float x0, y0, dx, dy (the placement)
//   offset  8: uint32 version = 1                   offset 48: float offset, scale (uint16 samples:
//   offset 12: uint32 sample type: 1 = float32,                height = offset + scale * q; float32: 0, 1)
//              2 = uint16                           offset 56: 8 zero bytes (reserved)
//   offset 16: uint32 nx, offset 20: uint32 ny
//   offset 24: uint64 header + sample bytes (the file's length)
// Reading checks the magic, version, sample type, sizes (at least 2, within the core's limits, and the
// file's length against them), a finite placement with positive spacings, a quantization the core accepts
// (scale > 0, offset + scale * 65535 finite), the reserved bytes zero, and every float sample (naming the first NaN or infinite one). A float32 file gives float heights; a uint16
// file gives a 16-bit grid (with float heights unless RasterOptions::floatHeights is off).
HeightGrid loadHfe(const std::string& path, const RasterOptions& options = {});

// Writes the grid: uint16 samples and their quantization for a 16-bit grid, else float32. Errors for what
// the reader would refuse (sizes and samples that disagree, a non-finite height or placement); a failed
// write leaves no file.
void writeHfe(const std::string& path, const HeightGrid& grid);

// By file extension: .pbrt, .hgt, .hfe, otherwise an image through OpenImageIO. (Raw files need dimensions:
// use loadRawFloat32.) options applies to rasters only, and floatHeights to every format.
HeightGrid loadHeightGrid(const std::string& path, const RasterOptions& options = {});

// A 16-bit greyscale PNG: value = round((h - offset) / scale) with offset = min height and scale =
// (max - min) / 65535, so the quantisation error is at most scale/2. The scale and offset are recorded
// in the PNG as text chunks "hfembree:HeightScale" / "hfembree:HeightOffset" (and in ImageDescription,
// for people), which loadImageHeightfield applies by default. A 16-bit grid is written as it is, its
// samples and quantization, so that it reads back exactly. The placement is not written.
void writePng16(const std::string& path, const HeightGrid& grid);

// A single-channel float32 TIFF of the heights, exactly. The placement is not written.
void writeFloatTiff(const std::string& path, const HeightGrid& grid);

}  // namespace hfe::io
