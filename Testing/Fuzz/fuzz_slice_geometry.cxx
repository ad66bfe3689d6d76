// libFuzzer harness: the grid of a stack of DICOM slices (afSliceGeometry's ComputeStackGeometry)
// from arbitrary positions, orientations, spacings and sizes. A stack it accepts has a finite
// grid with positive spacing, one slice per file.
#include "afSliceGeometry.h"

#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace
{
// Mostly ordinary millimetre values, sometimes any double (huge, NaN, infinite, denormal).
double Coordinate(FuzzedDataProvider& in)
{
  switch (in.ConsumeIntegralInRange<int>(0, 3))
  {
    case 0:
      return in.ConsumeFloatingPoint<double>();
    case 1:
      return in.ConsumeIntegralInRange<int>(-300, 300) * 0.5;
    default:
      return in.ConsumeFloatingPointInRange<double>(-500.0, 500.0);
  }
}
af::Vec3 Point(FuzzedDataProvider& in)
{
  const double x = Coordinate(in), y = Coordinate(in), z = Coordinate(in);
  return af::Vec3(x, y, z);
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  FuzzedDataProvider in(data, size);
  const int count = in.ConsumeIntegralInRange<int>(0, 40);
  // A template slice that the others vary from, as the slices of one series do.
  af::SliceHeader base;
  base.RowDirection = in.ConsumeBool() ? af::Vec3::UnitX() : Point(in);
  base.ColumnDirection = in.ConsumeBool() ? af::Vec3::UnitY() : Point(in);
  base.ColumnSpacing = in.ConsumeBool() ? 0.5 : Coordinate(in);
  base.RowSpacing = in.ConsumeBool() ? 0.5 : Coordinate(in);
  base.Columns = in.ConsumeIntegralInRange<int>(-1, 1024);
  base.Rows = in.ConsumeIntegralInRange<int>(-1, 1024);
  base.SliceThickness = Coordinate(in);
  const af::Vec3 start = Point(in);
  const af::Vec3 step = in.ConsumeBool() ? af::Vec3(0, 0, 1.25) : Point(in);
  std::vector<af::SliceHeader> slices;
  for (int k = 0; k < count; ++k)
  {
    af::SliceHeader s = base;
    s.File = "slice" + std::to_string(k);
    s.Position = start + k * step;
    switch (in.ConsumeIntegralInRange<int>(0, 7))
    {
      case 0:
        s.Position = Point(in);
        break;
      case 1:
        s.Position[in.ConsumeIntegralInRange<int>(0, 2)] = Coordinate(in);
        break;
      case 2:
        s.RowDirection = Point(in);
        break;
      case 3:
        s.ColumnSpacing = Coordinate(in);
        break;
      case 4:
        s.Columns = in.ConsumeIntegralInRange<int>(-1, 1024);
        break;
      default:
        break;
    }
    slices.push_back(s);
  }
  af::StackGeometry g;
  std::string error;
  if (!af::ComputeStackGeometry(slices, g, error))
  {
    if (error.empty())
    {
      std::fprintf(stderr, "a refused stack has no message\n");
      std::abort();
    }
    return 0;
  }
  const bool finite = g.Origin.allFinite() && g.Spacing.allFinite() && g.Direction.allFinite() &&
    g.Step.allFinite() && std::isfinite(g.TiltDegrees) && (g.Spacing.array() > 0).all();
  if (!finite || g.Dimensions[0] < 1 || g.Dimensions[1] < 1 || g.Dimensions[2] != count ||
      static_cast<int>(g.Files.size()) != count)
  {
    std::fprintf(stderr,
                 "an accepted stack of %d slices has a degenerate grid: spacing %g %g %g, "
                 "step %g %g %g\n",
                 count, g.Spacing[0], g.Spacing[1], g.Spacing[2], g.Step[0], g.Step[1], g.Step[2]);
    for (const af::SliceHeader& s : slices)
    {
      std::fprintf(stderr,
                   "  position %.17g %.17g %.17g row %.17g %.17g %.17g column %.17g %.17g "
                   "%.17g thickness %.17g\n",
                   s.Position[0], s.Position[1], s.Position[2], s.RowDirection[0],
                   s.RowDirection[1], s.RowDirection[2], s.ColumnDirection[0], s.ColumnDirection[1],
                   s.ColumnDirection[2], s.SliceThickness);
    }
    std::abort();
  }
  return 0;
}
