#include "afCameraCalibration.h"

#include <Eigen/SVD>

#include <cmath>

namespace af
{
namespace
{
/// Why the point pairs cannot give a DLT (different lengths, fewer than 6, a non-finite value);
/// false then, with `error` saying so.
bool CheckDLTInput(const std::vector<Vec3>& frame, const std::vector<Vec2>& pixels,
                   std::string& error)
{
  const std::size_t n = frame.size();
  if (n != pixels.size())
  {
    error = "the 3D and 2D point lists differ in length";
    return false;
  }
  if (n < 6)
  {
    error = "a projective camera needs at least 6 markers, got " + std::to_string(n);
    return false;
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    if (!frame[i].allFinite() || !pixels[i].allFinite())
    {
      error = "marker " + std::to_string(i) + " has a non-finite coordinate";
      return false;
    }
  }
  return true;
}

/// Hartley's normalisation: the centroids, the scales and the transforms T3 (frame) and T2
/// (pixels) that move the centroids to 0 and scale by them.
struct Normalisation
{
  Vec3 C3 = Vec3::Zero();
  Vec2 C2 = Vec2::Zero();
  double S3 = 1.0, S2 = 1.0;
  Eigen::Matrix4d T3 = Eigen::Matrix4d::Identity();
  Eigen::Matrix3d T2 = Eigen::Matrix3d::Identity();
};

/// Whether the markers' scatter spans 3D; false, with `error` saying how it does not.
bool SpansSpace(const Eigen::Matrix3d& scatter, std::string& error)
{
  // A camera is determined only by points that span 3D.
  const Eigen::JacobiSVD<Eigen::Matrix3d> spread(scatter);
  const Vec3 sv = spread.singularValues();
  if (sv[1] <= 1e-12 * sv[0])
  {
    error = "the markers lie on one line; a projection needs markers that span 3D";
    return false;
  }
  if (sv[2] <= 1e-10 * sv[0])
  {
    error = "the markers lie in one plane; a projective camera needs markers off that plane (use "
            "both plates of the view)";
    return false;
  }
  return true;
}

/// The normalisation of the pairs; false, with `error` saying why, when the markers coincide or do
/// not span 3D.
bool Normalise(const std::vector<Vec3>& frame, const std::vector<Vec2>& pixels, Normalisation& norm,
               std::string& error)
{
  const std::size_t n = frame.size();
  Vec3 c3 = Vec3::Zero();
  Vec2 c2 = Vec2::Zero();
  for (std::size_t i = 0; i < n; ++i)
  {
    c3 += frame[i] / static_cast<double>(n);
    c2 += pixels[i] / static_cast<double>(n);
  }
  double d3 = 0.0, d2 = 0.0;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i)
  {
    d3 += (frame[i] - c3).norm() / static_cast<double>(n);
    d2 += (pixels[i] - c2).norm() / static_cast<double>(n);
    scatter += (frame[i] - c3) * (frame[i] - c3).transpose();
  }
  if (!(d3 > 0) || !(d2 > 0))
  {
    error = "the markers coincide";
    return false;
  }
  if (!SpansSpace(scatter, error))
  {
    return false;
  }
  const double s3 = std::sqrt(3.0) / d3, s2 = std::sqrt(2.0) / d2;
  norm.C3 = c3;
  norm.C2 = c2;
  norm.S3 = s3;
  norm.S2 = s2;
  norm.T3 = Eigen::Matrix4d::Identity();
  norm.T3.topLeftCorner<3, 3>() *= s3;
  norm.T3.topRightCorner<3, 1>() = -s3 * c3;
  norm.T2 = Eigen::Matrix3d::Identity();
  norm.T2.topLeftCorner<2, 2>() *= s2;
  norm.T2.topRightCorner<2, 1>() = -s2 * c2;
  return true;
}

/// The projection in normalised coordinates: the smallest right singular vector of the 2N x 12
/// system A p = 0.
Mat34 NormalisedProjection(const std::vector<Vec3>& frame, const std::vector<Vec2>& pixels,
                           const Normalisation& norm)
{
  const std::size_t n = frame.size();
  const double s3 = norm.S3, s2 = norm.S2;
  const Vec3& c3 = norm.C3;
  const Vec2& c2 = norm.C2;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 12);
  for (std::size_t i = 0; i < n; ++i)
  {
    const Eigen::Vector4d X(s3 * (frame[i].x() - c3.x()), s3 * (frame[i].y() - c3.y()),
                            s3 * (frame[i].z() - c3.z()), 1.0);
    const Vec2 x = s2 * (pixels[i] - c2);
    A.block<1, 4>(2 * i, 0) = X.transpose();
    A.block<1, 4>(2 * i, 8) = -x.x() * X.transpose();
    A.block<1, 4>(2 * i + 1, 4) = X.transpose();
    A.block<1, 4>(2 * i + 1, 8) = -x.y() * X.transpose();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXd p = svd.matrixV().col(11);
  Mat34 normalised;
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      normalised(r, c) = p[4 * r + c];
    }
  }
  return normalised;
}

/// P scaled to a unit last row and signed so that the points lie in front of the source; false,
/// with `error` saying so, when P is degenerate.
bool ScaleInFront(const std::vector<Vec3>& frame, Mat34& P, std::string& error)
{
  const double scale = P.row(2).head<3>().norm();
  if (!(scale > 0) || !P.allFinite())
  {
    error = "the DLT solution is degenerate; check that the markers are matched correctly";
    return false;
  }
  P /= scale;
  double depth = 0.0;
  for (const Vec3& X : frame)
  {
    depth += ProjectiveDepth(P, X);
  }
  if (depth < 0)
  {
    P = -P;
  }
  return true;
}
} // namespace

bool EstimateProjectionDLT(const std::vector<Vec3>& frame, const std::vector<Vec2>& pixels,
                           Mat34& P, std::string& error)
{
  if (!CheckDLTInput(frame, pixels, error))
  {
    return false;
  }

  // Normalise: centroids at 0, mean distance sqrt(3) in 3D and sqrt(2) in 2D (Hartley).
  Normalisation norm;
  if (!Normalise(frame, pixels, norm, error))
  {
    return false;
  }

  // The 2N x 12 system A p = 0 in normalised coordinates; p is its smallest right singular vector.
  const Mat34 normalised = NormalisedProjection(frame, pixels, norm);
  P = norm.T2.inverse() * normalised * norm.T3;

  // Unit last row, points in front of the source.
  return ScaleInFront(frame, P, error);
}
} // namespace af
