#include "afLocalizationInputs.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace af
{
std::string ResolveModality(const std::string& requested, const std::string& recorded,
                            double minimum, std::string& error)
{
  if (!requested.empty())
  {
    return requested;
  }
  const std::string modality = !recorded.empty() ? recorded : minimum < CtAirLevel ? "CT" : "MR";
  if (modality != "CT" && modality != "MR")
  {
    error = "the volume's modality is \"" + modality +
      "\"; rods are found in CT or MR: set Modality";
    return "";
  }
  return modality;
}

ModalityLocalizers LocalizersFor(const FrameModel& model, const std::string& modality)
{
  ModalityLocalizers found;
  for (std::size_t i = 0; i < model.Localizers.size(); ++i)
  {
    const FrameLocalizer& l = model.Localizers[i];
    if (!l.UsedBy(modality))
    {
      continue;
    }
    found.Localizers.push_back(static_cast<int>(i));
    found.RodDiameter = std::max(found.RodDiameter, l.RodDiameter);
    const Vec3 up = (l.Rods[0].End - l.Rods[0].Start).normalized();
    const Vec3 diagonal = (l.Rods[1].End - l.Rods[1].Start).normalized();
    found.RodAngleDegrees = std::max(found.RodAngleDegrees,
                                     Degrees(std::acos(std::min(1.0, std::abs(up.dot(diagonal))))));
  }
  return found;
}

double MaxRodSectionLength(double rodDiameter, double rodAngleDegrees, double maxObliquityDegrees,
                           const Mat3& scannerFromIndex)
{
  const double steepest = Radians(std::min(80.0, rodAngleDegrees + maxObliquityDegrees));
  // The slab's thickness: the slice step along the slice plane's normal.
  const double sliceStep =
    std::abs((scannerFromIndex.col(2))
               .dot(scannerFromIndex.col(0).cross(scannerFromIndex.col(1)).normalized()));
  return rodDiameter / std::cos(steepest) + sliceStep * std::tan(steepest);
}

std::string SnapPickedSections(const std::vector<Vec3>& picked, const SliceStack& stack,
                               std::vector<RodPoint>& points)
{
  points.clear();
  const Mat3 indexFromScanner = stack.ScannerFromIndex.inverse();
  for (std::size_t i = 0; i < picked.size(); ++i)
  {
    const Vec3 index = indexFromScanner * (picked[i] - stack.Origin);
    const double k = std::round(index.z());
    if (!index.allFinite() || std::abs(index.z() - k) > 0.25 || k < 0 || k >= stack.Dimensions[2])
    {
      std::ostringstream problem;
      problem << "picked point " << i << " lies at slice index " << index.z()
              << ", not on a slice of the volume; pick the rod sections on the volume's slices";
      return problem.str();
    }
    points.push_back({ static_cast<int>(k), picked[i] });
  }
  return "";
}

std::vector<RodPoint> RodPointsOfSlices(const std::vector<std::vector<RodSection>>& found,
                                        const SliceStack& stack)
{
  std::vector<RodPoint> points;
  for (int k = 0; k < static_cast<int>(found.size()); ++k)
  {
    for (const RodSection& s : found[k])
    {
      points.push_back({ k, stack.Origin + stack.ScannerFromIndex * Vec3(s.I, s.J, k) });
    }
  }
  return points;
}
} // namespace af
