// Automatic camera model selection: the test statistics' distributions, and on randomised C-arm
// scenes the held-out reprojection error of Automatic against the fixed models.
#include "afCameraCalibration.h"
#include "afCameraModelSelection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

namespace
{
using af::CameraModel;
using af::Mat3;
using af::Mat34;
using af::Vec2;
using af::Vec3;

/// What the detector does to a square-pixel, skew-free camera.
struct Detector
{
  double Aspect = 1.0; ///< fv / fu
  double Skew = 0.0;   ///< K(0, 1) / fu
};

struct Scene
{
  Mat34 Truth;
  Mat3 K;
  std::vector<Vec3> Markers;
  std::vector<Vec2> Pixels;
  std::vector<Vec3> HeldOut; ///< inside a head-sized ellipsoid around the frame centre
  double Noise = 0.0;        ///< px
};

/// A C-arm view of a frame's two marker plates: 8-30 markers, 0.1-1 px noise, a narrow (source
/// 0.9-1.4 m away) or wide (0.45-0.6 m) cone, plates 160-260 mm apart or, near-degenerate, only
/// 15-30 mm apart; the view within 15 degrees of the plates' normal, any roll.
Scene RandomScene(std::mt19937& rng, const Detector& detector)
{
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  Scene s;
  const int count = 8 + static_cast<int>(unit(rng) * 23.0);
  s.Noise = uniform(0.1, 1.0);
  const bool wide = unit(rng) < 0.5;
  const bool nearlyFlat = unit(rng) < 0.25;
  const double distance = wide ? uniform(450, 600) : uniform(900, 1400);
  const double sid = distance + uniform(250, 400);
  const double pixel = uniform(0.2, 0.4);
  const double separation = nearlyFlat ? uniform(15, 30) : uniform(160, 260);
  for (int i = 0; i < count; ++i)
  {
    s.Markers.emplace_back(uniform(-60, 60), uniform(-60, 60), (i % 2 ? 0.5 : -0.5) * separation);
  }
  const Mat3 R =
    af::RotationFromAnglesXYZ(Vec3(uniform(-15, 15), uniform(-15, 15), uniform(-180, 180)));
  const Vec3 source = R.transpose() * Vec3(0, 0, -distance);
  const double f = sid / pixel;
  s.K << f, detector.Skew * f, 511.5 + uniform(-40, 40), 0.0, detector.Aspect * f,
    511.5 + uniform(-40, 40), 0.0, 0.0, 1.0;
  s.Truth = af::ComposeProjection(s.K, R, -R * source);
  std::normal_distribution<double> noise(0.0, s.Noise);
  for (const Vec3& X : s.Markers)
  {
    s.Pixels.push_back(af::Project(s.Truth, X) + Vec2(noise(rng), noise(rng)));
  }
  while (s.HeldOut.size() < 200)
  {
    const Vec3 p(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    if (p.squaredNorm() <= 1.0)
    {
      s.HeldOut.push_back(p.cwiseProduct(Vec3(75, 95, 85)));
    }
  }
  return s;
}

/// RMS distance (px) between the fitted and true projections of the held-out points.
double HeldOutError(const Scene& s, const Mat34& P)
{
  double sum = 0.0;
  for (const Vec3& X : s.HeldOut)
  {
    sum += (af::Project(P, X) - af::Project(s.Truth, X)).squaredNorm();
  }
  return std::sqrt(sum / s.HeldOut.size());
}

/// The noncentrality of the test that must refute `model` in a scene: the model's squared misfit
/// of the noise-free pixels over sigma^2. Above 100 a chi-square test at a false-alarm rate of
/// 0.001 misses the misfit with a chance below 1e-6; near 10 the misfit is hidden in the noise.
double Noncentrality(const Scene& s, CameraModel model, const Mat3& knownK)
{
  af::CameraFitOptions options;
  options.Model = model;
  options.HasKnownIntrinsics = true;
  options.KnownK = knownK;
  std::vector<Vec2> exact;
  for (const Vec3& X : s.Markers)
  {
    exact.push_back(af::Project(s.Truth, X));
  }
  af::CameraFit fit;
  std::string error;
  EXPECT_TRUE(af::CalibrateCamera(s.Markers, exact, options, fit, error)) << error;
  return fit.RmsPx * fit.RmsPx * s.Markers.size() / (s.Noise * s.Noise);
}

struct Tally
{
  int Scenes = 0;
  double Ratio[3] = { 0, 0, 0 }; ///< Automatic, Pinhole, Projective: mean error / the reference's
  double MeanRatio[3] = { 0, 0, 0 }; ///< the same, as the mean of each scene's ratio
  int Chosen[3] = { 0, 0, 0 };       ///< by CameraModel: Projective, Pinhole, Known Intrinsics
  int Hidden = 0;                    ///< scenes left out: the detector's misfit hidden in the noise
};

struct Trial
{
  Detector Camera;
  CameraModel Reference = CameraModel::Pinhole; ///< the true model
  bool Known = false; ///< Known Intrinsics given: the true K, or one with a wrong focal length
  double KnownFocalScale = 1.0;
  CameraModel Rival = CameraModel::Pinhole; ///< the smaller model the truth must beat
  unsigned Seed = 1;
  int Scenes = 200;
};

/// Fit every scene with Automatic, Pinhole and Projective (and Known Intrinsics when given), and
/// average each one's held-out error over the true model's. Scenes where the true model's edge
/// over its smaller rival may be hidden in the noise (noncentrality below 100, or the noise
/// estimated from fewer than 8 residual degrees of freedom) are counted apart.
Tally Compare(const Trial& trial)
{
  std::mt19937 rng(trial.Seed);
  Tally t;
  double referenceSum = 0.0;
  for (int i = 0; i < trial.Scenes; ++i)
  {
    const Scene s = RandomScene(rng, trial.Camera);
    af::CameraFitOptions options;
    options.HasKnownIntrinsics = trial.Known;
    options.KnownK = s.K;
    options.KnownK(0, 0) *= trial.KnownFocalScale;
    options.KnownK(1, 1) *= trial.KnownFocalScale;
    // Half the scenes give the pixel noise, half leave it to the residuals.
    options.PixelNoise = i % 2 ? s.Noise : 0.0;
    if (trial.Reference != trial.Rival &&
        (Noncentrality(s, trial.Rival, options.KnownK) < 100.0 ||
         (options.PixelNoise == 0.0 && 2 * s.Markers.size() < 11 + 8)))
    {
      ++t.Hidden;
      continue;
    }
    double error[4];
    const CameraModel models[4] = { CameraModel::Automatic, CameraModel::Pinhole,
                                    CameraModel::Projective, CameraModel::KnownIntrinsics };
    for (int m = 0; m < (trial.Known ? 4 : 3); ++m)
    {
      options.Model = models[m];
      af::CameraFit fit;
      std::string why;
      EXPECT_TRUE(af::CalibrateCamera(s.Markers, s.Pixels, options, fit, why)) << why;
      error[m] = HeldOutError(s, fit.P);
      if (m == 0)
      {
        ++t.Chosen[static_cast<int>(fit.Model)];
      }
    }
    const int reference = trial.Reference == CameraModel::Pinhole ? 1
      : trial.Reference == CameraModel::Projective                ? 2
                                                                  : 3;
    for (int m = 0; m < 3; ++m)
    {
      t.Ratio[m] += error[m];
      t.MeanRatio[m] += error[m] / error[reference];
    }
    referenceSum += error[reference];
    ++t.Scenes;
  }
  for (int m = 0; m < 3; ++m)
  {
    t.Ratio[m] /= referenceSum;
    t.MeanRatio[m] /= std::max(1, t.Scenes);
  }
  std::cout << "mean held-out error / the " << af::CameraModelName(trial.Reference)
            << " fit's over " << t.Scenes << " scenes (" << t.Hidden
            << " hidden in the noise left out): Automatic " << t.Ratio[0] << ", Pinhole "
            << t.Ratio[1] << ", Projective " << t.Ratio[2] << " (mean of the scenes' ratios "
            << t.MeanRatio[0] << ", " << t.MeanRatio[1] << ", " << t.MeanRatio[2]
            << "); Automatic chose Projective " << t.Chosen[0] << ", Pinhole " << t.Chosen[1]
            << ", Known Intrinsics " << t.Chosen[2] << "\n";
  return t;
}

TEST(CameraModelSelection, TestDistributionsMatchTheirClosedForms)
{
  for (double x : { 0.01, 0.5, 2.0, 9.21, 30.0 })
  {
    // Two degrees of freedom: an exponential; one: a squared normal.
    EXPECT_NEAR(af::ChiSquareSurvival(x, 2), std::exp(-0.5 * x), 1e-12) << x;
    EXPECT_NEAR(af::ChiSquareSurvival(x, 1), std::erfc(std::sqrt(0.5 * x)), 1e-12) << x;
    for (double d2 : { 1.0, 5.0, 40.0 })
    {
      EXPECT_NEAR(af::FSurvival(x, 2, d2), std::pow(1.0 + 2.0 * x / d2, -0.5 * d2), 1e-12)
        << x << " " << d2;
    }
    // F(d1, d2) tends to chi-square(d1) / d1 as d2 grows.
    EXPECT_NEAR(af::FSurvival(x / 3.0, 3, 1e7), af::ChiSquareSurvival(x, 3), 1e-5) << x;
  }
  EXPECT_NEAR(af::ChiSquareSurvival(11.345, 3), 0.01, 1e-4);
  EXPECT_NEAR(af::ChiSquareSurvival(15.086, 5), 0.01, 1e-4);
}

// X-ray detectors have square pixels and no skew: Automatic must cost nothing against Pinhole.
TEST(CameraModelSelection, AutomaticIsAsAccurateAsPinholeOnSquarePixelDetectors)
{
  Trial trial;
  trial.Seed = 101;
  trial.Scenes = 400;
  const Tally t = Compare(trial);
  EXPECT_LE(t.Ratio[0], 1.01);
  EXPECT_GT(t.Ratio[2], 1.05) << "the projective model fits the noise";
  // About the false-alarm rate of the scenes take the larger model.
  EXPECT_LE(t.Chosen[0], t.Scenes / 50);
}

TEST(CameraModelSelection, FindsADetectorWithSkewOrUnequalPixelSizes)
{
  for (const Detector d : { Detector{ 1.04, 0.0 }, Detector{ 0.96, 0.0 }, Detector{ 1.0, 0.04 },
                            Detector{ 1.02, -0.02 } })
  {
    SCOPED_TRACE("aspect " + std::to_string(d.Aspect) + ", skew " + std::to_string(d.Skew));
    Trial trial;
    trial.Camera = d;
    trial.Reference = CameraModel::Projective;
    trial.Seed = 202;
    const Tally t = Compare(trial);
    EXPECT_GE(t.Scenes, 100);
    EXPECT_GE(t.Chosen[0], t.Scenes * 49 / 50);
    // A rare miss costs the pinhole model's error, several times the projective one's.
    EXPECT_LE(t.Ratio[0], 1.05 * t.Ratio[2]);
    EXPECT_LT(4.0 * t.Ratio[0], t.Ratio[1]);
  }
}

TEST(CameraModelSelection, UsesKnownIntrinsicsUnlessTheMarkersRefuteThem)
{
  Trial trial;
  trial.Known = true;
  trial.Reference = trial.Rival = CameraModel::KnownIntrinsics;
  trial.Seed = 303;
  trial.Scenes = 600;
  const Tally known = Compare(trial);
  EXPECT_GE(known.Chosen[2], known.Scenes * 49 / 50);
  EXPECT_LE(known.Ratio[0], 1.01);
  EXPECT_GT(known.Ratio[1], 1.05) << "the known intrinsics are better than fitting them";

  // Metadata with a focal length 5% off: where the markers can tell, they refute it.
  trial.KnownFocalScale = 1.05;
  trial.Reference = CameraModel::Pinhole;
  trial.Rival = CameraModel::KnownIntrinsics;
  trial.Seed = 404;
  const Tally wrong = Compare(trial);
  EXPECT_GE(wrong.Scenes, 100);
  EXPECT_GE(wrong.Chosen[1], wrong.Scenes * 49 / 50);
  EXPECT_LE(wrong.Ratio[0], 1.05 * wrong.Ratio[1]);
}

TEST(CameraModelSelection, ReasonNamesTheStatisticAndTheThreshold)
{
  std::mt19937 rng(505);
  const Scene s = RandomScene(rng, Detector{ 1.05, 0.0 });
  af::CameraFitOptions options;
  options.PixelNoise = s.Noise;
  af::CameraFit fit;
  std::string error;
  ASSERT_TRUE(af::CalibrateCamera(s.Markers, s.Pixels, options, fit, error)) << error;
  EXPECT_EQ(fit.Model, CameraModel::Projective) << fit.Reason;
  EXPECT_NE(fit.Reason.find("chi-square"), std::string::npos) << fit.Reason;
  EXPECT_NE(fit.Reason.find("< 0.001"), std::string::npos) << fit.Reason;
  EXPECT_NE(fit.Reason.find("given"), std::string::npos) << fit.Reason;
  options.PixelNoise = 0.0;
  ASSERT_TRUE(af::CalibrateCamera(s.Markers, s.Pixels, options, fit, error)) << error;
  EXPECT_NE(fit.Reason.find("F "), std::string::npos) << fit.Reason;
  EXPECT_NE(fit.Reason.find("estimated from the Projective fit"), std::string::npos) << fit.Reason;
}

TEST(CameraModelSelection, RefusesAFalseAlarmRateOutsideZeroToOneHalf)
{
  std::mt19937 rng(606);
  const Scene s = RandomScene(rng, Detector());
  af::CameraFitOptions options;
  af::CameraFit fit;
  std::string error;
  for (double rate : { 0.0, -0.1, 0.5, std::nan("") })
  {
    options.FalseAlarmRate = rate;
    EXPECT_FALSE(af::CalibrateCamera(s.Markers, s.Pixels, options, fit, error)) << rate;
    EXPECT_NE(error.find("false-alarm rate"), std::string::npos) << error;
  }
}
} // namespace
