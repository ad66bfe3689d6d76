#include "afPhantomAngiograms.h"

#include "afCounterNoise.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace af
{
std::string ValidateAngiography(const AngiographyParams& p, const PhantomScene& scene)
{
  std::ostringstream msg;
  // The source and the detector must lie outside everything that is imaged.
  double reach = 0.0;
  for (const Sphere& s : scene.GetPellets())
  {
    reach = std::max(reach, (s.Centre - p.Isocenter).norm() + s.Radius);
  }
  for (const auto& region : scene.GetRegions())
  {
    reach = std::max(reach,
                     (region.Shape.Centre - p.Isocenter).norm() + region.Shape.SemiAxes.maxCoeff());
  }
  if (p.ImageDimensions[0] < 1 || p.ImageDimensions[1] < 1 || p.ImageDimensions[0] > 4096 ||
      p.ImageDimensions[1] > 4096)
  {
    msg << "AngiogramDimensions must be 1..4096 pixels each, got " << p.ImageDimensions[0] << " x "
        << p.ImageDimensions[1];
  }
  else if (!std::isfinite(p.PixelSpacing) || p.PixelSpacing <= 0 || p.PixelSpacing > 10)
  {
    msg << "DetectorPixelSpacing must be positive and at most 10 mm, got " << p.PixelSpacing;
  }
  else if (!std::isfinite(p.SourceToIsocenter) || p.SourceToIsocenter <= reach)
  {
    msg << "SourceToIsocenterDistance must exceed " << reach
        << " mm so the source lies outside the head and frame, got " << p.SourceToIsocenter;
  }
  else if (!std::isfinite(p.SourceToDetector) || p.SourceToDetector <= p.SourceToIsocenter + reach)
  {
    msg << "SourceToDetectorDistance must exceed SourceToIsocenterDistance + " << reach
        << " mm so the detector lies beyond the head and frame, got " << p.SourceToDetector;
  }
  else if (!p.Isocenter.allFinite())
  {
    msg << "Isocenter must be finite";
  }
  else if (!std::isfinite(p.StereoAngle) || p.StereoAngle < 0 || p.StereoAngle > 30)
  {
    msg << "StereoAngle must be within 0..30 degrees, got " << p.StereoAngle;
  }
  else if (p.DetectorSubsamples < 1 || p.DetectorSubsamples > 8)
  {
    msg << "DetectorSubsamples must be 1..8, got " << p.DetectorSubsamples;
  }
  else if (!std::isfinite(p.NoiseStandardDeviation) || p.NoiseStandardDeviation < 0)
  {
    msg << "AngiogramNoise must be zero or positive, got " << p.NoiseStandardDeviation;
  }
  return msg.str();
}

std::vector<AngiogramView> MakeStereoViews(const AngiographyParams& p)
{
  struct Base
  {
    const char* Direction;
    Vec3 TowardSource; // from the isocentre
  };
  const Base bases[] = { { "PA", Vec3::UnitY() }, { "LAT", -Vec3::UnitX() } };
  const Vec3 down = -Vec3::UnitZ(); // image rows run from superior to inferior

  std::vector<AngiogramView> views;
  for (const Base& base : bases)
  {
    for (int eye = 0; eye < 2; ++eye)
    {
      AngiogramView view;
      view.Direction = base.Direction;
      view.Eye = eye == 0 ? "Left" : "Right";
      view.Name = view.Direction + "_" + view.Eye;
      // The left eye's source sits to the viewer's left (-u side) of the base view.
      view.GantryAngle = (eye == 0 ? -0.5 : 0.5) * p.StereoAngle;
      view.Width = p.ImageDimensions[0];
      view.Height = p.ImageDimensions[1];
      view.PixelSpacing = p.PixelSpacing;
      view.SourceToDetector = p.SourceToDetector;
      view.SourceToIsocenter = p.SourceToIsocenter;

      const Mat3 gantry = RotationAboutAxis(Vec3::UnitZ(), view.GantryAngle);
      const Vec3 forward = -(gantry * base.TowardSource);
      const Vec3 vAxis = gantry * down;
      const Vec3 uAxis = vAxis.cross(forward);
      view.R.row(0) = uAxis.transpose();
      view.R.row(1) = vAxis.transpose();
      view.R.row(2) = forward.transpose();
      view.Source = p.Isocenter + p.SourceToIsocenter * (gantry * base.TowardSource);

      const double f = p.SourceToDetector / p.PixelSpacing;
      view.K << f, 0, 0.5 * (view.Width - 1), 0, f, 0.5 * (view.Height - 1), 0, 0, 1;
      view.P = ComposeProjection(view.K, view.R, -view.R * view.Source);
      NormalizeProjection(view.P);
      views.push_back(view);
    }
  }
  return views;
}

void RenderAngiogramRows(const PhantomScene& scene, const AngiogramView& view,
                         const AngiographyParams& p, int viewIndex, int rowBegin, int rowEnd,
                         float* unsubtracted, float* subtracted, float* markers)
{
  const int n = p.DetectorSubsamples;
  const double fu = view.K(0, 0), fv = view.K(1, 1), u0 = view.K(0, 2), v0 = view.K(1, 2);
  const Mat3 frameFromCamera = view.R.transpose();
  const double weight = 1.0 / (n * n);
  // Independent noise streams per view and per image.
  const std::uint64_t unsubSeed = MixBits(p.Seed * 4 + 2 * viewIndex);
  const std::uint64_t subSeed = MixBits(p.Seed * 4 + 2 * viewIndex + 1);

  for (int v = rowBegin; v < rowEnd; ++v)
  {
    for (int u = 0; u < view.Width; ++u)
    {
      LineIntegrals sum;
      for (int b = 0; b < n; ++b)
      {
        const double sv = v + (b + 0.5) / n - 0.5;
        for (int a = 0; a < n; ++a)
        {
          const double su = u + (a + 0.5) / n - 0.5;
          // The ray from the source to this point of the detector (camera depth = SID).
          const Vec3 cameraRay((su - u0) / fu, (sv - v0) / fv, 1.0);
          const double rayLength = view.SourceToDetector * cameraRay.norm();
          const Vec3 direction = frameFromCamera * cameraRay.normalized();
          const LineIntegrals li = scene.Integrate(view.Source, direction, 0.0, rayLength);
          sum.Anatomy += li.Anatomy;
          sum.Contrast += li.Contrast;
          sum.Markers += li.Markers;
        }
      }
      const std::size_t index =
        static_cast<std::size_t>(u) + static_cast<std::size_t>(view.Width) * v;
      double unsub = (sum.Anatomy + sum.Markers) * weight;
      double sub = sum.Contrast * weight;
      if (p.NoiseStandardDeviation > 0)
      {
        unsub += p.NoiseStandardDeviation * CounterGaussian(unsubSeed, index);
        sub += p.NoiseStandardDeviation * CounterGaussian(subSeed, index);
      }
      if (unsubtracted)
      {
        unsubtracted[index] = static_cast<float>(unsub);
      }
      if (subtracted)
      {
        subtracted[index] = static_cast<float>(sub);
      }
      if (markers)
      {
        markers[index] = static_cast<float>(sum.Markers * weight);
      }
    }
  }
}
} // namespace af
