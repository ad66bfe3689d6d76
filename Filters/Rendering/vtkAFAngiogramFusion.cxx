#include "vtkAFAngiogramFusion.h"

#include "afFusion.h"
#include "vtkAFCommon.h"
#include "vtkAFPieces.h"

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkUnsignedCharArray.h>

#include <cmath>
#include <sstream>

vtkStandardNewMacro(vtkAFAngiogramFusion);

vtkAFProcessRequestMacro(vtkAFAngiogramFusion);

namespace
{
const char* FusionName(int mode)
{
  static const char* names[] = { "Blend", "Colour Channels", "Vessels In Colour" };
  return names[mode];
}

const char* StereoName(int mode)
{
  static const char* names[] = { "None", "Side By Side", "Cross-Eyed", "Anaglyph" };
  return names[mode];
}

/// The values of a one-component array as float, converted from double as GetComponent gives
/// them (into `copy`).
const float* FirstComponent(vtkDataArray* a, std::vector<float>& copy)
{
  copy.resize(static_cast<std::size_t>(a->GetNumberOfTuples()));
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    copy[i] = static_cast<float>(a->GetComponent(i, 0));
  }
  return copy.data();
}

/// The windowed grey levels of an angiogram's `array` (its active scalars without it) and, with
/// `needVessels`, of its subtracted `vesselArray`; its size; "" or what to fix.
std::string ReadAngiogram(vtkImageData* angiogram, const std::string& array,
                          const std::string& vesselArray, bool needVessels, const double window[2],
                          bool invert, int& width, int& height, std::vector<float>& grey,
                          std::vector<float>& vessels)
{
  if (!angiogram || angiogram->GetNumberOfPoints() == 0)
  {
    return "an angiogram input holds no image";
  }
  int dims[3];
  angiogram->GetDimensions(dims);
  if (dims[2] != 1)
  {
    return "an angiogram input is not 2D; connect the angiograms (vtkImageData, one slice)";
  }
  width = dims[0];
  height = dims[1];
  vtkDataArray* values = angiogram->GetPointData()->GetArray(array.c_str());
  if (!values)
  {
    values = angiogram->GetPointData()->GetScalars();
  }
  if (!values || values->GetNumberOfComponents() != 1)
  {
    return "the angiogram has no one-component array \"" + array + "\" or active scalars";
  }
  std::vector<float> copy;
  const std::size_t count = static_cast<std::size_t>(values->GetNumberOfTuples());
  grey = af::WindowGrey(FirstComponent(values, copy), count, window[0], window[1], invert);
  if (needVessels)
  {
    vtkDataArray* v = angiogram->GetPointData()->GetArray(vesselArray.c_str());
    if (!v || v->GetNumberOfComponents() != 1)
    {
      return "Vessels In Colour needs the angiogram's subtracted array \"" + vesselArray + "\"";
    }
    vessels = af::WindowGrey(FirstComponent(v, copy),
                             static_cast<std::size_t>(v->GetNumberOfTuples()), 0.0, 0.0, false);
  }
  return "";
}

/// Over Projection's rendering placed on its pixels of a width x height angiogram, as RGBA (a
/// one-component radiograph as grey); "" or what to fix.
std::string ReadRendering(vtkImageData* rendering, int width, int height,
                          af::PlacedRendering& placed)
{
  if (!rendering || rendering->GetNumberOfPoints() == 0)
  {
    return "a rendering input holds no image; connect the view's Over Projection";
  }
  vtkDataArray* r = rendering->GetPointData()->GetArray("Rendering");
  if (!r || (r->GetNumberOfComponents() != 4 && r->GetNumberOfComponents() != 1))
  {
    return "a rendering input has no \"Rendering\" array (RGBA or one component); connect an "
           "Over Projection output";
  }
  int extent[6];
  rendering->GetExtent(extent);
  if (extent[0] < 0 || extent[2] < 0 || extent[1] >= width || extent[3] >= height ||
      extent[4] != extent[5])
  {
    std::ostringstream msg;
    msg << "a rendering (pixels " << extent[0] << ".." << extent[1] << " x " << extent[2] << ".."
        << extent[3] << ") does not fit its " << width << " x " << height
        << " angiogram; render the same view's camera";
    return msg.str();
  }
  placed.I0 = extent[0];
  placed.J0 = extent[2];
  placed.Width = extent[1] - extent[0] + 1;
  placed.Height = extent[3] - extent[2] + 1;
  const vtkIdType n = r->GetNumberOfTuples();
  placed.RGBA.resize(4 * static_cast<std::size_t>(n));
  if (r->GetNumberOfComponents() == 4)
  {
    for (vtkIdType i = 0; i < n; ++i)
    {
      for (int c = 0; c < 4; ++c)
      {
        placed.RGBA[4 * i + c] = static_cast<float>(r->GetComponent(i, c));
      }
    }
    return "";
  }
  std::vector<float> copy;
  const std::vector<float> g =
    af::WindowGrey(FirstComponent(r, copy), static_cast<std::size_t>(n), 0.0, 0.0, false);
  for (vtkIdType i = 0; i < n; ++i)
  {
    std::fill_n(&placed.RGBA[4 * i], 4, g[i]);
  }
  return "";
}

/// An angiogram and its view's rendering (ReadAngiogram, ReadRendering); "" or what to fix.
std::string ReadView(vtkImageData* angiogram, vtkImageData* rendering, const std::string& array,
                     const std::string& vesselArray, bool needVessels, const double window[2],
                     bool invert, int& width, int& height, std::vector<float>& grey,
                     std::vector<float>& vessels, af::PlacedRendering& placed)
{
  const std::string problem = ReadAngiogram(angiogram, array, vesselArray, needVessels, window,
                                            invert, width, height, grey, vessels);
  return problem.empty() ? ReadRendering(rendering, width, height, placed) : problem;
}
} // namespace

vtkAFAngiogramFusion::vtkAFAngiogramFusion()
{
  this->SetNumberOfInputPorts(2);
}

void vtkAFAngiogramFusion::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FusionMode: " << FusionName(this->FusionMode) << "\n"
     << indent << "StereoMode: " << StereoName(this->StereoMode) << "\n"
     << indent << "RenderingWeight: " << this->RenderingWeight << "\n"
     << indent << "AngiogramWindow: " << this->AngiogramWindow[0] << " " << this->AngiogramWindow[1]
     << (this->InvertAngiogram ? " inverted" : "") << "\n"
     << indent << "AngiogramArray: " << this->AngiogramArray << "\n"
     << indent << "VesselArray: " << this->VesselArray << "\n"
     << indent << "VesselColour: " << this->VesselColour[0] << " " << this->VesselColour[1] << " "
     << this->VesselColour[2] << "\n";
}

int vtkAFAngiogramFusion::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  info->Set(vtkAlgorithm::INPUT_IS_REPEATABLE(), 1);
  return 1;
}

int vtkAFAngiogramFusion::RequestInformation(vtkInformation*, vtkInformationVector** inputs,
                                             vtkInformationVector* outputs)
{
  vtkInformation* in = inputs[0]->GetInformationObject(0);
  vtkInformation* out = outputs->GetInformationObject(0);
  if (!in || !in->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    return 1;
  }
  int extent[6];
  in->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
  if (this->StereoMode == SIDE_BY_SIDE || this->StereoMode == CROSS_EYED)
  {
    extent[1] = extent[0] + 2 * (extent[1] - extent[0] + 1) - 1;
  }
  out->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  out->Set(vtkDataObject::ORIGIN(), 0.0, 0.0, 0.0);
  out->Set(vtkDataObject::SPACING(), 1.0, 1.0, 1.0);
  vtkDataObject::SetPointDataActiveScalarInfo(out, VTK_UNSIGNED_CHAR, 3);
  return 1;
}

int vtkAFAngiogramFusion::RequestUpdateExtent(vtkInformation*, vtkInformationVector** inputs,
                                              vtkInformationVector*)
{
  // Whole images on every input (the renderings have their own extents).
  for (int port = 0; port < 2; ++port)
  {
    for (int c = 0; c < inputs[port]->GetNumberOfInformationObjects(); ++c)
    {
      vtkInformation* info = inputs[port]->GetInformationObject(c);
      if (info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
      {
        info->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
                  info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
      }
    }
  }
  return 1;
}

int vtkAFAngiogramFusion::RequestData(vtkInformation*, vtkInformationVector** inputs,
                                      vtkInformationVector* outputs)
{
  vtkImageData* output = vtkImageData::GetData(outputs, 0);
  output->Initialize();
  const int views = inputs[0]->GetNumberOfInformationObjects();
  const int renderings = inputs[1]->GetNumberOfInformationObjects();
  const bool stereo = this->StereoMode != NO_STEREO;
  if (views != renderings || views < 1 || views > 2 || (stereo && views != 2))
  {
    vtkErrorMacro("Angiogram Fusion: "
                  << views << " angiogram(s) and " << renderings
                  << " rendering(s) are connected; connect one angiogram and its rendering, or two "
                     "of each (left, right) with a stereo mode.");
    return 0;
  }
  if (views == 2 && !stereo)
  {
    vtkWarningMacro("Angiogram Fusion: two views but Stereo Mode None: the left view only.");
  }
  int width = 0, height = 0;
  std::vector<std::vector<float>> fused;
  for (int view = 0; view < (stereo ? 2 : 1); ++view)
  {
    std::vector<float> grey, vessels;
    af::PlacedRendering placed;
    int w = 0, h = 0;
    const std::string problem =
      ReadView(vtkImageData::GetData(inputs[0], view), vtkImageData::GetData(inputs[1], view),
               this->AngiogramArray, this->VesselArray, this->FusionMode == VESSELS_IN_COLOUR,
               this->AngiogramWindow, this->InvertAngiogram, w, h, grey, vessels, placed);
    if (!problem.empty())
    {
      vtkAFErrorMacro("Angiogram Fusion", problem);
      return 0;
    }
    if (view == 1 && (w != width || h != height))
    {
      vtkErrorMacro("Angiogram Fusion: the left angiogram is "
                    << width << " x " << height << " pixels, the right " << w << " x " << h
                    << "; a stereo pair needs two images of one size.");
      return 0;
    }
    width = w;
    height = h;
    fused.push_back(af::FuseView(grey, vessels, placed, w, h,
                                 static_cast<af::FusionMode>(this->FusionMode),
                                 this->RenderingWeight, this->VesselColour));
  }
  int outWidth = width;
  const std::vector<float> rgb =
    af::CombineStereo(fused[0], stereo ? fused[1] : fused[0], width, height,
                      static_cast<af::StereoLayout>(this->StereoMode), outWidth);

  output->SetExtent(0, outWidth - 1, 0, height - 1, 0, 0);
  output->SetOrigin(0.0, 0.0, 0.0);
  output->SetSpacing(1.0, 1.0, 1.0);
  const vtkIdType pixels = static_cast<vtkIdType>(outWidth) * height;
  vtkNew<vtkFloatArray> floats;
  floats->SetName("Fused");
  floats->SetNumberOfComponents(3);
  floats->SetNumberOfTuples(pixels);
  std::copy(rgb.begin(), rgb.end(), floats->GetPointer(0));
  vtkNew<vtkUnsignedCharArray> bytes;
  bytes->SetName("FusedRGB");
  bytes->SetNumberOfComponents(3);
  bytes->SetNumberOfTuples(pixels);
  for (std::size_t i = 0; i < rgb.size(); ++i)
  {
    bytes->GetPointer(0)[i] = static_cast<unsigned char>(std::lround(255.0f * rgb[i]));
  }
  output->GetPointData()->AddArray(floats);
  output->GetPointData()->SetScalars(bytes);
  vtkFieldData* fd = output->GetFieldData();
  fd->PassData(vtkImageData::GetData(inputs[0], 0)->GetFieldData());
  afvtk::AddString(fd, "FusionMode", FusionName(this->FusionMode));
  afvtk::AddString(fd, "StereoMode", StereoName(this->StereoMode));
  return 1;
}

