// hfembree_io: heightfield files in and out (pbrt heightfields, greyscale images and GeoTIFFs through
// OpenImageIO, SRTM .hgt tiles, raw float32), as a HeightGrid that makes an hfe::Heightfield.
//
// Orientation. A HeightGrid stores heights[j*nx + i] for sample (i, j) at (x0 + i*dx, y0 + j*dy), as the
// core does.
//   - pbrt files keep pbrt's order: Pz[j*nu + i] is sample (i, j); placement is the unit square
//     (dx = 1/(nu-1), dy = 1/(nv-1)), as pbrt places its heightfield before the shape's transform.
//   - Every raster format (images, GeoTIFF, .hgt, raw) has row 0 at the north edge and column 0 at the
//     west edge. Column c becomes i = c, raster row r becomes j = ny-1-r: +x is east, +y is north, and a
//     map viewed from above (+z up) reads as the image does. Writers do the reverse.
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
// Voids. SRTM no-data (-32768) and the same value in int16 images are voids. By default a void is an
// error naming how many there are and the first one; VoidPolicy::Constant fills them with voidFill, and
// VoidPolicy::Interpolate fills each void region from its edge inwards, every pass giving each void sample
// that touches known ones the mean of its known 8-neighbours (what GIS users know as "fill no-data by
// interpolation from the edges"; smooth enough for rendering, not a survey-grade surface).
//
// Errors are hfe::Error with the file name (and the line for pbrt files): missing or unreadable file,
// wrong sizes or sample counts, NaN or infinite heights (naming the sample), voids.
#pragma once

#include <hfembree/hfembree.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hfe::io {

struct HeightGrid {
  uint32_t nx = 0, ny = 0;
  std::vector<float> heights;  // heights[j*nx + i]
  Placement placement;
  float height(uint32_t i, uint32_t j) const { return heights[size_t(j) * nx + i]; }
};

// The core's heightfield of a grid (copies the heights; validates as the core does).
Heightfield makeHeightfield(const HeightGrid& grid);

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
  float voidFill = 0;            // VoidPolicy::Constant: the height a void gets (after scaling)
};

// A greyscale image read through OpenImageIO: 8/16-bit PNG, int16/uint16/float TIFF and GeoTIFF, EXR, ...
HeightGrid loadImageHeightfield(const std::string& path, const RasterOptions& options = {});

// An SRTM .hgt tile: big-endian int16, 1201x1201 (SRTM-3) or 3601x3601 (SRTM-1), told apart by the size.
HeightGrid loadSrtmHgt(const std::string& path, const RasterOptions& options = {});

// Little-endian float32, nx*ny samples in raster order (row 0 north), no header: the file size must be
// exactly 4*nx*ny bytes.
HeightGrid loadRawFloat32(const std::string& path, uint32_t nx, uint32_t ny, const RasterOptions& options = {});

// By file extension: .pbrt, .hgt, otherwise an image through OpenImageIO. (Raw files need dimensions: use
// loadRawFloat32.) options applies to rasters only.
HeightGrid loadHeightGrid(const std::string& path, const RasterOptions& options = {});

// A 16-bit greyscale PNG: value = round((h - offset) / scale) with offset = min height and scale =
// (max - min) / 65535, so the quantisation error is at most scale/2. The scale and offset are recorded
// in the PNG as text chunks "hfembree:HeightScale" / "hfembree:HeightOffset" (and in ImageDescription,
// for people), which loadImageHeightfield applies by default. The placement is not written.
void writePng16(const std::string& path, const HeightGrid& grid);

// A single-channel float32 TIFF of the heights, exactly. The placement is not written.
void writeFloatTiff(const std::string& path, const HeightGrid& grid);

}  // namespace hfe::io
