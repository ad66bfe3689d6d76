#include "afLandmarkRegistration.h"

#include <Eigen/Dense>

#include <cmath>
#include <sstream>

namespace af
{
namespace
{
Vec3 Centroid(const std::vector<Vec3>& points)
{
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : points)
  {
    c += p;
  }
  return c / static_cast<double>(points.size());
}

// Singular values of the centred points: how many directions they span, relative to their size.
Vec3 Spread(const std::vector<Vec3>& points, const Vec3& centre)
{
  Eigen::Matrix<double, Eigen::Dynamic, 3> m(points.size(), 3);
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    m.row(i) = (points[i] - centre).transpose();
  }
  return Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 3>>(m).singularValues();
}

/// Why the pairs cannot be registered by `model` (sizes differ, too few, a non-finite
/// coordinate); "" when they can be tried.
std::string CheckPairs(const std::vector<Vec3>& moving, const std::vector<Vec3>& fixed,
                       TransformModel model)
{
  const std::size_t n = moving.size();
  const std::size_t needed = model == TransformModel::Affine ? 4 : 3;
  if (n != fixed.size())
  {
    return "the point sets differ in size (" + std::to_string(n) + " and " +
      std::to_string(fixed.size()) + "); every moving point needs its fixed partner";
  }
  if (n < needed)
  {
    return std::to_string(n) + " point pairs are too few: a " +
      (model == TransformModel::Affine ? std::string("affine")
                                       : std::string("rigid or similarity")) +
      " transform needs at least " + std::to_string(needed);
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    if (!moving[i].allFinite() || !fixed[i].allFinite())
    {
      return "point pair " + std::to_string(i) + " has a non-finite coordinate";
    }
  }
  return "";
}

/// The affine fit of the centred pairs: least squares [m 1] X = f by QR (A, t, and the scale of
/// A's determinant).
void FitAffine(const std::vector<Vec3>& moving, const std::vector<Vec3>& fixed, const Vec3& cm,
               const Vec3& cf, Mat3& A, Vec3& t, LandmarkRegistration& result)
{
  const std::size_t n = moving.size();
  Eigen::MatrixXd M(n, 4), F(n, 3);
  for (std::size_t i = 0; i < n; ++i)
  {
    M.row(i) << (moving[i] - cm).transpose(), 1.0;
    F.row(i) = (fixed[i] - cf).transpose();
  }
  const Eigen::MatrixXd X = M.colPivHouseholderQr().solve(F);
  A = X.topRows<3>().transpose();
  t = cf + X.row(3).transpose() - A * cm;
  result.Scale = std::cbrt(std::abs(A.determinant()));
}

/// The rigid or similarity fit of the centred pairs (Umeyama: the SVD of the cross-covariance,
/// the nearest proper rotation, and the scale for a similarity).
void FitOrthogonal(const std::vector<Vec3>& moving, const std::vector<Vec3>& fixed, const Vec3& cm,
                   const Vec3& cf, TransformModel model, Mat3& A, Vec3& t,
                   LandmarkRegistration& result)
{
  const std::size_t n = moving.size();
  Mat3 H = Mat3::Zero();
  double movingVariance = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const Vec3 a = moving[i] - cm, b = fixed[i] - cf;
    H += b * a.transpose();
    movingVariance += a.squaredNorm();
  }
  Eigen::JacobiSVD<Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Vec3 d = Vec3::Ones();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0)
  {
    d[2] = -1.0; // the nearest proper rotation
    result.Reflected = !result.Coplanar;
  }
  const Mat3 R = svd.matrixU() * d.asDiagonal() * svd.matrixV().transpose();
  double scale = 1.0;
  if (model == TransformModel::Similarity)
  {
    scale = (svd.singularValues().cwiseProduct(d)).sum() / movingVariance;
  }
  A = scale * R;
  t = cf - A * cm;
  result.Scale = scale;
}
} // namespace

bool RegisterLandmarks(const std::vector<Vec3>& moving, const std::vector<Vec3>& fixed,
                       TransformModel model, LandmarkRegistration& result, std::string& error)
{
  const std::string problem = CheckPairs(moving, fixed, model);
  if (!problem.empty())
  {
    error = problem;
    return false;
  }
  const std::size_t n = moving.size();
  const Vec3 cm = Centroid(moving), cf = Centroid(fixed);
  const Vec3 spread = Spread(moving, cm);
  const double size = spread[0];
  if (!(size > 0) || spread[1] < 1e-9 * size * std::sqrt(static_cast<double>(n)) ||
      spread[1] < 1e-12)
  {
    error =
      "the moving points are collinear (or coincide): a line does not fix a rotation about itself";
    return false;
  }
  result = LandmarkRegistration();
  result.Coplanar = spread[2] < 1e-9 * size;
  if (model == TransformModel::Affine && result.Coplanar)
  {
    error = "the moving points are coplanar: an affine transform is undetermined off their plane; "
            "use a rigid or similarity model, or add a point off the plane";
    return false;
  }

  Mat3 A;
  Vec3 t;
  if (model == TransformModel::Affine)
  {
    FitAffine(moving, fixed, cm, cf, A, t, result);
  }
  else
  {
    FitOrthogonal(moving, fixed, cm, cf, model, A, t, result);
  }
  result.FixedFromMoving.topLeftCorner<3, 3>() = A;
  result.FixedFromMoving.topRightCorner<3, 1>() = t;

  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const double r = (A * moving[i] + t - fixed[i]).norm();
    result.Residuals.push_back(r);
    sum += r * r;
  }
  result.FreRms = std::sqrt(sum / n);
  result.FleRms = n > 2 ? result.FreRms * std::sqrt(static_cast<double>(n) / (n - 2)) : 0.0;
  return true;
}

double PredictedTargetError(const std::vector<Vec3>& fiducials, double fleRms, const Vec3& target)
{
  const std::size_t n = fiducials.size();
  if (n < 3)
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const Vec3 c = Centroid(fiducials);
  Mat3 covariance = Mat3::Zero();
  for (const Vec3& p : fiducials)
  {
    covariance += (p - c) * (p - c).transpose();
  }
  Eigen::SelfAdjointEigenSolver<Mat3> eigen(covariance);
  double sum = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    const Vec3 axis = eigen.eigenvectors().col(k);
    // Squared distance from the k-th principal axis, of the target and (mean) of the fiducials.
    const Vec3 r = target - c;
    const double dk2 = r.squaredNorm() - std::pow(r.dot(axis), 2);
    double fk2 = 0.0;
    for (const Vec3& p : fiducials)
    {
      const Vec3 q = p - c;
      fk2 += q.squaredNorm() - std::pow(q.dot(axis), 2);
    }
    fk2 /= n;
    sum += dk2 / fk2;
  }
  return std::sqrt(fleRms * fleRms / n * (1.0 + sum / 3.0));
}
} // namespace af
