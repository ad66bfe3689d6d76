#include "afSliceGeometry.h"

#include <algorithm>
#include <array>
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
constexpr double MaximumCoordinate = 1e7; ///< mm

/// v / |v| without overflow for any finite v (its components near the largest double, too).
Vec3 Unit(const Vec3& v)
{
  const double largest = v.cwiseAbs().maxCoeff();
  return largest > 0 && std::isfinite(largest) ? Vec3((v / largest).normalized()) : Vec3::Zero();
}

double Median(std::vector<double> values)
{
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

/// The slices of one series lie on one line of steps: each slice's position, less its distance
/// along the normal times the median step, is the same point of the image plane (the first
/// slice's offset in a tilted stack, the same as the others'). A slice more than a pixel away
/// from the others' point (x = 1e308, say) is refused: stacking it in line would hide it.
bool CheckInPlaneOffsets(const std::vector<SliceHeader>& slices, const Vec3& normal,
                         std::string& error)
{
  const std::size_t n = slices.size();
  std::array<std::vector<double>, 3> stepComponents;
  for (std::size_t k = 0; k + 1 < n; ++k)
  {
    const Vec3 d = slices[k + 1].Position - slices[k].Position;
    for (int c = 0; c < 3; ++c)
    {
      stepComponents[c].push_back(d[c]);
    }
  }
  const Vec3 step(Median(stepComponents[0]), Median(stepComponents[1]), Median(stepComponents[2]));
  const double along = normal.dot(step);
  std::vector<Vec3> offsets;
  std::array<std::vector<double>, 3> offsetComponents;
  for (const SliceHeader& s : slices)
  {
    offsets.push_back(s.Position - (normal.dot(s.Position) / along) * step);
    for (int c = 0; c < 3; ++c)
    {
      offsetComponents[c].push_back(offsets.back()[c]);
    }
  }
  const Vec3 typical(Median(offsetComponents[0]), Median(offsetComponents[1]),
                     Median(offsetComponents[2]));
  const double pixel = std::min(slices.front().ColumnSpacing, slices.front().RowSpacing);
  for (std::size_t k = 0; k < n; ++k)
  {
    const double off = (offsets[k] - typical).norm();
    if (!(off <= pixel))
    {
      std::ostringstream msg;
      msg << Describe(slices[k]) << " lies " << off
          << " mm within the image plane from where the series' other slices place it (more "
             "than a pixel, "
          << pixel
          << " mm): its ImagePositionPatient is inconsistent with the series; remove the slice "
             "or choose one series";
      error = msg.str();
      return false;
    }
  }
  return true;
}

/// The grid's directions, from the first slice: its row and column directions and their normal.
struct SliceAxes
{
  Vec3 Row, Column, Normal;
};

/// The first slice, which the others are compared with: a valid position and orientation, a
/// pixel spacing, perpendicular directions and at least one pixel; false with the message else.
bool CheckFirstSlice(const SliceHeader& first, SliceAxes& axes, std::string& error)
{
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
  const Vec3 row = Unit(first.RowDirection);
  const Vec3 column = Unit(first.ColumnDirection);
  // Parallel (or nearly parallel) directions span no plane: there would be no normal to sort by.
  if (!(std::abs(row.dot(column)) < 1e-3))
  {
    error = Describe(first) +
      " has an ImageOrientationPatient whose row and column directions "
      "are not perpendicular; the header is corrupt";
    return false;
  }
  if (first.Columns < 1 || first.Rows < 1)
  {
    error = Describe(first) + " is " + std::to_string(first.Columns) + " x " +
      std::to_string(first.Rows) + " pixels; an image slice has at least one of each";
    return false;
  }
  axes.Row = row;
  axes.Column = column;
  axes.Normal = Unit(row.cross(column));
  return true;
}

/// Every slice like the first: a position near the origin, the same orientation, size and pixel
/// spacing; false with the message naming the first slice that differs.
bool CheckSlicesAgree(const std::vector<SliceHeader>& slices, const SliceHeader& first,
                      const SliceAxes& axes, std::string& error)
{
  for (const SliceHeader& s : slices)
  {
    if (!s.Position.allFinite())
    {
      error = Describe(s) +
        " has an ImagePositionPatient that is not a number (NaN or infinite); the header is "
        "corrupt (remove the slice)";
      return false;
    }
    // Beyond 10 km no scanner places a slice, and below it differences of positions cannot
    // overflow.
    if (!(s.Position.cwiseAbs().maxCoeff() <= MaximumCoordinate))
    {
      std::ostringstream msg;
      msg << Describe(s) << " has an ImagePositionPatient more than " << MaximumCoordinate
          << " mm from the origin, which no scanner gives; the header is corrupt (remove the "
             "slice)";
      error = msg.str();
      return false;
    }
    if ((Unit(s.RowDirection) - axes.Row).norm() > 1e-4 ||
        (Unit(s.ColumnDirection) - axes.Column).norm() > 1e-4)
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
  return true;
}

/// The step of a single slice: its SliceThickness along the normal, else 1 mm.
void SingleSliceStep(const SliceHeader& first, const Vec3& normal, StackGeometry& g)
{
  // One slice has no step; its SliceThickness stands in, 1 mm when it is absent or unusable.
  const bool usable = std::isfinite(first.SliceThickness) && first.SliceThickness >= 1e-6 &&
    first.SliceThickness <= 1e6;
  if (!usable && first.SliceThickness != 0.0)
  {
    std::ostringstream msg;
    msg << Describe(first) << " has a SliceThickness of " << first.SliceThickness
        << " mm, which cannot be a thickness; the single slice is given 1 mm";
    g.Warnings.push_back(msg.str());
  }
  g.Step = normal * (usable ? first.SliceThickness : 1.0);
}

/// The steps along the normal between sorted slices, each checked against their median: none at
/// the same position, none a gap of missing slices; a warning for each more than 1% off.
bool CheckSteps(const std::vector<SliceHeader>& slices, const Vec3& normal, StackGeometry& g,
                std::string& error)
{
  const int n = static_cast<int>(slices.size());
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
  return true;
}

/// The mean step of sorted slices, once their steps and in-plane offsets are checked.
bool StackStep(const std::vector<SliceHeader>& slices, const Vec3& normal, StackGeometry& g,
               std::string& error)
{
  const int n = static_cast<int>(slices.size());
  if (!CheckSteps(slices, normal, g, error) || !CheckInPlaneOffsets(slices, normal, error))
  {
    return false;
  }
  g.Step = (slices.back().Position - slices.front().Position) / (n - 1);
  return true;
}

/// Spacing, direction and tilt of the grid from its step; `first` gives the pixel spacing.
void FinishGrid(const SliceHeader& first, const SliceAxes& axes, StackGeometry& g)
{
  const double stepLength = g.Step.norm();
  g.Spacing = Vec3(first.ColumnSpacing, first.RowSpacing, stepLength);
  g.Direction.col(0) = axes.Row;
  g.Direction.col(1) = axes.Column;
  g.Direction.col(2) = g.Step / stepLength;
  g.TiltDegrees = Degrees(std::atan2(g.Step.cross(axes.Normal).norm(), g.Step.dot(axes.Normal)));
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
  SliceAxes axes;
  if (!CheckFirstSlice(first, axes, error) || !CheckSlicesAgree(slices, first, axes, error))
  {
    return false;
  }

  const Vec3& normal = axes.Normal;
  std::stable_sort(slices.begin(), slices.end(),
                   [&](const SliceHeader& a, const SliceHeader& b)
                   { return normal.dot(a.Position) < normal.dot(b.Position); });
  // `first` refers to slices.front(): from here on, the slice lowest along the normal.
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
    SingleSliceStep(first, normal, g);
  }
  else if (!StackStep(slices, normal, g, error))
  {
    return false;
  }
  FinishGrid(first, axes, g);
  return true;
}
} // namespace af
