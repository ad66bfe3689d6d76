#include "afProjection.h"

#include <Eigen/QR>

#include <cmath>

namespace af
{
Mat34 ComposeProjection(const Mat3& K, const Mat3& R, const Vec3& t)
{
  Mat34 Rt;
  Rt.leftCols<3>() = R;
  Rt.col(3) = t;
  return K * Rt;
}

Mat3 RotationLookingAlong(const Vec3& forward, const Vec3& down)
{
  const Vec3 f = forward.normalized();
  const Vec3 v = (down - down.dot(f) * f).normalized();
  Mat3 R;
  R.row(0) = v.cross(f).transpose();
  R.row(1) = v.transpose();
  R.row(2) = f.transpose();
  return R;
}

bool NormalizeProjection(Mat34& P, bool mirrored)
{
  if (!P.allFinite())
  {
    return false;
  }
  const Mat3 M = P.leftCols<3>();
  const double det = M.determinant();
  const double rowNorm = P.row(2).head<3>().norm();
  // Relative singularity test: det scales with the cube of the matrix's size.
  const double scale = M.norm();
  if (rowNorm == 0.0 || !(std::abs(det) > 1e-12 * scale * scale * scale))
  {
    return false;
  }
  P /= rowNorm;
  if ((det > 0) == mirrored)
  {
    P = -P;
  }
  return true;
}

bool DecomposeProjection(const Mat34& input, CameraDecomposition& out)
{
  Mat34 P = input;
  if (!NormalizeProjection(P))
  {
    return false;
  }
  // RQ decomposition of M = K R through the QR decomposition of the row-and-column reversed M^T.
  const Mat3 M = P.leftCols<3>();
  Mat3 flip = Mat3::Zero();
  flip(0, 2) = flip(1, 1) = flip(2, 0) = 1.0;
  const Mat3 A = (flip * M).transpose();
  Eigen::HouseholderQR<Mat3> qr(A);
  const Mat3 Q = qr.householderQ();
  const Mat3 Rq = qr.matrixQR().triangularView<Eigen::Upper>();
  Mat3 K = flip * Rq.transpose() * flip;
  Mat3 R = flip * Q.transpose();
  // Make K's diagonal positive; each sign flip moves to the matching row of R.
  for (int i = 0; i < 3; ++i)
  {
    if (K(i, i) < 0)
    {
      K.col(i) *= -1.0;
      R.row(i) *= -1.0;
    }
  }
  // det(M) > 0 and a positive diagonal of K give det(R) = +1; K(2, 2) is 1 after normalisation.
  const double k22 = K(2, 2);
  out.K = K / k22;
  out.R = R;
  out.T = K.inverse() * P.col(3);
  out.Source = -R.transpose() * out.T;
  out.Fu = out.K(0, 0);
  out.Fv = out.K(1, 1);
  out.Skew = out.K(0, 1);
  out.U0 = out.K(0, 2);
  out.V0 = out.K(1, 2);
  return std::isfinite(out.Fu) && std::isfinite(out.Fv);
}
} // namespace af
