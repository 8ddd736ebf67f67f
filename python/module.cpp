// The Python module hfembree._hfembree: an hfe::Heightfield from a numpy array or a terrain file, its DDA
// geometry in an Embree scene of its own, and batched intersect/occluded queries over numpy arrays, traced
// on all cores (TBB) with the GIL released. The package's __init__.py re-exports everything.
//
// Every argument is checked before anything is traced or written: a call either returns complete new
// arrays or raises, and nothing the caller passed is modified.
#include <hfembree/hfembree.h>
#ifdef HFE_PYTHON_WITH_IO
#include <hfembree/io.h>

#include <hfembree/image_file.h>
#endif

#include "analysis.h"
#include "arguments.h"
#include "util/memory_monitor.h"
#include "util/ray_batch.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>

namespace py = pybind11;

namespace {

using namespace hfe::python;

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

// A C-contiguous float32 copy or view of a real array (float64 and integers are converted to float32).
FloatArray asFloat32(const py::array& a, const std::string& name) {
  FloatArray f = FloatArray::ensure(a);
  if (!f) argError(name, "cannot convert dtype " + dtypeText(a) + " to float32");
  return f;
}

std::string floatText(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// The value a[r, c] as given, and what float32 made of it where that differs (an overflow to inf).
std::string originalText(const py::array& a, size_t r, size_t c, float converted) {
  const double given = a[py::make_tuple(r, c)].cast<double>();
  if (std::isnan(given) || double(converted) == given) return floatText(converted);
  return floatText(given) + " (" + floatText(converted) + " in float32)";
}

// (N, 3) real array as float32, every value finite and within Embree's ray limit (rtc::kMaxRayComponent:
// Embree asserts past it, which would abort the interpreter).
FloatArray vectors(py::handle obj, const std::string& name) {
  const py::array a = realArray(obj, name);
  if (a.ndim() != 2 || a.shape(1) != 3) argError(name, "expected shape (N, 3), got " + shapeText(a));
  FloatArray f = asFloat32(a, name);
  const float* p = f.data();
  const size_t n = size_t(f.shape(0));
  for (size_t k = 0; k < 3 * n; ++k)
    if (!(std::abs(p[k]) <= hfe::rtc::kMaxRayComponent))
      argError(name, "[" + std::to_string(k / 3) + ", " + std::to_string(k % 3) + "] is " +
                         originalText(a, k / 3, k % 3, p[k]) +
                         ", values must be finite and within +-1.844e18 (Embree's limit for rays)");
  return f;
}

// tnear or tfar: a scalar, or one value a ray. Returns the per-ray array (empty) or sets scalar.
struct RayParam {
  FloatArray values;  // empty (no data) when scalar
  float scalar = 0;
  bool isArray = false;
  float operator[](size_t k) const { return isArray ? values.data()[k] : scalar; }
};

RayParam rayParam(py::handle obj, const std::string& name, size_t n, bool isNear) {
  RayParam r;
  const py::array a = realArray(obj, name);
  if (a.ndim() == 0) {
    r.scalar = asFloat32(a, name).data()[0];
  } else if (a.ndim() == 1 && size_t(a.shape(0)) == n) {
    r.values = asFloat32(a, name);
    r.isArray = true;
  } else {
    argError(name, "expected a scalar or shape (" + std::to_string(n) + ",) to match origins, got " + shapeText(a));
  }
  const size_t count = r.isArray ? n : 1;
  for (size_t k = 0; k < count; ++k) {
    const float v = r[k];
    const std::string where = r.isArray ? "[" + std::to_string(k) + "]" : "";
    if (std::isnan(v)) argError(name + where, "is NaN");
    if (isNear && !(v >= 0)) argError(name + where, "is " + floatText(v) + ", must be >= 0 (Embree's rule)");
  }
  return r;
}

struct RayBatch {
  FloatArray origins, directions;
  RayParam tnear, tfar;
  size_t n = 0;
};

RayBatch rayBatch(py::handle origins, py::handle directions, py::handle tnear, py::handle tfar) {
  RayBatch b;
  b.origins = vectors(origins, "origins");
  b.directions = vectors(directions, "directions");
  b.n = size_t(b.origins.shape(0));
  if (size_t(b.directions.shape(0)) != b.n)
    argError("directions",
             "has " + std::to_string(b.directions.shape(0)) + " rays, origins has " + std::to_string(b.n));
  b.tnear = rayParam(tnear, "tnear", b.n, true);
  b.tfar = rayParam(tfar, "tfar", b.n, false);
  return b;
}

// ---- Embree ownership -----------------------------------------------------------------------------------

// An Embree device that keeps its first error and counts its own allocations (util::MemoryMonitor).
class Device {
 public:
  Device() {
    device_ = rtcNewDevice(nullptr);
    if (!device_)
      throw std::runtime_error("Embree: cannot create a device (error " + std::to_string(rtcGetDeviceError(nullptr)) +
                               ")");
    rtcSetDeviceErrorFunction(device_, &Device::onError, this);
    memory_.emplace(device_);
  }
  ~Device() {
    memory_.reset();  // unregisters itself from the device, which must still be there
    rtcReleaseDevice(device_);
  }
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  RTCDevice get() const { return device_; }
  int64_t bytes() const { return memory_->current(); }
  // Raises the device's first error since the last check, as a RuntimeError.
  void check(const char* during) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (error_.empty()) return;
    const std::string e = "Embree error during " + std::string(during) + ": " + error_;
    error_.clear();
    throw std::runtime_error(e);
  }

 private:
  static void onError(void* self, RTCError code, const char* message) {
    auto* d = static_cast<Device*>(self);
    std::lock_guard<std::mutex> lock(d->mutex_);
    if (d->error_.empty()) d->error_ = std::to_string(int(code)) + " " + (message ? message : "");
  }
  RTCDevice device_ = nullptr;
  std::optional<hfe::util::MemoryMonitor> memory_;
  std::mutex mutex_;
  std::string error_;
};

// What intersect() returns: new arrays, one row a ray.
struct Hits {
  py::array_t<float> t;
  py::array_t<uint32_t> primId;
  py::array_t<float> uv, normal;
  py::array_t<float> point, pointError;  // hfe::hitPoint of each hit; NaN rows for misses
};

// The heightfield, its own device and a scene holding only its DDA geometry.
class PyHeightfield {
 public:
  explicit PyHeightfield(hfe::Heightfield hf) : hf_(std::move(hf)) {
    scene_ = rtcNewScene(device_.get());
    try {
      geometry_ = hfe::newHeightfieldGeometry(device_.get(), hf_);
      rtcAttachGeometry(scene_, geometry_);
      rtcCommitScene(scene_);
      device_.check("the scene build");
    } catch (...) {
      release();
      throw;
    }
  }
  ~PyHeightfield() { release(); }
  PyHeightfield(const PyHeightfield&) = delete;
  PyHeightfield& operator=(const PyHeightfield&) = delete;

  const hfe::Heightfield& hf() const { return hf_; }
  size_t memoryBytes() const {
    return hfe::heightfieldGeometryBytes(geometry_) + size_t(std::max<int64_t>(0, device_.bytes()));
  }

  Hits intersect(const RayBatch& b) {
    const size_t n = b.n;
    const py::ssize_t rows = py::ssize_t(n);
    Hits h{py::array_t<float>(rows),
           py::array_t<uint32_t>(rows),
           py::array_t<float>({rows, py::ssize_t(2)}),
           py::array_t<float>({rows, py::ssize_t(3)}),
           py::array_t<float>({rows, py::ssize_t(3)}),
           py::array_t<float>({rows, py::ssize_t(3)})};
    float* t = h.t.mutable_data();
    uint32_t* prim = h.primId.mutable_data();
    float* uv = h.uv.mutable_data();
    float* normal = h.normal.mutable_data();
    float* point = h.point.mutable_data();
    float* pointError = h.pointError.mutable_data();
    forEachRay(b, [&](hfe::rtc::Query& query, const RTCRay& ray, size_t k) {
      RTCRayHit rh = hfe::util::makeRayHit(ray);
      if (rh.ray.tnear <= rh.ray.tfar) query.intersect(scene_, rh);
      if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
        t[k] = kInf;
        prim[k] = RTC_INVALID_GEOMETRY_ID;
        uv[2 * k] = uv[2 * k + 1] = 0;
        normal[3 * k] = normal[3 * k + 1] = normal[3 * k + 2] = 0;
        for (int a = 0; a < 3; ++a) point[3 * k + a] = pointError[3 * k + a] = kNaN;
        return;
      }
      t[k] = rh.ray.tfar;
      prim[k] = rh.hit.primID;
      uv[2 * k] = rh.hit.u;
      uv[2 * k + 1] = rh.hit.v;
      const float len = std::sqrt(rh.hit.Ng_x * rh.hit.Ng_x + rh.hit.Ng_y * rh.hit.Ng_y + rh.hit.Ng_z * rh.hit.Ng_z);
      const float inv = len > 0 ? 1 / len : 0;
      normal[3 * k] = rh.hit.Ng_x * inv;
      normal[3 * k + 1] = rh.hit.Ng_y * inv;
      normal[3 * k + 2] = rh.hit.Ng_z * inv;
      const hfe::HitPoint p = hfe::hitPoint(hf_, rh.hit.primID, rh.hit.u, rh.hit.v);
      point[3 * k] = p.p.x, point[3 * k + 1] = p.p.y, point[3 * k + 2] = p.p.z;
      pointError[3 * k] = p.error.x, pointError[3 * k + 1] = p.error.y, pointError[3 * k + 2] = p.error.z;
    });
    device_.check("intersect");
    return h;
  }

  py::array_t<bool> occluded(const RayBatch& b) {
    py::array_t<bool> out{py::ssize_t(b.n)};
    bool* o = out.mutable_data();
    forEachRay(b, [&](hfe::rtc::Query& query, RTCRay ray, size_t k) {
      // An empty segment is never occluded (and its tfar may already be -inf, Embree's mark).
      if (!(ray.tnear <= ray.tfar)) {
        o[k] = false;
        return;
      }
      query.occluded(scene_, ray);
      o[k] = ray.tfar == -kInf;
    });
    device_.check("occluded");
    return out;
  }

 private:
  // Calls perRay(query, ray, k) for every ray k of the batch, on all cores (util::forEachRay) with the
  // GIL released; the rays are shared by intersect and occluded.
  template <class PerRay>
  static void forEachRay(const RayBatch& b, PerRay&& perRay) {
    const float* org = b.origins.data();
    const float* dir = b.directions.data();
    py::gil_scoped_release release;
    hfe::util::forEachRay(b.n, [&](hfe::rtc::Query& query, size_t k) {
      perRay(query, hfe::util::makeRay(org + 3 * k, dir + 3 * k, b.tnear[k], b.tfar[k]), k);
    });
  }
  void release() {
    if (scene_) rtcReleaseScene(scene_);
    scene_ = nullptr;
    if (geometry_) hfe::releaseHeightfieldGeometry(geometry_);  // after the scene that used it
    geometry_ = nullptr;
  }

  hfe::Heightfield hf_;
  Device device_;
  RTCScene scene_ = nullptr;
  RTCGeometry geometry_ = nullptr;
};

// Origins for rays leaving the hits in the given directions (hfe::offsetRayOrigin); NaN rows for misses.
py::array_t<float> offsetOrigins(const Hits& hits, py::handle directions) {
  const FloatArray d = vectors(directions, "directions");
  const size_t n = size_t(hits.t.shape(0));
  if (size_t(d.shape(0)) != n)
    argError("directions", "has " + std::to_string(d.shape(0)) + " rays, hits has " + std::to_string(n));
  py::array_t<float> out({py::ssize_t(n), py::ssize_t(3)});
  float* o = out.mutable_data();
  const float *t = hits.t.data(), *p = hits.point.data(), *e = hits.pointError.data(), *ng = hits.normal.data();
  const float* w = d.data();
  for (size_t k = 0; k < n; ++k) {
    if (!(t[k] < kInf)) {
      o[3 * k] = o[3 * k + 1] = o[3 * k + 2] = kNaN;
      continue;
    }
    const hfe::HitPoint hp{{p[3 * k], p[3 * k + 1], p[3 * k + 2]}, {e[3 * k], e[3 * k + 1], e[3 * k + 2]}};
    // The normalised normal: the direction of Embree's Ng, all the offset needs.
    const hfe::Vec3 q =
        hfe::offsetRayOrigin(hp, {ng[3 * k], ng[3 * k + 1], ng[3 * k + 2]}, {w[3 * k], w[3 * k + 1], w[3 * k + 2]});
    o[3 * k] = q.x, o[3 * k + 1] = q.y, o[3 * k + 2] = q.z;
  }
  return out;
}

// Embree's bytes for the same surface as a native triangle mesh in a default scene (hf_bench's "bvh"),
// measured on a device of its own and freed again.
size_t triangleMeshBytes(const hfe::Heightfield& hf) {
  Device device;
  RTCScene scene = rtcNewScene(device.get());
  RTCGeometry g = nullptr;
  try {
    g = hfe::newTriangleGeometry(device.get(), hf);
    rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);  // the scene holds it
    g = nullptr;
    rtcCommitScene(scene);
    device.check("the triangle mesh build");
  } catch (...) {
    if (g) rtcReleaseGeometry(g);
    rtcReleaseScene(scene);
    throw;
  }
  const int64_t bytes = device.bytes();
  rtcReleaseScene(scene);
  return size_t(std::max<int64_t>(0, bytes));
}

std::unique_ptr<PyHeightfield> fromArray(py::object heights, float x0, float y0, float dx, float dy) {
  const py::array a = realArray(heights, "heights");
  if (a.ndim() != 2) argError("heights", "expected a 2-D array of shape (ny, nx), got shape " + shapeText(a));
  if (a.shape(0) < 2 || a.shape(1) < 2) argError("heights", "needs at least 2x2 samples, got shape " + shapeText(a));
  if (uint64_t(a.shape(0)) > hfe::kMaxSide || uint64_t(a.shape(1)) > hfe::kMaxSide)
    argError("heights", "a side is above 2^24 - 1 samples: shape " + shapeText(a));
  const FloatArray f = asFloat32(a, "heights");
  const uint32_t ny = uint32_t(f.shape(0)), nx = uint32_t(f.shape(1));
  const float* p = f.data();
  for (size_t k = 0; k < size_t(nx) * ny; ++k)
    if (!std::isfinite(p[k]))
      argError("heights", "[" + std::to_string(k / nx) + ", " + std::to_string(k % nx) +
                              "] (sample i=" + std::to_string(k % nx) + ", j=" + std::to_string(k / nx) + ") is " +
                              originalText(a, k / nx, k % nx, p[k]) + ", heights must be finite");
  py::gil_scoped_release release;
  return std::make_unique<PyHeightfield>(hfe::Heightfield(nx, ny, p, hfe::Placement{x0, y0, dx, dy}));
}

#ifdef HFE_PYTHON_WITH_IO
hfe::io::RasterOptions rasterOptions(const std::string& voids, float voidFill, std::optional<float> spacing,
                                     std::optional<float> heightScale, std::optional<float> heightOffset, int channel) {
  hfe::io::RasterOptions o;
  if (voids == "error")
    o.voids = hfe::io::VoidPolicy::Error;
  else if (voids == "constant")
    o.voids = hfe::io::VoidPolicy::Constant;
  else if (voids == "interpolate")
    o.voids = hfe::io::VoidPolicy::Interpolate;
  else
    argError("voids", "expected 'error', 'constant' or 'interpolate', got '" + voids + "'");
  if (!std::isfinite(voidFill)) argError("void_fill", "must be finite");
  if (spacing && !(std::isfinite(*spacing) && *spacing > 0)) argError("spacing", "must be finite and > 0");
  if (heightScale && !std::isfinite(*heightScale)) argError("height_scale", "must be finite");
  if (heightOffset && !std::isfinite(*heightOffset)) argError("height_offset", "must be finite");
  if (channel < 0) argError("channel", "must be >= 0");
  o.voidFill = voidFill;
  o.spacing = spacing;
  o.heightScale = heightScale;
  o.heightOffset = heightOffset;
  o.channel = channel;
  return o;
}

// pixels: (h, w) or (h, w, c) with c in 1..4, uint8, uint16 or float32/float64 (written as float), row 0 at
// the top of the image. The format comes from the file extension (<hfembree/image_file.h>).
void writeImage(const std::filesystem::path& path, py::object pixels) {
  py::array a = py::array::ensure(pixels);
  if (!a) argError("pixels", "expected an array");
  if (a.ndim() != 2 && a.ndim() != 3)
    argError("pixels", "expected shape (h, w) or (h, w, channels), got " + shapeText(a));
  const int channels = a.ndim() == 3 ? int(a.shape(2)) : 1;
  if (channels < 1 || channels > 4) argError("pixels", "expected 1 to 4 channels, got shape " + shapeText(a));
  if (a.shape(0) < 1 || a.shape(1) < 1) argError("pixels", "is empty: shape " + shapeText(a));
  hfe::io::ImageFile image;
  py::array data;
  if (py::isinstance<py::array_t<uint8_t>>(a)) {
    image.header.type = hfe::io::PixelType::UInt8;
    data = py::array_t<uint8_t, py::array::c_style | py::array::forcecast>::ensure(a);
  } else if (py::isinstance<py::array_t<uint16_t>>(a)) {
    image.header.type = hfe::io::PixelType::UInt16;
    data = py::array_t<uint16_t, py::array::c_style | py::array::forcecast>::ensure(a);
  } else if (a.dtype().kind() == 'f') {
    image.header.type = hfe::io::PixelType::Float;
    data = FloatArray::ensure(a);
  } else {
    argError("pixels", "expected dtype uint8, uint16, float32 or float64, got " + dtypeText(a));
  }
  image.header.width = uint32_t(a.shape(1));
  image.header.height = uint32_t(a.shape(0));
  image.header.channels = uint32_t(channels);
  image.pixels.resize(size_t(data.nbytes()));
  std::memcpy(image.pixels.data(), data.data(), image.pixels.size());
  const std::string file = path.string();
  py::gil_scoped_release release;
  hfe::io::writeImageFile(file, image);
}
#endif

py::array_t<double> boundsArray(const hfe::Heightfield& hf) {
  const hfe::Bounds b = hf.bounds();
  py::array_t<double> out({2, 3});
  double* p = out.mutable_data();
  p[0] = b.lower.x, p[1] = b.lower.y, p[2] = b.lower.z;
  p[3] = b.upper.x, p[4] = b.upper.y, p[5] = b.upper.z;
  return out;
}

const char* kModuleDoc = R"(A terrain heightfield traced by hfembree's 2D-DDA Embree geometry, from numpy.

Heightfield(heights, x0, y0, dx, dy) or load(path) make one; intersect() and occluded() trace batches of
rays on all cores with the GIL released. See help(hfembree.Heightfield).)";

const char* kHeightfieldDoc = R"(A heightfield: sample (i, j) at (x0 + i*dx, y0 + j*dy, heights[j, i]).

heights is an (ny, nx) array, row j = y, column i = x (row-major, as hfe::Heightfield's heights[j*nx+i]);
nx, ny >= 2. Any real integer or floating dtype is accepted and converted to float32 (float64 rounds);
NaN or infinite heights, other dtypes and other shapes raise ValueError naming the argument. The samples
are copied: changing the array afterwards does not change the heightfield.

The surface is pbrt's split of each cell into two triangles, as hfe::newTriangleGeometry builds it:
cell (i, j) has k=0 = (v(i,j), v(i+1,j), v(i+1,j+1)) and k=1 = (v(i,j), v(i+1,j+1), v(i,j+1)),
prim_id = 2*(j*(nx-1) + i) + k. It is traced by the DDA user geometry in an Embree scene owned by this
object; nothing of it is a triangle mesh.)";

const char* kRayArgsDoc = R"(
origins, directions: (N, 3) arrays, float32 or float64 (float64 and integers are converted to float32),
    finite values. Directions need not be unit length; t is in units of their length.
tnear, tfar: scalars or (N,) arrays; a ray finds hits with tnear < t <= tfar. tnear >= 0 (Embree's
    rule); tfar may be inf; a ray with tfar < tnear finds nothing. NaN raises ValueError.
Every argument is checked before anything is traced; a ValueError names the argument (and the ray).
Traced on all cores with the GIL released.)";

}  // namespace

PYBIND11_MODULE(_hfembree, m) {
  m.doc() = kModuleDoc;
  m.attr("__version__") = HFE_VERSION;
  m.attr("INVALID_ID") = py::int_(RTC_INVALID_GEOMETRY_ID);

  static py::exception<hfe::Error> error(m, "Error", PyExc_ValueError);
  error.doc() =
      "An error reported by the hfembree C++ library (hfe::Error): an invalid heightfield or placement, or "
      "a terrain file that is missing, unreadable or malformed. A subclass of ValueError.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const hfe::Error& e) {
      error(e.what());
    }
  });

  py::class_<Hits>(m, "Hits", R"(The result of Heightfield.intersect(): new arrays, row k for ray k.

t:       (N,) float32, the hit distance in units of the direction's length; inf where the ray missed.
prim_id: (N,) uint32, the triangle hit, numbered as hfe::newTriangleGeometry numbers them
         (2*(j*(nx-1) + i) + k); INVALID_ID (RTC_INVALID_GEOMETRY_ID, 2**32-1) where missed.
uv:      (N, 2) float32, Embree's barycentrics of the hit in that triangle: p = (1-u-v) v0 + u v1 + v v2;
         0 where missed.
normal:  (N, 3) float32, the geometric normal: Embree's unnormalised Ng = cross(v1-v0, v2-v0), normalised
         (it points to +z, up, for dx, dy > 0, whichever side the ray came from); 0 where missed.
point:   (N, 3) float32, the hit point (1-u-v) v0 + u v1 + v v2 from prim_id and uv (hfe::hitPoint), on
         the triangle within point_error; NaN where missed (a miss has no point, and NaN cannot pass for
         one).
point_error: (N, 3) float32, per axis a bound of |exact point - point|, the exact point being that
         interpolation in exact arithmetic over the float vertices; NaN where missed.
hit:     (N,) bool, t < inf.

offset_origins(hits, directions) turns point and point_error into origins for shadow or reflection rays.)")
      .def_readonly("t", &Hits::t)
      .def_readonly("prim_id", &Hits::primId)
      .def_readonly("uv", &Hits::uv)
      .def_readonly("normal", &Hits::normal)
      .def_readonly("point", &Hits::point)
      .def_readonly("point_error", &Hits::pointError)
      .def_property_readonly("hit",
                             [](const Hits& h) {
                               const size_t n = size_t(h.t.shape(0));
                               py::array_t<bool> out{py::ssize_t(n)};
                               bool* o = out.mutable_data();
                               const float* t = h.t.data();
                               for (size_t k = 0; k < n; ++k) o[k] = t[k] < kInf;
                               return out;
                             })
      .def("__len__", [](const Hits& h) { return size_t(h.t.shape(0)); })
      .def("__repr__", [](const Hits& h) {
        size_t hits = 0;
        const float* t = h.t.data();
        for (py::ssize_t k = 0; k < h.t.shape(0); ++k) hits += t[k] < kInf;
        return "<hfembree.Hits: " + std::to_string(h.t.shape(0)) + " rays, " + std::to_string(hits) + " hits>";
      });

  m.def("offset_origins", &offsetOrigins, py::arg("hits"), py::arg("directions"),
        R"((N, 3) float32 origins for rays leaving the hits of Heightfield.intersect() in the given directions,
shadow or reflection rays, to trace with tnear=0 (hfe::offsetRayOrigin): each hit's point moved along its
normal, to the side its direction leaves by, past point_error, and then one float further on each axis.
Such a ray does not find its own triangle again, where one from hits.point itself does about half the
time. directions: (N, 3), one a hit, any length (checked as intersect() checks them). Rows of misses are
NaN: select hits.hit before tracing, as intersect() rejects NaN origins.)");

  py::class_<PyHeightfield>(m, "Heightfield", kHeightfieldDoc)
      .def(py::init(&fromArray), py::arg("heights"), py::arg("x0") = 0.0f, py::arg("y0") = 0.0f, py::arg("dx") = 1.0f,
           py::arg("dy") = 1.0f)
      .def_property_readonly(
          "nx", [](const PyHeightfield& h) { return h.hf().nx(); }, "Samples along x.")
      .def_property_readonly(
          "ny", [](const PyHeightfield& h) { return h.hf().ny(); }, "Samples along y.")
      .def_property_readonly("x0", [](const PyHeightfield& h) { return h.hf().placement().x0; })
      .def_property_readonly("y0", [](const PyHeightfield& h) { return h.hf().placement().y0; })
      .def_property_readonly("dx", [](const PyHeightfield& h) { return h.hf().placement().dx; })
      .def_property_readonly("dy", [](const PyHeightfield& h) { return h.hf().placement().dy; })
      .def_property_readonly("triangle_count", [](const PyHeightfield& h) { return h.hf().triangleCount(); })
      .def_property_readonly(
          "bounds", [](const PyHeightfield& h) { return boundsArray(h.hf()); },
          "(2, 3) float64 array: [[xmin, ymin, zmin], [xmax, ymax, zmax]] of the vertices.")
      .def_property_readonly(
          "heights",
          [](py::object self) {
            const hfe::Heightfield& hf = self.cast<const PyHeightfield&>().hf();
            py::array_t<float> view({py::ssize_t(hf.ny()), py::ssize_t(hf.nx())}, hf.heights(), self);
            view.attr("setflags")(py::arg("write") = false);
            return view;
          },
          "The float32 samples as held, (ny, nx), a read-only view.")
      .def_property_readonly("memory_bytes", &PyHeightfield::memoryBytes,
                             "Bytes held for tracing: the library's (heights, cell ranges, hierarchy) and "
                             "Embree's own allocations for this object's scene and geometry (counted by a "
                             "device memory monitor).")
      .def(
          "mesh_memory_bytes",
          [](const PyHeightfield& h) {
            py::gil_scoped_release release;
            return triangleMeshBytes(h.hf());
          },
          "Builds the same surface as an Embree triangle mesh in a default scene on a device of its own, and "
          "returns the bytes Embree holds for it after the build (vertices, indices, BVH). For comparison "
          "with memory_bytes; the mesh is freed again.")
      .def(
          "intersect",
          [](PyHeightfield& h, py::object origins, py::object directions, py::object tnear, py::object tfar) {
            return h.intersect(rayBatch(origins, directions, tnear, tfar));
          },
          py::arg("origins"), py::arg("directions"), py::arg("tnear") = 0.0f, py::arg("tfar") = kInf,
          (std::string("The nearest hit of each ray, as Hits (t, prim_id, uv, normal, point, point_error, hit).\n") +
           kRayArgsDoc)
              .c_str())
      .def(
          "occluded",
          [](PyHeightfield& h, py::object origins, py::object directions, py::object tnear, py::object tfar) {
            return h.occluded(rayBatch(origins, directions, tnear, tfar));
          },
          py::arg("origins"), py::arg("directions"), py::arg("tnear") = 0.0f, py::arg("tfar") = kInf,
          (std::string("(N,) bool: True where the ray meets the surface in tnear < t <= tfar.\n") + kRayArgsDoc)
              .c_str())
      .def("__repr__", [](const PyHeightfield& h) {
        const hfe::Placement& p = h.hf().placement();
        std::ostringstream s;
        s << "<hfembree.Heightfield " << h.hf().nx() << "x" << h.hf().ny() << " x0=" << floatText(p.x0)
          << " y0=" << floatText(p.y0) << " dx=" << floatText(p.dx) << " dy=" << floatText(p.dy) << ">";
        return s.str();
      });

  // ---- terrain analysis (analysis.cpp) ----
  constexpr const char* kAnalysisConventions = R"(
Conventions: azimuths in radians clockwise from north (+y), azimuth a looking along (sin a, cos a);
elevation angles in radians above the horizontal, negative where the terrain falls away; the observer
stands `height` above the surface at each point; terrain farther than max_distance (horizontal) is
ignored. Results follow the grid: row j = y, column i = x. window=(i0, j0, nx, ny) takes only the samples
i0 <= i < i0 + nx, j0 <= j < j0 + ny (a tile's own, the rest of the grid its halo: hfembree.dask), the
result of that shape. Computed on all cores with the GIL released.
Bad arguments raise ValueError naming them.)";
  m.def(
      "horizon",
      [](const PyHeightfield& h, py::object azimuths, py::object points, double height, double maxDistance,
         double accuracy, py::object window) {
        return hfe::python::horizon(h.hf(), azimuths, points, height, maxDistance, accuracy, window);
      },
      py::arg("hf"), py::arg("azimuths"), py::kw_only(), py::arg("points") = py::none(), py::arg("height") = 0.0,
      py::arg("max_distance") = std::numeric_limits<double>::infinity(), py::arg("accuracy") = 0.0,
      py::arg("window") = py::none(),
      (std::string(R"(The elevation angle of the terrain's horizon from each point in each azimuth, exact (the
maximum over every crossing of a grid line or cell diagonal along the azimuth, to float rounding), or with
accuracy > 0 (radians, at most 0.1; HORAYZON's 0.25 degrees is 0.00436) up to that much below it, never
above, and faster.

Returns float32 (ny, nx, len(azimuths)) from every sample, or (N, len(azimuths)) for points, an (N, 2)
array of x, y inside the grid. -pi/2 where no terrain lies within reach (looking out from the edge).)") +
       kAnalysisConventions)
          .c_str());
  m.def(
      "sky_view_factor",
      [](const PyHeightfield& h, py::object azimuths, const std::string& model, double height, double maxDistance,
         double accuracy, py::object window) {
        return hfe::python::skyViewFactor(h.hf(), azimuths, model, height, maxDistance, accuracy, window);
      },
      py::arg("hf"), py::arg("azimuths"), py::kw_only(), py::arg("model") = "slope-aware", py::arg("height") = 0.0,
      py::arg("max_distance") = std::numeric_limits<double>::infinity(), py::arg("accuracy") = 0.0,
      py::arg("window") = py::none(),
      (std::string(R"(The sky-view factor at every sample, float32 (ny, nx): the fraction of an isotropic sky's
irradiance that reaches the surface, 1 for an open flat plane, from the horizon in the given azimuths (each
weighted by half the gaps to its neighbours on the circle), each horizon as hfembree.horizon's with the same
accuracy.

model='slope-aware' (default): of the surface element tilted as the terrain (normal from central differences),
the sky cut by the horizon and by the element's own plane, (1/2pi) integral of n_z sin^2 Z + (n_x sin a +
n_y cos a)(Z - sin Z cos Z) over the azimuth a, Z the zenith angle of that limit (HORAYZON's; on a flat cell it
is the flat one). model='flat': of a horizontal element, (1/2pi) integral of cos^2(max(horizon, 0)).)") +
       kAnalysisConventions)
          .c_str());
  m.def(
      "sun_shadow",
      [](const PyHeightfield& h, py::object azimuth, py::object elevation, double height, double maxDistance,
         py::object window) { return hfe::python::sunShadow(h.hf(), azimuth, elevation, height, maxDistance, window); },
      py::arg("hf"), py::arg("azimuth"), py::arg("elevation"), py::kw_only(), py::arg("height") = 0.0,
      py::arg("max_distance") = std::numeric_limits<double>::infinity(), py::arg("window") = py::none(),
      (std::string(R"(Where the terrain hides the sun: bool (ny, nx), True where the horizon in the sun's azimuth
is above its elevation. azimuth and elevation: numbers, or 1-D arrays of equal length for a series of sun
positions (a day's), giving (N, ny, nx).)") +
       kAnalysisConventions)
          .c_str());

#ifdef HFE_PYTHON_WITH_IO
  m.attr("has_io") = true;
  m.def(
       "load",
       [](const std::filesystem::path& path, const std::string& voids, float voidFill, std::optional<float> spacing,
          std::optional<float> heightScale, std::optional<float> heightOffset, int channel) {
         const hfe::io::RasterOptions o = rasterOptions(voids, voidFill, spacing, heightScale, heightOffset, channel);
         py::gil_scoped_release release;
         return std::make_unique<PyHeightfield>(hfe::io::makeHeightfield(hfe::io::loadHeightGrid(path.string(), o)));
       },
       py::arg("path"), py::arg("voids") = "error", py::arg("void_fill") = 0.0f, py::arg("spacing") = py::none(),
       py::arg("height_scale") = py::none(), py::arg("height_offset") = py::none(), py::arg("channel") = 0,
       R"(A Heightfield from a terrain file, by extension: .pbrt (Shape "heightfield"), .hgt (SRTM), otherwise an
image (PNG, EXR, and through OpenImageIO TIFF, GeoTIFF, ...), with the file's placement (hfe::io's rules:
raster row 0 is north, +x east, +y north; SRTM in metres).

voids: 'error' (default), 'constant' (void_fill) or 'interpolate' for SRTM/int16 no-data (-32768).
spacing: dx = dy for rasters (default 1, SRTM metres). height_scale, height_offset: height = value *
scale + offset. channel: which channel of a multi-channel image. Options apply to rasters only.
A missing or malformed file raises hfembree.Error naming it.)")
      .def(
          "load_raw",
          [](const std::filesystem::path& path, uint32_t nx, uint32_t ny, std::optional<float> spacing,
             std::optional<float> heightScale, std::optional<float> heightOffset) {
            const hfe::io::RasterOptions o = rasterOptions("error", 0, spacing, heightScale, heightOffset, 0);
            py::gil_scoped_release release;
            return std::make_unique<PyHeightfield>(
                hfe::io::makeHeightfield(hfe::io::loadRawFloat32(path.string(), nx, ny, o)));
          },
          py::arg("path"), py::arg("nx"), py::arg("ny"), py::arg("spacing") = py::none(),
          py::arg("height_scale") = py::none(), py::arg("height_offset") = py::none(),
          "A Heightfield from raw little-endian float32 samples in raster order (row 0 north); the file size "
          "must be 4*nx*ny bytes.")
      .def("write_image", &writeImage, py::arg("path"), py::arg("pixels"),
           R"(Writes pixels as an image, the format by extension: .png (libpng), .exr (OpenEXR), others (.tif, ...)
through OpenImageIO.

pixels: (h, w) or (h, w, channels) with 1 to 4 channels; uint8, uint16, or float (written as float32).
Row 0 is the top of the image: for a map of a Heightfield (row j = y, south first) pass a[::-1] to put
north at the top. Raises hfembree.Error if the file cannot be written (and leaves no partial file).)");
#else
  m.attr("has_io") = false;
#endif
}
