#include "afFrameBudget.h"

#include <algorithm>
#include <cmath>

namespace af
{
FrameSampling ChooseFrameSampling(const FrameBudget& b, double budgetSeconds, double drawSeconds,
                                  int minimumStep, bool firstOfDrag)
{
  // The rays get the budget less ParaView's own drawing (the last render's time less ours inside
  // it) and less what does not scale with them (spreading them onto every pixel, the texels), at
  // least a quarter of it.
  const double draw = std::max(0.0, drawSeconds - b.OwnFrameSeconds);
  const double ours = std::max(0.25 * budgetSeconds, budgetSeconds - draw - b.FixedFrameSeconds);
  const double full = b.FullFrameSeconds *
    (firstOfDrag ? b.CoarseCostRatio / FrameBudget::FirstFrameShare : 1.0);
  const double reduction =
    b.FullFrameSeconds > 0 ? b.Pressure * full / ours : FrameBudget::UnmeasuredReduction;
  // The finest step that meets the budget with slices up to twice as far apart (the pixel step
  // blurs the whole image, coarser slices only its finest depth detail); then the slice factor
  // that just meets it.
  const double fMax = FrameBudget::MaximumSliceFactor;
  const int step = static_cast<int>(std::ceil(std::sqrt(reduction / fMax) - 1e-9));
  FrameSampling sampling;
  sampling.PixelStep = std::clamp(std::max(step, minimumStep), 1, 16);
  const double s = sampling.PixelStep;
  sampling.SliceFactor = std::clamp(reduction / (s * s), 1.0, fMax);
  return sampling;
}

void CorrectPressure(FrameBudget& b, double frameSeconds, double budgetSeconds)
{
  b.Pressure = std::clamp(b.Pressure * std::sqrt(frameSeconds / budgetSeconds), 0.25, 8.0);
}

void RecordFrame(FrameBudget& b, int pixelStep, double sliceFactor, double raysSeconds,
                 double ownSeconds, bool interactive)
{
  // What the frame would have cost with every pixel's ray and every slice (the time scales with
  // 1 / s^2 and 1 / f).
  const double s = pixelStep;
  const double rays = std::min(ownSeconds, raysSeconds);
  const double full = rays * s * s * sliceFactor;
  if (!interactive)
  {
    b.StillFullFrameSeconds = full;
  }
  else if (b.StillFullFrameSeconds > 0)
  {
    b.CoarseCostRatio = std::clamp(full / b.StillFullFrameSeconds, 1.0, 4.0);
  }
  b.FullFrameSeconds = full;
  b.FixedFrameSeconds = ownSeconds - rays;
  b.OwnFrameSeconds = ownSeconds;
}
} // namespace af
