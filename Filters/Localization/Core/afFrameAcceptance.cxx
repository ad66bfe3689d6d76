#include "afFrameAcceptance.h"
#include "afLocalizerAssignment.h"
#include "afText.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace af
{
namespace
{
/// Every localizer is found in the slices that cut it, but for a few.
void CheckCoverage(const FrameModel& model, const std::vector<int>& localizers,
                   const FrameLocalizationResult& result, std::vector<std::string>& broken)
{
  for (int l : localizers)
  {
    const int expected = result.ExpectedPerLocalizer[l];
    if (expected <= 0)
    {
      continue;
    }
    const int found = std::min(result.UsedPerLocalizer[l], expected);
    const int allowed = std::max(3, expected / 4);
    const std::string name = "localizer \"" + model.Localizers[l].Name + "\"";
    if (found == 0)
    {
      broken.push_back(name + " is not found, although " + std::to_string(expected) +
                       " slices cut it under this fit (its rods may be occluded or below the "
                       "threshold; a frame imaged without this plate needs a frame model file "
                       "without it)");
    }
    else if (expected - found > allowed)
    {
      broken.push_back(name + " is found in only " + std::to_string(found) + " of the " +
                       std::to_string(expected) + " slices that cut it under this fit");
    }
  }
}

/// The used sections lie within a rod diameter of the model, and most sections are used.
void CheckResiduals(const FrameModel& model, const std::vector<int>& localizers,
                    const FrameLocalizationResult& result, std::vector<std::string>& broken)
{
  double diameter = 0.0;
  for (int l : localizers)
  {
    diameter = std::max(diameter, model.Localizers[l].RodDiameter);
  }
  if (result.RmsResidual > diameter)
  {
    broken.push_back("the diagonal sections lie " + Fixed(result.RmsResidual) +
                     " mm RMS from the model, more than a rod diameter (" + Fixed(diameter, 1) +
                     " mm)");
  }
  const int assigned = static_cast<int>(result.Sections.size());
  if (2 * result.SectionsUsed < assigned)
  {
    broken.push_back("the fit explains only " + std::to_string(result.SectionsUsed) + " of the " +
                     std::to_string(assigned) + " N sections assigned (" +
                     std::to_string(result.OffRod) + " lie off their rods, " +
                     std::to_string(result.Outliers) + " are outliers)");
  }
}

/// The fitted frame is turned no further from the model's nominal orientation than a head is.
void CheckOrientation(const FrameModel& model, const FrameLocalizationParams& p,
                      const FrameLocalizationResult& result, std::vector<std::string>& broken)
{
  if (!p.HasNominal)
  {
    return;
  }
  const double angle =
    RotationAngleBetween(NearestRotation(result.FrameFromScanner), p.NominalFrameFromScanner);
  if (angle > NominalToleranceDegrees)
  {
    broken.push_back("the fitted frame is turned " + Fixed(angle, 0) +
                     " degrees from the model's nominal "
                     "orientation (x " +
                     model.AxisX + ", y " + model.AxisY + ", z " + model.AxisZ + "), more than " +
                     Fixed(NominalToleranceDegrees, 0));
  }
}
} // namespace

bool CheckLocalization(const FrameModel& model, const std::vector<int>& localizers,
                       const FrameLocalizationParams& params, const FrameLocalizationResult& result,
                       std::string& error)
{
  std::vector<std::string> broken;
  if (params.HasStack && params.RequireEverySlice)
  {
    CheckCoverage(model, localizers, result, broken);
  }
  CheckResiduals(model, localizers, result, broken);
  CheckOrientation(model, params, result, broken);
  if (broken.empty())
  {
    return true;
  }
  std::string reasons;
  for (const std::string& b : broken)
  {
    reasons += (reasons.empty() ? "" : "; ") + b;
  }
  error = "refused the fit of frame model \"" + model.Name + "\" (" + Fixed(result.RmsResidual) +
    " mm RMS, " + std::to_string(result.SectionsUsed) + " sections): " + reasons +
    ". Check that the frame model is the frame that was imaged, that the volume's orientation is "
    "right, and the rod threshold";
  return false;
}

std::string FrameModelPhrase(const std::string& name)
{
  if (name == "LeksellG")
  {
    return "a Leksell G indicator box";
  }
  if (name == "BRW")
  {
    return "a BRW localizer";
  }
  if (name == "AngioFusionPhantom")
  {
    return "the AngioFusion phantom's frame";
  }
  return "frame model \"" + name + "\"";
}

std::string SuggestFrameModel(const std::vector<RodPoint>& points, const std::string& modality,
                              const std::string& tried, const FrameLocalizationParams& params)
{
  std::string best;
  int bestSections = 0;
  double bestRms = 0.0;
  for (const std::string& name : EmbeddedFrameModelNames())
  {
    FrameModel model;
    std::string error;
    if (name == tried || !GetEmbeddedFrameModel(name, model, error))
    {
      continue;
    }
    FrameLocalizationParams p = params;
    p.Localizers.clear();
    for (std::size_t i = 0; i < model.Localizers.size(); ++i)
    {
      if (model.Localizers[i].UsedBy(modality))
      {
        p.Localizers.push_back(static_cast<int>(i));
      }
    }
    if (p.Localizers.empty())
    {
      continue;
    }
    p.HasNominal = NominalFrameFromPatient(model, p.NominalFrameFromScanner);
    FrameLocalizationResult result;
    if (!LocalizeFrame(points, model, p, result, error))
    {
      continue;
    }
    if (best.empty() || result.SectionsUsed > bestSections ||
        (result.SectionsUsed == bestSections && result.RmsResidual < bestRms))
    {
      best = name;
      bestSections = result.SectionsUsed;
      bestRms = result.RmsResidual;
    }
  }
  return best;
}
} // namespace af
