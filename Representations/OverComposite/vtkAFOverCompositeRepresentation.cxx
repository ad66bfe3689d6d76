#include "vtkAFOverCompositeRepresentation.h"

#include "vtkAFCommon.h"
#include "vtkAFMarchedView.h"
#include "vtkAFOverProjection.h"
#include "vtkAFPerspectivePyramid.h"
#include "vtkAFPyramidRecord.h"
#include "vtkAFSharedMarch.h"
#include "vtkAFTransferTable.h"

#include "afDetectorCamera.h"
#include "afFrameBudget.h"
#include "afFieldNames.h"

#include <vtkActor.h>
#include <vtkAlgorithmOutput.h>
#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkObjectFactory.h>
#include <vtkPVLODVolume.h>
#include <vtkPVRenderView.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPlaneSource.h>
#include <vtkPointData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkShaderProperty.h>
#include <vtkTable.h>
#include <vtkTexture.h>
#include <vtkTimerLog.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <cmath>
#include <sstream>

vtkStandardNewMacro(vtkAFOverCompositeRepresentation);

vtkAFOverCompositeRepresentation::vtkAFOverCompositeRepresentation()
  : Marched(new afvtk::MarchedView)
  , Budget(new af::FrameBudget)
  , Shared(new afvtk::SharedMarch)
{
  afvtk::UseThreadedBackend();
  this->PlaneMapper->SetInputConnection(this->Plane->GetOutputPort());
  this->Texture->SetInputData(this->Texels);
  this->Texture->InterpolateOff(); // one texel per angiogram pixel
  this->Texture->SetColorModeToDirectScalars();
  this->ImageActor->SetMapper(this->PlaneMapper);
  this->ImageActor->SetTexture(this->Texture);
  this->ImageActor->GetProperty()->LightingOff();
  this->ImageActor->SetVisibility(0);
  if (this->Shared->Parallel())
  {
    // Where the image is drawn in the opaque pass (RenderStarted), its empty texels write no
    // depth: what other ranks draw behind them stays visible.
    this->ImageActor->GetShaderProperty()->AddFragmentShaderReplacement(
      "//VTK::TCoord::Impl", true,
      "//VTK::TCoord::Impl\n  if (gl_FragData[0].a <= 0.0) { discard; }\n", false);
  }
  this->Warp->SetVolumeEdges(this->VolumeEdges);
}

vtkAFOverCompositeRepresentation::~vtkAFOverCompositeRepresentation() = default;

void vtkAFOverCompositeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "CompositeMode: " << this->CompositeMode << "\n"
     << indent << "ImageOffset: " << this->ImageOffset << "\n"
     << indent << "Preintegrated: " << this->Preintegrated << "\n"
     << indent << "PixelStep: " << this->PixelStep << "\n"
     << indent << "Antialiasing: " << this->Antialiasing << "\n"
     << indent << "InteractiveFrameBudget: " << this->InteractiveFrameBudget << " ms\n";
}

void vtkAFOverCompositeRepresentation::SetInteractiveFrameBudget(double ms)
{
  ms = std::isfinite(ms) ? std::max(0.0, ms) : 0.0;
  if (ms != this->InteractiveFrameBudget)
  {
    this->InteractiveFrameBudget = ms;
    this->Modified();
  }
}

void vtkAFOverCompositeRepresentation::SetCompositeMode(int mode)
{
  mode = std::clamp(mode, 0, 4);
  if (mode != this->CompositeMode)
  {
    this->CompositeMode = mode;
    this->Warp->SetAntialiasing(this->PyramidAntialiasing());
    this->Modified();
  }
}

double vtkAFOverCompositeRepresentation::AdditiveOffset()
{
  double range[2] = { 0.0, 0.0 };
  if (vtkColorTransferFunction* colours = this->Colours())
  {
    colours->GetRange(range);
  }
  else if (vtkPiecewiseFunction* opacity = this->Opacity())
  {
    opacity->GetRange(range);
  }
  return std::isfinite(range[0]) ? -range[0] : 0.0;
}

int vtkAFOverCompositeRepresentation::PyramidAntialiasing() const
{
  return this->CompositeMode == static_cast<int>(af::CompositeMode::Additive) ? 0
                                                                              : this->Antialiasing;
}

void vtkAFOverCompositeRepresentation::SetImageOffset(double z)
{
  if (z != this->ImageOffset)
  {
    this->ImageOffset = z;
    this->Modified();
  }
}

void vtkAFOverCompositeRepresentation::SetPreintegrated(bool on)
{
  if (on != this->Preintegrated)
  {
    this->Preintegrated = on;
    this->Modified();
  }
}

void vtkAFOverCompositeRepresentation::SetPixelStep(int step)
{
  step = std::clamp(step, 0, af::MaximumPixelStep);
  if (step != this->PixelStep)
  {
    this->PixelStep = step;
    this->Warp->SetPixelStep(step);
    this->Modified();
  }
}

void vtkAFOverCompositeRepresentation::SetAntialiasing(int mode)
{
  mode = std::clamp(mode, 0, 2);
  if (mode != this->Antialiasing)
  {
    this->Antialiasing = mode;
    this->Warp->SetAntialiasing(this->PyramidAntialiasing());
    this->Modified();
  }
}

void vtkAFOverCompositeRepresentation::SetVolumeEdges(int edges)
{
  edges = std::clamp(edges, static_cast<int>(vtkAFPerspectivePyramid::VOXEL_FACES),
                     static_cast<int>(vtkAFPerspectivePyramid::OUTER_SAMPLE_CENTRES));
  if (edges != this->VolumeEdges)
  {
    this->VolumeEdges = edges;
    this->Warp->SetVolumeEdges(edges);
    this->Modified();
  }
}

vtkImageData* vtkAFOverCompositeRepresentation::GetComposite()
{
  if (this->LastPath != 1)
  {
    return this->Compositor->GetOutput();
  }
  // The fused path's last image, as Over Projection writes it.
  this->Marched->SpreadOntoPixels();
  const int* e = this->Marched->Extent();
  const std::vector<float>& image = this->Marched->Image();
  const std::size_t pixels = static_cast<std::size_t>(e[1] - e[0] + 1) * (e[3] - e[2] + 1);
  const int components = pixels > 0 ? static_cast<int>(image.size() / pixels) : 1;
  vtkNew<vtkFloatArray> rendering;
  rendering->SetName("Rendering");
  rendering->SetNumberOfComponents(components);
  rendering->SetNumberOfTuples(static_cast<vtkIdType>(image.size() / components));
  std::copy(image.begin(), image.end(), rendering->GetPointer(0));
  this->MarchedComposite->Initialize();
  this->MarchedComposite->SetExtent(e[0], e[1], e[2], e[3], 0, 0);
  this->MarchedComposite->GetPointData()->SetScalars(rendering);
  return this->MarchedComposite;
}

void vtkAFOverCompositeRepresentation::SetVisibility(bool visible)
{
  this->Superclass::SetVisibility(visible);
  this->Visible = visible;
  // The volume actor stays hidden: the composite is what is drawn.
  this->Actor->SetVisibility(0);
  this->ImageActor->SetVisibility(visible && this->CompositeTime > 0 ? 1 : 0);
}

bool vtkAFOverCompositeRepresentation::AddToView(vtkView* view)
{
  vtkPVRenderView* renderView = vtkPVRenderView::SafeDownCast(view);
  if (!renderView || !this->Superclass::AddToView(view))
  {
    return false;
  }
  renderView->GetRenderer()->AddActor(this->ImageActor);
  // After ParaView's own observers (its camera synchronisation between client and server).
  this->RenderObserver = renderView->GetRenderer()->AddObserver(
    vtkCommand::StartEvent, this, &vtkAFOverCompositeRepresentation::RenderStarted, -1.0f);
  this->Actor->SetVisibility(0);
  return true;
}

void vtkAFOverCompositeRepresentation::RenderStarted(vtkObject* caller, unsigned long, void*)
{
  // Every rank renders the view together. Where the first one holds all the data (AngioFusion's
  // results), it leads and the others follow its order, marching their share of the rays when it
  // marches.
  // On several ranks ParaView composites the ranks' images by depth (IceT). A translucent image,
  // held by the first rank only, keeps its depth through depth peeling; without peeling VTK's
  // order-independent translucency writes none, and the image would be lost to the others'
  // empty pixels: it is then drawn in the opaque pass, blended over what lies behind it.
  auto* renderer = vtkRenderer::SafeDownCast(caller);
  this->ImageActor->SetForceOpaque(
    this->Shared->Parallel() && renderer && !renderer->GetUseDepthPeeling() ? 1 : 0);
  const bool holds = this->FreeCameraPiece && this->FreeCameraView && this->GetVisibility();
  this->FreeCameraVolume = holds ? this->FreeCameraPiece : nullptr;
  bool shared = false;
  this->Guarded([this, holds, &shared] { shared = this->Shared->Share(holds); });
  if (shared && this->Shared->Split())
  {
    // ParaView split the volume between the ranks: its pieces are gathered onto the first rank,
    // which leads the march as for a volume it holds whole; no rank draws its own piece.
    vtkImageData* whole = nullptr;
    this->Guarded([this, holds, &whole]
                  { whole = this->Shared->GatherPieces(holds ? this->FreeCameraPiece : nullptr); });
    if (this->Shared->Leads())
    {
      if (whole && this->DefaultMaps && whole->GetMTime() > this->DefaultRampsTime)
      {
        this->SetDefaultRamps(whole->GetPointData()->GetScalars()); // the whole volume's range
      }
      this->FreeCameraVolume = whole;
    }
  }
  if (shared && !this->Shared->Leads())
  {
    this->ImageActor->SetVisibility(0); // the first rank draws the joined image
    this->Guarded([this] { this->Shared->Follow(*this->Marched); });
    return;
  }
  if (!this->FreeCameraVolume && this->CompositeDrawn && this->GetVisibility())
  {
    // In the camera being drawn (synchronised from the client by now).
    this->PlaceComposite(renderer ? renderer->GetActiveCamera() : nullptr);
  }
  if (this->FreeCameraVolume && this->FreeCameraView && this->GetVisibility())
  {
    this->Guarded(
      [this]
      {
        this->UpdateFreeCamera(this->FreeCameraVolume, this->FreeCameraView,
                               this->FreeCameraInteractive);
      });
  }
  this->Guarded([this] { this->Shared->Finish(); });
}

int vtkAFOverCompositeRepresentation::GetLastMarchRanks() const
{
  return this->Shared->LastRanks();
}

double vtkAFOverCompositeRepresentation::GetLastMarchSamples() const
{
  return this->Shared->LastSamples();
}

double vtkAFOverCompositeRepresentation::GetLastLocalMarchSamples() const
{
  return this->Marched->Samples();
}

bool vtkAFOverCompositeRepresentation::RemoveFromView(vtkView* view)
{
  if (vtkPVRenderView* renderView = vtkPVRenderView::SafeDownCast(view))
  {
    renderView->GetRenderer()->RemoveActor(this->ImageActor);
    renderView->GetRenderer()->RemoveObserver(this->RenderObserver);
  }
  this->FreeCameraVolume = nullptr;
  this->FreeCameraPiece = nullptr;
  return this->Superclass::RemoveFromView(view);
}

int vtkAFOverCompositeRepresentation::ProcessViewRequest(vtkInformationRequestKey* request,
                                                         vtkInformation* inInfo,
                                                         vtkInformation* outInfo)
{
  if (!this->Superclass::ProcessViewRequest(request, inInfo, outInfo))
  {
    return 0;
  }
  if (request == vtkPVView::REQUEST_RENDER())
  {
    this->Actor->SetVisibility(0);
    vtkAlgorithmOutput* producer = vtkPVRenderView::GetPieceProducer(inInfo, this);
    vtkPVRenderView* view = vtkPVRenderView::SafeDownCast(inInfo->Get(vtkPVView::VIEW()));
    if (producer && view)
    {
      producer->GetProducer()->Update(producer->GetIndex());
      auto* data = vtkImageData::SafeDownCast(
        producer->GetProducer()->GetOutputDataObject(producer->GetIndex()));
      this->FreeCameraPiece = nullptr;
      // ParaView's interaction asks the window for frames at its interactive rate (VTK's
      // interactor styles set the window's desired update rate while a button is held); a
      // still render asks for far less than one frame a second. The view is kept also where
      // this rank holds no piece of a volume split between the ranks: the first rank then draws
      // the gathered volume.
      this->FreeCameraView = view;
      this->FreeCameraInteractive = inInfo->Has(vtkPVRenderView::USE_LOD()) ||
        view->GetRenderWindow()->GetDesiredUpdateRate() >= 1.0;
      if (data && data->GetNumberOfPoints() > 0)
      {
        data = this->ChooseScalars(data);
      }
      if (!data || data->GetNumberOfPoints() == 0)
      {
        this->ImageActor->SetVisibility(0);
      }
      else if (data->GetFieldData()->GetArray(af::field::PyramidDepths))
      {
        this->Guarded([this, data] { this->UpdateComposite(data); });
      }
      else
      {
        // Drawn when the render starts, in the camera being drawn.
        this->FreeCameraPiece = data;
      }
    }
  }
  return 1;
}

vtkImageData* vtkAFOverCompositeRepresentation::ChooseScalars(vtkImageData* data)
{
  // The colour array (ParaView's ColorArrayName), as the Volume representation composites it.
  const char* name = nullptr;
  vtkInformation* info = this->GetInputArrayInformation(0);
  if (info && info->Has(vtkDataObject::FIELD_NAME()))
  {
    name = info->Get(vtkDataObject::FIELD_NAME());
  }
  const bool chosen = name && name[0] != 0;
  vtkDataArray* scalars = chosen ? data->GetPointData()->GetArray(name) : nullptr;
  std::string notice;
  const bool defaults = !scalars;
  if (defaults != this->DefaultMaps)
  {
    this->DefaultMaps = defaults;
    this->ChoiceTime.Modified();
  }
  if (!scalars)
  {
    // Solid Color (no array), or an array the compositing cannot take: the active point scalars
    // (else the first point array) with grey and opacity ramps over their range.
    scalars = data->GetPointData()->GetScalars();
    for (int a = 0; !scalars && a < data->GetPointData()->GetNumberOfArrays(); ++a)
    {
      scalars = data->GetPointData()->GetArray(a);
    }
    if (!scalars)
    {
      this->Notify("Over Composite: the volume has no point array to composite, so nothing is "
                   "drawn; give it point scalars (Cell Data to Point Data) or show it as Outline",
                   true);
      return nullptr;
    }
    std::ostringstream why;
    why << "Over Composite: "
        << (chosen ? std::string("\"") + name + "\" is not a point array of the volume"
                   : std::string("no array is chosen to colour by (Solid Color)"))
        << "; compositing \"" << (scalars->GetName() ? scalars->GetName() : "") << "\" with grey "
        << "and opacity ramps over its range instead; colour by a point array to composite it "
           "with its colour and opacity maps";
    notice = why.str();
  }
  this->Notify(notice, false);

  // The chosen array as the active scalars of a shallow copy, made again only when the data or the
  // choice changed (so that the composite's cached times hold).
  const bool same = this->ShownFrom == data && this->ShownTime == data->GetMTime() &&
    this->ShownScalars == scalars;
  if (!same)
  {
    this->Shown->ShallowCopy(data);
    this->Shown->GetPointData()->SetActiveScalars(scalars->GetName());
    if (this->Shown->GetPointData()->GetScalars() != scalars)
    {
      this->Shown->GetPointData()->SetScalars(scalars); // an unnamed array
    }
    this->ShownFrom = data;
    this->ShownTime = data->GetMTime();
    this->ShownScalars = scalars;
    this->ChoiceTime.Modified();
    if (this->DefaultMaps)
    {
      this->SetDefaultRamps(scalars);
    }
  }
  return this->Shown;
}

void vtkAFOverCompositeRepresentation::SetDefaultRamps(vtkDataArray* scalars)
{
  // Black to white and transparent to opaque over the array's finite range (ParaView's own
  // default opacity map for a volume; infinite voxels then take the ramps' ends).
  double range[2] = { 0.0, 1.0 };
  if (scalars)
  {
    scalars->GetFiniteRange(range, 0);
  }
  if (!(range[1] > range[0]))
  {
    range[1] = range[0] + 1.0;
  }
  this->DefaultColours->RemoveAllPoints();
  this->DefaultColours->AddRGBPoint(range[0], 0.0, 0.0, 0.0);
  this->DefaultColours->AddRGBPoint(range[1], 1.0, 1.0, 1.0);
  this->DefaultOpacity->RemoveAllPoints();
  this->DefaultOpacity->AddPoint(range[0], 0.0);
  this->DefaultOpacity->AddPoint(range[1], 1.0);
  this->DefaultRampsTime.Modified();
}

void vtkAFOverCompositeRepresentation::Guarded(const std::function<void()>& step)
{
  try
  {
    step();
  }
  catch (...)
  {
    this->ImageActor->SetVisibility(0);
    this->CompositeTime = 0; // nothing valid is held: the next render composites again
    this->CompositeDrawn = false;
    this->Notify("Over Composite: " + afvtk::ProblemOfCurrentException(), true);
  }
}

void vtkAFOverCompositeRepresentation::Notify(const std::string& notice, bool error)
{
  // Once per new notice, not at every render.
  if (notice == this->Notice)
  {
    return;
  }
  this->Notice = notice;
  if (notice.empty())
  {
    return;
  }
  if (error)
  {
    vtkErrorMacro(<< notice << ".");
  }
  else
  {
    vtkWarningMacro(<< notice << ".");
  }
}

vtkMTimeType vtkAFOverCompositeRepresentation::MapsTime() const
{
  vtkMTimeType time = this->ChoiceTime.GetMTime();
  if (this->DefaultMaps)
  {
    time = std::max({ time, this->DefaultColours->GetMTime(), this->DefaultOpacity->GetMTime() });
  }
  return time;
}

vtkColorTransferFunction* vtkAFOverCompositeRepresentation::Colours()
{
  return this->DefaultMaps ? this->DefaultColours.Get() : this->Property->GetRGBTransferFunction(0);
}

vtkPiecewiseFunction* vtkAFOverCompositeRepresentation::Opacity()
{
  return this->DefaultMaps ? this->DefaultOpacity.Get() : this->Property->GetScalarOpacity(0);
}

bool vtkAFOverCompositeRepresentation::UpdateTexels()
{
  // Over Projection's own straight-alpha bytes of its rendering are the texels.
  vtkImageData* composite = this->Compositor->GetOutput();
  vtkDataArray* bytes = composite->GetPointData()->GetArray("RenderingRGBA");
  if (!bytes)
  {
    // Over Projection said why (a bad transfer function, ...).
    this->ImageActor->SetVisibility(0);
    return false;
  }
  int extent[6];
  composite->GetExtent(extent);
  this->Texels->SetDimensions(extent[1] - extent[0] + 1, extent[3] - extent[2] + 1, 1);
  this->Texels->GetPointData()->SetScalars(bytes);
  this->Texture->Modified();
  return true;
}

void vtkAFOverCompositeRepresentation::WriteTexels(const float* rendering, int components, int w,
                                                   int h)
{
  // Straight alpha for the blend with what lies behind (the angiogram): colour = C / A.
  vtkSmartPointer<vtkUnsignedCharArray> bytes =
    vtkAFOverProjection::DisplayBytes(rendering, components, static_cast<vtkIdType>(w) * h);
  this->Texels->SetDimensions(w, h, 1);
  this->Texels->GetPointData()->SetScalars(bytes);
  this->Texture->Modified();
}

bool vtkAFOverCompositeRepresentation::Composite(vtkImageData* pyramid, vtkImageData* volume)
{
  vtkAFOverProjection* c = this->Compositor;
  c->SetInputData(pyramid);
  c->SetInputData(3, volume); // the volume's own gradients for shading, when it is at hand
  c->SetMode(this->CompositeMode);
  c->SetAdditiveOffset(this->AdditiveOffset());
  c->SetPreintegrated(this->Preintegrated);
  c->SetColorTransferFunction(this->Colours());
  c->SetOpacityTransferFunction(this->Opacity());
  c->SetScalarOpacityUnitDistance(this->Property->GetScalarOpacityUnitDistance(0));
  c->SetAmbient(this->Property->GetAmbient(0));
  c->SetDiffuse(this->Property->GetDiffuse(0));
  c->SetSpecular(this->Property->GetSpecular(0));
  c->SetSpecularPower(this->Property->GetSpecularPower(0));
  c->Update();
  return this->UpdateTexels();
}

void vtkAFOverCompositeRepresentation::UpdateComposite(vtkImageData* pyramid)
{
  // Recomposite only when the data, the transfer functions, the lighting or the mode changed.
  const vtkMTimeType changed = std::max({ pyramid->GetMTime(), this->Property->GetMTime(),
                                          this->GetMTime(), this->MapsTime() });
  if (changed <= this->CompositeTime)
  {
    return;
  }
  this->CompositeTime = changed;
  this->Input->ShallowCopy(pyramid);
  this->CompositeDrawn = this->Composite(this->Input);
  this->ImageActor->SetVisibility(this->Visible && this->CompositeDrawn ? 1 : 0);
}

void vtkAFOverCompositeRepresentation::PlaceComposite(vtkCamera* camera)
{
  int extent[6];
  this->Compositor->GetOutput()->GetExtent(extent);
  // One texel per pixel: the rectangle spans the pixels' edges, on the camera's side of z = 0.
  const bool fromBelow = camera && camera->GetDirectionOfProjection()[2] > 0.0;
  const double z = fromBelow ? -this->ImageOffset : this->ImageOffset;
  this->Plane->SetOrigin(extent[0] - 0.5, extent[2] - 0.5, z);
  this->Plane->SetPoint1(extent[1] + 0.5, extent[2] - 0.5, z);
  this->Plane->SetPoint2(extent[0] - 0.5, extent[3] + 0.5, z);
}
