#include "vtkAFOverCompositeRepresentation.h"

#include "vtkAFOverProjection.h"

#include <vtkActor.h>
#include <vtkAlgorithmOutput.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataArray.h>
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
#include <vtkRenderer.h>
#include <vtkTexture.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkAFOverCompositeRepresentation);

vtkAFOverCompositeRepresentation::vtkAFOverCompositeRepresentation()
{
  this->PlaneMapper->SetInputConnection(this->Plane->GetOutputPort());
  this->Texture->SetInputData(this->Texels);
  this->Texture->InterpolateOff(); // one texel per angiogram pixel
  this->Texture->SetColorModeToDirectScalars();
  this->ImageActor->SetMapper(this->PlaneMapper);
  this->ImageActor->SetTexture(this->Texture);
  this->ImageActor->GetProperty()->LightingOff();
  this->ImageActor->SetVisibility(0);
}

vtkAFOverCompositeRepresentation::~vtkAFOverCompositeRepresentation() = default;

void vtkAFOverCompositeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "CompositeMode: " << this->CompositeMode << "\n"
     << indent << "ImageOffset: " << this->ImageOffset << "\n";
}

void vtkAFOverCompositeRepresentation::SetCompositeMode(int mode)
{
  mode = std::clamp(mode, 0, 4);
  if (mode != this->CompositeMode)
  {
    this->CompositeMode = mode;
    this->Modified();
  }
}

void vtkAFOverCompositeRepresentation::SetImageOffset(double z)
{
  if (z != this->ImageOffset)
  {
    this->ImageOffset = z;
    this->Modified();
  }
}

vtkImageData* vtkAFOverCompositeRepresentation::GetComposite()
{
  return this->Compositor->GetOutput();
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
  this->Actor->SetVisibility(0);
  return true;
}

bool vtkAFOverCompositeRepresentation::RemoveFromView(vtkView* view)
{
  if (vtkPVRenderView* renderView = vtkPVRenderView::SafeDownCast(view))
  {
    renderView->GetRenderer()->RemoveActor(this->ImageActor);
  }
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
    if (producer)
    {
      producer->GetProducer()->Update(producer->GetIndex());
      this->UpdateComposite(
        vtkImageData::SafeDownCast(producer->GetProducer()->GetOutputDataObject(producer->GetIndex())));
    }
  }
  return 1;
}

void vtkAFOverCompositeRepresentation::UpdateComposite(vtkImageData* pyramid)
{
  if (!pyramid || pyramid->GetNumberOfPoints() == 0)
  {
    this->ImageActor->SetVisibility(0);
    return;
  }
  // Recomposite only when the data, the transfer functions, the lighting or the mode changed.
  const vtkMTimeType changed =
    std::max({ pyramid->GetMTime(), this->Property->GetMTime(), this->GetMTime() });
  if (changed <= this->CompositeTime)
  {
    return;
  }
  this->CompositeTime = changed;
  this->Input->ShallowCopy(pyramid);
  vtkAFOverProjection* c = this->Compositor;
  c->SetInputData(this->Input);
  c->SetMode(this->CompositeMode);
  c->SetColorTransferFunction(this->Property->GetRGBTransferFunction(0));
  c->SetOpacityTransferFunction(this->Property->GetScalarOpacity(0));
  c->SetScalarOpacityUnitDistance(this->Property->GetScalarOpacityUnitDistance(0));
  c->SetAmbient(this->Property->GetAmbient(0));
  c->SetDiffuse(this->Property->GetDiffuse(0));
  c->SetSpecular(this->Property->GetSpecular(0));
  c->SetSpecularPower(this->Property->GetSpecularPower(0));
  c->Update();
  vtkImageData* composite = c->GetOutput();
  vtkDataArray* rendering = composite->GetPointData()->GetArray("Rendering");
  if (!rendering)
  {
    // Over Projection said why (not a Perspective Pyramid output, a bad transfer function).
    this->ImageActor->SetVisibility(0);
    return;
  }

  // Straight alpha for the blend with what lies behind (the angiogram): colour = C / A.
  int extent[6];
  composite->GetExtent(extent);
  const int w = extent[1] - extent[0] + 1, h = extent[3] - extent[2] + 1;
  const vtkIdType n = static_cast<vtkIdType>(w) * h;
  const bool grey = rendering->GetNumberOfComponents() == 1;
  double scale = 1.0;
  if (grey)
  {
    double range[2];
    rendering->GetRange(range, 0);
    scale = range[1] > 0 ? 1.0 / range[1] : 1.0;
  }
  vtkNew<vtkUnsignedCharArray> bytes;
  bytes->SetNumberOfComponents(4);
  bytes->SetNumberOfTuples(n);
  unsigned char* out = bytes->GetPointer(0);
  for (vtkIdType i = 0; i < n; ++i)
  {
    double rgba[4];
    if (grey)
    {
      const double g = std::clamp(rendering->GetComponent(i, 0) * scale, 0.0, 1.0);
      rgba[0] = rgba[1] = rgba[2] = 1.0;
      rgba[3] = g;
    }
    else
    {
      for (int k = 0; k < 4; ++k)
      {
        rgba[k] = rendering->GetComponent(i, k);
      }
      const double a = rgba[3];
      for (int k = 0; k < 3; ++k)
      {
        rgba[k] = a > 0 ? std::clamp(rgba[k] / a, 0.0, 1.0) : 0.0;
      }
    }
    for (int k = 0; k < 4; ++k)
    {
      out[4 * i + k] = static_cast<unsigned char>(std::lround(255.0 * std::clamp(rgba[k], 0.0, 1.0)));
    }
  }
  this->Texels->SetDimensions(w, h, 1);
  this->Texels->GetPointData()->SetScalars(bytes);
  this->Texture->Modified();
  // One texel per pixel: the rectangle spans the pixels' edges.
  const double z = this->ImageOffset;
  this->Plane->SetOrigin(extent[0] - 0.5, extent[2] - 0.5, z);
  this->Plane->SetPoint1(extent[1] + 0.5, extent[2] - 0.5, z);
  this->Plane->SetPoint2(extent[0] - 0.5, extent[3] + 0.5, z);
  this->ImageActor->SetVisibility(this->Visible ? 1 : 0);
}
