#include "afNearClip.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace af
{
namespace
{
/// The vertices of the box cut by the plane depth = nearDepth: the corners in front of it and
/// the crossings of the edges (corners c and c ^ bit) that pass through it.
std::vector<Vec3> CutVertices(const std::vector<Vec3>& corners, const std::vector<double>& depths,
                              double nearDepth)
{
  std::vector<Vec3> vertices;
  for (int c = 0; c < 8; ++c)
  {
    if (depths[c] >= nearDepth)
    {
      vertices.push_back(corners[c]);
    }
    for (int bit = 1; bit < 8; bit <<= 1)
    {
      const int d = c ^ bit;
      if (d > c && (depths[c] < nearDepth) != (depths[d] < nearDepth))
      {
        const double t = (nearDepth - depths[c]) / (depths[d] - depths[c]);
        vertices.push_back(corners[c] + t * (corners[d] - corners[c]));
      }
    }
  }
  return vertices;
}
/// The volume's grid, the image size, the near depth, the slice spacing and the pixel step, and
/// the camera, normalised in place; "" or what to fix.
std::string CheckNearClipInput(const GridGeometry& volume, Mat34& camera,
                               const PyramidParams& params, double nearDepth)
{
  const std::string gridProblem = CheckGrid(volume, "the volume");
  if (!gridProblem.empty())
  {
    return gridProblem;
  }
  std::ostringstream msg;
  const int W = params.ImageSize[0], H = params.ImageSize[1];
  if (W < 1 || H < 1)
  {
    msg << "the image size must be positive (got " << W << " x " << H << ")";
    return msg.str();
  }
  if (!(nearDepth > 0) || !std::isfinite(nearDepth))
  {
    msg << "the near clipping depth must be a positive number of mm (got " << nearDepth
        << "); reset the view's camera";
    return msg.str();
  }
  if (!(params.SliceSpacing >= 0) || !std::isfinite(params.SliceSpacing))
  {
    return "SliceSpacing must be 0 (the volume's smallest spacing) or a positive number of mm";
  }
  const std::string stepProblem = CheckPixelStep(params.PixelStep, true);
  if (!stepProblem.empty())
  {
    return stepProblem;
  }
  if (!NormalizeProjection(camera, false))
  {
    return "the view's camera is not finite or its left 3x3 block is singular; reset the camera";
  }
  return "";
}

/// The image pixels (first and last column, first and last row) that the points in front of the
/// camera project onto; false when they all project outside the image.
bool PixelsOf(const Mat34& camera, const std::vector<Vec3>& points, const int imageSize[2],
              int pixels[4])
{
  double umin = std::numeric_limits<double>::infinity(), umax = -umin, vmin = umin, vmax = -umin;
  for (const Vec3& x : points)
  {
    const Vec3 h = camera * x.homogeneous();
    umin = std::min(umin, h(0) / h(2));
    umax = std::max(umax, h(0) / h(2));
    vmin = std::min(vmin, h(1) / h(2));
    vmax = std::max(vmax, h(1) / h(2));
  }
  pixels[0] = std::max(0, static_cast<int>(std::floor(umin)));
  pixels[1] = std::min(imageSize[0] - 1, static_cast<int>(std::ceil(umax)));
  pixels[2] = std::max(0, static_cast<int>(std::floor(vmin)));
  pixels[3] = std::min(imageSize[1] - 1, static_cast<int>(std::ceil(vmax)));
  return pixels[0] <= pixels[1] && pixels[2] <= pixels[3];
}

/// The pyramid's pixel rectangle and camera for every s-th pixel of `pixels`, as af::PlanPyramid
/// steps them (u' = u / s).
void StepPixels(const int pixels[4], int pixelStep, PyramidGeometry& pyramid)
{
  pyramid.I0 = pixels[0];
  pyramid.I1 = pixels[1];
  pyramid.J0 = pixels[2];
  pyramid.J1 = pixels[3];
  const int s = std::max(1, pixelStep);
  if (s > 1)
  {
    pyramid.P.topRows<2>() /= s;
    pyramid.I0 = static_cast<int>(std::floor(pixels[0] / static_cast<double>(s)));
    pyramid.J0 = static_cast<int>(std::floor(pixels[2] / static_cast<double>(s)));
    pyramid.I1 = static_cast<int>(std::ceil(pixels[1] / static_cast<double>(s)));
    pyramid.J1 = static_cast<int>(std::ceil(pixels[3] / static_cast<double>(s)));
  }
  pyramid.PixelStep = s;
}
} // namespace

std::string PlanNearClippedPyramid(const GridGeometry& volume, const Mat34& P,
                                   const PyramidParams& params, double nearDepth,
                                   PyramidGeometry& pyramid, NearClipPart& part)
{
  pyramid = PyramidGeometry();
  part = NearClipPart::Nothing;
  Mat34 camera = P;
  const std::string problem = CheckNearClipInput(volume, camera, params, nearDepth);
  if (!problem.empty())
  {
    return problem;
  }

  // What lies in front of the plane, and where it projects.
  const std::vector<Vec3> corners = BoxCorners(volume, params.EndAtOuterSamples);
  std::vector<double> depths;
  for (const Vec3& x : corners)
  {
    depths.push_back(ProjectiveDepth(camera, x));
  }
  const std::vector<Vec3> vertices = CutVertices(corners, depths, nearDepth);
  int pixels[4];
  if (vertices.empty() || !PixelsOf(camera, vertices, params.ImageSize, pixels))
  {
    return ""; // the volume lies wholly behind the near plane, or outside the image
  }
  if (*std::min_element(depths.begin(), depths.end()) >= nearDepth)
  {
    part = NearClipPart::Whole;
    return PlanPyramid(volume, P, params, pyramid);
  }

  // The cut pyramid: from the plane to the farthest corner, over the cut part's pixels.
  part = NearClipPart::Cut;
  pyramid.P = camera;
  pyramid.NearDepth = nearDepth;
  pyramid.FarDepth = std::max(*std::max_element(depths.begin(), depths.end()), nearDepth);
  StepPixels(pixels, params.PixelStep, pyramid);
  const double step = params.SliceSpacing > 0 ? params.SliceSpacing : volume.Spacing.minCoeff();
  const double slices = std::ceil((pyramid.FarDepth - pyramid.NearDepth) / step - 1e-9) + 1.0;
  if (slices > params.MaximumSlices ||
      slices * pyramid.Width() * pyramid.Height() > 2147483647.0)
  {
    std::ostringstream msg;
    msg << "the pyramid in front of the camera would need " << slices << " slices of "
        << pyramid.Width() << " x " << pyramid.Height() << " pixels; raise the pixel step";
    part = NearClipPart::Nothing;
    pyramid = PyramidGeometry();
    return msg.str();
  }
  pyramid.Slices = std::max(2, static_cast<int>(slices));
  pyramid.FeatherSigma = params.Feather > 0 ? params.Feather / 2.3548200450309493 : 0.0;
  return "";
}
} // namespace af
