/**
 * @file afLandmarkRegistration.h
 * @brief Point-pair registration in closed form, with fiducial and predicted target errors.
 *
 * Rigid and similarity transforms come from the SVD of the cross-covariance of the centred point
 * sets (Arun, Horn, Umeyama); a reflection (det < 0) is resolved by flipping the axis of the
 * smallest singular value, so the result is always a proper rotation. Affine transforms are the
 * least-squares solution by QR. Collinear sets are refused; coplanar sets determine rigid and
 * similarity transforms uniquely but not affine ones (refused).
 *
 * Errors (Fitzpatrick, West and Maurer 1998), for isotropic fiducial localisation error FLE:
 * <FRE^2> = (1 - 2/N) <FLE^2> for a rigid fit of N points, so FLE is estimated from the residuals
 * as FLE^2 = FRE^2 N / (N - 2); the expected target error at r is <TRE^2(r)> = <FLE^2> / N * (1 +
 * 1/3 sum_k d_k^2 / f_k^2), with d_k the distance of r from the k-th principal axis of the
 * fiducials and f_k the RMS distance of the fiducials from that axis.
 */
#pragma once

#include "afRigidTransform.h"

#include <string>
#include <vector>

namespace af
{
enum class TransformModel
{
  Rigid = 0,
  Similarity = 1,
  Affine = 2
};

struct LandmarkRegistration
{
  Mat4 FixedFromMoving = Mat4::Identity();
  double Scale = 1.0;            ///< similarity scale (1 for rigid; the mean for affine)
  std::vector<double> Residuals; ///< |T(moving_i) - fixed_i|, mm
  double FreRms = 0.0;           ///< RMS of the residuals, mm
  double FleRms = 0.0;           ///< FLE estimated from FRE (rigid formula), mm
  bool Coplanar = false;         ///< the moving points lie in one plane
  bool Reflected = false;        ///< the best orthogonal fit was a reflection, and was corrected
};

/// Fit fixed = T(moving). Fails with a message for fewer than 3 (affine: 4) pairs, mismatched
/// sizes, non-finite coordinates, collinear points, or coplanar points with the affine model.
bool RegisterLandmarks(const std::vector<Vec3>& moving, const std::vector<Vec3>& fixed,
                       TransformModel model, LandmarkRegistration& result, std::string& error);

/// Root of the expected squared target registration error at `target` (same space as `fiducials`)
/// for a rigid fit with the given RMS fiducial localisation error.
double PredictedTargetError(const std::vector<Vec3>& fiducials, double fleRms, const Vec3& target);
} // namespace af
