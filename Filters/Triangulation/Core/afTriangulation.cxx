#include "afTriangulation.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace af
{
namespace
{
constexpr double NaN = std::numeric_limits<double>::quiet_NaN();

std::string CameraName(const TriangulationParams& params, std::size_t i)
{
  if (i < params.CameraNames.size() && !params.CameraNames[i].empty())
  {
    return params.CameraNames[i];
  }
  return "camera " + std::to_string(i);
}

// One seeing camera, in the normalised coordinates Y = (X - centre) / scale.
struct View
{
  std::size_t Camera = 0;
  Mat34 P;       // normalised, in frame mm
  Mat34 PNormed; // P [scale I, centre; 0 1]: maps Y to pixels
  Vec2 Pixel;    // observed, px
  Vec3 Source;   // frame mm
  Vec3 Ray;      // unit back-projected direction of the observed pixel
};

// Reprojection residuals (observed - predicted, px) and their Jacobian d(predicted)/dY.
// Returns false where a point reaches a source's plane.
bool Evaluate(const std::vector<View>& views, const Vec3& Y, Eigen::VectorXd& r, Eigen::MatrixXd& J,
              Eigen::VectorXd* depths = nullptr)
{
  const Eigen::Index n = static_cast<Eigen::Index>(views.size());
  r.resize(2 * n);
  J.resize(2 * n, 3);
  if (depths)
  {
    depths->resize(n);
  }
  for (Eigen::Index i = 0; i < n; ++i)
  {
    const Mat34& P = views[i].PNormed;
    const Vec3 x = P.leftCols<3>() * Y + P.col(3);
    if (!(std::abs(x[2]) > 0.0) || !x.allFinite())
    {
      return false;
    }
    const double u = x[0] / x[2], v = x[1] / x[2];
    r[2 * i] = views[i].Pixel.x() - u;
    r[2 * i + 1] = views[i].Pixel.y() - v;
    // d(x0 / x2)/dY = (P0 - u P2) / x2 on the left 3x3 block.
    J.row(2 * i) = (P.row(0).head<3>() - u * P.row(2).head<3>()) / x[2];
    J.row(2 * i + 1) = (P.row(1).head<3>() - v * P.row(2).head<3>()) / x[2];
    if (depths)
    {
      (*depths)[i] = x[2];
    }
  }
  return true;
}

// The point closest to all rays in the least-squares sense (their "midpoint").
bool ClosestPointToRays(const std::vector<View>& views, Vec3& point)
{
  Mat3 A = Mat3::Zero();
  Vec3 b = Vec3::Zero();
  for (const View& view : views)
  {
    const Mat3 across = Mat3::Identity() - view.Ray * view.Ray.transpose();
    A += across;
    b += across * view.Source;
  }
  Eigen::FullPivLU<Mat3> lu(A);
  if (!lu.isInvertible())
  {
    return false;
  }
  point = lu.solve(b);
  return point.allFinite();
}
} // namespace

Vec3 ProjectionSource(const Mat34& P)
{
  return -P.leftCols<3>().inverse() * P.col(3);
}

Vec3 BackProjectDirection(const Mat34& input, const Vec2& pixel)
{
  Mat34 P = input;
  NormalizeProjection(P);
  // With det(M) > 0 and |m3| = 1, M d = (u, v, 1) gives m3 . d = 1 > 0: d points in front.
  return (P.leftCols<3>().inverse() * Vec3(pixel.x(), pixel.y(), 1.0)).normalized();
}

namespace
{
/// Why the cameras, pixels or parameters cannot be triangulated; false then, with `error`.
bool CheckTriangulationInput(const std::vector<Mat34>& cameras,
                             const std::vector<std::optional<Vec2>>& pixels,
                             const TriangulationParams& params, std::string& error)
{
  std::ostringstream message;
  if (cameras.size() != pixels.size())
  {
    message << "there are " << cameras.size() << " cameras but " << pixels.size()
            << " pixel entries; give one entry (or none) per camera";
    error = message.str();
    return false;
  }
  if (!(params.PixelNoise > 0.0) || !std::isfinite(params.PixelNoise))
  {
    message << "the pixel noise must be positive and finite (got " << params.PixelNoise << " px)";
    error = message.str();
    return false;
  }
  return true;
}

/// The cameras that see the point, each checked, its projection normalised and its ray found.
bool SeeingViews(const std::vector<Mat34>& cameras, const std::vector<std::optional<Vec2>>& pixels,
                 const TriangulationParams& params, std::vector<View>& views, std::string& error)
{
  for (std::size_t i = 0; i < cameras.size(); ++i)
  {
    if (!pixels[i])
    {
      continue;
    }
    View view;
    view.Camera = i;
    view.P = cameras[i];
    view.Pixel = *pixels[i];
    if (!view.Pixel.allFinite())
    {
      error = "the pixel of " + CameraName(params, i) + " is not finite; remove the point there";
      return false;
    }
    if (!NormalizeProjection(view.P))
    {
      error = "the projection matrix of " + CameraName(params, i) +
        " is not finite or its left 3x3 block is singular; calibrate that view again";
      return false;
    }
    view.Source = ProjectionSource(view.P);
    view.Ray = BackProjectDirection(view.P, view.Pixel);
    views.push_back(view);
  }
  return true;
}

/// Whether the rays of at least two views lie far enough apart to determine the depth.
bool CheckRays(const std::vector<View>& views, const TriangulationParams& params,
               std::string& error)
{
  std::ostringstream message;
  if (views.size() < 2)
  {
    message << "the point is seen in " << views.size()
            << " view(s); triangulation needs it in at least 2";
    error = message.str();
    return false;
  }
  double widest = 0.0;
  for (std::size_t a = 0; a < views.size(); ++a)
  {
    for (std::size_t b = a + 1; b < views.size(); ++b)
    {
      widest = std::max(
        widest,
        std::atan2(views[a].Ray.cross(views[b].Ray).norm(), views[a].Ray.dot(views[b].Ray)));
    }
  }
  if (Degrees(widest) < params.MinimumStereoAngle)
  {
    message << "the rays are " << (widest == 0.0 ? "parallel" : "nearly parallel") << " (at most "
            << Degrees(widest) << " degrees apart, below the minimum of "
            << params.MinimumStereoAngle
            << " degrees): the depth is not determined; use views further apart";
    error = message.str();
    return false;
  }
  return true;
}

/// The normalised coordinates Y = (X - Centre) / Scale of the views' PNormed.
struct Normalisation
{
  Vec3 Centre = Vec3::Zero();
  double Scale = 1.0;
};

/// Centre on the rays' closest point, scale by the mean source distance, and set every view's
/// PNormed.
bool Normalise(std::vector<View>& views, Normalisation& normed, std::string& error)
{
  Vec3 centre;
  if (!ClosestPointToRays(views, centre))
  {
    error = "the rays do not determine a point (they are parallel); use views further apart";
    return false;
  }
  double scale = 0.0;
  for (const View& view : views)
  {
    scale += (view.Source - centre).norm();
  }
  scale = std::max(scale / static_cast<double>(views.size()), 1e-6);
  Eigen::Matrix4d normedFromY = Eigen::Matrix4d::Identity();
  normedFromY.topLeftCorner<3, 3>() *= scale;
  normedFromY.topRightCorner<3, 1>() = centre;
  for (View& view : views)
  {
    view.PNormed = view.P * normedFromY;
  }
  normed.Centre = centre;
  normed.Scale = scale;
  return true;
}

/// The homogeneous DLT, u p3 - p1 = 0 and v p3 - p2 = 0, each row of unit length: Y.
bool LinearEstimate(const std::vector<View>& views, Vec3& Y, std::string& error)
{
  Eigen::MatrixXd A(2 * views.size(), 4);
  for (std::size_t i = 0; i < views.size(); ++i)
  {
    const Mat34& P = views[i].PNormed;
    const Eigen::RowVector4d rowU = views[i].Pixel.x() * P.row(2) - P.row(0);
    const Eigen::RowVector4d rowV = views[i].Pixel.y() * P.row(2) - P.row(1);
    A.row(2 * i) = rowU / std::max(rowU.norm(), 1e-300);
    A.row(2 * i + 1) = rowV / std::max(rowV.norm(), 1e-300);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d h = svd.matrixV().col(3);
  if (!(std::abs(h[3]) > 1e-12 * h.head<3>().norm()))
  {
    error = "the linear estimate lies at infinity (the rays are parallel); use views further "
            "apart";
    return false;
  }
  Y = h.head<3>() / h[3];
  return true;
}

/// Levenberg-Marquardt on the reprojection error from Y, keeping the point on its side of every
/// source plane; JtJ is J^T J at the result (normalised coordinates).
bool RefinePoint(const std::vector<View>& views, const TriangulationParams& params, Vec3& Y,
                 Eigen::Matrix3d& JtJ, int& iterations, std::string& error)
{
  Eigen::VectorXd r, depths;
  Eigen::MatrixXd J;
  if (!Evaluate(views, Y, r, J, &depths))
  {
    error = "the linear estimate lies in a camera's source plane; check that the cameras and "
            "pixels belong together";
    return false;
  }
  Eigen::VectorXd startSigns = depths.array().sign();
  double cost = r.squaredNorm();
  JtJ = J.transpose() * J;
  double lambda = 1e-3 * JtJ.diagonal().maxCoeff();
  int iteration = 0;
  for (; iteration < params.MaximumIterations && cost > 0.0; ++iteration)
  {
    const Vec3 gradient = J.transpose() * r;
    Mat3 damped = JtJ;
    damped.diagonal() += lambda * JtJ.diagonal();
    const Vec3 step = damped.ldlt().solve(gradient);
    const Vec3 trial = Y + step;
    Eigen::VectorXd rTrial, dTrial;
    Eigen::MatrixXd JTrial;
    const bool valid = step.allFinite() && Evaluate(views, trial, rTrial, JTrial, &dTrial) &&
      (dTrial.array().sign() == startSigns.array()).all();
    const double trialCost = valid ? rTrial.squaredNorm() : std::numeric_limits<double>::max();
    if (trialCost < cost)
    {
      const double decrease = cost - trialCost;
      Y = trial;
      r = rTrial;
      J = JTrial;
      depths = dTrial;
      JtJ = J.transpose() * J;
      cost = trialCost;
      lambda = std::max(lambda * 0.1, 1e-15 * JtJ.diagonal().maxCoeff());
      if (step.norm() < 1e-14 * (1.0 + Y.norm()) || decrease <= 1e-15 * trialCost)
      {
        ++iteration;
        break;
      }
    }
    else
    {
      lambda *= 10.0;
      if (lambda > 1e20 * std::max(JtJ.diagonal().maxCoeff(), 1e-300))
      {
        break;
      }
    }
  }
  iterations = iteration;
  return true;
}

/// Cheirality: whether the point lies in front of every source that sees it.
bool CheckInFront(const std::vector<View>& views, const TriangulationParams& params,
                  const Vec3& position, std::string& error)
{
  for (std::size_t i = 0; i < views.size(); ++i)
  {
    const double depth = ProjectiveDepth(views[i].P, position);
    if (!(depth > 0.0))
    {
      std::ostringstream message;
      message << "the rays meet behind the source of " << CameraName(params, views[i].Camera)
              << " (depth " << depth
              << " mm); check that the cameras and the pixels belong together";
      error = message.str();
      return false;
    }
  }
  return true;
}

/// Residuals per camera (of `cameras`), NaN where the camera does not see the point, and their
/// RMS over the views.
void SetResiduals(const std::vector<View>& views, std::size_t cameras, Triangulation& result)
{
  result.ResidualVectors.assign(cameras, Vec2::Constant(NaN));
  result.Residuals.assign(cameras, NaN);
  double sum = 0.0;
  for (std::size_t i = 0; i < views.size(); ++i)
  {
    const Vec2 residual = views[i].Pixel - Project(views[i].P, result.Position);
    result.ResidualVectors[views[i].Camera] = residual;
    result.Residuals[views[i].Camera] = residual.norm();
    sum += residual.squaredNorm();
  }
  result.ReprojectionRms = std::sqrt(sum / static_cast<double>(views.size()));
}

/// Covariance sigma^2 (J^T J)^-1 in mm from JtJ in normalised coordinates: J in px/mm is
/// J_Y / scale. Fails where the point is not determined in every direction.
bool SetCovariance(const Eigen::Matrix3d& JtJ, double scale, const TriangulationParams& params,
                   Triangulation& result, std::string& error)
{
  const Mat3 information = JtJ / (scale * scale);
  Eigen::SelfAdjointEigenSolver<Mat3> eigen(information);
  const Vec3 lambdas = eigen.eigenvalues();
  result.Condition =
    lambdas[0] > 0.0 ? lambdas[2] / lambdas[0] : std::numeric_limits<double>::infinity();
  if (!(lambdas[0] > 0.0) || !(result.Condition <= params.MaximumCondition))
  {
    std::ostringstream message;
    message << "the point is not determined in every direction (J^T J has condition "
            << result.Condition << ", above " << params.MaximumCondition
            << "); use views further apart";
    error = message.str();
    return false;
  }
  const double sigma2 = params.PixelNoise * params.PixelNoise;
  result.Covariance = sigma2 * eigen.eigenvectors() * lambdas.cwiseInverse().asDiagonal() *
    eigen.eigenvectors().transpose();
  return true;
}

/// The mean viewing direction, the stereo angle, and the uncertainty along and across it.
void SetViewingGeometry(const std::vector<View>& views, Triangulation& result)
{
  Vec3 mean = Vec3::Zero();
  std::vector<Vec3> rays;
  for (const View& view : views)
  {
    rays.push_back((result.Position - view.Source).normalized());
    mean += rays.back();
  }
  result.ViewingDirection = mean.normalized();
  double angle = 0.0;
  for (std::size_t a = 0; a < rays.size(); ++a)
  {
    for (std::size_t b = a + 1; b < rays.size(); ++b)
    {
      angle = std::max(angle, std::atan2(rays[a].cross(rays[b]).norm(), rays[a].dot(rays[b])));
    }
  }
  result.StereoAngle = Degrees(angle);
  const Vec3& d = result.ViewingDirection;
  const double along = d.dot(result.Covariance * d);
  result.DepthUncertainty = std::sqrt(std::max(along, 0.0));
  result.LateralUncertainty = std::sqrt(std::max(result.Covariance.trace() - along, 0.0) / 2.0);
}
} // namespace

bool TriangulatePoint(const std::vector<Mat34>& cameras,
                      const std::vector<std::optional<Vec2>>& pixels,
                      const TriangulationParams& params, Triangulation& result, std::string& error)
{
  result = Triangulation();
  if (!CheckTriangulationInput(cameras, pixels, params, error))
  {
    return false;
  }

  // Check and normalise every seeing camera.
  std::vector<View> views;
  if (!SeeingViews(cameras, pixels, params, views, error))
  {
    return false;
  }
  result.ViewCount = static_cast<int>(views.size());
  // Refuse (near) parallel rays before solving: their intersection is not determined.
  if (!CheckRays(views, params, error))
  {
    return false;
  }

  // Normalise the coordinates, start from the linear estimate and refine it.
  Normalisation normed;
  Vec3 Y;
  if (!Normalise(views, normed, error) || !LinearEstimate(views, Y, error))
  {
    return false;
  }
  result.LinearPosition = normed.Centre + normed.Scale * Y;
  Eigen::Matrix3d JtJ;
  if (!RefinePoint(views, params, Y, JtJ, result.Iterations, error))
  {
    return false;
  }
  result.Position = normed.Centre + normed.Scale * Y;

  // The point must lie in front of every source that sees it; then its residuals, covariance and
  // viewing geometry.
  if (!CheckInFront(views, params, result.Position, error))
  {
    return false;
  }
  SetResiduals(views, cameras.size(), result);
  if (!SetCovariance(JtJ, normed.Scale, params, result, error))
  {
    return false;
  }
  SetViewingGeometry(views, result);
  return true;
}
} // namespace af
