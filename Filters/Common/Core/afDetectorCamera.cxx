#include "afDetectorCamera.h"

#include <cmath>
#include <sstream>

namespace af
{
std::string CheckPixelStep(double step, bool allowAutomatic, const std::string& what)
{
  if ((allowAutomatic && step == 0) ||
      (step >= 1 && step <= MaximumPixelStep && step == std::floor(step)))
  {
    return "";
  }
  std::ostringstream msg;
  msg << what << " must be " << (allowAutomatic ? "0 (automatic) or " : "")
      << "a whole number of detector pixels from 1 to " << MaximumPixelStep << " (it is " << step
      << ")";
  return msg.str();
}

bool IsMirrored(const Mat34& P, const Vec3& inFront)
{
  return P.leftCols<3>().determinant() * ProjectiveDepth(P, inFront) < 0;
}

std::string DetectorCamera::Make(const Mat34& P, const Vec3& inFront,
                                 std::array<int, 2> imageSize, int pixelStep,
                                 DetectorCamera& camera)
{
  const std::string stepProblem = CheckPixelStep(pixelStep, false);
  if (!stepProblem.empty())
  {
    return stepProblem;
  }
  DetectorCamera made;
  made.P = P;
  made.Mirrored = IsMirrored(P, inFront);
  if (!NormalizeProjection(made.P, made.Mirrored))
  {
    return "the projection matrix is not finite or its left 3x3 block is singular; recover the "
           "camera again";
  }
  made.ImageSize = imageSize;
  made.PixelStep = pixelStep;
  camera = made;
  return "";
}

Mat34 DetectorCamera::SteppedP() const
{
  Mat34 stepped = this->P;
  stepped.topRows<2>() /= this->PixelStep;
  return stepped;
}

Mat34 DetectorCamera::DetectorP(const Mat34& stepped, int pixelStep)
{
  Mat34 detector = stepped;
  detector.topRows<2>() *= pixelStep;
  return detector;
}

ViewCamera ViewOfDetector(const CameraDecomposition& camera, int width, int height,
                          double focalDepth)
{
  ViewCamera view;
  const Vec3 axis = camera.R.row(2).transpose();
  view.Position = camera.Source;
  view.FocalPoint = camera.Source + focalDepth * axis;
  view.ViewUp = -camera.R.row(1).transpose();
  view.ViewAngle = Degrees(2.0 * std::atan(0.5 * height / std::abs(camera.Fv)));
  // vtkCamera's window centre moves the view window: a piercing point right of the image centre
  // needs the window moved left (checked by rendering in Python.AngiogramViewCamera).
  view.WindowCenter = Vec2(-(camera.U0 - 0.5 * (width - 1)) / (0.5 * width),
                           (camera.V0 - 0.5 * (height - 1)) / (0.5 * height));
  return view;
}

void EyeFromWorld(const ViewCamera& view, Mat3& rotation, Vec3& translation)
{
  // VTK's look-at (vtkPerspectiveTransform::SetupCamera): the rows are the eye axes.
  const Vec3 back = (view.Position - view.FocalPoint).normalized();
  const Vec3 sideways = view.ViewUp.cross(back).normalized();
  const Vec3 up = back.cross(sideways);
  rotation.row(0) = sideways.transpose();
  rotation.row(1) = up.transpose();
  rotation.row(2) = back.transpose();
  translation = -rotation * view.Position;
}

Mat34 DetectorOfView(const Mat3& eyeRotation, const Vec3& eyeTranslation, double viewAngle,
                     bool horizontalAngle, const Vec2& windowCenter, int width, int height)
{
  // Eye y up and z back become v down and the depth ahead.
  const Vec3 sign(1.0, -1.0, -1.0);
  const Mat3 R = sign.asDiagonal() * eyeRotation;
  const Vec3 t = sign.cwiseProduct(eyeTranslation);
  const double angle = viewAngle * 3.14159265358979323846 / 180.0;
  const double f = horizontalAngle ? 0.5 * width / std::tan(0.5 * angle)
                                   : 0.5 * height / std::tan(0.5 * angle);
  Mat3 K;
  K << f, 0.0, 0.5 * (width - 1) - windowCenter[0] * 0.5 * width, 0.0, f,
    0.5 * (height - 1) + windowCenter[1] * 0.5 * height, 0.0, 0.0, 1.0;
  return ComposeProjection(K, R, t);
}
} // namespace af
