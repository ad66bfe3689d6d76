/**
 * @file afFusion.h
 * @brief The angiogram laid over its matched rendering: grey windows, the three fusion modes and
 * the stereo layouts (side by side, cross-eyed, red-cyan anaglyph).
 */
#pragma once

#include <string>
#include <vector>

namespace af
{
enum class FusionMode
{
  Blend = 0,          ///< w C + (1 - w A) g: the premultiplied rendering over the angiogram
  ColourChannels = 1, ///< red: the rendering's luminance; green, blue: the angiogram
  VesselsInColour = 2 ///< the rendering over black, the windowed vessels over it in a colour
};

enum class StereoLayout
{
  None = 0,
  SideBySide = 1, ///< left | right
  CrossEyed = 2,  ///< right | left
  Anaglyph = 3    ///< red: the left's luminance; green and blue: the right's
};

/// Grey levels 0..1 of `count` values: (v - level) / width + 0.5, clamped; width <= 0 takes the
/// window from the 1st to the 99th percentile of the finite values. Inverted: 1 - grey.
std::vector<float> WindowGrey(const float* values, std::size_t count, double level, double width,
                              bool invert);

/// A rendering placed on the angiogram's grid: premultiplied RGBA (4 per pixel) over pixels
/// [I0, I0 + Width) x [J0, J0 + Height); a one-component (additive) rendering is given as grey with
/// alpha = grey.
struct PlacedRendering
{
  std::vector<float> RGBA;
  int I0 = 0, J0 = 0, Width = 0, Height = 0;
};

/// One fused view, RGB (3 per pixel) over the angiogram's width x height pixels. `vessels` may be
/// empty unless the mode is VesselsInColour.
std::vector<float> FuseView(const std::vector<float>& angiogram, const std::vector<float>& vessels,
                            const PlacedRendering& rendering, int width, int height,
                            FusionMode mode, double weight, const double vesselColour[3]);

/// Two fused views (RGB, width x height each) in a stereo layout; `outWidth` is the result's
/// width (2 width side by side).
std::vector<float> CombineStereo(const std::vector<float>& left, const std::vector<float>& right,
                                 int width, int height, StereoLayout layout, int& outWidth);

/// Rec. 709 luminance of an RGB triple.
inline float Luminance(const float* rgb)
{
  return 0.2126f * rgb[0] + 0.7152f * rgb[1] + 0.0722f * rgb[2];
}
} // namespace af
