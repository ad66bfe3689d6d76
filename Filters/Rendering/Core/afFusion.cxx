#include "afFusion.h"

#include <algorithm>
#include <cmath>

namespace af
{
std::vector<float> WindowGrey(const float* values, std::size_t count, double level, double width,
                              bool invert)
{
  if (!(width > 0))
  {
    std::vector<float> finite;
    finite.reserve(count);
    for (std::size_t i = 0; i < count; ++i)
    {
      if (std::isfinite(values[i]))
      {
        finite.push_back(values[i]);
      }
    }
    if (finite.empty())
    {
      return std::vector<float>(count, 0.0f);
    }
    const auto at = [&](double q)
    {
      auto it = finite.begin() + static_cast<std::ptrdiff_t>(q * (finite.size() - 1));
      std::nth_element(finite.begin(), it, finite.end());
      return static_cast<double>(*it);
    };
    const double lo = at(0.01), hi = at(0.99);
    width = hi > lo ? hi - lo : 1.0;
    level = 0.5 * (lo + hi);
  }
  std::vector<float> grey(count);
  for (std::size_t i = 0; i < count; ++i)
  {
    const double g = std::isfinite(values[i]) ? std::clamp((values[i] - level) / width + 0.5, 0.0, 1.0) : 0.0;
    grey[i] = static_cast<float>(invert ? 1.0 - g : g);
  }
  return grey;
}

std::vector<float> FuseView(const std::vector<float>& angiogram, const std::vector<float>& vessels,
                            const PlacedRendering& rendering, int width, int height,
                            FusionMode mode, double weight, const double vesselColour[3])
{
  std::vector<float> out(3 * static_cast<std::size_t>(width) * height, 0.0f);
  for (int v = 0; v < height; ++v)
  {
    for (int u = 0; u < width; ++u)
    {
      const std::size_t p = static_cast<std::size_t>(v) * width + u;
      float C[3] = { 0, 0, 0 }, A = 0;
      const int ru = u - rendering.I0, rv = v - rendering.J0;
      if (ru >= 0 && rv >= 0 && ru < rendering.Width && rv < rendering.Height)
      {
        const float* r = &rendering.RGBA[4 * (static_cast<std::size_t>(rv) * rendering.Width + ru)];
        C[0] = r[0];
        C[1] = r[1];
        C[2] = r[2];
        A = r[3];
      }
      const float g = angiogram[p];
      float* o = &out[3 * p];
      switch (mode)
      {
        case FusionMode::Blend:
          for (int c = 0; c < 3; ++c)
          {
            o[c] = static_cast<float>(weight * C[c] + (1.0 - weight * A) * g);
          }
          break;
        case FusionMode::ColourChannels:
          o[0] = Luminance(C);
          o[1] = o[2] = g;
          break;
        case FusionMode::VesselsInColour:
        {
          const float s = vessels.empty() ? 0.0f : vessels[p];
          for (int c = 0; c < 3; ++c)
          {
            o[c] = static_cast<float>((1.0 - s) * C[c] + s * vesselColour[c]);
          }
          break;
        }
      }
      for (int c = 0; c < 3; ++c)
      {
        o[c] = std::clamp(o[c], 0.0f, 1.0f);
      }
    }
  }
  return out;
}

std::vector<float> CombineStereo(const std::vector<float>& left, const std::vector<float>& right,
                                 int width, int height, StereoLayout layout, int& outWidth)
{
  if (layout == StereoLayout::None)
  {
    outWidth = width;
    return left;
  }
  if (layout == StereoLayout::Anaglyph)
  {
    outWidth = width;
    std::vector<float> out(left.size());
    for (std::size_t p = 0; p < left.size() / 3; ++p)
    {
      out[3 * p] = Luminance(&left[3 * p]);
      out[3 * p + 1] = out[3 * p + 2] = Luminance(&right[3 * p]);
    }
    return out;
  }
  outWidth = 2 * width;
  const std::vector<float>& first = layout == StereoLayout::SideBySide ? left : right;
  const std::vector<float>& second = layout == StereoLayout::SideBySide ? right : left;
  std::vector<float> out(2 * left.size());
  for (int v = 0; v < height; ++v)
  {
    const std::size_t row = 3 * static_cast<std::size_t>(v) * width;
    std::copy(first.begin() + row, first.begin() + row + 3 * width, out.begin() + 2 * row);
    std::copy(second.begin() + row, second.begin() + row + 3 * width, out.begin() + 2 * row + 3 * width);
  }
  return out;
}
} // namespace af
