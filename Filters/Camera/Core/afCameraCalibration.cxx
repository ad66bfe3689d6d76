#include "afCameraCalibration.h"
#include "afCameraModelSelection.h"
#include "afCameraRefinement.h"
#include "afText.h"

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <sstream>

namespace af
{
namespace
{
struct ModelFit
{
  CameraModel Model;
  CameraState State;
  double Cost = 0.0;
  int Iterations = 0;
  bool Valid = false;
};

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

int CameraModelDegrees(CameraModel model)
{
  return model == CameraModel::Projective ? 11 : model == CameraModel::Pinhole ? 9 : 6;
}
const char* CameraModelName(CameraModel model)
{
  switch (model)
  {
    case CameraModel::Projective:
      return "Projective";
    case CameraModel::Pinhole:
      return "Pinhole";
    case CameraModel::KnownIntrinsics:
      return "Known Intrinsics";
    case CameraModel::Automatic:
      return "Automatic";
  }
  return "Unknown";
}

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

namespace af
{
namespace
{
/// Reprojection errors of all markers under a refined fit of the markers in `use`, with the
/// model the caller asked for (Pinhole for Automatic, Known Intrinsics when they are known).
bool TrialErrors(const std::vector<Vec3>& frame, const std::vector<Vec2>& pixels,
                 const CameraFitOptions& options, const std::vector<int>& use,
                 std::vector<double>& errors)
{
  std::vector<Vec3> X;
  std::vector<Vec2> x;
  for (int i : use)
  {
    X.push_back(frame[i]);
    x.push_back(pixels[i]);
  }
  Mat34 P;
  std::string ignored;
  if (!EstimateProjectionDLT(X, x, P, ignored) || P.leftCols<3>().determinant() < 0)
  {
    return false;
  }
  CameraState state;
  if (!StateFromProjection(P, state))
  {
    return false;
  }
  CameraModel model = options.Model;
  if (model == CameraModel::Automatic)
  {
    model = options.HasKnownIntrinsics ? CameraModel::KnownIntrinsics : CameraModel::Pinhole;
  }
  if (model == CameraModel::Pinhole)
  {
    state.Fu = state.Fv = 0.5 * (state.Fu + state.Fv);
    state.Skew = 0.0;
  }
  else if (model == CameraModel::KnownIntrinsics)
  {
    state.Fu = options.KnownK(0, 0);
    state.Skew = options.KnownK(0, 1);
    state.U0 = options.KnownK(0, 2);
    state.Fv = options.KnownK(1, 1);
    state.V0 = options.KnownK(1, 2);
  }
  int iterations = 0;
  Refine(state, model, frame, pixels, use, options.MaxIterations, iterations);
  const Mat34 fitted = state.Projection();
  errors.resize(frame.size());
  for (std::size_t i = 0; i < frame.size(); ++i)
  {
    errors[i] = ProjectiveDepth(fitted, frame[i]) * ProjectiveDepth(fitted, frame[use[0]]) > 0
      ? (Project(fitted, frame[i]) - pixels[i]).norm()
      : std::numeric_limits<double>::infinity();
  }
  return true;
}

/// The sets of markers whose refined fits propose the inliers: for up to 30 markers all of them
/// and every set that leaves out one marker, or two (`leaveTwo`); for more, 300 random samples
/// of 7.
std::vector<std::vector<int>> InlierTrials(int n, bool leaveTwo)
{
  std::vector<std::vector<int>> trials;
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  if (n <= 30)
  {
    trials.push_back(all);
    for (int a = 0; a < n; ++a)
    {
      std::vector<int> t;
      for (int i = 0; i < n; ++i)
      {
        if (i != a)
        {
          t.push_back(i);
        }
      }
      trials.push_back(t);
      for (int b = a + 1; b < n && leaveTwo; ++b)
      {
        std::vector<int> u;
        for (int i : t)
        {
          if (i != b)
          {
            u.push_back(i);
          }
        }
        trials.push_back(u);
      }
    }
  }
  else
  {
    std::mt19937 rng(12345);
    for (int t = 0; t < 300; ++t)
    {
      std::vector<int> sample = all;
      std::shuffle(sample.begin(), sample.end(), rng);
      sample.resize(7);
      trials.push_back(sample);
    }
  }
  return trials;
}

/// The markers within the inlier threshold of the camera refined on `trial`, and the sum of their
/// squared errors; false when the trial has fewer than 6 markers or its camera fails.
bool TrialInliers(const std::vector<Vec3>& frame, const std::vector<Vec2>& pixels,
                  const CameraFitOptions& options, const std::vector<int>& trial,
                  std::vector<int>& inliers, double& cost)
{
  if (trial.size() < 6)
  {
    return false;
  }
  std::vector<double> errors;
  if (!TrialErrors(frame, pixels, options, trial, errors))
  {
    return false;
  }
  inliers.clear();
  cost = 0.0;
  for (int i = 0; i < static_cast<int>(frame.size()); ++i)
  {
    if (errors[i] <= options.InlierThreshold)
    {
      inliers.push_back(i);
      cost += errors[i] * errors[i];
    }
  }
  return true;
}

/// The largest set of markers that one camera of the requested model explains within the inlier
/// threshold: every set that leaves out at most two markers is refined (the fit itself, not a
/// minimal sample, decides; a 6-marker DLT has too little redundancy to expose an outlier), and
/// for many markers 6-marker DLT samples (RANSAC) propose the sets.
bool RobustInliers(const std::vector<Vec3>& frame, const std::vector<Vec2>& pixels,
                   const CameraFitOptions& options, std::vector<int>& best, std::string& error)
{
  const int n = static_cast<int>(frame.size());
  const CameraModel model = options.Model != CameraModel::Automatic ? options.Model
    : options.HasKnownIntrinsics                                    ? CameraModel::KnownIntrinsics
                                                                    : CameraModel::Pinhole;
  // Two markers may be left out while the rest still over-determine the camera.
  const bool leaveTwo = 2 * (n - 2) - CameraModelDegrees(model) >= 3;
  std::size_t bestCount = 0;
  double bestCost = std::numeric_limits<double>::infinity();
  for (const std::vector<int>& trial : InlierTrials(n, leaveTwo))
  {
    std::vector<int> inliers;
    double cost = 0.0;
    if (!TrialInliers(frame, pixels, options, trial, inliers, cost))
    {
      continue;
    }
    if (inliers.size() > bestCount || (inliers.size() == bestCount && cost < bestCost))
    {
      bestCount = inliers.size();
      bestCost = cost;
      best = inliers;
    }
  }
  if (bestCount < 6)
  {
    error = "no 6 markers agree on a camera within " + Fixed(options.InlierThreshold, 1) +
      " px; check the marker labels or raise the inlier threshold";
    return false;
  }
  return true;
}

/// Why the markers or the options cannot be fitted; false then, with `error` saying so.
bool CheckCalibrationInput(const std::vector<Vec3>& frame, const std::vector<Vec2>& pixels,
                           const CameraFitOptions& options, std::string& error)
{
  const std::size_t n = frame.size();
  if (n != pixels.size())
  {
    error = "the 3D and 2D marker lists differ in length";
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
  if (options.Model == CameraModel::KnownIntrinsics && !options.HasKnownIntrinsics)
  {
    error = "the Known Intrinsics model needs the focal length and piercing point (from the "
            "angiogram's metadata or the properties)";
    return false;
  }
  if (!(options.InlierThreshold > 0) || options.PixelNoise < 0 ||
      !std::isfinite(options.PixelNoise) ||
      !(options.FalseAlarmRate > 0 && options.FalseAlarmRate < 0.5) ||
      !(options.MetadataFalseAlarmRate > 0 && options.MetadataFalseAlarmRate < 0.5))
  {
    error = "the inlier threshold must be positive, the pixel noise 0 (estimate) or positive and "
            "the false-alarm rates between 0 and 0.5";
    return false;
  }
  return true;
}

/// The DLT camera that starts the refinement and the markers it is fitted to (`use`): all of
/// them, or with options.Robust the largest set that one camera explains.
bool StartingProjection(const std::vector<Vec3>& frame, const std::vector<Vec2>& pixels,
                        const CameraFitOptions& options, std::vector<int>& use, Mat34& start,
                        std::string& error)
{
  use.resize(frame.size());
  std::iota(use.begin(), use.end(), 0);
  if (!EstimateProjectionDLT(frame, pixels, start, error))
  {
    return false;
  }
  if (options.Robust)
  {
    if (!RobustInliers(frame, pixels, options, use, error))
    {
      return false;
    }
    std::vector<Vec3> X;
    std::vector<Vec2> x;
    for (int i : use)
    {
      X.push_back(frame[i]);
      x.push_back(pixels[i]);
    }
    if (!EstimateProjectionDLT(X, x, start, error))
    {
      return false;
    }
  }
  return true;
}

/// The pixels to fit: u negated for a mirrored image, and the first row of `start` with it;
/// fit.Mirrored and its warning say so.
std::vector<Vec2> PixelsToFit(const std::vector<Vec2>& pixelsIn, Mat34& start, CameraFit& fit)
{
  std::vector<Vec2> pixels = pixelsIn;
  fit.Mirrored = start.leftCols<3>().determinant() < 0;
  if (fit.Mirrored)
  {
    start.row(0) *= -1.0;
    for (Vec2& p : pixels)
    {
      p.x() = -p.x();
    }
    fit.Warnings.push_back("the image is mirrored (det P < 0): the u axis points the other way; "
                           "check how the angiogram was stored");
  }
  return pixels;
}

/// The requested model, or for Automatic every model the metadata allow, the largest first.
std::vector<CameraModel> CandidateModels(const CameraFitOptions& options)
{
  std::vector<CameraModel> models;
  if (options.Model == CameraModel::Automatic)
  {
    models = { CameraModel::Projective, CameraModel::Pinhole };
    if (options.HasKnownIntrinsics)
    {
      models.push_back(CameraModel::KnownIntrinsics);
    }
  }
  else
  {
    models = { options.Model };
  }
  return models;
}

/// What every model's refinement fits: the markers in `Use`, their pixels with u negated for a
/// mirrored image, and the options.
struct FitProblem
{
  const std::vector<Vec3>& Frame;
  const std::vector<Vec2>& Pixels;
  const std::vector<int>& Use;
  const CameraFitOptions& Options;
  bool Mirrored = false;
};

/// The camera `s` with the constraints of `model`: equal focal lengths and no skew (Pinhole), or
/// the known intrinsics (u negated for a mirrored image).
CameraState Constrain(CameraState s, CameraModel model, const FitProblem& problem)
{
  if (model == CameraModel::Pinhole)
  {
    s.Fu = s.Fv = 0.5 * (s.Fu + s.Fv);
    s.Skew = 0.0;
  }
  else if (model == CameraModel::KnownIntrinsics)
  {
    const Mat3& K = problem.Options.KnownK;
    s.Fu = problem.Mirrored ? -K(0, 0) : K(0, 0);
    s.Skew = problem.Mirrored ? -K(0, 1) : K(0, 1);
    s.U0 = problem.Mirrored ? -K(0, 2) : K(0, 2);
    s.Fv = K(1, 1);
    s.V0 = K(1, 2);
  }
  return s;
}

/// The best refinement of `model` from the DLT camera and from every larger model's fit in
/// `fits`: a smaller model's least squares must not stop in a local minimum above what the larger
/// fit hands it, or the test between them sees a misfit that is not there.
ModelFit FitModel(CameraModel model, const CameraState& initial, const std::vector<ModelFit>& fits,
                  const FitProblem& problem)
{
  const int maxIterations = problem.Options.MaxIterations;
  std::vector<CameraState> starts = { Constrain(initial, model, problem) };
  for (const ModelFit& f : fits)
  {
    if (f.Valid)
    {
      starts.push_back(Constrain(f.State, model, problem));
    }
  }
  // A model asked for alone starts from the next larger model's fit as well, as in Automatic.
  const CameraModel larger =
    model == CameraModel::KnownIntrinsics ? CameraModel::Pinhole : CameraModel::Projective;
  if (fits.empty() && model != CameraModel::Projective &&
      2 * problem.Use.size() > static_cast<std::size_t>(CameraModelDegrees(larger)))
  {
    CameraState state = Constrain(initial, larger, problem);
    int ignored = 0;
    Refine(state, larger, problem.Frame, problem.Pixels, problem.Use, maxIterations, ignored);
    starts.push_back(Constrain(state, model, problem));
  }
  ModelFit best;
  best.Model = model;
  best.Cost = std::numeric_limits<double>::infinity();
  for (CameraState state : starts)
  {
    int iterations = 0;
    const double cost =
      Refine(state, model, problem.Frame, problem.Pixels, problem.Use, maxIterations, iterations);
    if (cost < best.Cost)
    {
      best.State = state;
      best.Cost = cost;
      best.Iterations = iterations;
    }
  }
  best.Valid = std::isfinite(best.Cost);
  return best;
}

/// Automatic: the least model that no larger one beats by more than the pixel noise explains
/// (`observations` residual components); fit.Model, fit.Reason and fit.Iterations say which.
const ModelFit& ChooseFit(const std::vector<ModelFit>& fits, double observations,
                          const CameraFitOptions& options, CameraFit& fit)
{
  const ModelFit* chosen = &fits[0];
  if (fits.size() > 1)
  {
    std::vector<ModelCost> costs;
    for (const ModelFit& f : fits)
    {
      costs.push_back({ f.Model, f.Cost, f.Valid });
    }
    const ModelChoice choice =
      ChooseCameraModel(costs, observations, options.PixelNoise, options.FalseAlarmRate,
                        options.MetadataFalseAlarmRate);
    chosen = &fits[choice.Index];
    fit.Reason = choice.Reason;
  }
  else
  {
    fit.Reason = std::string(CameraModelName(chosen->Model)) + " as requested";
  }
  fit.Model = chosen->Model;
  fit.Iterations = chosen->Iterations;
  return *chosen;
}

/// fit.P and fit.Camera from the fitted camera `st`, in the stored image (u = -u' when mirrored);
/// `marker` decides the sign of P (in front).
void SetCamera(const CameraState& st, const Vec3& marker, CameraFit& fit)
{
  Mat34 P = st.Projection();
  P /= P.row(2).head<3>().norm();
  if (ProjectiveDepth(P, marker) < 0)
  {
    P = -P;
  }
  fit.Camera.K << st.Fu, st.Skew, st.U0, 0.0, st.Fv, st.V0, 0.0, 0.0, 1.0;
  fit.Camera.R = st.R;
  fit.Camera.Source = st.C;
  fit.Camera.T = -st.R * st.C;
  fit.Camera.Fu = st.Fu;
  fit.Camera.Fv = st.Fv;
  fit.Camera.Skew = st.Skew;
  fit.Camera.U0 = st.U0;
  fit.Camera.V0 = st.V0;
  if (fit.Mirrored)
  {
    // Back to the stored image: u = -u'.
    P.row(0) *= -1.0;
    fit.Camera.K.row(0) *= -1.0;
    fit.Camera.Fu = -st.Fu;
    fit.Camera.Skew = -st.Skew;
    fit.Camera.U0 = -st.U0;
  }
  fit.P = P;
}

/// Every marker's residual under fit.P, which markers are inliers (`use`), and their RMS.
void SetResiduals(const std::vector<Vec3>& frame, const std::vector<Vec2>& pixelsIn,
                  const std::vector<int>& use, CameraFit& fit)
{
  const std::size_t n = frame.size();
  fit.Residuals.resize(n);
  fit.Inliers.assign(n, false);
  double inlierSum = 0.0;
  for (int i : use)
  {
    fit.Inliers[i] = true;
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    fit.Residuals[i] = (Project(fit.P, frame[i]) - pixelsIn[i]).norm();
    if (fit.Inliers[i])
    {
      inlierSum += fit.Residuals[i] * fit.Residuals[i];
    }
  }
  fit.RmsPx = std::sqrt(inlierSum / use.size());
}

/// The condition number of the column-scaled Jacobian J (k parameters), with a warning naming
/// the parameter that the markers barely fix.
void SetConditionNumber(const Eigen::MatrixXd& J, int k, CameraFit& fit)
{
  Eigen::MatrixXd scaled = J;
  for (int j = 0; j < k; ++j)
  {
    const double norm = J.col(j).norm();
    scaled.col(j) /= norm > 0 ? norm : 1.0;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(scaled, Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  fit.ConditionNumber = sv[k - 1] > 0 ? sv[0] / sv[k - 1] : std::numeric_limits<double>::infinity();
  if (!(fit.ConditionNumber < 1e6))
  {
    int worst = 0;
    svd.matrixV().col(k - 1).cwiseAbs().maxCoeff(&worst);
    fit.Warnings.push_back("the markers barely determine the " +
                           std::string(ParameterName(fit.Model, worst)) + " (condition number " +
                           Fixed(fit.ConditionNumber, 0) +
                           "); fix it from the metadata (Known Intrinsics) or add markers");
  }
}

/// The pixel noise, the condition number, the source's and the piercing point's covariances of
/// the chosen fit, and the warnings where the markers barely fix the camera.
void SetUncertainty(const ModelFit& chosen, const FitProblem& problem, double observations,
                    CameraFit& fit)
{
  const CameraState& st = chosen.State;
  const std::vector<int>& use = problem.Use;
  const int k = CameraModelDegrees(fit.Model);
  fit.PixelNoise = problem.Options.PixelNoise > 0
    ? problem.Options.PixelNoise
    : std::sqrt(chosen.Cost / std::max(1.0, observations - k));
  const Eigen::MatrixXd J = Jacobian(st, fit.Model, problem.Frame, problem.Pixels, use);
  // Condition number of the column-scaled Jacobian: which parameter the markers barely fix.
  SetConditionNumber(J, k, fit);
  const Eigen::MatrixXd covariance = fit.PixelNoise * fit.PixelNoise *
    (J.transpose() * J).completeOrthogonalDecomposition().pseudoInverse();
  fit.SourceCovariance = covariance.bottomRightCorner<3, 3>();
  if (fit.Model == CameraModel::Projective)
  {
    fit.PiercingCovariance = covariance.block<2, 2>(3, 3);
  }
  else if (fit.Model == CameraModel::Pinhole)
  {
    fit.PiercingCovariance = covariance.block<2, 2>(1, 1);
  }
  // The source's predicted error against its distance from the markers: a layout that barely
  // fixes the camera (a plate seen edge-on, markers in too narrow a cone) shows here first.
  Vec3 centroid = Vec3::Zero();
  for (int i : use)
  {
    centroid += problem.Frame[i] / static_cast<double>(use.size());
  }
  const double sourceSd = std::sqrt(std::max(0.0, fit.SourceCovariance.trace()));
  if (sourceSd > 0.01 * (st.C - centroid).norm())
  {
    fit.Warnings.push_back("the markers determine the source only to +-" + Fixed(sourceSd, 1) +
                           " mm (1 sigma at " + Fixed(fit.PixelNoise, 2) +
                           " px); use markers spread in depth or known intrinsics");
  }
  if (2 * use.size() - k < 2)
  {
    fit.Warnings.push_back(
      "only " + std::to_string(use.size()) + " markers for " + std::to_string(k) +
      " parameters: the residual cannot show the noise or a mislabelled marker");
  }
}
} // namespace

bool CalibrateCamera(const std::vector<Vec3>& frame, const std::vector<Vec2>& pixelsIn,
                     const CameraFitOptions& options, CameraFit& fit, std::string& error)
{
  fit = CameraFit();
  if (!CheckCalibrationInput(frame, pixelsIn, options, error))
  {
    return false;
  }

  // Start from the DLT on all markers, or the best consensus of 6-marker samples.
  std::vector<int> use;
  Mat34 start;
  if (!StartingProjection(frame, pixelsIn, options, use, start, error))
  {
    return false;
  }
  // A mirrored image (det < 0 with the markers in front) is fitted with u negated.
  const std::vector<Vec2> pixels = PixelsToFit(pixelsIn, start, fit);
  CameraState initial;
  if (!StateFromProjection(start, initial))
  {
    error = "the DLT camera cannot be decomposed; check the marker labels";
    return false;
  }

  // Fit the requested model, or every model the markers and metadata allow, each from the DLT
  // camera and from every larger model's fit.
  const std::vector<CameraModel> models = CandidateModels(options);
  if (use.size() * 2 <= static_cast<std::size_t>(CameraModelDegrees(models.front())))
  {
    error = "too few markers for the " + std::string(CameraModelName(models.front())) + " model";
    return false;
  }
  const FitProblem problem{ frame, pixels, use, options, fit.Mirrored };
  std::vector<ModelFit> fits;
  for (CameraModel model : models)
  {
    fits.push_back(FitModel(model, initial, fits, problem));
  }

  // Choose the model, then report its camera, residuals and uncertainty.
  const double m = 2.0 * use.size();
  const ModelFit& chosen = ChooseFit(fits, m, options, fit);
  SetCamera(chosen.State, frame[use[0]], fit);
  SetResiduals(frame, pixelsIn, use, fit);
  SetUncertainty(chosen, problem, m, fit);
  return true;
}
} // namespace af
