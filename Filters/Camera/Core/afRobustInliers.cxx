#include "afRobustInliers.h"
#include "afCameraRefinement.h"
#include "afText.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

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
} // namespace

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
} // namespace af
