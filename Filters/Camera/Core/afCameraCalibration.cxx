#include "afCameraCalibration.h"
#include "afCameraModelSelection.h"
#include "afCameraRefinement.h"
#include "afRobustInliers.h"
#include "afText.h"

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace af
{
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
