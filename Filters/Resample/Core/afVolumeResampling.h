/**
 * @file afVolumeResampling.h
 * @brief Plans and runs gantry-tilt correction and isotropic resampling on a volume grid (LPS mm).
 *
 * Gantry-tilt correction (thesis 4.3.1, "correction of skew"): with row and column directions r
 * and c (unit, orthogonal), normal n = r x c and slice step s, a point of slice k at in-plane index
 * (i, j) lies at origin + i dr r + j dc c + k s. On the rectilinear grid with axes (r, c, n) and
 * slice spacing h = s . n, the same slice holds the point at index (i - k (s . r) / dr,
 * j - k (s . c) / dc): each slice is shifted in its own plane, and only in-plane interpolation is
 * needed. A zero tilt is a copy.
 *
 * Isotropic resampling (cell convention: voxel i covers [i - 1/2, i + 1/2] spacings): each axis of
 * n samples of spacing d, length n d, gets n' = max(1, round(n d / h)) cubic voxels of size h
 * centred on the same centre, so the physical extent is kept to within h / 2 at each end (exactly
 * when n d is a multiple of h).
 */
#pragma once

#include "afGridGeometry.h"
#include "afResample.h"

#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace af
{
enum class TiltExtent
{
  KeepGrid = 0,   ///< the input's in-plane grid; uncovered samples get the fill value
  CropToData = 1, ///< only the region every slice covers
  PadToData = 2   ///< the region any slice covers; nothing is lost
};

struct TiltCorrectionPlan
{
  GridGeometry Output;
  double TiltDegrees = 0.0;
  Vec3 Step = Vec3::Zero();        ///< the slice step used, mm
  double OffsetI = 0, OffsetJ = 0; ///< input index of output (0, 0) in slice 0
  double ShiftI = 0, ShiftJ = 0;   ///< change of that input index per slice
  bool Identity = false;           ///< nothing to shift: the output is the input
};

/// The step comes from the input grid (its third direction column times its third spacing), or,
/// with userTilt, from tiltDegrees about the row (axis 0) or column (axis 1) axis with the input's
/// third spacing as the table step. Fails when rows and columns are not orthogonal or the step
/// lies in the slice plane.
bool PlanTiltCorrection(const GridGeometry& input, bool userTilt, double tiltDegrees, int axis,
                        TiltExtent extent, TiltCorrectionPlan& plan, std::string& error);

/// Shift slices [kBegin, kEnd) of `input` into `output` (both x fastest). Samples whose input
/// position falls outside the input slice get `fill`.
void CorrectTiltSlices(const float* input, const GridGeometry& inputGrid,
                       const TiltCorrectionPlan& plan, Kernel kernel, float fill, int kBegin,
                       int kEnd, float* output);

/// The output samples `extent` (index ranges of plan.Output, inclusive) of slices [kBegin, kEnd)
/// within it: `input` holds the input's slices from extent[4] on (each output slice comes from the
/// input slice of the same index, read whole), `output` the piece (x fastest, from extent[4]).
/// Each sample equals CorrectTiltSlices's, bit for bit (a piece of ParaView's on one MPI rank).
void CorrectTiltPiece(const float* input, const GridGeometry& inputGrid,
                      const TiltCorrectionPlan& plan, Kernel kernel, float fill,
                      const int extent[6], int kBegin, int kEnd, float* output);

struct IsotropicPlan
{
  GridGeometry Output;
  std::array<double, 3> Start{ 0, 0, 0 }; ///< input index of output sample 0, per axis
  std::array<double, 3> Step{ 1, 1, 1 };  ///< input index step per output sample, per axis
};

/// voxelSize 0 means the smallest input spacing. Fails on a sheared or non-orthonormal direction
/// ("correct the gantry tilt first"), a non-positive or non-finite size, or an output over 2^31
/// voxels.
bool PlanIsotropicResample(const GridGeometry& input, double voxelSize, IsotropicPlan& plan,
                           std::string& error);

/// One 1D pass of an isotropic resampling: along `Axis`, after the B-spline prefilter along it
/// when `Prefilter`.
struct IsotropicPass
{
  int Axis = 0;
  bool Prefilter = false;
  AxisWeights Weights;
};

/// What one piece of an isotropic resampling (an extent of the output, as ParaView asks of an MPI
/// rank) reads and does: the input samples `Input` (index ranges per axis, inclusive, 0 at the
/// input's first sample) and the passes, x before y before z, over the axes that move. The
/// values equal the whole resampling's at the same samples, bit for bit.
struct IsotropicPiece
{
  std::array<int, 6> Input{ 0, -1, 0, -1, 0, -1 };
  std::array<int, 6> Output{ 0, -1, 0, -1, 0, -1 };
  std::vector<IsotropicPass> Passes;

  bool Empty() const
  {
    return Output[1] < Output[0] || Output[3] < Output[2] || Output[5] < Output[4];
  }
  /// Samples along each axis of the input part and of the output piece.
  std::array<int, 3> InputDimensions() const;
  std::array<int, 3> OutputDimensions() const;
  /// Whether an input holding the samples `inputExtent` holds all that the piece reads.
  bool ReadsWithin(const int inputExtent[6]) const;
};

/// The piece of `plan` (of an input of `inputDimensions`) that computes the output samples
/// `outputExtent` (index ranges, inclusive; clamped to the output's grid). The B-spline
/// prefilter runs along whole lines, so along an axis it prefilters the whole input is read.
IsotropicPiece PlanIsotropicPiece(const IsotropicPlan& plan, const int inputDimensions[3],
                                  Kernel kernel, bool antialias, const int outputExtent[6]);

/// Run work(begin, end) over [0, items), reporting progress from progressStart to progressEnd;
/// false when the user aborted.
using PassRunner = std::function<bool(std::size_t items, double progressStart, double progressEnd,
                                      const std::function<void(std::size_t, std::size_t)>& work)>;

/// Resample a piece: `input` holds the input samples `inputExtent` (index ranges per axis,
/// inclusive, x fastest), which contain piece.Input; `output` receives piece.Output. Samples
/// beyond piece.Input are carried along (the whole input, read in place, on one process).
/// Working volumes: one per pass but the last, which writes `output`. False when the input does
/// not hold piece.Input (ReadsWithin), or when `run` reports an abort (the output is then
/// incomplete).
bool ResampleIsotropicPiece(const float* input, const int inputExtent[6],
                            const IsotropicPiece& piece, float* output, const PassRunner& run);
} // namespace af
