/**
 * @file afCameraModelSelection.h
 * @brief The least camera model the markers support: nested likelihood-ratio tests (internal to
 * afCameraCalibration).
 *
 * The models are nested: Known Intrinsics (6 DoF) inside Pinhole (9) inside Projective (11). A
 * larger model always lowers the squared reprojection error J; under isotropic Gaussian pixel noise
 * of standard deviation sigma the drop (J_small - J_large) / sigma^2 of a correct small model is
 * chi-square distributed with as many degrees of freedom as the large model adds. A model is
 * rejected only when a larger model lowers J by more than noise would at the false-alarm rate:
 * the chi-square test when sigma is given, the F test (sigma^2 estimated from the largest model's
 * residual) when it is not. The least model that no larger one rejects is chosen. Metadata
 * (Known Intrinsics) are overruled at a smaller rate than a fitted model: a false alarm there
 * throws away the focal length and piercing point, which costs the most held-out accuracy.
 */
#pragma once

#include "afCameraCalibration.h"

#include <string>
#include <vector>

namespace af
{
/// P(X > x) for X chi-square distributed with `dof` degrees of freedom.
double ChiSquareSurvival(double x, double dof);

/// P(F > f) for F distributed as F(d1, d2).
double FSurvival(double f, double d1, double d2);

/// One fitted model: its squared reprojection error over the markers used.
struct ModelCost
{
  CameraModel Model = CameraModel::Projective;
  double Cost = 0.0; ///< sum of squared residuals, px^2
  bool Valid = false;
};

struct ModelChoice
{
  int Index = 0;      ///< into the candidates
  std::string Reason; ///< the tests in words, with their statistics and threshold
};

/// Choose among fitted models (any order) from `observations` residual components (2 per
/// marker). `pixelNoise` > 0 is the given sigma (px); 0 estimates it from the largest model.
/// Known Intrinsics (the metadata) are overruled at `metadataFalseAlarmRate`, the other models at
/// `falseAlarmRate`.
ModelChoice ChooseCameraModel(const std::vector<ModelCost>& candidates, double observations,
                              double pixelNoise, double falseAlarmRate,
                              double metadataFalseAlarmRate);
} // namespace af
