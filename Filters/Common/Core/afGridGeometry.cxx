#include "afGridGeometry.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace af
{
std::string CheckGrid(const GridGeometry& grid, const std::string& what)
{
  std::ostringstream msg;
  for (int a = 0; a < 3; ++a)
  {
    if (grid.Dimensions[a] < 1)
    {
      msg << what << " has " << grid.Dimensions[a] << " samples along axis " << a
          << "; it needs at least one along every axis";
      return msg.str();
    }
    if (!std::isfinite(grid.Spacing[a]) || grid.Spacing[a] <= 0.0)
    {
      msg << what << "'s spacing along axis " << a << " is " << grid.Spacing[a]
          << "; it must be positive and finite";
      return msg.str();
    }
  }
  if (!grid.Origin.allFinite())
  {
    return what + "'s origin is not finite";
  }
  if (!grid.Direction.allFinite() || std::abs(grid.Direction.determinant()) < 1e-6)
  {
    return what + "'s direction matrix is not finite or not invertible";
  }
  if (static_cast<double>(grid.Count()) > 1e15)
  {
    return what + " has more than 1e15 voxels";
  }
  return "";
}

std::vector<double> GridRecord(const GridGeometry& grid)
{
  std::vector<double> record(grid.Dimensions.begin(), grid.Dimensions.end());
  record.insert(record.end(), grid.Origin.data(), grid.Origin.data() + 3);
  record.insert(record.end(), grid.Spacing.data(), grid.Spacing.data() + 3);
  record.insert(record.end(), grid.Direction.data(), grid.Direction.data() + 9);
  return record;
}

bool GridFromRecord(const std::vector<double>& record, GridGeometry& grid)
{
  if (record.size() != 18 ||
      !std::all_of(record.begin(), record.end(), [](double x) { return std::isfinite(x); }))
  {
    return false;
  }
  GridGeometry g;
  for (int a = 0; a < 3; ++a)
  {
    if (!(record[a] >= 1 && record[a] <= 2147483647.0 && record[a] == std::floor(record[a])))
    {
      return false;
    }
    g.Dimensions[a] = static_cast<int>(record[a]);
    g.Origin(a) = record[3 + a];
    g.Spacing(a) = record[6 + a];
  }
  g.Direction = Eigen::Map<const Mat3>(record.data() + 9); // column by column, as written
  grid = g;
  return true;
}

bool SameGrid(const GridGeometry& a, const GridGeometry& b)
{
  const std::vector<double> x = GridRecord(a), y = GridRecord(b);
  for (std::size_t q = 0; q < x.size(); ++q)
  {
    const double scale = std::max({ 1.0, std::abs(x[q]), std::abs(y[q]) });
    if (!(std::abs(x[q] - y[q]) <= 1e-9 * scale))
    {
      return false;
    }
  }
  return true;
}
std::vector<Vec3> BoxCorners(const GridGeometry& grid, bool endAtOuterSamples)
{
  const double border = endAtOuterSamples ? 0.0 : 0.5;
  std::vector<Vec3> corners;
  for (int c = 0; c < 8; ++c)
  {
    Vec3 index;
    for (int a = 0; a < 3; ++a)
    {
      index(a) = (c >> a & 1) ? grid.Dimensions[a] - 1 + border : -border;
    }
    corners.push_back(grid.Origin + grid.Direction * grid.Spacing.cwiseProduct(index));
  }
  return corners;
}

bool RunInside(const GridGeometry& grid, const double row[3], const double step[3], int first,
               int count, int reach)
{
  constexpr double Margin = 1e-6;
  for (int a = 0; a < 3; ++a)
  {
    const double begin = row[a] + first * step[a], end = row[a] + (first + count - 1) * step[a];
    const double bottom = reach + Margin, top = grid.Dimensions[a] - 1 - reach - Margin;
    if (!(begin >= bottom && end >= bottom && begin < top && end < top))
    {
      return false;
    }
  }
  return true;
}
} // namespace af
