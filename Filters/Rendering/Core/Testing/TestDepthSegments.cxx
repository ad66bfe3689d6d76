// Depth segments of a shared rendering: every slice in one segment, nearest first, and segments
// balanced by what the last rendering's held (the march and the join of segments are tested
// against the whole ray in TestRayMarching.cxx).
#include "afDepthSegments.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace
{
/// Checks that the segments of `bounds` share out `slices` nearest first, each slice once;
/// returns their lengths.
std::vector<int> Lengths(int slices, const af::SegmentBounds& bounds)
{
  std::vector<int> lengths;
  int expectedLast = slices - 1;
  for (int part = 0; part + 1 < static_cast<int>(bounds.size()); ++part)
  {
    int first = 0, last = 0;
    af::SegmentSlices(slices, bounds, part, first, last);
    EXPECT_EQ(last, expectedLast) << slices << " slices, part " << part;
    expectedLast = first - 1;
    lengths.push_back(last - first + 1);
  }
  EXPECT_EQ(expectedLast, -1) << "every slice, down to slice 0";
  return lengths;
}

/// The samples each segment of `bounds` holds when the samples per unit depth are `density`.
std::vector<double> SamplesOf(const af::SegmentBounds& bounds, double (*density)(double))
{
  std::vector<double> samples;
  for (std::size_t r = 0; r + 1 < bounds.size(); ++r)
  {
    double sum = 0.0;
    const int steps = 2000;
    for (int i = 0; i < steps; ++i)
    {
      const double x = bounds[r] + (i + 0.5) / steps * (bounds[r + 1] - bounds[r]);
      sum += density(x) * (bounds[r + 1] - bounds[r]) / steps;
    }
    samples.push_back(sum);
  }
  return samples;
}
} // namespace

TEST(DepthSegments, EvenSegmentsShareOutEverySliceOnceNearestFirst)
{
  for (int slices : { 1, 2, 7, 100, 331 })
  {
    for (int parts : { 1, 2, 3, 8 })
    {
      const std::vector<int> lengths = Lengths(slices, af::EvenSegments(parts));
      EXPECT_LE(*std::max_element(lengths.begin(), lengths.end()) -
                  *std::min_element(lengths.begin(), lengths.end()),
                1)
        << "as evenly as " << slices << " slices divide into " << parts;
    }
  }
  int first = 0, last = 0;
  af::SegmentSlices(10, af::EvenSegments(3), 3, first, last);
  EXPECT_GT(first, last) << "a part beyond the parts marches nothing";
}

TEST(DepthSegments, BalancingGivesEverySegmentTheSameSamples)
{
  // The samples crowd towards the front (a head nearer the camera in its box): even segments
  // give the first far more, and a few renderings of the same view balance them.
  const auto density = [](double x) { return std::exp(-3.0 * x) + 0.05; };
  for (int parts : { 2, 3, 5 })
  {
    af::SegmentBounds bounds = af::EvenSegments(parts);
    std::vector<double> samples = SamplesOf(bounds, density);
    const auto spread = [](const std::vector<double>& s)
    { return *std::max_element(s.begin(), s.end()) / *std::min_element(s.begin(), s.end()); };
    EXPECT_GT(spread(samples), 2.0) << parts << " parts";
    for (int frame = 0; frame < 8; ++frame)
    {
      bounds = af::BalanceSegments(bounds, samples);
      samples = SamplesOf(bounds, density);
      Lengths(331, bounds);
    }
    EXPECT_LT(spread(samples), 1.02) << parts << " parts";
  }
}

TEST(DepthSegments, BalancingKeepsEverySegmentAndIgnoresWhatSaysNothing)
{
  // All samples in the first segment: the others keep at least 2 % of the depth each.
  const af::SegmentBounds even = af::EvenSegments(4);
  af::SegmentBounds bounds = even;
  for (int frame = 0; frame < 20; ++frame)
  {
    bounds = af::BalanceSegments(bounds, { 100.0, 0.0, 0.0, 0.0 });
  }
  for (std::size_t r = 0; r + 1 < bounds.size(); ++r)
  {
    EXPECT_GE(bounds[r + 1] - bounds[r], 0.02 - 1e-12);
  }
  EXPECT_EQ(bounds.front(), 0.0);
  EXPECT_EQ(bounds.back(), 1.0);
  // No samples, a NaN, a negative count or the wrong number of segments: unchanged.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const std::vector<double>& samples : std::vector<std::vector<double>>{
         { 0, 0, 0, 0 }, { 1, nan, 1, 1 }, { 1, -1, 1, 1 }, { 1, 1 } })
  {
    EXPECT_EQ(af::BalanceSegments(even, samples), even);
  }
}

TEST(DepthSegments, JoiningIsOverInDepthOrderAndTheSumForOneComponent)
{
  // Two premultiplied pixels: half-opaque red in front of opaque blue; and Additive's sums.
  const float nearer[8] = { 0.5f, 0, 0, 0.5f, 0, 0, 0, 0 };
  const float farther[8] = { 0, 0, 1, 1, 0, 0.25f, 0, 0.25f };
  float out[8];
  af::CompositeSegments({ nearer, farther }, 4, 2, out);
  const float expected[8] = { 0.5f, 0, 0.5f, 1, 0, 0.25f, 0, 0.25f };
  for (int i = 0; i < 8; ++i)
  {
    EXPECT_FLOAT_EQ(out[i], expected[i]) << i;
  }
  af::CompositeSegments({ farther, nearer }, 4, 2, out);
  EXPECT_FLOAT_EQ(out[2], 1.0f) << "the opaque blue in front hides the red";
  EXPECT_FLOAT_EQ(out[0], 0.0f);
  const float a[3] = { 1, 2, 3 }, b[3] = { 10, 20, 30 }, c[3] = { 100, 200, 300 };
  af::CompositeSegments({ a, b, c }, 1, 3, out);
  EXPECT_FLOAT_EQ(out[0], 111.0f);
  EXPECT_FLOAT_EQ(out[2], 333.0f);
}
