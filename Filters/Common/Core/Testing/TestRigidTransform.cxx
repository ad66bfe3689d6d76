#include "afRigidTransform.h"

#include <gtest/gtest.h>

namespace af
{
TEST(RigidTransform, AnglesApplyAboutXThenYThenZ)
{
  const Mat3 R = RotationFromAnglesXYZ(Vec3(90, 0, 90));
  // x first: +y -> +z; then z: +z stays.
  EXPECT_TRUE((R * Vec3::UnitY()).isApprox(Vec3::UnitZ()));
  // +x is untouched by Rx, then Rz(90) takes it to +y.
  EXPECT_TRUE((R * Vec3::UnitX()).isApprox(Vec3::UnitY()));
}

TEST(RigidTransform, InverseUndoesTheTransform)
{
  const Mat4 m = MakeRigid(RotationFromAnglesXYZ(Vec3(3, -20, 170)), Vec3(1e4, -2e4, 33));
  const Vec3 p(5, 6, 7);
  EXPECT_LT((TransformPoint(InvertRigid(m), TransformPoint(m, p)) - p).norm(), 1e-9);
}

TEST(RigidTransform, RotationAngleIsAccurateForTinyAngles)
{
  const Mat3 a = RotationFromAnglesXYZ(Vec3(10, 20, 30));
  const Mat3 b = a * RotationAboutAxis(Vec3(1, 1, 0), 1e-6);
  EXPECT_NEAR(RotationAngleBetween(a, b), 1e-6, 1e-12);
  EXPECT_NEAR(RotationAngleBetween(a, a * RotationAboutAxis(Vec3::UnitZ(), 179.0)), 179.0, 1e-9);
}
} // namespace af
