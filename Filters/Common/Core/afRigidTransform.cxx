#include "afRigidTransform.h"

#include <algorithm>
#include <cmath>

namespace af
{
Mat3 RotationFromAnglesXYZ(const Vec3& anglesDegrees)
{
  const Eigen::AngleAxisd rx(Radians(anglesDegrees[0]), Vec3::UnitX());
  const Eigen::AngleAxisd ry(Radians(anglesDegrees[1]), Vec3::UnitY());
  const Eigen::AngleAxisd rz(Radians(anglesDegrees[2]), Vec3::UnitZ());
  return (rz * ry * rx).toRotationMatrix();
}

Mat3 RotationAboutAxis(const Vec3& axis, double angleDegrees)
{
  return Eigen::AngleAxisd(Radians(angleDegrees), axis.normalized()).toRotationMatrix();
}

Mat4 MakeRigid(const Mat3& rotation, const Vec3& translation)
{
  Mat4 m = Mat4::Identity();
  m.topLeftCorner<3, 3>() = rotation;
  m.topRightCorner<3, 1>() = translation;
  return m;
}

Mat4 InvertRigid(const Mat4& rigid)
{
  const Mat3 rt = rigid.topLeftCorner<3, 3>().transpose();
  return MakeRigid(rt, -rt * rigid.topRightCorner<3, 1>());
}

double RotationAngleBetween(const Mat3& a, const Mat3& b)
{
  // The angle of a^T b from its quaternion is accurate near zero, unlike acos((trace - 1) / 2).
  const Eigen::Quaterniond q(a.transpose() * b);
  const double s = q.vec().norm();
  return Degrees(2.0 * std::atan2(s, std::abs(q.w())));
}
} // namespace af
