/**
 * @file afCameraCalibration.h
 * @brief Recovers an angiogram's 3x4 projection from markers with known frame positions.
 *
 * The normalised direct linear transform (Hartley: points centred and scaled to mean distance
 * sqrt(3) in 3D and sqrt(2) in 2D, P from the SVD of the 2N x 12 system) starts a Levenberg-Marquardt
 * refinement of the reprojection error, which is the maximum-likelihood estimate under isotropic
 * Gaussian pixel noise. The camera is parameterised with only the degrees of freedom its model
 * has: Projective (11), Pinhole (square pixels, zero skew: 9), Known Intrinsics (pose only: 6).
 * Automatic fits every model the markers and metadata allow and keeps the least one that no larger
 * model beats in a likelihood-ratio test (afCameraModelSelection.h).
 */
#pragma once

#include "afProjection.h"

#include <string>
#include <vector>

namespace af
{
enum class CameraModel
{
  Projective = 0,      ///< 11 DoF: fu, fv, skew, u0, v0, rotation, source
  Pinhole = 1,         ///< 9 DoF: f, u0, v0, rotation, source (square pixels, zero skew)
  KnownIntrinsics = 2, ///< 6 DoF: rotation, source (K given)
  Automatic = 3        ///< the least model that no larger one beats beyond the pixel noise
};

const char* CameraModelName(CameraModel model);

/// Degrees of freedom of a model (11, 9 or 6).
int CameraModelDegrees(CameraModel model);

struct CameraFitOptions
{
  CameraModel Model = CameraModel::Automatic;
  bool HasKnownIntrinsics = false; ///< KnownK holds fu, fv, skew, u0, v0 (from DICOM or the user)
  Mat3 KnownK = Mat3::Identity();
  bool Robust = false;          ///< RANSAC over 6-marker samples before the refinement
  double InlierThreshold = 3.0; ///< px, for the robust fit
  double PixelNoise = 0.0;      ///< px (1 sigma); 0: estimated from the residuals
  /// Automatic: the chance per test of taking a larger model than the camera has (a false alarm)
  double FalseAlarmRate = 0.001;
  /// Automatic: the chance of overruling correct metadata (Known Intrinsics) by a fitted model
  double MetadataFalseAlarmRate = 0.0001;
  int MaxIterations = 100;
};

struct CameraFit
{
  Mat34 P = Mat34::Zero(); ///< normalised: unit last row, markers at positive depth
  CameraModel Model = CameraModel::Projective;
  std::string Reason;      ///< why this model (Automatic), in words
  CameraDecomposition Camera;
  bool Mirrored = false;   ///< the image is mirrored: det P[:, 0:3] < 0, Camera.Fu < 0
  std::vector<double> Residuals; ///< px, per marker (outliers included)
  std::vector<bool> Inliers;
  double RmsPx = 0.0;      ///< over the inliers
  double PixelNoise = 0.0; ///< sigma used for the covariances, px
  Mat3 SourceCovariance = Mat3::Zero();  ///< mm^2
  Eigen::Matrix2d PiercingCovariance = Eigen::Matrix2d::Zero(); ///< px^2
  double ConditionNumber = 0.0; ///< of the column-scaled Jacobian
  int Iterations = 0;
  std::vector<std::string> Warnings;
};

/// Fit a camera to markers (frame mm) and their pixel positions. Fails, saying why, for mismatched
/// or non-finite input, fewer markers than the model needs, degenerate layouts (the projective
/// model: one plane or one line), a missing KnownK for Known Intrinsics, or a failed robust fit.
bool CalibrateCamera(const std::vector<Vec3>& frame, const std::vector<Vec2>& pixels,
                     const CameraFitOptions& options, CameraFit& fit, std::string& error);

/// Normalised DLT from at least 6 point pairs (frame mm -> pixels). P is scaled so that its last
/// row's first three entries have unit length and the points lie at positive depth; then
/// det(P[:, 0:3]) > 0 unless the image is mirrored. Fails with a message for fewer than 6 pairs,
/// non-finite values, or points that lie on one plane or one line (P is then not determined).
bool EstimateProjectionDLT(const std::vector<Vec3>& frame, const std::vector<Vec2>& pixels, Mat34& P,
                           std::string& error);
} // namespace af
