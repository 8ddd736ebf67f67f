// RGB colour, the only spectral representation the tracer needs (pbrt-v2's default RGBSpectrum).
#pragma once

namespace hfe::render {

struct Rgb {
  float r = 0, g = 0, b = 0;
  Rgb() = default;
  constexpr Rgb(float r_, float g_, float b_) : r(r_), g(g_), b(b_) {}
  explicit constexpr Rgb(float v) : r(v), g(v), b(v) {}
  bool isBlack() const { return r == 0 && g == 0 && b == 0; }
  // pbrt's luminance weights, used where a colour texture is read as a float.
  float luminance() const { return 0.212671f * r + 0.715160f * g + 0.072169f * b; }
  Rgb& operator+=(Rgb o) {
    r += o.r;
    g += o.g;
    b += o.b;
    return *this;
  }
};

inline Rgb operator+(Rgb a, Rgb b) { return {a.r + b.r, a.g + b.g, a.b + b.b}; }
inline Rgb operator-(Rgb a, Rgb b) { return {a.r - b.r, a.g - b.g, a.b - b.b}; }
inline Rgb operator*(Rgb a, Rgb b) { return {a.r * b.r, a.g * b.g, a.b * b.b}; }
inline Rgb operator*(Rgb a, float s) { return {a.r * s, a.g * s, a.b * s}; }
inline Rgb operator*(float s, Rgb a) { return a * s; }
inline Rgb operator/(Rgb a, float s) { return a * (1.0f / s); }

}  // namespace hfe::render
