#include "afVolumeResampling.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <vector>

namespace af
{
bool PlanTiltCorrection(const GridGeometry& in, bool userTilt, double tiltDegrees, int axis,
                        TiltExtent extent, TiltCorrectionPlan& plan, std::string& error)
{
  const Vec3 r = in.Direction.col(0).normalized();
  const Vec3 c = in.Direction.col(1).normalized();
  if (std::abs(r.dot(c)) > 1e-6)
  {
    error = "the input's row and column directions are not orthogonal; only the slice stacking may "
            "be sheared";
    return false;
  }
  const Vec3 n = r.cross(c);
  Vec3 s = in.Direction.col(2).normalized() * in.Spacing[2];
  if (userTilt)
  {
    if (!std::isfinite(tiltDegrees) || std::abs(tiltDegrees) >= 80.0)
    {
      error = "TiltAngle must be finite and within -80..80 degrees";
      return false;
    }
    if (axis != 0 && axis != 1)
    {
      error = "TiltAxis must be 0 (about the row axis) or 1 (about the column axis)";
      return false;
    }
    // About the row axis the step leans towards the columns' direction, and vice versa.
    const Vec3 lean = axis == 0 ? c : r;
    s =
      in.Spacing[2] * (std::cos(Radians(tiltDegrees)) * n + std::sin(Radians(tiltDegrees)) * lean);
  }
  const double h = s.dot(n);
  if (!(h > 1e-6 * s.norm()))
  {
    error = "the slice step does not leave the slice plane (or runs against the normal); the "
            "volume cannot be a stack of slices";
    return false;
  }
  plan = TiltCorrectionPlan();
  plan.Step = s;
  plan.TiltDegrees = Degrees(std::atan2(s.cross(n).norm(), h));
  plan.ShiftI = s.dot(r) / in.Spacing[0];
  plan.ShiftJ = s.dot(c) / in.Spacing[1];
  const int nk = in.Dimensions[2];
  // The in-plane index range of the data, over all slices, for the output's extent.
  const double lastI = plan.ShiftI * (nk - 1), lastJ = plan.ShiftJ * (nk - 1);
  int dims[2] = { in.Dimensions[0], in.Dimensions[1] };
  double first[2] = { 0.0, 0.0 };
  const double shift[2] = { lastI, lastJ };
  for (int a = 0; a < 2; ++a)
  {
    const double lo = std::min(0.0, shift[a]), hi = std::max(0.0, shift[a]);
    if (extent == TiltExtent::PadToData)
    {
      first[a] = std::floor(lo + 1e-9);
      dims[a] = in.Dimensions[a] + static_cast<int>(std::ceil(hi - 1e-9) - first[a]);
    }
    else if (extent == TiltExtent::CropToData)
    {
      first[a] = std::ceil(hi - 1e-9);
      dims[a] = in.Dimensions[a] - static_cast<int>(first[a] - std::floor(lo + 1e-9));
      if (dims[a] < 1)
      {
        error = "the slices of this tilt do not overlap in the plane; use KeepGrid or PadToData";
        return false;
      }
    }
  }
  plan.OffsetI = first[0];
  plan.OffsetJ = first[1];
  plan.Identity = std::abs(plan.ShiftI) < 1e-12 && std::abs(plan.ShiftJ) < 1e-12 && first[0] == 0 &&
    first[1] == 0 && (in.Direction.col(2) - n).norm() < 1e-12;
  plan.Output.Dimensions = { dims[0], dims[1], nk };
  plan.Output.Spacing = Vec3(in.Spacing[0], in.Spacing[1], h);
  plan.Output.Direction.col(0) = r;
  plan.Output.Direction.col(1) = c;
  plan.Output.Direction.col(2) = n;
  plan.Output.Origin = in.Origin + first[0] * in.Spacing[0] * r + first[1] * in.Spacing[1] * c;
  return true;
}

void CorrectTiltSlices(const float* input, const GridGeometry& in, const TiltCorrectionPlan& plan,
                       Kernel kernel, float fill, int kBegin, int kEnd, float* output)
{
  const int all[6] = { 0, plan.Output.Dimensions[0] - 1, 0, plan.Output.Dimensions[1] - 1,
                       0, plan.Output.Dimensions[2] - 1 };
  CorrectTiltPiece(input, in, plan, kernel, fill, all, kBegin, kEnd, output);
}

namespace
{
// Weights of output samples [first, last] of an axis's weights (the buffer they read unchanged).
AxisWeights Samples(const AxisWeights& all, int first, int last)
{
  AxisWeights w;
  w.TapsPerSample = all.TapsPerSample;
  w.Identity = all.Identity;
  w.First.assign(all.First.begin() + first, all.First.begin() + last + 1);
  w.Weights.assign(all.Weights.begin() + static_cast<std::ptrdiff_t>(first) * all.TapsPerSample,
                   all.Weights.begin() + static_cast<std::ptrdiff_t>(last + 1) * all.TapsPerSample);
  return w;
}
} // namespace

void CorrectTiltPiece(const float* input, const GridGeometry& in, const TiltCorrectionPlan& plan,
                      Kernel kernel, float fill, const int extent[6], int kBegin, int kEnd,
                      float* output)
{
  const int nx = in.Dimensions[0], ny = in.Dimensions[1];
  const int x0 = extent[0], y0 = extent[2], px = extent[1] - x0 + 1, py = extent[3] - y0 + 1;
  const std::size_t inSlice = static_cast<std::size_t>(nx) * ny;
  const std::size_t outSlice = static_cast<std::size_t>(px) * py;
  std::vector<float> work(inSlice), rows(static_cast<std::size_t>(px) * ny);
  for (int k = kBegin; k < kEnd; ++k)
  {
    const float* slice = input + inSlice * (k - extent[4]);
    float* out = output + outSlice * (k - extent[4]);
    if (plan.Identity)
    {
      for (int j = 0; j < py; ++j)
      {
        const float* row = slice + x0 + static_cast<std::size_t>(nx) * (y0 + j);
        std::copy(row, row + px, out + static_cast<std::size_t>(px) * j);
      }
      continue;
    }
    // Input index of output (0, 0) in this slice.
    const double startI = plan.OffsetI - k * plan.ShiftI;
    const double startJ = plan.OffsetJ - k * plan.ShiftJ;
    std::copy(slice, slice + inSlice, work.begin());
    int dims[3] = { nx, ny, 1 };
    if (kernel == Kernel::CubicBSpline)
    {
      BSplinePrefilterAxis(work.data(), dims, 0, 0, PrefilterWorkItems(dims, 0));
      BSplinePrefilterAxis(work.data(), dims, 1, 0, PrefilterWorkItems(dims, 1));
    }
    // Shift along i, then along j: the tensor-product interpolation of the in-plane shift, for the
    // piece's columns and rows (each sample computed as in the whole slice).
    const AxisWeights wi =
      Samples(MakeAxisWeights(kernel, startI, 1.0, plan.Output.Dimensions[0]), x0, extent[1]);
    ResampleAxis(work.data(), dims, 0, wi, rows.data(), 0, WorkItems(dims, 0, wi));
    int rowDims[3] = { px, ny, 1 };
    const AxisWeights wj =
      Samples(MakeAxisWeights(kernel, startJ, 1.0, plan.Output.Dimensions[1]), y0, extent[3]);
    ResampleAxis(rows.data(), rowDims, 1, wj, out, 0, WorkItems(rowDims, 1, wj));
    // Samples that come from outside the slice (cell convention: beyond half a pixel) are fill.
    for (int j = 0; j < py; ++j)
    {
      const double v = startJ + (y0 + j);
      const bool rowInside = v >= -0.5 && v <= ny - 0.5;
      for (int i = 0; i < px; ++i)
      {
        const double u = startI + (x0 + i);
        if (!rowInside || u < -0.5 || u > nx - 0.5)
        {
          out[i + static_cast<std::size_t>(px) * j] = fill;
        }
      }
    }
  }
}

bool PlanIsotropicResample(const GridGeometry& in, double voxelSize, IsotropicPlan& plan,
                           std::string& error)
{
  if (!((in.Direction.transpose() * in.Direction - Mat3::Identity()).cwiseAbs().maxCoeff() < 1e-6))
  {
    error = "the input grid is sheared (its direction matrix is not orthonormal, as after a gantry "
            "tilt); apply Gantry Tilt Correction first";
    return false;
  }
  const double h = voxelSize == 0.0 ? in.Spacing.minCoeff() : voxelSize;
  if (!std::isfinite(h) || h <= 0)
  {
    std::ostringstream msg;
    msg << "VoxelSize must be positive (or 0 for the smallest input spacing), got " << voxelSize;
    error = msg.str();
    return false;
  }
  plan = IsotropicPlan();
  double total = 1.0;
  for (int a = 0; a < 3; ++a)
  {
    const double length = in.Dimensions[a] * in.Spacing[a];
    const int n = std::max(1, static_cast<int>(std::lround(length / h)));
    plan.Output.Dimensions[a] = n;
    plan.Step[a] = h / in.Spacing[a];
    plan.Start[a] = 0.5 * (in.Dimensions[a] - 1) - 0.5 * (n - 1) * plan.Step[a];
    total *= n;
  }
  if (total > 2147483647.0)
  {
    error = "VoxelSize " + std::to_string(h) +
      " mm would give more than 2^31 voxels; choose a larger size";
    return false;
  }
  plan.Output.Spacing = Vec3::Constant(h);
  plan.Output.Direction = in.Direction;
  plan.Output.Origin = in.Origin +
    in.Direction *
      Vec3(plan.Start[0] * in.Spacing[0], plan.Start[1] * in.Spacing[1],
           plan.Start[2] * in.Spacing[2]);
  return true;
}

namespace
{
std::array<int, 3> Sizes(const std::array<int, 6>& extent)
{
  return { std::max(0, extent[1] - extent[0] + 1), std::max(0, extent[3] - extent[2] + 1),
           std::max(0, extent[5] - extent[4] + 1) };
}

// An axis the resampling moves: not the identity of the same length.
bool Moves(const IsotropicPlan& plan, const int inputDimensions[3], int axis)
{
  return !(plan.Step[axis] == 1.0 && plan.Start[axis] == 0.0 &&
           plan.Output.Dimensions[axis] == inputDimensions[axis]);
}
} // namespace

std::array<int, 3> IsotropicPiece::InputDimensions() const
{
  return Sizes(this->Input);
}

std::array<int, 3> IsotropicPiece::OutputDimensions() const
{
  return Sizes(this->Output);
}

bool IsotropicPiece::ReadsWithin(const int inputExtent[6]) const
{
  for (int a = 0; a < 3; ++a)
  {
    if (inputExtent[2 * a] > this->Input[2 * a] || inputExtent[2 * a + 1] < this->Input[2 * a + 1])
    {
      return false;
    }
  }
  return true;
}

IsotropicPiece PlanIsotropicPiece(const IsotropicPlan& plan, const int inputDimensions[3],
                                  Kernel kernel, bool antialias, const int outputExtent[6])
{
  IsotropicPiece piece;
  for (int a = 0; a < 3; ++a)
  {
    piece.Output[2 * a] = std::max(0, outputExtent[2 * a]);
    piece.Output[2 * a + 1] = std::min(plan.Output.Dimensions[a] - 1, outputExtent[2 * a + 1]);
  }
  if (piece.Empty())
  {
    piece.Output = { 0, -1, 0, -1, 0, -1 };
    return piece;
  }
  for (int a = 0; a < 3; ++a)
  {
    const int first = piece.Output[2 * a], count = piece.Output[2 * a + 1] - first + 1;
    if (!Moves(plan, inputDimensions, a))
    {
      piece.Input[2 * a] = piece.Output[2 * a];
      piece.Input[2 * a + 1] = piece.Output[2 * a + 1];
      continue;
    }
    IsotropicPass pass;
    pass.Axis = a;
    pass.Prefilter = kernel == Kernel::CubicBSpline && plan.Step[a] <= 1.0;
    const AxisWeights whole =
      MakeAxisWeights(kernel, plan.Start[a], plan.Step[a], plan.Output.Dimensions[a], antialias);
    AxisPart part = PartOfAxis(whole, inputDimensions[a], first, count, pass.Prefilter);
    pass.Weights = std::move(part.Weights);
    piece.Input[2 * a] = part.Lo;
    piece.Input[2 * a + 1] = part.Hi;
    piece.Passes.push_back(std::move(pass));
  }
  return piece;
}

namespace
{
// The passes that run on an input holding `inputExtent`: the piece's, their weights counted from
// the first sample the input holds (a part of an axis may be read from more of it, PartOfAxis),
// and a copy of the piece's samples along an axis that does not move but of which the input
// holds more.
std::vector<IsotropicPass> PassesOnInput(const IsotropicPiece& piece, const int inputExtent[6])
{
  std::vector<IsotropicPass> passes;
  auto planned = piece.Passes.begin();
  for (int a = 0; a < 3; ++a)
  {
    const int offset = piece.Input[2 * a] - inputExtent[2 * a];
    if (planned != piece.Passes.end() && planned->Axis == a)
    {
      passes.push_back(*planned++);
      for (int& first : passes.back().Weights.First)
      {
        first += offset;
      }
    }
    else if (offset != 0 || inputExtent[2 * a + 1] != piece.Input[2 * a + 1])
    {
      IsotropicPass copy;
      copy.Axis = a;
      copy.Weights.TapsPerSample = 1;
      copy.Weights.Identity = true;
      const int count = piece.Output[2 * a + 1] - piece.Output[2 * a] + 1;
      for (int j = 0; j < count; ++j)
      {
        copy.Weights.First.push_back(offset + j);
      }
      copy.Weights.Weights.assign(count, 1.0f);
      passes.push_back(std::move(copy));
    }
  }
  return passes;
}
} // namespace

bool ResampleIsotropicPiece(const float* input, const int inputExtent[6],
                            const IsotropicPiece& piece, float* output, const PassRunner& run)
{
  if (!piece.ReadsWithin(inputExtent))
  {
    return false;
  }
  std::array<int, 3> dims;
  for (int a = 0; a < 3; ++a)
  {
    dims[a] = inputExtent[2 * a + 1] - inputExtent[2 * a] + 1;
  }
  const std::vector<IsotropicPass> onInput = PassesOnInput(piece, inputExtent);
  if (onInput.empty())
  {
    std::copy(input, input + static_cast<std::size_t>(dims[0]) * dims[1] * dims[2], output);
    return true;
  }
  // The input is read in place; the prefilter, which works in place, on a copy of it.
  const float* source = input;
  std::unique_ptr<float[]> work, next;
  const std::size_t passes = onInput.size();
  for (std::size_t m = 0; m < passes; ++m)
  {
    const IsotropicPass& pass = onInput[m];
    const double progressStart = static_cast<double>(m) / passes;
    const double progressEnd = static_cast<double>(m + 1) / passes;
    const std::size_t size = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];
    if (pass.Prefilter)
    {
      if (source != work.get())
      {
        std::unique_ptr<float[]> copy(new float[size]);
        std::copy(source, source + size, copy.get());
        work = std::move(copy);
        source = work.get();
      }
      float* volume = work.get();
      const int* d = dims.data();
      if (!run(PrefilterWorkItems(d, pass.Axis), progressStart, progressStart,
               [volume, d, &pass](std::size_t begin, std::size_t end)
               { BSplinePrefilterAxis(volume, d, pass.Axis, begin, end); }))
      {
        return false;
      }
    }
    std::array<int, 3> outDims = dims;
    outDims[pass.Axis] = static_cast<int>(pass.Weights.First.size());
    const bool last = m + 1 == passes;
    if (!last)
    {
      next.reset(new float[static_cast<std::size_t>(outDims[0]) * outDims[1] * outDims[2]]);
    }
    float* destination = last ? output : next.get();
    const int* d = dims.data();
    if (!run(WorkItems(d, pass.Axis, pass.Weights), progressStart, progressEnd,
             [source, d, &pass, destination](std::size_t begin, std::size_t end)
             { ResampleAxis(source, d, pass.Axis, pass.Weights, destination, begin, end); }))
    {
      return false;
    }
    if (!last)
    {
      work = std::move(next);
      source = work.get();
    }
    dims = outDims;
  }
  return true;
}
} // namespace af
