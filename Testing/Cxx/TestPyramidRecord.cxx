#include "vtkAFCommon.h"
#include "vtkAFPyramidRecord.h"

#include "afDetectorCamera.h"
#include "afFieldNames.h"

#include <vtkCamera.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>

#include <gtest/gtest.h>

#include <cmath>

namespace
{
/// A pyramid's record as Perspective Pyramid makes one: a tilted C-arm camera at pixel step 2.
afvtk::PyramidRecord ExampleRecord()
{
  afvtk::PyramidRecord record;
  af::PyramidGeometry& g = record.Geometry;
  const af::Mat3 R = af::RotationFromAnglesXYZ(af::Vec3(12.0, -25.0, 80.0));
  const af::Vec3 source(4.0e4, -900.0, 1.0e3);
  af::Mat3 K;
  K << 1800.0, 0.0, 260.0, 0.0, 1810.0, 250.0, 0.0, 0.0, 1.0;
  af::DetectorCamera detector;
  EXPECT_EQ(af::DetectorCamera::Make(af::ComposeProjection(K, R, -R * source),
                                     source + 1000.0 * R.row(2).transpose(), { 512, 500 }, 2,
                                     detector),
            "");
  g.P = detector.SteppedP();
  g.PixelStep = 2;
  g.I0 = 10;
  g.I1 = 240;
  g.J0 = 3;
  g.J1 = 200;
  g.Slices = 37;
  g.FarDepth = 1100.0;
  g.NearDepth = 900.5;
  g.AntialiasingSigma = 0.375;
  g.FeatherSigma = 0.25;
  g.Supersampling = 2;
  g.PixelTent = 0.1875;
  record.ImageSize = { 512, 500 };
  record.Interpolation = "Catmull-Rom";
  record.HasVolume = true;
  record.Volume.Dimensions = { 64, 48, 30 };
  record.Volume.Origin = af::Vec3(4.0e4, -2.0, 7.0);
  record.Volume.Spacing = af::Vec3(0.9, 0.9, 1.5);
  record.Volume.Direction = af::RotationFromAnglesXYZ(af::Vec3(0.0, 5.0, 0.0));
  record.VolumeEndsAtOuterSamples = true;
  record.ViewName = "lateral left eye";
  return record;
}

vtkNew<vtkImageData> PyramidImage(const afvtk::PyramidRecord& record)
{
  vtkNew<vtkImageData> image;
  const af::PyramidGeometry& g = record.Geometry;
  image->SetExtent(g.I0, g.I1, g.J0, g.J1, 0, g.Slices - 1);
  image->AllocateScalars(VTK_FLOAT, 1);
  afvtk::WritePyramidRecord(record, image);
  return image;
}
} // namespace

TEST(PyramidRecord, EveryEntryRoundTripsThroughFieldData)
{
  const afvtk::PyramidRecord record = ExampleRecord();
  vtkNew<vtkImageData> image = PyramidImage(record);
  afvtk::PyramidRecord back;
  ASSERT_EQ(afvtk::ReadPyramidRecord(image, back), "");
  const af::PyramidGeometry &g = record.Geometry, &h = back.Geometry;
  EXPECT_LT((h.P - g.P).norm(), 1e-15 * g.P.norm());
  EXPECT_EQ(h.PixelStep, g.PixelStep);
  EXPECT_EQ(h.I0, g.I0);
  EXPECT_EQ(h.I1, g.I1);
  EXPECT_EQ(h.J0, g.J0);
  EXPECT_EQ(h.J1, g.J1);
  EXPECT_EQ(h.Slices, g.Slices);
  EXPECT_DOUBLE_EQ(h.FarDepth, g.FarDepth);
  EXPECT_NEAR(h.NearDepth, g.NearDepth, 1e-12);
  EXPECT_EQ(h.AntialiasingSigma, g.AntialiasingSigma);
  EXPECT_EQ(h.FeatherSigma, g.FeatherSigma);
  EXPECT_EQ(h.BlurSigma(), g.BlurSigma());
  EXPECT_EQ(h.Supersampling, g.Supersampling);
  EXPECT_EQ(h.PixelTent, g.PixelTent);
  EXPECT_EQ(back.ImageSize, record.ImageSize);
  EXPECT_EQ(back.Interpolation, record.Interpolation);
  ASSERT_TRUE(back.HasVolume);
  EXPECT_TRUE(af::SameGrid(back.Volume, record.Volume));
  EXPECT_TRUE(back.VolumeEndsAtOuterSamples);
  EXPECT_EQ(back.ViewName, record.ViewName);
  // The detector camera: P at detector pixels, as every other camera output carries it.
  const af::DetectorCamera detector = back.Detector();
  EXPECT_EQ(detector.PixelStep, 2);
  EXPECT_FALSE(detector.Mirrored);
  const af::Vec3 X = g.Point(100.0, 50.0, 10);
  const af::Vec2 pixel = af::Project(detector.P, X);
  EXPECT_NEAR(pixel[0], 200.0, 1e-6);
  EXPECT_NEAR(pixel[1], 100.0, 1e-6);
  EXPECT_NEAR(afvtk::FieldValues(image, af::field::SourcePosition)[0], 4.0e4, 1e-6);
}

TEST(PyramidRecord, AnInconsistentPyramidIsRefusedWithWhatToFix)
{
  afvtk::PyramidRecord record = ExampleRecord();
  afvtk::PyramidRecord back;
  EXPECT_NE(afvtk::ReadPyramidRecord(nullptr, back), "");

  vtkNew<vtkImageData> image = PyramidImage(record);
  const double badStep = 1.5;
  afvtk::AddValues(image->GetFieldData(), af::field::PixelStep, &badStep, 1);
  EXPECT_NE(afvtk::ReadPyramidRecord(image, back).find("PixelStep"), std::string::npos);

  vtkNew<vtkImageData> fewer = PyramidImage(record);
  fewer->SetExtent(record.Geometry.I0, record.Geometry.I1, record.Geometry.J0,
                   record.Geometry.J1, 0, record.Geometry.Slices - 2);
  fewer->AllocateScalars(VTK_FLOAT, 1);
  EXPECT_NE(afvtk::ReadPyramidRecord(fewer, back).find("PyramidDepths"), std::string::npos);

  vtkNew<vtkImageData> noCamera = PyramidImage(record);
  noCamera->GetFieldData()->RemoveArray(af::field::ProjectionMatrix);
  EXPECT_NE(afvtk::ReadPyramidRecord(noCamera, back).find("ProjectionMatrix"), std::string::npos);

  // A pyramid written before the antialiasing and volume entries existed keeps their defaults.
  vtkNew<vtkImageData> older = PyramidImage(record);
  for (const char* name : { af::field::Supersampling, af::field::PixelTent,
                            af::field::FeatherSigma, af::field::VolumeGrid })
  {
    older->GetFieldData()->RemoveArray(name);
  }
  ASSERT_EQ(afvtk::ReadPyramidRecord(older, back), "");
  EXPECT_EQ(back.Geometry.Supersampling, 1);
  EXPECT_EQ(back.Geometry.PixelTent, 0.0);
  EXPECT_FALSE(back.HasVolume);
}

TEST(DetectorCamera, AVtkCameraMadeFromAnAngiogramProjectsItsPointsOnTheSamePixels)
{
  // An angiogram's camera with its piercing point off centre, shown in a 640 x 480 view.
  const int width = 640, height = 480;
  const af::Mat3 R = af::RotationFromAnglesXYZ(af::Vec3(-70.0, 10.0, 35.0));
  const af::Vec3 source(250.0, -800.0, 300.0), centre = source + 950.0 * R.row(2).transpose();
  af::Mat3 K;
  K << 1500.0, 0.0, 350.0, 0.0, 1500.0, 200.0, 0.0, 0.0, 1.0;
  const af::Mat34 P = af::ComposeProjection(K, R, -R * source);
  af::CameraDecomposition d;
  ASSERT_TRUE(af::DecomposeProjection(P, d));
  const af::ViewCamera view = af::ViewOfDetector(d, width, height, 950.0);
  vtkNew<vtkCamera> camera;
  camera->SetPosition(view.Position.data());
  camera->SetFocalPoint(view.FocalPoint.data());
  camera->SetViewUp(view.ViewUp.data());
  camera->SetViewAngle(view.ViewAngle);
  camera->SetWindowCenter(view.WindowCenter[0], view.WindowCenter[1]);
  camera->SetClippingRange(100.0, 2000.0);

  // VTK's own projection (world to normalised device coordinates) is the oracle.
  vtkMatrix4x4* ndcFromWorld =
    camera->GetCompositeProjectionTransformMatrix(double(width) / height, -1.0, 1.0);
  af::Mat3 eyeRotation;
  af::Vec3 eyeTranslation;
  vtkMatrix4x4* eye = camera->GetViewTransformMatrix();
  for (int r = 0; r < 3; ++r)
  {
    for (int k = 0; k < 3; ++k)
    {
      eyeRotation(r, k) = eye->GetElement(r, k);
    }
    eyeTranslation(r) = eye->GetElement(r, 3);
  }
  const af::Mat34 fromView = af::DetectorOfView(eyeRotation, eyeTranslation, camera->GetViewAngle(),
                                                false, af::Vec2(camera->GetWindowCenter()), width,
                                                height);
  af::Mat3 lookAtRotation;
  af::Vec3 lookAtTranslation;
  af::EyeFromWorld(view, lookAtRotation, lookAtTranslation);
  EXPECT_LT((lookAtRotation - eyeRotation).norm(), 1e-12);
  EXPECT_LT((lookAtTranslation - eyeTranslation).norm(), 1e-9);
  for (int c = 0; c < 8; ++c)
  {
    const af::Vec3 X = centre + 80.0 * af::Vec3(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1);
    const double world[4] = { X[0], X[1], X[2], 1.0 };
    double ndc[4];
    ndcFromWorld->MultiplyPoint(world, ndc);
    // NDC x, y in [-1, 1] span the pixels' outer edges; v runs down.
    const double u = 0.5 * (ndc[0] / ndc[3] + 1.0) * width - 0.5;
    const double v = 0.5 * (1.0 - ndc[1] / ndc[3]) * height - 0.5;
    const af::Vec2 angiogram = af::Project(P, X), onView = af::Project(fromView, X);
    EXPECT_NEAR(onView[0], u, 1e-6);
    EXPECT_NEAR(onView[1], v, 1e-6);
    EXPECT_NEAR(angiogram[0], u, 1e-6);
    EXPECT_NEAR(angiogram[1], v, 1e-6);
  }
}
