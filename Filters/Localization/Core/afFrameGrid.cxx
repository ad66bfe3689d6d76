#include "afFrameGrid.h"

#include <cmath>
#include <limits>

namespace af
{
GridGeometry FrameGridOf(const GridGeometry& scannerGrid, const Mat4& frameFromScanner)
{
  const Mat3 scannerFromIndex = scannerGrid.Direction * scannerGrid.Spacing.asDiagonal();
  const Mat3 frameFromIndex = frameFromScanner.topLeftCorner<3, 3>() * scannerFromIndex;
  GridGeometry frame;
  frame.Dimensions = scannerGrid.Dimensions;
  for (int c = 0; c < 3; ++c)
  {
    frame.Spacing[c] = frameFromIndex.col(c).norm();
    frame.Direction.col(c) = frameFromIndex.col(c) / frame.Spacing[c];
  }
  frame.Origin = TransformPoint(frameFromScanner, scannerGrid.Origin);
  return frame;
}

double FrameAxesVoxel(double outputSpacing, const Vec3& inputSpacing)
{
  return outputSpacing > 0 ? outputSpacing : inputSpacing.minCoeff();
}

GridGeometry FrameAxesGrid(const FrameModel& model, double voxel)
{
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const FrameLocalizer& l : model.Localizers)
  {
    for (const FrameRod& rod : l.Rods)
    {
      lo = lo.cwiseMin(rod.Start).cwiseMin(rod.End);
      hi = hi.cwiseMax(rod.Start).cwiseMax(rod.End);
    }
  }
  GridGeometry grid;
  grid.Spacing = Vec3::Constant(voxel);
  grid.Origin = lo - Vec3::Constant(10.0);
  for (int a = 0; a < 3; ++a)
  {
    grid.Dimensions[a] = static_cast<int>(std::ceil((hi[a] - lo[a] + 20.0) / voxel)) + 1;
  }
  return grid;
}
} // namespace af
