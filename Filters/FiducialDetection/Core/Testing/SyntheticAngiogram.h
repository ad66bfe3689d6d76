// Synthetic angiograms for the fiducial-detection tests: a C-arm camera like the Stereotactic
// Phantom's, and images of spheres (line-integral profile) averaged over sub-pixel samples (partial
// volume) on a background with a ramp and a bone-like crease, plus Gaussian noise.
#pragma once

#include "afFrameModel.h"
#include "afProjection.h"

#include <cmath>
#include <random>
#include <vector>

namespace aftest
{
/// A pinhole C-arm: source at `sourceDistance` mm from the frame origin on `sourceDirection`,
/// detector `detectorDistance` mm from the source, square pixels of `pixel` mm, the piercing point
/// at the image centre; image rows run along `down` (projected off the viewing direction).
inline af::Mat34 CArmCamera(const af::Vec3& sourceDirection, const af::Vec3& down, int width,
                            int height, double sourceDistance = 750.0,
                            double detectorDistance = 1000.0, double pixel = 0.4)
{
  const af::Mat3 R = af::RotationLookingAlong(-sourceDirection, down);
  af::Mat3 K;
  const double f = detectorDistance / pixel;
  K << f, 0, 0.5 * (width - 1), 0, f, 0.5 * (height - 1), 0, 0, 1;
  const af::Vec3 C = sourceDistance * sourceDirection.normalized();
  return af::ComposeProjection(K, R, -R * C);
}

/// The phantom's PA camera turned by `degrees` about the frame's +z axis (a stereo eye).
inline af::Mat34 PACamera(double degrees, int size = 512)
{
  const af::Mat3 turn = af::RotationAboutAxis(af::Vec3::UnitZ(), degrees);
  return CArmCamera(turn * af::Vec3(0, 1, 0), af::Vec3(0, 0, -1), size, size);
}

/// The phantom's LAT camera (source at the patient's right, -x) turned by `degrees` about +z.
inline af::Mat34 LATCamera(double degrees, int size = 512)
{
  const af::Mat3 turn = af::RotationAboutAxis(af::Vec3::UnitZ(), degrees);
  return CArmCamera(turn * af::Vec3(-1, 0, 0), af::Vec3(0, 0, -1), size, size);
}

struct Sphere
{
  af::Vec2 Centre;  ///< px
  double Radius;    ///< px
  double Amplitude; ///< peak line integral
};

/// The image sphere of a pellet under P (radius from its depth; amplitude = 2 r mu for steel).
inline Sphere PelletImage(const af::Mat34& P, const af::FramePellet& pellet, double focalPixels)
{
  const double depth = af::ProjectiveDepth(P, pellet.Position);
  return { af::Project(P, pellet.Position), 0.5 * pellet.Diameter * focalPixels / depth,
           0.8 * pellet.Diameter };
}

struct Background
{
  double Level = 3.0;                          ///< line integral of the head
  af::Vec2 Slope = af::Vec2(0.002, -0.001);    ///< per px
  af::Vec2 CreasePoint = af::Vec2(-1e9, -1e9); ///< a point on a bone-like crease (off by default)
  af::Vec2 CreaseNormal = af::Vec2(1, 0);
  double CreaseHeight = 0.5; ///< peak of the crease
  double CreaseWidth = 6.0;  ///< px, half width
};

inline double BackgroundAt(const Background& b, double u, double v)
{
  double value = b.Level + b.Slope.dot(af::Vec2(u, v));
  const double t = b.CreaseNormal.normalized().dot(af::Vec2(u, v) - b.CreasePoint);
  if (std::abs(t) < b.CreaseWidth)
  {
    value += b.CreaseHeight * (1.0 - std::abs(t) / b.CreaseWidth);
  }
  return value;
}

/// Line-integral image: background + spheres, each pixel the mean of samples x samples points,
/// then Gaussian noise.
inline std::vector<float> Render(int width, int height, const std::vector<Sphere>& spheres,
                                 const Background& background, double noise, unsigned seed,
                                 int samples = 5)
{
  std::vector<float> image(static_cast<std::size_t>(width) * height);
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int v = 0; v < height; ++v)
  {
    for (int u = 0; u < width; ++u)
    {
      double sum = 0.0;
      for (int sv = 0; sv < samples; ++sv)
      {
        for (int su = 0; su < samples; ++su)
        {
          const double x = u + (su + 0.5) / samples - 0.5, y = v + (sv + 0.5) / samples - 0.5;
          double value = BackgroundAt(background, x, y);
          for (const Sphere& s : spheres)
          {
            const double rho2 =
              (x - s.Centre.x()) * (x - s.Centre.x()) + (y - s.Centre.y()) * (y - s.Centre.y());
            if (rho2 < s.Radius * s.Radius)
            {
              value += s.Amplitude * std::sqrt(1.0 - rho2 / (s.Radius * s.Radius));
            }
          }
          sum += value;
        }
      }
      image[static_cast<std::size_t>(v) * width + u] =
        static_cast<float>(sum / (samples * samples) + noise * gauss(rng));
    }
  }
  return image;
}

/// Mirror an image left-right (u -> width - 1 - u).
inline std::vector<float> MirrorColumns(const std::vector<float>& image, int width, int height)
{
  std::vector<float> out(image.size());
  for (int v = 0; v < height; ++v)
  {
    for (int u = 0; u < width; ++u)
    {
      out[static_cast<std::size_t>(v) * width + u] =
        image[static_cast<std::size_t>(v) * width + (width - 1 - u)];
    }
  }
  return out;
}
} // namespace aftest
