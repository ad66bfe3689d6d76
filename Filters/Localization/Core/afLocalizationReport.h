/**
 * @file afLocalizationReport.h
 * @brief What a frame localisation says about each rod section and in sum: where the fit puts a
 * section, where the model says it should be, why a section was left out, and the summary a user
 * reads.
 */
#pragma once

#include "afFrameLocalization.h"

#include <limits>
#include <string>
#include <vector>

namespace af
{
/// One rod section (an input point) under the fitted frameFromScanner.
struct SectionReport
{
  Vec3 Frame = Vec3::Zero(); ///< the section under frameFromScanner, frame mm
  int Localizer = -1;        ///< model localizer, -1 when not assigned
  int Rod = -1;              ///< 0 first, 1 diagonal, 2 second, -1 when not assigned
  bool Used = false;         ///< its N section is used by the fit
  /// Why it is not used ("" when used): an outlier, off its rod (with the distance), or not
  /// assigned to a localizer
  std::string Excluded;
  /// The diagonal section's frame point by the N-localizer equation, or the nearest point of its
  /// parallel rod (mm); NaN when not assigned
  Vec3 Model = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  double Residual = std::numeric_limits<double>::quiet_NaN(); ///< |Frame - Model|, mm
};

/// A report per input point of the localisation `result` of `points` (collinearityTolerance mm,
/// as in the fit's parameters: it names the gate of a section off its rod).
std::vector<SectionReport> ReportSections(const std::vector<RodPoint>& points,
                                          const FrameModel& model,
                                          const FrameLocalizationResult& result,
                                          double collinearityTolerance);

/// The number of sections of each slice left out because they lie off their rods, one per row of
/// result.Slices.
std::vector<int> OffRodPerSlice(const FrameLocalizationResult& result);

/// How the sections were had, for the summary: picked by the user, or found above a threshold.
struct SectionSource
{
  bool Picked = false;
  double Threshold = 0.0; ///< image units
  std::string Rule;       ///< how the threshold was chosen, in words
};

/// The summary a user reads (ParaView's information panel): the frame, the modality, where the
/// sections came from, how many were used per localizer against the slices that cut it, the
/// residuals (mm), the scale unless `rigid`, and the warnings.
std::string LocalizationSummary(const FrameModel& model, const std::string& modality,
                                const SectionSource& source, const std::vector<int>& localizers,
                                const FrameLocalizationResult& result, bool rigid);
} // namespace af
