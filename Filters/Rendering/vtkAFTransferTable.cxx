#include "vtkAFTransferTable.h"

#include <vtkPiecewiseFunction.h>
#include <vtkScalarsToColors.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace afvtk
{
std::string MakeTransferTable(vtkScalarsToColors* colours, vtkPiecewiseFunction* opacity,
                              const double range[2], int entries, double unitDistance,
                              af::TransferTable& table)
{
  double lo = range[0], hi = range[1];
  if (colours)
  {
    const double* r = colours->GetRange();
    lo = r[0];
    hi = r[1];
  }
  else if (opacity)
  {
    double r[2];
    opacity->GetRange(r);
    lo = r[0];
    hi = r[1];
  }
  if (!std::isfinite(lo) || !std::isfinite(hi))
  {
    // ParaView rescales its maps to the data's range, which is infinite where voxels are.
    std::ostringstream why;
    why << "the transfer functions span a range that is not finite (" << lo << " to " << hi
        << "; the data may hold infinite values); rescale them to a custom, finite range";
    return why.str();
  }
  if (!(hi > lo))
  {
    return "the transfer functions span an empty scalar range; rescale them to the data";
  }
  table.Minimum = lo;
  table.Maximum = hi;
  table.UnitDistance = unitDistance;
  table.Colour.resize(3 * static_cast<std::size_t>(entries));
  table.Opacity.resize(entries);
  for (int e = 0; e < entries; ++e)
  {
    const double t = static_cast<double>(e) / (entries - 1);
    const double s = lo + t * (hi - lo);
    double rgb[3] = { t, t, t };
    if (colours)
    {
      colours->GetColor(s, rgb);
    }
    for (int c = 0; c < 3; ++c)
    {
      table.Colour[3 * e + c] = static_cast<float>(std::clamp(rgb[c], 0.0, 1.0));
    }
    table.Opacity[e] = static_cast<float>(std::clamp(opacity ? opacity->GetValue(s) : t, 0.0, 1.0));
  }
  return "";
}
} // namespace afvtk
