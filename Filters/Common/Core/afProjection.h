/**
 * @file afProjection.h
 * @brief 3x4 perspective projection matrices in the AngioFusion convention.
 *
 * A projection matrix P maps homogeneous frame (or world) millimetres to homogeneous pixels:
 * x = P [X Y Z 1]^T, (u, v) = (x0 / x2, x1 / x2), u = column and v = row of the stored image, (0,
 * 0) the centre of the first stored pixel. Normalised, the first three entries of its last row have
 * unit length and det(P[:, 0:3]) > 0; then x2 is the depth in mm in front of the source. P = K [R |
 * t] with K = [[fu, s, u0], [0, fv, v0], [0, 0, 1]], fu, fv > 0 (focal distance in pixels), R a
 * proper rotation, source position C = -R^T t, piercing point (u0, v0).
 */
#pragma once

#include "afRigidTransform.h"

namespace af
{
using Mat34 = Eigen::Matrix<double, 3, 4>;

/// The parameters of P = K [R | t].
struct CameraDecomposition
{
  Mat3 K = Mat3::Identity();  ///< upper triangular, K(2, 2) = 1
  Mat3 R = Mat3::Identity();  ///< rows: image u axis, image v axis, viewing direction (frame axes)
  Vec3 T = Vec3::Zero();      ///< translation, mm
  Vec3 Source = Vec3::Zero(); ///< X-ray source (centre of projection), frame mm
  double Fu = 0, Fv = 0;      ///< focal distance in pixels along u and v
  double Skew = 0;            ///< K(0, 1), pixels
  double U0 = 0, V0 = 0;      ///< piercing point (principal point), pixels
};

/// P = K [R | t].
Mat34 ComposeProjection(const Mat3& K, const Mat3& R, const Vec3& t);

/// The rotation of a camera looking along `forward` with its image rows running along `down`
/// projected off the viewing direction, in AngioFusion's detector convention (u right, v down,
/// depth ahead): rows v x f, v, f, all of unit length (f = forward normalised). `down` must not be
/// parallel to `forward`.
Mat3 RotationLookingAlong(const Vec3& forward, const Vec3& down);

/// The one normalisation of a projection matrix: scale P so that its last row's first three
/// entries have unit length and det(P[:, 0:3]) > 0, or < 0 for a `mirrored` image (so that the
/// scene keeps positive depth: see IsMirrored in afDetectorCamera.h). Returns false (and leaves P
/// unchanged) when P[:, 0:3] is singular or not finite.
bool NormalizeProjection(Mat34& P, bool mirrored = false);

/// Decompose a projection matrix (normalised or not) into K [R | t] with fu, fv > 0 and det R = +1.
/// Returns false when P[:, 0:3] is singular or not finite.
bool DecomposeProjection(const Mat34& P, CameraDecomposition& out);

/// Pixel position (u, v) of a frame point. The point must not lie in the source's plane.
inline Vec2 Project(const Mat34& P, const Vec3& X)
{
  const Eigen::Vector3d x = P.leftCols<3>() * X + P.col(3);
  return Vec2(x[0] / x[2], x[1] / x[2]);
}

/// x2 of P [X 1]: the depth in mm in front of the source when P is normalised.
inline double ProjectiveDepth(const Mat34& P, const Vec3& X)
{
  return P.row(2).head<3>().dot(X) + P(2, 3);
}
} // namespace af
