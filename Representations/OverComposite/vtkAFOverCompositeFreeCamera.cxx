// The "Over Composite" representation's free-camera path: a volume (not a Perspective Pyramid)
// composited in the render view's own camera. The view camera becomes a projection P in
// AngioFusion's convention; the rays of its pyramid are marched through the volume (the fused
// path, vtkAFMarchedView.h) or, for settings that need it, the pyramid is warped and composited;
// interactive frames are sampled to fit InteractiveFrameBudget; the drawn rectangle is placed in
// the view. The rest of the class (ParaView's requests, the colour choice, the texels) is in
// vtkAFOverCompositeRepresentation.cxx.
#include "vtkAFOverCompositeRepresentation.h"

#include "vtkAFCommon.h"
#include "vtkAFMarchedView.h"
#include "vtkAFOverProjection.h"
#include "vtkAFPerspectivePyramid.h"
#include "vtkAFPyramidRecord.h"
#include "vtkAFSharedMarch.h"
#include "vtkAFTransferTable.h"

#include "afDetectorCamera.h"
#include "afFieldNames.h"
#include "afFrameBudget.h"

#include <vtkCamera.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkPVRenderView.h>
#include <vtkPlaneSource.h>
#include <vtkPointData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTexture.h>
#include <vtkTimerLog.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

namespace
{
/// The view camera of a W x H viewport as P = K [R | t] in AngioFusion's convention (u right,
/// v down, depth ahead), row-major.
std::array<double, 12> ProjectionOfView(vtkCamera* camera, int W, int H)
{
  vtkMatrix4x4* eye = camera->GetViewTransformMatrix();
  af::Mat3 eyeRotation;
  af::Vec3 eyeTranslation;
  for (int r = 0; r < 3; ++r)
  {
    for (int k = 0; k < 3; ++k)
    {
      eyeRotation(r, k) = eye->GetElement(r, k);
    }
    eyeTranslation(r) = eye->GetElement(r, 3);
  }
  const af::Mat34 P = af::DetectorOfView(eyeRotation, eyeTranslation, camera->GetViewAngle(),
                                         camera->GetUseHorizontalViewAngle(),
                                         af::Vec2(camera->GetWindowCenter()), W, H);
  std::array<double, 12> row;
  for (int i = 0; i < 12; ++i)
  {
    row[i] = P(i / 4, i % 4);
  }
  return row;
}

/// The fused path's view and sampling for this frame: the view's size, the frame's pixel step and
/// slices (SliceFactor times the volume's finest spacing), and whether the rays are spread onto
/// every pixel (a still frame) or drawn as they are (an interactive one at a pixel step).
afvtk::MarchedView::Settings SampledSettings(vtkImageData* volume, int width, int height,
                                             const af::FrameSampling& sampling, double nearDepth,
                                             bool interactive)
{
  afvtk::MarchedView::Settings settings;
  settings.ImageSize[0] = width;
  settings.ImageSize[1] = height;
  settings.PixelStep = sampling.PixelStep;
  settings.SpreadOntoPixels = !(interactive && sampling.PixelStep > 1);
  const double* spacing = volume->GetSpacing();
  settings.SliceSpacing = sampling.SliceFactor > 1.0 ? sampling.SliceFactor *
      std::min({ std::abs(spacing[0]), std::abs(spacing[1]), std::abs(spacing[2]) })
                                                     : 0.0;
  settings.NearDepth = nearDepth;
  return settings;
}
} // namespace

void vtkAFOverCompositeRepresentation::UpdateFreeCamera(vtkImageData* volume, vtkPVRenderView* view,
                                                        bool interactive)
{
  vtkCamera* camera = view->GetActiveCamera();
  const int* size = view->GetRenderer()->GetSize();
  if (camera->GetParallelProjection())
  {
    vtkErrorMacro("Over Composite: a volume that is not a Perspective Pyramid is composited in the "
                  "view's own camera, which must be a perspective one; turn parallel projection "
                  "off.");
    this->ImageActor->SetVisibility(0);
    return;
  }
  const int W = size[0], H = size[1];
  if (W < 2 || H < 2)
  {
    return;
  }
  const std::array<double, 12> P = ProjectionOfView(camera, W, H);
  const double* row = P.data();
  const double nearDepth = NearDepthOf(camera, volume);
  const bool coarse = interactive && this->InteractiveFrameBudget > 0;
  const af::FrameSampling sampling = this->ChooseSampling(view, coarse);

  // Nothing to do when the camera, the data, the pixel step and the rendering settings are those
  // of the image on screen.
  const int step = sampling.PixelStep;
  double key[16];
  std::copy(row, row + 12, key);
  key[12] = static_cast<double>(volume->GetMTime());
  key[13] = step;
  key[14] = coarse ? sampling.SliceFactor : 0.0;
  key[15] = nearDepth;
  const vtkMTimeType changed =
    std::max({ this->Property->GetMTime(), this->GetMTime(), this->MapsTime() });
  if (std::equal(key, key + 16, this->WarpedCamera) && changed <= this->CompositeTime)
  {
    return;
  }
  std::copy(key, key + 16, this->WarpedCamera);
  this->CompositeTime = std::max(changed, volume->GetMTime());
  this->LastPixelStep = step;
  this->LastSliceFactor = 1.0; // the warp below samples at the volume's spacing
  if (this->MarchFreeCamera(volume, row, W, H, sampling, nearDepth, coarse))
  {
    return;
  }
  this->Input->ShallowCopy(volume);
  if (this->Marched->Cut())
  {
    // The camera beside or inside the volume, with settings that need the pyramid: the part in
    // front of the near plane, warped here (Perspective Pyramid takes only a volume wholly in
    // front of its camera).
    this->LastPath = 0;
    if (!this->Marched->Warp(this->CutPyramid) || !this->Composite(this->CutPyramid, this->Input))
    {
      this->ImageActor->SetVisibility(0);
      return;
    }
    this->PlaceCompositeInView(row, this->Marched->Pyramid().NearDepth);
    return;
  }
  this->WarpAndComposite(row, W, H, step);
}

af::FrameSampling vtkAFOverCompositeRepresentation::ChooseSampling(vtkPVRenderView* view,
                                                                   bool coarse)
{
  // The renderer's whole last render: ours inside it, and ParaView's drawing.
  const double lastFrame = view->GetRenderer()->GetLastRenderTimeInSeconds();
  const double now =
    std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  const double budget = 1e-3 * this->InteractiveFrameBudget;
  if (coarse && this->LastFrameInteractive && lastFrame > 0)
  {
    // What the cost model misses (the rays do not scale exactly with their number and samples,
    // and ParaView works around the renderer too): the last interactive frame's time over the
    // budget corrects the next one's sampling. During a drag the frames follow each other, and
    // the time since the last one began is the whole frame, not only the renderer's part.
    const double period = now - this->LastInteractiveStart;
    const double frame =
      period > 0.0 && period < 3.0 * budget ? std::max(lastFrame, period) : lastFrame;
    af::CorrectPressure(*this->Budget, frame, budget);
  }
  // The first frame of a drag has only still frames' timing to go by.
  const bool firstOfDrag = coarse && !this->LastFrameInteractive;
  this->LastFrameInteractive = coarse;
  this->LastInteractiveStart = coarse ? now : -1.0;
  af::FrameSampling sampling;
  sampling.PixelStep = this->PixelStep;
  if (coarse)
  {
    sampling =
      af::ChooseFrameSampling(*this->Budget, budget, lastFrame, this->PixelStep, firstOfDrag);
  }
  return sampling;
}

void vtkAFOverCompositeRepresentation::WarpAndComposite(const double P[12], int W, int H, int step)
{
  // The camera as a table, the warp, the composite.
  this->ViewCamera->Initialize();
  vtkNew<vtkDoubleArray> matrix, imageSize;
  matrix->SetName(af::field::ProjectionMatrix);
  matrix->SetNumberOfComponents(12);
  matrix->InsertNextTuple(P);
  imageSize->SetName(af::field::ImageSize);
  imageSize->SetNumberOfComponents(2);
  imageSize->InsertNextTuple2(W, H);
  this->ViewCamera->AddColumn(matrix);
  this->ViewCamera->AddColumn(imageSize);
  this->Warp->SetPixelStep(step);
  this->Warp->SetInputData(0, this->Input);
  this->Warp->SetInputData(1, this->ViewCamera);
  this->Warp->Update();
  vtkImageData* pyramid = this->Warp->GetOutput();
  this->LastPath = 0;
  if (pyramid->GetNumberOfPoints() == 0 || !this->Composite(pyramid, this->Input))
  {
    this->ImageActor->SetVisibility(0); // the warp said why
    return;
  }
  afvtk::PyramidRecord record;
  afvtk::ReadPyramidRecord(pyramid, record); // the warp's own output: it reads
  this->PlaceCompositeInView(P, record.Geometry.NearDepth);
}

void vtkAFOverCompositeRepresentation::PlaceCompositeInView(const double P[12], double nearDepth)
{
  int extent[6];
  this->Compositor->GetOutput()->GetExtent(extent);
  const int pixels[4] = { extent[0], extent[1], extent[2], extent[3] };
  this->PlaceInView(P, nearDepth, PixelEdges(pixels).data());
  this->Texture->InterpolateOff();
}

std::string vtkAFOverCompositeRepresentation::ViewCompositing(af::CompositeParams& p)
{
  p.Mode = static_cast<af::CompositeMode>(this->CompositeMode);
  p.AdditiveOffset = this->AdditiveOffset();
  p.Preintegrated = this->Preintegrated;
  // The Volume representation's lighting, as the warp path passes it to Over Projection.
  p.Ambient = this->Property->GetAmbient(0);
  p.Diffuse = this->Property->GetDiffuse(0);
  p.Specular = this->Property->GetSpecular(0);
  p.SpecularPower = this->Property->GetSpecularPower(0);
  if (p.Mode == af::CompositeMode::Additive)
  {
    return "";
  }
  const double range[2] = { 0.0, 1.0 }; // the functions give the table its range
  return afvtk::MakeTransferTable(this->Colours(), this->Opacity(), range,
                                  this->Compositor->GetTableSize(),
                                  this->Property->GetScalarOpacityUnitDistance(0), p.Table);
}

bool vtkAFOverCompositeRepresentation::MarchFreeCamera(vtkImageData* volume, const double row[12],
                                                       int width, int height,
                                                       const af::FrameSampling& sampling,
                                                       double nearDepth, bool interactive)
{
  const auto start = std::chrono::steady_clock::now();
  afvtk::MarchedView::Settings settings =
    SampledSettings(volume, width, height, sampling, nearDepth, interactive);
  settings.EndAtOuterSamples = this->VolumeEdges == vtkAFPerspectivePyramid::OUTER_SAMPLE_CENTRES;
  // An interactive frame is a coarse preview: no antialiasing, so that it takes the fused path.
  settings.Antialiasing =
    interactive ? af::Antialias::Off : static_cast<af::Antialias>(this->PyramidAntialiasing());
  // A still frame keeps its samples for a transfer-function edit at the same camera.
  settings.KeepSamples = !interactive;
  const std::string problem = this->ViewCompositing(settings.Composite);
  if (!problem.empty())
  {
    vtkErrorMacro("Over Composite: " << problem << ".");
    this->ImageActor->SetVisibility(0);
    this->LastPath = 1;
    return true;
  }
  af::Mat34 P;
  for (int i = 0; i < 12; ++i)
  {
    P(i / 4, i % 4) = row[i];
  }
  if (this->Shared->Parallel())
  {
    // Each rank marches a depth segment of every ray; the segments are joined here.
    this->Shared->Lead(P, settings);
    settings.Share = this->Shared.get();
  }
  afvtk::MarchedView::Outcome outcome;
  {
    vtkTimerLogScope timer("Over Composite: march the rays");
    outcome = this->Marched->Render(volume, nullptr, P, settings);
  }
  switch (outcome)
  {
    case afvtk::MarchedView::Outcome::NeedsPyramid:
      return false;
    case afvtk::MarchedView::Outcome::Nothing:
      // The volume behind the near plane or out of the view, as a flight past it leaves it.
      this->ImageActor->SetVisibility(0);
      this->LastPath = 1;
      return true;
    case afvtk::MarchedView::Outcome::Failed:
      vtkErrorMacro("Over Composite: " << this->Marched->Why() << ".");
      this->ImageActor->SetVisibility(0);
      this->LastPath = 1;
      return true;
    case afvtk::MarchedView::Outcome::Rendered:
      break;
  }
  this->LastPath = 1;
  this->DrawMarchedView(row, af::CompositeComponents(settings.Composite.Mode),
                        !settings.SpreadOntoPixels);
  // What the next interactive frame's sampling is chosen by.
  const double own =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  af::RecordFrame(*this->Budget, this->Marched->Pyramid().PixelStep, sampling.SliceFactor,
                  this->Marched->RaysSeconds(), own, interactive);
  this->LastSliceFactor = sampling.SliceFactor;
  return true;
}

void vtkAFOverCompositeRepresentation::DrawMarchedView(const double P[12], int components,
                                                       bool asRays)
{
  // Its texels (GetComposite makes the image as Over Projection writes it, only when asked). An
  // interactive frame at a pixel step draws its rays as they are, one texel each, and the texture
  // interpolates them onto the screen; a still frame draws every pixel's value.
  const af::PyramidGeometry& pyramid = this->Marched->Pyramid();
  if (asRays)
  {
    const double s = pyramid.PixelStep;
    this->WriteTexels(this->Marched->RayImage().data(), components, pyramid.Width(),
                      pyramid.Height());
    const double edges[4] = { (pyramid.I0 - 0.5) * s, (pyramid.I1 + 0.5) * s,
                              (pyramid.J0 - 0.5) * s, (pyramid.J1 + 0.5) * s };
    this->PlaceInView(P, pyramid.Depth(pyramid.Slices - 1), edges);
  }
  else
  {
    const int* e = this->Marched->Extent();
    this->WriteTexels(this->Marched->Image().data(), components, e[1] - e[0] + 1, e[3] - e[2] + 1);
    this->PlaceInView(P, pyramid.Depth(pyramid.Slices - 1), PixelEdges(e).data());
  }
  this->Texture->SetInterpolate(asRays ? 1 : 0);
}

double vtkAFOverCompositeRepresentation::NearDepthOf(vtkCamera* camera, vtkImageData* volume)
{
  // ParaView resets the clipping range to the visible bounds before the render starts: the part of
  // the volume beyond its near plane is drawn, on a rectangle just beyond that plane (inside the
  // range OpenGL keeps).
  double range[2];
  camera->GetClippingRange(range);
  const double nearDepth = 1.01 * range[0];
  if (nearDepth > 0 && std::isfinite(nearDepth) && nearDepth < range[1])
  {
    return nearDepth;
  }
  // No usable range (a camera never reset): a thousandth of the volume's diagonal.
  double bounds[6];
  volume->GetBounds(bounds);
  const double diagonal = std::sqrt((bounds[1] - bounds[0]) * (bounds[1] - bounds[0]) +
                                    (bounds[3] - bounds[2]) * (bounds[3] - bounds[2]) +
                                    (bounds[5] - bounds[4]) * (bounds[5] - bounds[4]));
  return std::max(1e-3 * diagonal, 1e-3);
}

std::array<double, 4> vtkAFOverCompositeRepresentation::PixelEdges(const int extent[4])
{
  return { extent[0] - 0.5, extent[1] + 0.5, extent[2] - 0.5, extent[3] + 0.5 };
}

void vtkAFOverCompositeRepresentation::PlaceInView(const double row[12], double z,
                                                   const double edges[4])
{
  // The rectangle at depth z whose corners project onto the edges (u left, right, v top, bottom).
  af::Mat34 normalised;
  for (int i = 0; i < 12; ++i)
  {
    normalised(i / 4, i % 4) = row[i];
  }
  af::NormalizeProjection(normalised);
  const af::Mat3 Minv = normalised.leftCols<3>().inverse();
  const auto corner = [&](double u, double v)
  { return af::Vec3(Minv * (z * af::Vec3(u, v, 1.0) - normalised.col(3))); };
  af::Vec3 o = corner(edges[0], edges[2]);
  af::Vec3 p1 = corner(edges[1], edges[2]);
  af::Vec3 p2 = corner(edges[0], edges[3]);
  this->Plane->SetOrigin(o.data());
  this->Plane->SetPoint1(p1.data());
  this->Plane->SetPoint2(p2.data());
  this->ImageActor->SetVisibility(this->Visible ? 1 : 0);
}
