#include "afAnalyticShapes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace af
{
namespace
{
// Real roots of a t^2 + 2 b t + c = 0, in increasing order; returns how many (0 or 2; a double root
// counts twice). Uses the cancellation-free form of the quadratic formula.
int SolveQuadratic(double a, double b, double c, double& r0, double& r1)
{
  const double disc = b * b - a * c;
  if (disc < 0 || a == 0)
  {
    return 0;
  }
  const double q = -(b + std::copysign(std::sqrt(disc), b));
  if (q == 0)
  {
    r0 = r1 = 0;
    return 2;
  }
  r0 = q / a;
  r1 = c / q;
  if (r0 > r1)
  {
    std::swap(r0, r1);
  }
  return 2;
}
} // namespace

double Ellipsoid::ScaledRadiusMinusOne(const Vec3& p) const
{
  const Vec3 q = (this->Axes.transpose() * (p - this->Centre)).cwiseQuotient(this->SemiAxes);
  return q.norm() - 1.0;
}

bool Ellipsoid::Contains(const Vec3& p) const
{
  const Vec3 q = (this->Axes.transpose() * (p - this->Centre)).cwiseQuotient(this->SemiAxes);
  return q.squaredNorm() <= 1.0;
}

double Ellipsoid::SurfaceDistanceLowerBound(const Vec3& p) const
{
  // p = c + Axes diag(a) q: distances shrink at most by the smallest semi-axis under q -> p.
  return this->SemiAxes.minCoeff() * std::abs(this->ScaledRadiusMinusOne(p));
}

bool Ellipsoid::Intersect(const Vec3& origin, const Vec3& direction, Interval& hit) const
{
  const Vec3 q0 = (this->Axes.transpose() * (origin - this->Centre)).cwiseQuotient(this->SemiAxes);
  const Vec3 qd = (this->Axes.transpose() * direction).cwiseQuotient(this->SemiAxes);
  return SolveQuadratic(qd.squaredNorm(), q0.dot(qd), q0.squaredNorm() - 1.0, hit.T0, hit.T1) ==
    2 &&
    hit.T1 > hit.T0;
}

double Sphere::SurfaceDistance(const Vec3& p) const
{
  return std::abs((p - this->Centre).norm() - this->Radius);
}

bool Sphere::Intersect(const Vec3& origin, const Vec3& direction, Interval& hit) const
{
  const Vec3 w = origin - this->Centre;
  return SolveQuadratic(direction.squaredNorm(), w.dot(direction),
                        w.squaredNorm() - this->Radius * this->Radius, hit.T0, hit.T1) == 2 &&
    hit.T1 > hit.T0;
}

bool Frustum::Contains(const Vec3& p) const
{
  const Vec3 axis = this->End - this->Start;
  const double length = axis.norm();
  const Vec3 n = axis / length;
  const Vec3 w = p - this->Start;
  const double s = w.dot(n);
  if (s < 0 || s > length)
  {
    return false;
  }
  const double r = this->StartRadius + (this->EndRadius - this->StartRadius) * s / length;
  return (w - s * n).squaredNorm() <= r * r;
}

double Frustum::AxisDistance(const Vec3& p) const
{
  const Vec3 axis = this->End - this->Start;
  const double s = std::clamp((p - this->Start).dot(axis) / axis.squaredNorm(), 0.0, 1.0);
  return (p - (this->Start + s * axis)).norm();
}

bool Frustum::Intersect(const Vec3& origin, const Vec3& direction, Interval& hit) const
{
  const Vec3 axis = this->End - this->Start;
  const double length = axis.norm();
  const Vec3 n = axis / length;
  const Vec3 w0 = origin - this->Start;
  const double s0 = w0.dot(n);
  const double sd = direction.dot(n);

  // Clip the ray to the slab between the end caps.
  double ta = -std::numeric_limits<double>::infinity();
  double tb = std::numeric_limits<double>::infinity();
  if (std::abs(sd) > 1e-15)
  {
    ta = -s0 / sd;
    tb = (length - s0) / sd;
    if (ta > tb)
    {
      std::swap(ta, tb);
    }
  }
  else if (s0 < 0 || s0 > length)
  {
    return false;
  }

  // Inside the cone where f(t) = rho(t)^2 - r(s(t))^2 <= 0; r is linear in t.
  const double k = (this->EndRadius - this->StartRadius) / length;
  const double alpha = this->StartRadius + k * s0;
  const double beta = k * sd;
  const double a = direction.squaredNorm() - sd * sd - beta * beta;
  const double b = w0.dot(direction) - s0 * sd - alpha * beta;
  const double c = w0.squaredNorm() - s0 * s0 - alpha * alpha;
  const auto f = [&](double t) { return (a * t + 2 * b) * t + c; };

  // Within the slab the frustum is convex, so the set where f <= 0 is one interval whose ends are
  // slab ends or roots of f. Split the slab at the roots and keep the pieces where f <= 0.
  std::array<double, 4> cuts{};
  int count = 0;
  double r0 = 0, r1 = 0;
  int roots = 0;
  if (std::abs(a) > 1e-15)
  {
    roots = SolveQuadratic(a, b, c, r0, r1);
  }
  else if (std::abs(b) > 0)
  {
    r0 = -c / (2 * b);
    roots = 1;
  }
  if (!std::isfinite(ta) || !std::isfinite(tb))
  {
    // A ray parallel to the caps: the roots bound the interval.
    if (roots < 2)
    {
      return false;
    }
    ta = r0;
    tb = r1;
    if (!(f(0.5 * (ta + tb)) <= 0))
    {
      return false;
    }
    hit.T0 = ta;
    hit.T1 = tb;
    return tb > ta;
  }
  cuts[count++] = ta;
  for (double r : { r0, r1 })
  {
    if (roots-- > 0 && r > ta && r < tb)
    {
      cuts[count++] = r;
    }
  }
  cuts[count++] = tb;
  std::sort(cuts.data(), cuts.data() + count);
  bool found = false;
  for (int i = 0; i + 1 < count; ++i)
  {
    if (cuts[i + 1] > cuts[i] && f(0.5 * (cuts[i] + cuts[i + 1])) <= 0)
    {
      if (!found)
      {
        hit.T0 = cuts[i];
        found = true;
      }
      hit.T1 = cuts[i + 1];
    }
  }
  return found && hit.T1 > hit.T0;
}

double UnionLength(std::vector<Interval>& intervals, double tMin, double tMax)
{
  std::sort(intervals.begin(), intervals.end(),
            [](const Interval& x, const Interval& y) { return x.T0 < y.T0; });
  double total = 0.0;
  double start = 0.0, end = 0.0;
  bool open = false;
  for (const Interval& raw : intervals)
  {
    const double t0 = std::max(raw.T0, tMin);
    const double t1 = std::min(raw.T1, tMax);
    if (t1 <= t0)
    {
      continue;
    }
    if (!open)
    {
      start = t0;
      end = t1;
      open = true;
    }
    else if (t0 <= end)
    {
      end = std::max(end, t1);
    }
    else
    {
      total += end - start;
      start = t0;
      end = t1;
    }
  }
  if (open)
  {
    total += end - start;
  }
  return total;
}
} // namespace af
