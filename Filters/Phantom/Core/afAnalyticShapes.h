/**
 * @file afAnalyticShapes.h
 * @brief Exact ray intervals, point tests and distance bounds for the phantom's primitives.
 *
 * Every primitive is convex, so a ray meets it in one interval [t0, t1] (t in mm along a unit
 * direction). The line integral through a union of primitives is the length of the union of their
 * intervals (UnionLength), so overlapping vessel segments are not counted twice.
 */
#pragma once

#include "afRigidTransform.h"

#include <vector>

namespace af
{
struct Interval
{
  double T0 = 0.0;
  double T1 = 0.0;
};

/// An ellipsoid with semi-axes along the columns of Axes (a rotation).
struct Ellipsoid
{
  Vec3 Centre = Vec3::Zero();
  Vec3 SemiAxes = Vec3::Ones(); ///< mm, all > 0
  Mat3 Axes = Mat3::Identity(); ///< columns: the principal axes in frame coordinates

  bool Contains(const Vec3& p) const;
  /// |q| - 1 in the ellipsoid's unit-sphere coordinates: negative inside.
  double ScaledRadiusMinusOne(const Vec3& p) const;
  /// A lower bound of the distance from p to the surface (mm).
  double SurfaceDistanceLowerBound(const Vec3& p) const;
  bool Intersect(const Vec3& origin, const Vec3& direction, Interval& hit) const;
};

struct Sphere
{
  Vec3 Centre = Vec3::Zero();
  double Radius = 1.0; ///< mm

  bool Contains(const Vec3& p) const { return (p - Centre).squaredNorm() <= Radius * Radius; }
  double SurfaceDistance(const Vec3& p) const;
  bool Intersect(const Vec3& origin, const Vec3& direction, Interval& hit) const;
};

/// A truncated cone (a cylinder when both radii are equal) with flat end caps.
struct Frustum
{
  Vec3 Start = Vec3::Zero();
  Vec3 End = Vec3::UnitZ();
  double StartRadius = 1.0; ///< mm, > 0
  double EndRadius = 1.0;   ///< mm, > 0

  bool Contains(const Vec3& p) const;
  /// Distance from p to the axis segment (mm); the frustum lies within max radius of it.
  double AxisDistance(const Vec3& p) const;
  double MaxRadius() const { return StartRadius > EndRadius ? StartRadius : EndRadius; }
  bool Intersect(const Vec3& origin, const Vec3& direction, Interval& hit) const;
};

/// Length of the union of the intervals clipped to [tMin, tMax]. Reorders the intervals.
double UnionLength(std::vector<Interval>& intervals, double tMin, double tMax);

/// Length of one interval clipped to [tMin, tMax].
inline double ClippedLength(const Interval& i, double tMin, double tMax)
{
  const double a = i.T0 > tMin ? i.T0 : tMin;
  const double b = i.T1 < tMax ? i.T1 : tMax;
  return b > a ? b - a : 0.0;
}
} // namespace af
