/**
 * @file afRigidTransform.h
 * @brief Rigid transforms in millimetres, named destination-from-source (frameFromScanner).
 *
 * Angles are in degrees at the interface and radians inside. A rotation given as three angles is
 * applied about the fixed x axis first, then y, then z: R = Rz * Ry * Rx.
 */
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace af
{
using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;

constexpr double Pi = 3.14159265358979323846;
inline double Radians(double degrees)
{
  return degrees * Pi / 180.0;
}
inline double Degrees(double radians)
{
  return radians * 180.0 / Pi;
}

/// R = Rz(angles[2]) * Ry(angles[1]) * Rx(angles[0]), angles in degrees.
Mat3 RotationFromAnglesXYZ(const Vec3& anglesDegrees);

/// Rotation by angleDegrees about a unit axis (right-hand rule).
Mat3 RotationAboutAxis(const Vec3& axis, double angleDegrees);

/// 4x4 homogeneous matrix [R t; 0 1].
Mat4 MakeRigid(const Mat3& rotation, const Vec3& translation);

/// Inverse of a rigid (rotation + translation) 4x4 matrix, exact in form: [R^T, -R^T t].
Mat4 InvertRigid(const Mat4& rigid);

/// Apply a 4x4 affine matrix to a point.
inline Vec3 TransformPoint(const Mat4& m, const Vec3& p)
{
  return m.topLeftCorner<3, 3>() * p + m.topRightCorner<3, 1>();
}

/// Angle in degrees of the rotation that takes a to b (0 when equal).
double RotationAngleBetween(const Mat3& a, const Mat3& b);
} // namespace af
