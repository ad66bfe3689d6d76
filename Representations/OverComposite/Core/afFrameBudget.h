/**
 * @file afFrameBudget.h
 * @brief How an interactive frame of the "Over Composite" representation is sampled to fit a frame
 * budget, and how the frames' measured times correct that choice: ParaView's still/interactive
 * convention (still renders full quality, interactive ones coarse enough to keep up).
 *
 * The rays' cost is about proportional to their samples: s^2 fewer rays at pixel step s, f times
 * fewer slices at f times their spacing. A frame's rays get the budget less ParaView's drawing and
 * less what does not scale with them, at least a quarter of it; the frame takes the finest pixel
 * step that fits with slices up to MaximumSliceFactor times as far apart, then the slice factor
 * that just fits. A pressure (the last frames' time over the budget, a square-root step at a
 * time) corrects what the model misses. The first frame of a drag has only still frames' timing:
 * it scales their time by what a coarse frame's rays cost per sample against a still frame's (the
 * ratio the last drag ended with), and aims at FirstFrameShare of its share.
 */
#pragma once

namespace af
{
/// What the frames so far say (seconds), and what the choice keeps between frames.
struct FrameBudget
{
  static constexpr double MaximumSliceFactor = 2.0;
  static constexpr double FirstFrameShare = 0.9;
  /// Before anything was measured: sixteen times fewer samples than a still frame.
  static constexpr double UnmeasuredReduction = 16.0;

  double FullFrameSeconds = 0.0;  ///< the last fused frame's rays scaled to every ray and slice
  double StillFullFrameSeconds = 0.0; ///< the same, of the last still frame
  double FixedFrameSeconds = 0.0; ///< the rest of the last fused frame's own time
  double OwnFrameSeconds = 0.0;   ///< the last fused frame's whole time inside the renderer
  /// The correction from the interactive frames' times; it starts where drags of the head CT at
  /// 512 x 512 settled (1.4 to 1.6).
  double Pressure = 1.5;
  /// A coarse frame's rays' cost per sample over a still frame's (1.4 to 2.2 measured on the head
  /// CT): the last interactive frame's FullFrameSeconds over the still frame's before its drag.
  double CoarseCostRatio = 1.5;
};

/// An interactive frame's sampling.
struct FrameSampling
{
  int PixelStep = 1;
  double SliceFactor = 1.0;
};

/// The sampling of an interactive frame under `budgetSeconds`: `drawSeconds` is the renderer's
/// last whole render (ours inside it included), `minimumStep` the representation's own pixel step
/// (at least 1), `firstOfDrag` whether the last frame was a still one. Pixel steps stay within
/// [minimumStep, 16].
FrameSampling ChooseFrameSampling(const FrameBudget& b, double budgetSeconds, double drawSeconds,
                                  int minimumStep, bool firstOfDrag);

/// After an interactive frame that took `frameSeconds` (its whole time as the user waits for it):
/// the pressure's square-root step towards the budget, within [0.25, 8].
void CorrectPressure(FrameBudget& b, double frameSeconds, double budgetSeconds);

/// After a fused frame at `pixelStep` and `sliceFactor` whose rays took `raysSeconds` of its own
/// `ownSeconds`: the costs the next choice reads (an interactive frame also updates
/// CoarseCostRatio, within [1, 4]).
void RecordFrame(FrameBudget& b, int pixelStep, double sliceFactor, double raysSeconds,
                 double ownSeconds, bool interactive);
} // namespace af
