// Samples with no value (NaN, where the warp read a NaN voxel) in every compositing mode: the over
// modes take the table's lowest entry, a radiograph leaves them out, and no mode indexes a table
// with them.
#include "PyramidScenes.h"
#include "afOverCompositing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

using namespace aftest;

TEST(OverCompositing, SamplesWithNoValueTakeTheLowestEntryInEveryMode)
{
  // A NaN sample (a NaN voxel warped) names no table entry by itself: the classification must not
  // index the table with it. It takes the lowest entry, as the plain kernel's does, in every mode;
  // where only the classification reads it, the image is the one with the lowest value there.
  af::GridGeometry g;
  const std::vector<float> voxels = RandomCube(17, g);
  const Scene s = Pyramid(voxels, g, AlongZ(100.0, 4.0));
  std::vector<float> holes = s.Samples, lowest = s.Samples;
  for (std::size_t n = 0; n < holes.size(); n += 37)
  {
    holes[n] = std::numeric_limits<float>::quiet_NaN();
    lowest[n] = -50.0f; // below the table: its lowest entry too
  }
  af::CompositeParams p;
  p.Table = WhiteTable({ 0.3f, 0.02f, 0.1f, 0.05f });
  p.Table.Opacity[0] = 0.3f; // the lowest entry is visible: taking it shows
  for (const bool preintegrated : { false, true })
  {
    p.Preintegrated = preintegrated;
    const std::vector<float> a = Render(holes, s.Pyramid, p), b = Render(lowest, s.Pyramid, p);
    double worst = 0.0;
    for (std::size_t n = 0; n < a.size(); ++n)
    {
      worst = std::max(worst, static_cast<double>(std::abs(a[n] - b[n])));
    }
    EXPECT_LT(worst, 1e-6) << (preintegrated ? "pre-integrated" : "by the slices");
  }
  p.Preintegrated = false;
  // A radiograph leaves them out: as if they held -AdditiveOffset (adding nothing).
  p.Mode = af::CompositeMode::Additive;
  p.AdditiveOffset = 1000.0;
  std::vector<float> nothing = s.Samples;
  for (std::size_t n = 0; n < nothing.size(); n += 37)
  {
    nothing[n] = -1000.0f;
  }
  const std::vector<float> radiograph = Render(holes, s.Pyramid, p), expected = Render(nothing, s.Pyramid, p);
  double worst = 0.0, peak = 0.0;
  for (std::size_t n = 0; n < radiograph.size(); ++n)
  {
    worst = std::max(worst, static_cast<double>(std::abs(radiograph[n] - expected[n])));
    peak = std::max(peak, static_cast<double>(expected[n]));
  }
  EXPECT_GT(peak, 1e3);
  EXPECT_LT(worst, 1e-6 * peak);
  p.Mode = af::CompositeMode::ColourOpacity;
  // The gradient modes read the NaN's neighbours too (their gradient has no direction): finite
  // images, every pixel composited.
  for (const af::CompositeMode mode : { af::CompositeMode::Shaded, af::CompositeMode::Gradient })
  {
    p.Mode = mode;
    const std::vector<float> image = Render(holes, s.Pyramid, p);
    EXPECT_TRUE(std::all_of(image.begin(), image.end(), [](float v) { return std::isfinite(v); }))
      << af::CompositeModeName(mode);
    EXPECT_GT(*std::max_element(image.begin(), image.end()), 0.1f);
  }
}
