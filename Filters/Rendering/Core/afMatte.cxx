#include "afMatte.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>

namespace af
{
namespace
{
/// Standard normal CDF.
double Phi(double x)
{
  return 0.5 * std::erfc(-x / std::sqrt(2.0));
}

/// A box in frame mm from its corners in its own coordinates y = A X + b.
std::string BoxMatte(const MatteShape& shape, Matte& matte)
{
  const Mat3 A = shape.Transform == MatteShape::Linear
    ? Mat3(shape.ShapeFromFrame.topLeftCorner<3, 3>())
    : Mat3::Identity();
  const Vec3 b = shape.Transform == MatteShape::Linear
    ? Vec3(shape.ShapeFromFrame.topRightCorner<3, 1>())
    : Vec3::Zero();
  const Mat3 toFrame = A.inverse();
  if (!toFrame.allFinite())
  {
    return "the box matte's transform is singular (a zero length?)";
  }
  for (int i = 0; i < 3; ++i)
  {
    for (int j = i + 1; j < 3; ++j)
    {
      if (std::abs(toFrame.col(i).dot(toFrame.col(j))) >
          1e-9 * toFrame.col(i).norm() * toFrame.col(j).norm())
      {
        return "the box matte is sheared (its transform is not a rotation and a scaling)";
      }
    }
  }
  const Vec3 centre = 0.5 * (shape.Minimum + shape.Maximum),
             half = 0.5 * (shape.Maximum - shape.Minimum);
  matte.Kind = Matte::Box;
  matte.Centre = toFrame * (centre - b);
  for (int i = 0; i < 3; ++i)
  {
    matte.Axes.row(i) = toFrame.col(i).normalized().transpose();
    matte.HalfSize(i) = std::abs(half(i)) * toFrame.col(i).norm();
  }
  return "";
}
} // namespace

double MatteFactor(const Matte& m, const Vec3& X)
{
  // Signed distance, negative inside.
  double d = 0.0;
  switch (m.Kind)
  {
    case Matte::Plane:
      d = m.Normal.dot(X - m.Centre);
      break;
    case Matte::Sphere:
      d = (X - m.Centre).norm() - m.Radius;
      break;
    case Matte::Box:
    {
      const Vec3 q = (m.Axes * (X - m.Centre)).cwiseAbs() - m.HalfSize;
      d = q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
      break;
    }
    case Matte::DepthRamp:
      return 1.0;
  }
  const double inside =
    m.Feather > 0 ? Phi(-d / (m.Feather / 2.3548200450309493)) : (d <= 0 ? 1.0 : 0.0);
  return m.Inside ? inside : 1.0 - inside;
}

std::string MatteFromShape(const MatteShape& shape, bool inside, double feather, Matte& matte)
{
  matte.Inside = inside;
  matte.Feather = feather;
  if (shape.Transform == MatteShape::NonLinear)
  {
    return "the matte's implicit function has a non-linear transform";
  }
  if (shape.Type == MatteShape::Box)
  {
    return BoxMatte(shape, matte);
  }
  // A plane's or a sphere's transform would make it another shape (an ellipsoid, a moved plane
  // that its own parameters say better).
  if (shape.Transform == MatteShape::Linear &&
      ((shape.ShapeFromFrame - Mat4::Identity()).array().abs() > 1e-12).any())
  {
    return "the matte's plane or sphere is transformed; give the shape in frame mm directly";
  }
  switch (shape.Type)
  {
    case MatteShape::Plane:
      matte.Kind = Matte::Plane;
      matte.Centre = shape.Origin;
      matte.Normal = shape.Normal.normalized();
      return "";
    case MatteShape::Sphere:
      matte.Kind = Matte::Sphere;
      matte.Centre = shape.Centre;
      matte.Radius = shape.Radius;
      return "";
    default:
      return "the matte must be a plane, a sphere or a box (got " + shape.TypeName + ")";
  }
}
} // namespace af
