// The interactive frames' sampling (afFrameBudget.h) against the cost model worked by hand: the
// samples a frame may take, the finest pixel step with slices up to twice as far apart, the slice
// factor that then fits; the first frame of a drag made coarser by what coarse rays cost; the
// pressure's square-root step; and the costs a frame leaves for the next choice.
#include "afFrameBudget.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
af::FrameBudget Measured()
{
  af::FrameBudget b;
  b.FullFrameSeconds = 0.100;  // every ray and slice: 100 ms
  b.StillFullFrameSeconds = 0.100;
  b.FixedFrameSeconds = 0.002;
  b.OwnFrameSeconds = 0.030;
  b.Pressure = 1.0;
  b.CoarseCostRatio = 1.6;
  return b;
}
} // namespace

TEST(FrameBudget, TheFinestStepThatFitsWithSlicesUpToTwiceApartThenTheSliceFactor)
{
  const af::FrameBudget b = Measured();
  // 50 ms budget, the last render 40 ms of which 30 ours: ParaView drew 10 ms; the rays get
  // 50 - 10 - 2 = 38 ms, a reduction of 100 / 38 = 2.63: step ceil(sqrt(2.63 / 2)) = 2, then
  // slices 2.63 / 4 -> 1 (no coarser slices needed).
  af::FrameSampling s = af::ChooseFrameSampling(b, 0.050, 0.040, 1, false);
  EXPECT_EQ(s.PixelStep, 2);
  EXPECT_DOUBLE_EQ(s.SliceFactor, 1.0);
  // Four times the cost: reduction 10.5, step ceil(sqrt(5.26)) = 3, slices 10.5 / 9 = 1.17.
  af::FrameBudget slow = b;
  slow.FullFrameSeconds = 0.400;
  s = af::ChooseFrameSampling(slow, 0.050, 0.040, 1, false);
  EXPECT_EQ(s.PixelStep, 3);
  EXPECT_NEAR(s.SliceFactor, 0.400 / 0.038 / 9.0, 1e-12);
  // The representation's own step is the finest, 16 the coarsest.
  EXPECT_EQ(af::ChooseFrameSampling(b, 0.050, 0.040, 5, false).PixelStep, 5);
  slow.FullFrameSeconds = 1e3;
  s = af::ChooseFrameSampling(slow, 0.050, 0.040, 1, false);
  EXPECT_EQ(s.PixelStep, 16);
  EXPECT_DOUBLE_EQ(s.SliceFactor, 2.0);
  // Drawing that takes the whole budget leaves the rays a quarter of it.
  s = af::ChooseFrameSampling(b, 0.050, 0.200, 1, false);
  const double reduction = 0.100 / (0.25 * 0.050);
  EXPECT_EQ(s.PixelStep, static_cast<int>(std::ceil(std::sqrt(reduction / 2.0))));
}

TEST(FrameBudget, BeforeAnythingIsMeasuredAFrameTakesSixteenTimesFewerSamples)
{
  const af::FrameSampling s = af::ChooseFrameSampling(af::FrameBudget(), 0.050, 0.0, 1, false);
  EXPECT_EQ(s.PixelStep, 3); // ceil(sqrt(16 / 2))
  EXPECT_NEAR(s.SliceFactor, 16.0 / 9.0, 1e-12);
}

TEST(FrameBudget, TheFirstFrameOfADragCountsWhatCoarseRaysCostAndKeepsAMargin)
{
  af::FrameBudget b = Measured();
  b.FullFrameSeconds = 0.200;
  // A drag frame: reduction 200 / 38 = 5.26, step 2, slices 1.32; the first frame of a drag:
  // 5.26 x 1.6 / 0.9 = 9.36, step 3, slices 1.04.
  const af::FrameSampling drag = af::ChooseFrameSampling(b, 0.050, 0.040, 1, false);
  const af::FrameSampling first = af::ChooseFrameSampling(b, 0.050, 0.040, 1, true);
  EXPECT_EQ(drag.PixelStep, 2);
  EXPECT_NEAR(drag.SliceFactor, 0.200 / 0.038 / 4.0, 1e-12);
  EXPECT_EQ(first.PixelStep, 3);
  EXPECT_NEAR(first.SliceFactor, 0.200 / 0.038 * 1.6 / 0.9 / 9.0, 1e-12);
}

TEST(FrameBudget, ThePressureStepsBySquareRootsWithinItsBounds)
{
  af::FrameBudget b;
  b.Pressure = 1.0;
  af::CorrectPressure(b, 0.080, 0.050);
  EXPECT_NEAR(b.Pressure, std::sqrt(1.6), 1e-12);
  af::CorrectPressure(b, 0.050, 0.050);
  EXPECT_NEAR(b.Pressure, std::sqrt(1.6), 1e-12); // on budget: unchanged
  for (int i = 0; i < 40; ++i)
  {
    af::CorrectPressure(b, 5.0, 0.050);
  }
  EXPECT_DOUBLE_EQ(b.Pressure, 8.0);
  for (int i = 0; i < 40; ++i)
  {
    af::CorrectPressure(b, 0.0001, 0.050);
  }
  EXPECT_DOUBLE_EQ(b.Pressure, 0.25);
}

TEST(FrameBudget, AFrameLeavesItsCostsAndAnInteractiveOneTheCoarseCostRatio)
{
  af::FrameBudget b;
  // A still frame at step 1: 80 ms of rays in 84 ms.
  af::RecordFrame(b, 1, 1.0, 0.080, 0.084, false);
  EXPECT_DOUBLE_EQ(b.FullFrameSeconds, 0.080);
  EXPECT_DOUBLE_EQ(b.StillFullFrameSeconds, 0.080);
  EXPECT_NEAR(b.FixedFrameSeconds, 0.004, 1e-15);
  EXPECT_DOUBLE_EQ(b.OwnFrameSeconds, 0.084);
  EXPECT_DOUBLE_EQ(b.CoarseCostRatio, 1.5); // still frames leave it
  // An interactive frame at step 2 and slices 1.25 apart: 26 ms of rays stand for
  // 26 x 4 x 1.25 = 130 ms, 1.625 times the still frame's.
  af::RecordFrame(b, 2, 1.25, 0.026, 0.027, true);
  EXPECT_NEAR(b.FullFrameSeconds, 0.130, 1e-15);
  EXPECT_DOUBLE_EQ(b.StillFullFrameSeconds, 0.080);
  EXPECT_NEAR(b.CoarseCostRatio, 1.625, 1e-12);
  // Rays timed longer than the frame count as the frame; the ratio stays within [1, 4].
  af::RecordFrame(b, 4, 2.0, 0.5, 0.05, true);
  EXPECT_NEAR(b.FullFrameSeconds, 0.05 * 32, 1e-12);
  EXPECT_DOUBLE_EQ(b.FixedFrameSeconds, 0.0);
  EXPECT_DOUBLE_EQ(b.CoarseCostRatio, 4.0);
}
