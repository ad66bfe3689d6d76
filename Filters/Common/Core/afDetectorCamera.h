/**
 * @file afDetectorCamera.h
 * @brief The detector camera every capability shares: an angiogram's (or a view's) projection
 * matrix with its image size, pixel step and mirroring, its one normalisation, and the conversion
 * to and from a ParaView (VTK) view camera.
 *
 * P maps frame (world) mm to detector pixels as afProjection.h says: u = column, v = row of the
 * stored image, (0, 0) the centre of the first pixel. A PixelStep s > 1 describes a coarser image
 * of the same detector whose pixel (u', v') is the detector's (s u', s v'): its camera is
 * diag(1/s, 1/s, 1) P.
 *
 * A view camera is VTK's: a position, a focal point and a view-up, a vertical view angle, and a
 * window centre that shifts the view window by half-widths (VTK's screen x right, y up). The view
 * shows pixel (u, v) of the detector image at column u from the left and row v from the top of a
 * width x height view. Such a camera has square pixels and no skew: a detector camera with
 * unequal focal lengths or a skew is shown with its vertical focal length (the view's aspect
 * follows the window), the rest is the pyramid's business.
 */
#pragma once

#include "afProjection.h"

#include <array>
#include <string>

namespace af
{
constexpr int MaximumPixelStep = 64;

/// "" when `step` is a whole number of detector pixels from 1 to MaximumPixelStep (or 0, with
/// `allowAutomatic`), else what to fix; `what` names it in the message ("PixelStep").
std::string CheckPixelStep(double step, bool allowAutomatic, const std::string& what = "PixelStep");

/// Whether P images a mirror view of `inFront`: det(P[:, 0:3]) and the depth of `inFront` have
/// opposite signs (a stored image flipped left-right or top-bottom).
bool IsMirrored(const Mat34& P, const Vec3& inFront);

struct DetectorCamera
{
  Mat34 P = Mat34::Zero();             ///< frame mm -> detector pixels, normalised
  std::array<int, 2> ImageSize{ 0, 0 }; ///< detector width and height, pixels; 0 0: unknown
  int PixelStep = 1;                    ///< detector pixels per pixel of a coarser image
  bool Mirrored = false;                ///< det(P[:, 0:3]) < 0 with the scene in front

  /// A camera from any scaling of P, normalised with `inFront` at positive depth (the mirroring
  /// follows). "" or what to fix: a non-finite or singular P, a bad pixel step.
  static std::string Make(const Mat34& P, const Vec3& inFront, std::array<int, 2> imageSize,
                          int pixelStep, DetectorCamera& camera);

  /// The camera of the coarser image: diag(1/s, 1/s, 1) P.
  Mat34 SteppedP() const;
  /// The detector camera of a coarser image's camera `stepped` (diag(s, s, 1) stepped).
  static Mat34 DetectorP(const Mat34& stepped, int pixelStep);
  /// Depth (mm in front of the source) of a frame point.
  double Depth(const Vec3& X) const { return ProjectiveDepth(this->P, X); }
  /// The X-ray source (centre of projection), frame mm.
  Vec3 Source() const { return -this->P.leftCols<3>().inverse() * this->P.col(3); }
};

/// A ParaView / VTK view camera (see the file comment).
struct ViewCamera
{
  Vec3 Position = Vec3::Zero();
  Vec3 FocalPoint = Vec3(0.0, 0.0, -1.0);
  Vec3 ViewUp = Vec3(0.0, 1.0, 0.0);
  double ViewAngle = 30.0;                 ///< vertical, degrees
  Vec2 WindowCenter = Vec2::Zero();        ///< VTK's, in half-widths and half-heights
};

/// The view camera that shows the camera `camera` (a decomposition of P) in a width x height view:
/// at the source, looking along the optical axis with up = -v (row 0 on top), the focal point
/// `focalDepth` mm ahead, the view angle of fv and the window centre of the piercing point.
ViewCamera ViewOfDetector(const CameraDecomposition& camera, int width, int height,
                          double focalDepth);

/// VTK's world-to-eye transform of a view camera (its view transform matrix without the last
/// row): eye z points back from the focal point to the position, eye x = up x z, eye y = z x x.
void EyeFromWorld(const ViewCamera& view, Mat3& rotation, Vec3& translation);

/// The detector camera of a width x height view with VTK's world-to-eye transform (rotation,
/// translation), its view angle (degrees; the horizontal one when `horizontalAngle`, as
/// vtkCamera's UseHorizontalViewAngle) and window centre: P = K [R | t] with u right, v down and
/// the depth ahead (normalised, det > 0).
Mat34 DetectorOfView(const Mat3& eyeRotation, const Vec3& eyeTranslation, double viewAngle,
                     bool horizontalAngle, const Vec2& windowCenter, int width, int height);
} // namespace af
