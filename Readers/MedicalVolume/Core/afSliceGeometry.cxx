#include "afSliceGeometry.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace af
{
namespace
{
std::string Describe(const SliceHeader& s)
{
  std::ostringstream out;
  out << "'" << s.File << "' (position " << s.Position.x() << ", " << s.Position.y() << ", "
      << s.Position.z() << ")";
  return out.str();
}
} // namespace

bool ComputeStackGeometry(std::vector<SliceHeader> slices, StackGeometry& g, std::string& error)
{
  if (slices.empty())
  {
    error = "the series holds no image slices";
    return false;
  }
  const SliceHeader& first = slices.front();
  if (!first.Position.allFinite() || !first.RowDirection.allFinite() ||
      !first.ColumnDirection.allFinite() || first.RowDirection.norm() < 0.5 ||
      first.ColumnDirection.norm() < 0.5)
  {
    error = Describe(first) + " has no valid ImagePositionPatient / ImageOrientationPatient";
    return false;
  }
  if (!(first.ColumnSpacing > 0) || !(first.RowSpacing > 0) ||
      !std::isfinite(first.ColumnSpacing) || !std::isfinite(first.RowSpacing))
  {
    error = Describe(first) + " has a zero, negative or missing PixelSpacing";
    return false;
  }
  const Vec3 row = first.RowDirection.normalized();
  const Vec3 column = first.ColumnDirection.normalized();
  const Vec3 normal = row.cross(column).normalized();
  for (const SliceHeader& s : slices)
  {
    if (!s.Position.allFinite() || (s.RowDirection.normalized() - row).norm() > 1e-4 ||
        (s.ColumnDirection.normalized() - column).norm() > 1e-4)
    {
      error = Describe(s) + " is oriented differently from " + Describe(first) +
        ": the folder mixes series; choose one series";
      return false;
    }
    if (s.Columns != first.Columns || s.Rows != first.Rows)
    {
      error = Describe(s) + " is " + std::to_string(s.Columns) + " x " + std::to_string(s.Rows) +
        " pixels, " + Describe(first) + " " + std::to_string(first.Columns) + " x " +
        std::to_string(first.Rows) + ": the folder mixes series; choose one series";
      return false;
    }
    if (std::abs(s.ColumnSpacing - first.ColumnSpacing) > 1e-4 * first.ColumnSpacing ||
        std::abs(s.RowSpacing - first.RowSpacing) > 1e-4 * first.RowSpacing)
    {
      error = Describe(s) + " has a different PixelSpacing from " + Describe(first);
      return false;
    }
  }

  std::stable_sort(slices.begin(), slices.end(),
                   [&](const SliceHeader& a, const SliceHeader& b)
                   { return normal.dot(a.Position) < normal.dot(b.Position); });
  const int n = static_cast<int>(slices.size());
  g = StackGeometry();
  g.Normal = normal;
  g.Dimensions = { first.Columns, first.Rows, n };
  g.Origin = slices.front().Position;
  for (const SliceHeader& s : slices)
  {
    g.Files.push_back(s.File);
  }

  if (n == 1)
  {
    const double thickness = first.SliceThickness > 0 ? first.SliceThickness : 1.0;
    g.Step = normal * thickness;
  }
  else
  {
    std::vector<double> steps;
    for (int k = 0; k + 1 < n; ++k)
    {
      steps.push_back(normal.dot(slices[k + 1].Position - slices[k].Position));
    }
    std::vector<double> sorted = steps;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double median = sorted[sorted.size() / 2];
    for (int k = 0; k + 1 < n; ++k)
    {
      if (steps[k] < 1e-3 * std::max(median, 1e-3))
      {
        error = Describe(slices[k]) + " and " + Describe(slices[k + 1]) +
          " lie at the same position: the folder holds duplicate slices or several series";
        return false;
      }
      if (steps[k] > 1.5 * median)
      {
        std::ostringstream msg;
        msg << "slices are missing between " << Describe(slices[k]) << " and "
            << Describe(slices[k + 1]) << ": a gap of " << steps[k] << " mm where the step is "
            << median << " mm";
        error = msg.str();
        return false;
      }
      if (std::abs(steps[k] - median) > 0.01 * median)
      {
        std::ostringstream msg;
        msg << "the step between " << Describe(slices[k]) << " and " << Describe(slices[k + 1])
            << " is " << steps[k] << " mm, not " << median << " mm; the grid uses the mean step";
        g.Warnings.push_back(msg.str());
      }
    }
    g.Step = (slices.back().Position - slices.front().Position) / (n - 1);
  }
  const double stepLength = g.Step.norm();
  g.Spacing = Vec3(first.ColumnSpacing, first.RowSpacing, stepLength);
  g.Direction.col(0) = row;
  g.Direction.col(1) = column;
  g.Direction.col(2) = g.Step / stepLength;
  g.TiltDegrees = Degrees(std::atan2(g.Step.cross(normal).norm(), g.Step.dot(normal)));
  return true;
}
} // namespace af
