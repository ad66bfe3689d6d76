/**
 * @file afLocalizationInputs.h
 * @brief What a frame localisation looks for in a volume, before any rod is found: the modality,
 * the localizers it images and their rods' geometry, how long a rod section can be in a slice, and
 * the rod sections a user picked, snapped to the slices they lie on.
 *
 * The slices are the volume's third index axis (as acquired, a gantry tilt's shear included):
 * slice k's voxel (i, j) lies at stack.Origin + stack.ScannerFromIndex (i, j, k), scanner mm.
 */
#pragma once

#include "afFrameLocalization.h"
#include "afRodDetection.h"

#include <string>
#include <vector>

namespace af
{
/// Below this value (Hounsfield units: air is -1000) a volume is taken for a CT; an MR's values
/// are not negative.
constexpr double CtAirLevel = -500.0;

/// The modality whose localizers and threshold rule apply: `requested` ("CT" or "MR") when the
/// user chose one; else the volume's `recorded` modality (its field data), else "CT" when the
/// volume's `minimum` lies below CtAirLevel and "MR" otherwise. "" with `error` when the recorded
/// modality is neither CT nor MR.
std::string ResolveModality(const std::string& requested, const std::string& recorded,
                            double minimum, std::string& error);

/// The localizers of a frame model that a modality images, and their rods' extremes.
struct ModalityLocalizers
{
  std::vector<int> Localizers; ///< indices into the model's localizers
  double RodDiameter = 0.0;    ///< the largest rod diameter among them, mm
  double RodAngleDegrees = 0.0; ///< the largest angle between a first rod and its diagonal
};

/// The localizers of `model` used by `modality` (FrameLocalizer::UsedBy), in model order.
ModalityLocalizers LocalizersFor(const FrameModel& model, const std::string& modality);

/// The longest section (mm) a rod can leave in one slice: the most oblique rod (its diagonal's
/// angle to the parallel rods, tilted by up to maxObliquityDegrees more, at most 80 degrees) cut
/// through a slab one slice spacing thick, measured across the slice plane.
double MaxRodSectionLength(double rodDiameter, double rodAngleDegrees, double maxObliquityDegrees,
                           const Mat3& scannerFromIndex);

/// Picked rod sections (scanner mm) as rod points of the slices they lie on: each must lie within
/// a quarter slice (in index units) of a slice of `stack`, and keeps its picked position. "" or
/// what to fix, naming the first point that lies between slices or outside the volume.
std::string SnapPickedSections(const std::vector<Vec3>& picked, const SliceStack& stack,
                               std::vector<RodPoint>& points);

/// The sections found slice by slice (`found[k]` for slice k, pixel indices) as scanner points.
std::vector<RodPoint> RodPointsOfSlices(const std::vector<std::vector<RodSection>>& found,
                                        const SliceStack& stack);
} // namespace af
