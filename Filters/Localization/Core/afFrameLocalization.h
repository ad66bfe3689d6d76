/**
 * @file afFrameLocalization.h
 * @brief Locates a stereotactic frame from the rod sections of its N-localizers (thesis 2.3.2).
 *
 * A slice cuts an N-localizer's three coplanar rods in three collinear points a, m, b: a and b on
 * the parallel rods, m on the diagonal that runs from the first rod's start to the second rod's
 * end. The line of the slice through the plate crosses the diagonal at the fraction
 * s = |a m| / |a b| of the way from the first rod to the second, whatever the slice's tilt, so the
 * diagonal section lies at frame point D0 + s (D1 - D0) (the N-localizer equation). Each N cut by a
 * slice gives one point pair (scanner mm, frame mm); over all slices they fix frameFromScanner by
 * least squares (rigid by default).
 *
 * Steps: collinear triples spaced like the model's localizers are found in each slice; triples of
 * the same N in nearby slices are linked into tracks; tracks are assigned to the model's
 * localizers (and their direction, first rod vs second) by the assignment whose rigid fit has the
 * smallest residual, starting from every pair of tracks; the transform is refitted with outlier
 * rejection; slices with three or more N sections also get their own transform, so motion between
 * slices shows.
 *
 * A result is refused, with a message that says what to check, unless (1) every localizer of the
 * modality is found in the slices that cut it (a few missed), (2) the fit explains the sections
 * within a rod diameter, and (3) the frame lies within 60 degrees of the model's nominal
 * orientation. A section whose parallel-rod sections lie farther from their rods than the rod's
 * radius plus the collinearity tolerance is never used: a blob beside a rod that has ended is not
 * its section.
 */
#pragma once

#include "afFrameModel.h"
#include "afLandmarkRegistration.h"

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace af
{
/// Largest angle between the fitted frame and the model's nominal orientation in patient (LPS)
/// coordinates, degrees: a head is turned in a frame and a frame on a table by tens of degrees.
constexpr double NominalToleranceDegrees = 60.0;

/// A rod section found or picked in one slice.
struct RodPoint
{
  int Slice = 0;
  Vec3 Scanner = Vec3::Zero(); ///< centre of the section, scanner (volume physical) mm
};

/// Three collinear rod sections of one N-localizer in one slice.
struct NSection
{
  int Slice = 0;
  int Track = -1;
  int Localizer = -1; ///< model localizer, -1 when not assigned
  std::array<int, 3> Points{ -1, -1,
                             -1 }; ///< first rod, diagonal, second rod (indices into the points)
  double Ratio = 0.0;              ///< s = |a m| / |a b| from the first rod, 0..1
  Vec3 Scanner = Vec3::Zero();     ///< the diagonal section, scanner mm
  Vec3 Frame = Vec3::Zero();       ///< its frame position from the N-localizer equation
  double Residual = std::numeric_limits<double>::quiet_NaN(); ///< |T(Scanner) - Frame|, mm
  /// The larger distance of the two parallel-rod sections from their rods under the fit, mm
  double RodDistance = std::numeric_limits<double>::quiet_NaN();
  bool Used = false;    ///< kept by the outlier rejection and the rod gate
  bool OffRod = false;  ///< not used: a parallel-rod section lies off its rod (RodDistance)
  bool Outlier = false; ///< not used: the diagonal residual is an outlier
};

struct SliceLocalization
{
  int Slice = 0;
  int Sections = 0;                                      ///< N sections assigned in this slice
  int Used = 0;                                          ///< of them, kept by the outlier rejection
  double Rms = std::numeric_limits<double>::quiet_NaN(); ///< residual of its sections, mm
  bool HasTransform = false; ///< three or more sections: the slice's own rigid fit
  Mat4 FrameFromScanner = Mat4::Identity();
  double DeviationMm =
    std::numeric_limits<double>::quiet_NaN(); ///< from the global fit at the sections' centre
  double DeviationDegrees = std::numeric_limits<double>::quiet_NaN();
};

/// The slices of a volume: slice k's voxel (i, j) centre is Origin + ScannerFromIndex (i, j, k).
struct SliceStack
{
  Vec3 Origin = Vec3::Zero();
  Mat3 ScannerFromIndex = Mat3::Identity();
  std::array<int, 3> Dimensions{ 0, 0, 0 };
};

/// Slices whose plane cuts all three rods of `localizer` inside the slice's field of view, each
/// at least `margin` mm from the rod's ends, with the three sections at least `separation` mm
/// apart (closer, near the ends where the diagonal meets a parallel rod, they merge into one).
std::vector<int> SlicesCuttingLocalizer(const FrameLocalizer& localizer,
                                        const Mat4& scannerFromFrame, const SliceStack& stack,
                                        double margin, double separation);

struct FrameLocalizationParams
{
  TransformModel Model = TransformModel::Rigid;
  bool RejectOutliers = true;
  double OutlierFactor = 4.0;         ///< reject residuals above this many robust sigmas (per axis)
  double CollinearityTolerance = 1.0; ///< mm off the line through the outer sections
  double MaxObliquityDegrees = 45.0;  ///< largest angle between the rods and the slice normal
  double AssignmentTolerance = 3.0;   ///< RMS (mm) below which an assignment fits the model
  double SliceSpacing = 1.0;          ///< mm between consecutive slices (for linking tracks)
  std::vector<int> Localizers;        ///< model localizers to look for (empty: all)
  bool HasNominal = false;            ///< NominalFrameFromScanner breaks ties of symmetric frames
  Mat3 NominalFrameFromScanner = Mat3::Identity();
  bool HasStack = false; ///< Stack lets the result say which slices cut each localizer
  /// With Stack: refuse a localizer missing from the slices that cut it (sections found in every
  /// slice); false for picked sections, which a user places in some slices only
  bool RequireEverySlice = true;
  SliceStack Stack;
};

struct FrameLocalizationResult
{
  Mat4 FrameFromScanner = Mat4::Identity();
  double Scale = 1.0;
  double RmsResidual = 0.0; ///< RMS of the used sections' residuals, mm
  double MaxResidual = 0.0; ///< mm
  double RodRms = 0.0;      ///< RMS distance of the used parallel-rod sections to their rods, mm
  int SlicesUsed = 0;
  int SectionsUsed = 0;
  int Outliers = 0;
  bool Ambiguous = false; ///< another assignment fitted as well; the nominal orientation decided
  std::vector<int> PointLocalizer; ///< per input point: model localizer or -1
  std::vector<int> PointRod;       ///< per input point: 0 first, 1 diagonal, 2 second, -1
  std::vector<NSection> Sections;
  std::vector<SliceLocalization> Slices; ///< slices with at least one assigned section
  std::vector<int> SectionsPerLocalizer; ///< per model localizer: sections assigned
  std::vector<int> UsedPerLocalizer;     ///< per model localizer: sections used
  std::vector<int> ExpectedPerLocalizer; ///< per model localizer: slices that cut it (with Stack)
  int OffRod = 0;                        ///< sections not used because they lie off their rods
  std::vector<std::string> Warnings;
};

/// Locate the frame. Fails, saying what is missing, when no collinear triples are found, fewer
/// than two localizers are found, the sections do not fit the model, or the fit is degenerate;
/// refuses (false, with `result` filled for diagnosis) a fit that breaks the rules above.
bool LocalizeFrame(const std::vector<RodPoint>& points, const FrameModel& model,
                   const FrameLocalizationParams& params, FrameLocalizationResult& result,
                   std::string& error);

/// Distance between a localizer's two parallel rods, mm.
double ParallelRodDistance(const FrameLocalizer& localizer);
} // namespace af
