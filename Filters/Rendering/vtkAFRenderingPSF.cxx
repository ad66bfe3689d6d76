#include "vtkAFRenderingPSF.h"

#include "afProjection.h"
#include "afRenderingPSF.h"
#include "vtkAFCommon.h"
#include "vtkAFRenderingCamera.h"

#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkStringArray.h>
#include <vtkTable.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkAFRenderingPSF);

namespace
{
vtkDoubleArray* Column(vtkTable* table, const char* name, const std::vector<double>& values)
{
  vtkNew<vtkDoubleArray> column;
  column->SetName(name);
  column->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    column->SetValue(static_cast<vtkIdType>(i), values[i]);
  }
  table->AddColumn(column);
  return column;
}

/// A square 2D image of `half` bins each side of 0, spacing `step`, origin 0 at its centre.
void SquareImage(vtkImageData* image, int half, double step)
{
  image->SetExtent(-half, half, -half, half, 0, 0);
  image->SetOrigin(0.0, 0.0, 0.0);
  image->SetSpacing(step, step, 1.0);
}

void AddImageArray(vtkImageData* image, const char* name, const std::vector<double>& values)
{
  vtkNew<vtkDoubleArray> array;
  array->SetName(name);
  array->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    array->SetValue(static_cast<vtkIdType>(i), values[i]);
  }
  image->GetPointData()->AddArray(array);
}

/// Outputs 0 and 1: the PSF image and its profiles through the centre.
void WritePsf(const af::PsfResult& r, vtkImageData* image, vtkTable* profiles)
{
  SquareImage(image, r.GridSize / 2, r.Bin);
  AddImageArray(image, "PSF", r.Psf);
  image->GetPointData()->SetActiveScalars("PSF");
  std::vector<double> offsets;
  for (std::size_t i = 0; i < r.Horizontal.size(); ++i)
  {
    offsets.push_back((static_cast<double>(i) - static_cast<double>(r.Horizontal.size() / 2)) *
                      r.ProfileBin);
  }
  Column(profiles, "Offset (px)", offsets);
  Column(profiles, "Horizontal (u)", r.Horizontal);
  Column(profiles, "Vertical (v)", r.Vertical);
}

/// Outputs 2 and 3: the MTF image (of the PSF, and of the random fields when measured) and its
/// profiles along u and v.
void WriteMtf(const af::PsfResult& r, vtkImageData* image, vtkTable* profiles)
{
  SquareImage(image, r.MtfSize / 2, 1.0 / (r.MtfSize - 1));
  AddImageArray(image, "MTF (PSF)", r.Mtf2D);
  if (!r.FieldMtf2D.empty())
  {
    AddImageArray(image, "MTF (fields)", r.FieldMtf2D);
  }
  image->GetPointData()->SetActiveScalars("MTF (PSF)");
  Column(profiles, "Frequency (cycles/px)", r.Frequencies);
  Column(profiles, "MTF u (PSF)", r.MtfU);
  Column(profiles, "MTF v (PSF)", r.MtfV);
  if (!r.FieldMtfU.empty())
  {
    Column(profiles, "MTF u (fields)", r.FieldMtfU);
    Column(profiles, "MTF v (fields)", r.FieldMtfV);
  }
}

/// Output 4: the widths against the sweep's angle (empty without a sweep).
void WriteWidthsByAngle(const af::PsfResult& r, vtkTable* table)
{
  if (r.SweepAngles.empty())
  {
    return;
  }
  std::vector<double> w[8];
  for (std::size_t a = 0; a < r.SweepAngles.size(); ++a)
  {
    const af::PsfWidths* both[2] = { &r.SweepU[a], &r.SweepV[a] };
    for (int axis = 0; axis < 2; ++axis)
    {
      w[4 * axis + 0].push_back(both[axis]->FwhmGauss);
      w[4 * axis + 1].push_back(both[axis]->FwtmGauss);
      w[4 * axis + 2].push_back(both[axis]->FwhmDirect);
      w[4 * axis + 3].push_back(both[axis]->FwtmDirect);
    }
  }
  const char* names[8] = { "FWHM u (Gaussian)", "FWTM u (Gaussian)", "FWHM u (direct)",
                           "FWTM u (direct)",   "FWHM v (Gaussian)", "FWTM v (Gaussian)",
                           "FWHM v (direct)",   "FWTM v (direct)" };
  Column(table, "Angle (deg)", r.SweepAngles);
  for (int c = 0; c < 8; ++c)
  {
    Column(table, names[c], w[c]);
  }
}

/// Output 5: the summary, a measure a row, along u and v.
void WriteSummary(const af::PsfResult& r, vtkTable* table)
{
  vtkNew<vtkStringArray> measure;
  measure->SetName("Measure");
  const std::vector<std::pair<std::string, std::pair<double, double>>> rows = {
    { "FWHM, direct (px)", { r.Widths[0].FwhmDirect, r.Widths[1].FwhmDirect } },
    { "FWHM, Gaussian fit (px)", { r.Widths[0].FwhmGauss, r.Widths[1].FwhmGauss } },
    { "FWTM, direct (px)", { r.Widths[0].FwtmDirect, r.Widths[1].FwtmDirect } },
    { "FWTM, Gaussian fit (px)", { r.Widths[0].FwtmGauss, r.Widths[1].FwtmGauss } },
    { "3 dB point, MTF of the PSF (cycles/px)", { r.ThreeDb[0], r.ThreeDb[1] } },
    { "3 dB point, MTF of random fields (cycles/px)",
      { r.FieldMtf2D.empty() ? std::nan("") : r.FieldThreeDb[0],
        r.FieldMtf2D.empty() ? std::nan("") : r.FieldThreeDb[1] } },
    { "centroid less P X, RMS (px)", { r.CentroidRms[0], r.CentroidRms[1] } },
    { "centroid less P X, largest (px)", { r.CentroidLargest[0], r.CentroidLargest[1] } },
    { "pixels per mm at the centre", { r.Magnification, r.Magnification } },
    { "PSF samples", { double(r.Samples), double(r.Samples) } },
  };
  std::vector<double> along[2];
  for (const auto& row : rows)
  {
    measure->InsertNextValue(row.first);
    along[0].push_back(row.second.first);
    along[1].push_back(row.second.second);
  }
  table->AddColumn(measure);
  Column(table, "Horizontal (u)", along[0]);
  Column(table, "Vertical (v)", along[1]);
}
} // namespace

vtkAFRenderingPSF::vtkAFRenderingPSF()
{
  afvtk::UseThreadedBackend();
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(NUMBER_OF_OUTPUTS);
}

void vtkAFRenderingPSF::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Centre: " << this->Centre[0] << " " << this->Centre[1] << " " << this->Centre[2]
     << "\n"
     << indent << "VoxelSpacing: " << this->VoxelSpacing[0] << " " << this->VoxelSpacing[1] << " "
     << this->VoxelSpacing[2] << "\n"
     << indent << "Rotation: " << this->Rotation[0] << " " << this->Rotation[1] << " "
     << this->Rotation[2] << "\n"
     << indent << "SourceDistance: " << this->SourceDistance << "\n"
     << indent << "PixelsPerVoxel: " << this->PixelsPerVoxel << "\n"
     << indent << "Interpolation: " << this->Interpolation << "\n"
     << indent << "NumberOfVoxels: " << this->NumberOfVoxels << "\n"
     << indent << "NumberOfFields: " << this->NumberOfFields << "\n"
     << indent << "SweepAxis: " << this->SweepAxis << "\n";
}

int vtkAFRenderingPSF::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataObject");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

int vtkAFRenderingPSF::FillOutputPortInformation(int port, vtkInformation* info)
{
  const bool image = port == PSF_IMAGE || port == MTF_IMAGE;
  info->Set(vtkDataObject::DATA_TYPE_NAME(), image ? "vtkImageData" : "vtkTable");
  return 1;
}

int vtkAFRenderingPSF::RequestInformation(vtkInformation*, vtkInformationVector**,
                                          vtkInformationVector* outputs)
{
  // The images' extents follow from the properties alone (bad ones are reported by RequestData).
  const int psfHalf = std::max(1, this->Radius) * std::max(1, this->Oversampling);
  const int mtfHalf = std::max(2, this->FrequencySteps);
  const int psf[6] = { -psfHalf, psfHalf, -psfHalf, psfHalf, 0, 0 };
  const int mtf[6] = { -mtfHalf, mtfHalf, -mtfHalf, mtfHalf, 0, 0 };
  outputs->GetInformationObject(PSF_IMAGE)->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(),
                                                psf, 6);
  outputs->GetInformationObject(MTF_IMAGE)->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(),
                                                mtf, 6);
  return 1;
}

int vtkAFRenderingPSF::RequestData(vtkInformation*, vtkInformationVector** inputs,
                                   vtkInformationVector* outputs)
{
  vtkImageData* psfImage = vtkImageData::GetData(outputs, PSF_IMAGE);
  vtkImageData* mtfImage = vtkImageData::GetData(outputs, MTF_IMAGE);
  vtkTable* tables[4] = { vtkTable::GetData(outputs, PSF_PROFILES),
                          vtkTable::GetData(outputs, MTF_PROFILES),
                          vtkTable::GetData(outputs, WIDTHS_BY_ANGLE),
                          vtkTable::GetData(outputs, SUMMARY) };
  psfImage->Initialize();
  mtfImage->Initialize();
  for (vtkTable* t : tables)
  {
    t->Initialize();
  }

  af::PsfGeometry geometry;
  geometry.Centre = af::Vec3(this->Centre);
  geometry.Spacing = af::Vec3(this->VoxelSpacing);
  geometry.RotationDegrees = af::Vec3(this->Rotation);
  vtkDataObject* camera =
    inputs[0]->GetNumberOfInformationObjects() ? vtkDataObject::GetData(inputs[0]) : nullptr;
  if (camera)
  {
    int size[2] = { 0, 0 };
    const std::string problem = afvtk::ReadRenderingCamera(camera, geometry.P, size);
    if (!problem.empty())
    {
      vtkAFErrorMacro("Rendering PSF", problem);
      return 0;
    }
  }
  else
  {
    if (!(this->SourceDistance > 0) || !(this->PixelsPerVoxel > 0) ||
        !std::isfinite(this->SourceDistance) || !std::isfinite(this->PixelsPerVoxel) ||
        !(this->VoxelSpacing[0] > 0))
    {
      vtkErrorMacro("Rendering PSF: without a camera, SourceDistance, PixelsPerVoxel and the voxel "
                    "spacing must be positive and finite.");
      return 0;
    }
    // Looking along +z at Centre from SourceDistance mm; one voxel spans PixelsPerVoxel pixels.
    af::Mat3 K;
    const double f = this->PixelsPerVoxel * this->SourceDistance / this->VoxelSpacing[0];
    K << f, 0.0, 255.5, 0.0, f, 255.5, 0.0, 0.0, 1.0;
    const af::Vec3 source = geometry.Centre - this->SourceDistance * af::Vec3::UnitZ();
    geometry.P = af::ComposeProjection(K, af::Mat3::Identity(), -source);
  }

  af::PsfParams params;
  params.Pyramid.Interpolation = static_cast<af::Kernel>(this->Interpolation);
  params.Pyramid.SliceSpacing = this->SliceSpacing;
  params.Pyramid.Antialiasing = static_cast<af::Antialias>(this->Antialiasing);
  params.Voxels = this->NumberOfVoxels;
  params.Fields = this->NumberOfFields;
  params.FieldSize = this->FieldSize;
  params.Oversampling = this->Oversampling;
  params.Radius = this->Radius;
  params.FrequencySteps = this->FrequencySteps;
  params.SweepAxis = this->SweepAxis;
  params.SweepVoxels = this->SweepVoxels;
  params.Seed = static_cast<unsigned>(this->RandomSeed);
  af::PsfResult r;
  const std::string problem = af::MeasurePsf(geometry, params, r,
                                             [this](double fraction)
                                             {
                                               this->UpdateProgress(fraction);
                                               return !this->GetAbortExecute();
                                             });
  if (problem == "stopped")
  {
    return 1;
  }
  if (!problem.empty())
  {
    vtkAFErrorMacro("Rendering PSF", problem);
    return 0;
  }

  // The outputs: the PSF, the MTF, the widths against the angle, the summary.
  WritePsf(r, psfImage, tables[0]);
  WriteMtf(r, mtfImage, tables[1]);
  WriteWidthsByAngle(r, tables[2]);
  WriteSummary(r, tables[3]);
  return 1;
}
