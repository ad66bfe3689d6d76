#include "vtkAFMedicalVolumeReader.h"

#include "afDicomScan.h"
#include "afDicomSeries.h"
#include "afNifti.h"
#include "vtkAFCommon.h"

#include <vtkDataObject.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <vtksys/SystemTools.hxx>

#include <algorithm>
#include <cmath>
#include <cstring>

vtkStandardNewMacro(vtkAFMedicalVolumeReader);

vtkTypeBool vtkAFMedicalVolumeReader::ProcessRequest(vtkInformation* request,
                                                     vtkInformationVector** inputs,
                                                     vtkInformationVector* outputs)
{
  // The reader reads the extent it is asked for (ParaView's pieces on MPI ranks), unlike
  // AngioFusion's other algorithms (vtkAFPieces.h); no exception leaves it.
  return afvtk::GuardRequest(
    this, outputs, [&] { return this->Superclass::ProcessRequest(request, inputs, outputs); });
}

struct vtkAFMedicalVolumeReader::Internals
{
  enum class Kind
  {
    None,
    Nifti,
    Dicom
  };
  Kind Format = Kind::None;
  af::NiftiHeader NiftiHeader;
  af::NiftiGeometry NiftiGeometry;
  af::DicomVolume Dicom;

  // The grid both formats end with.
  std::array<int, 3> Dimensions{ 0, 0, 0 };
  af::Vec3 Origin = af::Vec3::Zero(), Spacing = af::Vec3::Ones();
  af::Mat3 Direction = af::Mat3::Identity();
  af::Vec3 Normal = af::Vec3::UnitZ(), Step = af::Vec3::UnitZ();
  std::string Source;
  std::string Error; ///< why RequestInformation failed, repeated by RequestData
};

namespace
{
const char* const AutomaticSeries = "Automatic";

bool IsNiftiName(const std::string& name)
{
  const std::string lower = vtksys::SystemTools::LowerCase(name);
  for (const char* suffix : { ".nii", ".nii.gz", ".hdr", ".hdr.gz" })
  {
    const std::size_t n = std::strlen(suffix);
    if (lower.size() >= n && lower.compare(lower.size() - n, n, suffix) == 0)
    {
      return true;
    }
  }
  return false;
}

/// The series of `series` that holds `file` (the last, should several), else null.
const af::DicomSeriesInfo* SeriesHolding(const std::vector<af::DicomSeriesInfo>& series,
                                         const std::string& file)
{
  const af::DicomSeriesInfo* chosen = nullptr;
  const std::string wanted = vtksys::SystemTools::CollapseFullPath(file);
  for (const af::DicomSeriesInfo& s : series)
  {
    for (const std::string& f : s.Files)
    {
      if (vtksys::SystemTools::CollapseFullPath(f) == wanted)
      {
        chosen = &s;
      }
    }
  }
  return chosen;
}

/// `extent`, the whole extent, narrowed to the update extent the pipeline asks for, if any.
void ClampToUpdateExtent(vtkInformation* info, int extent[6])
{
  if (info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT()))
  {
    const int* asked = info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT());
    for (int a = 0; a < 3; ++a)
    {
      extent[2 * a] = std::max(extent[2 * a], asked[2 * a]);
      extent[2 * a + 1] = std::min(extent[2 * a + 1], asked[2 * a + 1]);
    }
  }
}

/// The voxels of `extent`'s rows and columns, of the whole slices read of a volume of
/// `dimensions`.
void CropToExtent(const std::array<int, 3>& dimensions, const int extent[6], int slices,
                  std::vector<float>& voxels)
{
  const int nx = extent[1] - extent[0] + 1, ny = extent[3] - extent[2] + 1;
  if (nx != dimensions[0] || ny != dimensions[1])
  {
    // Rows and columns of the slices read: in place, front to back.
    std::size_t to = 0;
    for (int k = 0; k < slices; ++k)
    {
      for (int j = extent[2]; j <= extent[3]; ++j)
      {
        const std::size_t from =
          (static_cast<std::size_t>(k) * dimensions[1] + j) * dimensions[0] + extent[0];
        std::copy(voxels.begin() + from, voxels.begin() + from + nx, voxels.begin() + to);
        to += nx;
      }
    }
    voxels.resize(to);
  }
}
} // namespace

vtkAFMedicalVolumeReader::vtkAFMedicalVolumeReader()
  : Internal(new Internals)
{
  afvtk::UseThreadedBackend();
  this->SetNumberOfInputPorts(0);
}

vtkAFMedicalVolumeReader::~vtkAFMedicalVolumeReader() = default;

void vtkAFMedicalVolumeReader::SetSeriesUID(const char* uid)
{
  std::string value = uid ? uid : "";
  if (value == AutomaticSeries)
  {
    value.clear();
  }
  if (value != this->SeriesUID)
  {
    this->SeriesUID = value;
    this->Modified();
  }
}

const char* vtkAFMedicalVolumeReader::GetSeriesUID(int i) const
{
  return i >= 0 && i < this->GetNumberOfSeries() ? this->SeriesUIDs[i].c_str() : nullptr;
}

const char* vtkAFMedicalVolumeReader::GetSeriesDescription(int i) const
{
  return i >= 0 && i < this->GetNumberOfSeries() ? this->SeriesDescriptions[i].c_str() : nullptr;
}

vtkStringArray* vtkAFMedicalVolumeReader::GetSeriesUIDList()
{
  // "Automatic" first, so that ParaView's list domain defaults to it rather than to a series.
  this->SeriesUIDArray->Initialize();
  this->SeriesUIDArray->InsertNextValue(AutomaticSeries);
  for (const std::string& uid : this->SeriesUIDs)
  {
    this->SeriesUIDArray->InsertNextValue(uid);
  }
  return this->SeriesUIDArray;
}

vtkStringArray* vtkAFMedicalVolumeReader::GetSeriesDescriptionList()
{
  this->SeriesDescriptionArray->Initialize();
  this->SeriesDescriptionArray->InsertNextValue("the series of the chosen file, else the first");
  for (const std::string& text : this->SeriesDescriptions)
  {
    this->SeriesDescriptionArray->InsertNextValue(text);
  }
  return this->SeriesDescriptionArray;
}

int vtkAFMedicalVolumeReader::CanReadFile(const char* name)
{
  if (!name)
  {
    return 0;
  }
  if (vtksys::SystemTools::FileIsDirectory(name))
  {
    return 1;
  }
  af::NiftiHeader header;
  std::string error;
  if (af::ReadNiftiHeader(name, header, error))
  {
    return 1;
  }
  if (!af::LooksLikeDicom(name))
  {
    return 0;
  }
  // A projection radiograph (an angiogram) is the Angiogram Reader's, not a slice of a series;
  // a file the scan refuses is ours, so that the reader's message says what is wrong with it.
  af::DicomScanEntry scan;
  if (!af::ScanDicomFile(name, scan, error))
  {
    return 1;
  }
  const std::string& modality = scan.Modality;
  return modality == "XA" || modality == "RF" || modality == "CR" || modality == "DX" ? 0 : 1;
}

/// The DICOM series of the folder RequestInformation reads.
struct vtkAFMedicalVolumeReader::SeriesListing
{
  std::string Folder; ///< FileName, or the folder that holds it
  std::vector<af::DicomSeriesInfo> Series;
  std::vector<std::string> Skipped; ///< why each DICOM file left out as damaged was
};

int vtkAFMedicalVolumeReader::RequestInformation(vtkInformation*, vtkInformationVector**,
                                                 vtkInformationVector* outputs)
{
  Internals& in = *this->Internal;
  in = Internals();
  this->SeriesUIDs.clear();
  this->SeriesDescriptions.clear();
  vtkInformation* info = outputs->GetInformationObject(0);
  info->Remove(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
  info->Remove(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
  const auto fail = [&](const std::string& message)
  {
    vtkErrorMacro("Medical Volume Reader: " << message);
    in.Format = Internals::Kind::None;
    in.Error = message;
    afvtk::AnnounceNothing(outputs);
    return 0;
  };
  std::string error;
  if (!this->CheckFileName(error))
  {
    return fail(error);
  }

  const bool isFolder = vtksys::SystemTools::FileIsDirectory(this->FileName);
  if (!isFolder && IsNiftiName(this->FileName))
  {
    in.Format = Internals::Kind::Nifti;
    if (!this->ReadNiftiInformation(info, error))
    {
      return fail(error);
    }
  }
  else
  {
    // A DICOM file selects its folder's series; a folder lists its series.
    in.Format = Internals::Kind::Dicom;
    SeriesListing listing;
    const af::DicomSeriesInfo* chosen = nullptr;
    if (!this->ListSeries(isFolder, listing, error) ||
        !this->ChooseSeries(isFolder, listing, chosen, error) ||
        !this->ReadSeriesGeometry(*chosen, listing, error))
    {
      return fail(error);
    }
  }

  this->GantryTilt =
    af::Degrees(std::atan2(in.Step.cross(in.Normal).norm(), std::abs(in.Step.dot(in.Normal))));
  std::copy(in.Step.data(), in.Step.data() + 3, this->SliceStep);
  afvtk::AnnounceVolume(info, in.Dimensions.data(), in.Origin, in.Spacing, in.Direction);
  // Any sub-extent: ParaView's pieces of the volume on MPI ranks, each read from its own slices.
  info->Set(vtkAlgorithm::CAN_PRODUCE_SUB_EXTENT(), 1);
  return 1;
}

bool vtkAFMedicalVolumeReader::CheckFileName(std::string& error) const
{
  if (this->FileName.empty())
  {
    error = "no FileName; choose a NIfTI file, a DICOM file or a folder of DICOM files";
    return false;
  }
  if (!vtksys::SystemTools::FileExists(this->FileName))
  {
    error = "'" + this->FileName + "' does not exist";
    return false;
  }
  return true;
}

bool vtkAFMedicalVolumeReader::ReadNiftiInformation(vtkInformation* info, std::string& error)
{
  Internals& in = *this->Internal;
  if (!af::ReadNiftiHeader(this->FileName, in.NiftiHeader, error) ||
      !af::ComputeNiftiGeometry(in.NiftiHeader, in.NiftiGeometry, error))
  {
    return false;
  }
  const af::NiftiGeometry& g = in.NiftiGeometry;
  in.Dimensions = g.Dimensions;
  in.Origin = g.Origin;
  in.Spacing = g.Spacing;
  in.Direction = g.Direction;
  in.Normal = g.Direction.col(0).cross(g.Direction.col(1)).normalized();
  in.Step = g.Direction.col(2) * g.Spacing[2];
  in.Source = g.Source;
  if (g.TimePoints > 1)
  {
    std::vector<double> times(g.TimePoints);
    for (int t = 0; t < g.TimePoints; ++t)
    {
      times[t] = t * g.TimeStep;
    }
    info->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), times.data(), g.TimePoints);
    const double range[2] = { times.front(), times.back() };
    info->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
  }
  return true;
}

bool vtkAFMedicalVolumeReader::ListSeries(bool isFolder, SeriesListing& listing,
                                          std::string& error) const
{
  listing.Folder = isFolder ? this->FileName : vtksys::SystemTools::GetFilenamePath(this->FileName);
  const std::string& folder = listing.Folder;
  if (!af::ListDicomSeries(folder.empty() ? "." : folder, listing.Series, error, &listing.Skipped))
  {
    // A named file says best what is wrong with it.
    af::DicomFileHeader header;
    if (!isFolder)
    {
      af::ReadDicomFileHeader(this->FileName, header, error);
    }
    return false;
  }
  return true;
}

bool vtkAFMedicalVolumeReader::ChooseSeries(bool isFolder, const SeriesListing& listing,
                                            const af::DicomSeriesInfo*& chosen, std::string& error)
{
  const std::vector<af::DicomSeriesInfo>& series = listing.Series;
  const std::string& folder = listing.Folder;
  for (const af::DicomSeriesInfo& s : series)
  {
    this->SeriesUIDs.push_back(s.Uid);
    this->SeriesDescriptions.push_back(s.Description);
    if (!this->SeriesUID.empty() && s.Uid == this->SeriesUID)
    {
      chosen = &s;
    }
  }
  if (!this->SeriesUID.empty() && !chosen)
  {
    error = "no series '" + this->SeriesUID + "' in '" + folder + "'; it holds " +
      std::to_string(series.size()) + " series (see the SeriesUID list)";
    return false;
  }
  if (!chosen && !isFolder)
  {
    chosen = SeriesHolding(series, this->FileName);
    if (!chosen)
    {
      af::DicomFileHeader header;
      if (af::ReadDicomFileHeader(this->FileName, header, error))
      {
        error = "'" + this->FileName + "' is not part of any DICOM image series in its folder";
      }
      return false;
    }
  }
  if (!chosen)
  {
    chosen = &series.front();
    if (series.size() > 1)
    {
      vtkWarningMacro("Medical Volume Reader: '" << folder << "' holds " << series.size()
                                                 << " series; reading '" << chosen->Description
                                                 << "'. Set SeriesUID to choose another.");
    }
  }
  return true;
}

bool vtkAFMedicalVolumeReader::ReadSeriesGeometry(const af::DicomSeriesInfo& chosen,
                                                  const SeriesListing& listing, std::string& error)
{
  Internals& in = *this->Internal;
  const std::vector<std::string>& skipped = listing.Skipped;
  // A damaged file the listing left out may be a slice of this series: say so, rather than let
  // the gap it leaves speak for it.
  std::string leftOut;
  if (!skipped.empty())
  {
    leftOut = std::to_string(skipped.size()) + " DICOM file(s) of '" + listing.Folder +
      "' were left out as damaged: " + skipped.front() +
      (skipped.size() > 1 ? " (and " + std::to_string(skipped.size() - 1) + " more)" : "");
  }
  if (!af::ReadDicomGeometry(chosen.Files, in.Dicom, error))
  {
    if (!leftOut.empty())
    {
      error += "; " + leftOut;
    }
    return false;
  }
  if (!leftOut.empty())
  {
    vtkWarningMacro("Medical Volume Reader: " << leftOut);
  }
  for (const std::string& w : in.Dicom.Geometry.Warnings)
  {
    vtkWarningMacro("Medical Volume Reader: " << w);
  }
  const af::StackGeometry& g = in.Dicom.Geometry;
  in.Dimensions = g.Dimensions;
  in.Origin = g.Origin;
  in.Spacing = g.Spacing;
  in.Direction = g.Direction;
  in.Normal = g.Normal;
  in.Step = g.Step;
  in.Source = "DICOM";
  return true;
}

int vtkAFMedicalVolumeReader::RequestData(vtkInformation*, vtkInformationVector**,
                                          vtkInformationVector* outputs)
{
  Internals& in = *this->Internal;
  vtkImageData* output = vtkImageData::GetData(outputs, 0);
  vtkInformation* info = outputs->GetInformationObject(0);
  if (!output || in.Format == Internals::Kind::None)
  {
    vtkErrorMacro("Medical Volume Reader: "
                  << (in.Error.empty() ? std::string("nothing to read; set a valid FileName")
                                       : in.Error));
    if (output)
    {
      output->Initialize();
    }
    return 0;
  }

  // The extent asked for (all of it by default), read slice by slice: the slices it spans, then
  // its rows and columns of those.
  int extent[6] = { 0, in.Dimensions[0] - 1, 0, in.Dimensions[1] - 1, 0, in.Dimensions[2] - 1 };
  ClampToUpdateExtent(info, extent);
  if (extent[1] < extent[0] || extent[3] < extent[2] || extent[5] < extent[4])
  {
    output->Initialize(); // nothing asked of this piece
    return 1;
  }
  const int firstSlice = extent[4], slices = extent[5] - extent[4] + 1;
  std::vector<float> voxels;
  const bool read = in.Format == Internals::Kind::Nifti
    ? this->ReadNiftiSlices(info, output, firstSlice, slices, voxels)
    : this->ReadDicomSlices(firstSlice, slices, voxels);
  if (!read)
  {
    output->Initialize();
    // An aborted DICOM read is no failure.
    return in.Format == Internals::Kind::Dicom && this->GetAbortExecute() ? 1 : 0;
  }

  CropToExtent(in.Dimensions, extent, slices, voxels);
  this->FillVolume(output, extent, voxels);
  this->AddFieldData(output);
  return 1;
}

bool vtkAFMedicalVolumeReader::ReadNiftiSlices(vtkInformation* info, vtkImageData* output,
                                               int firstSlice, int slices,
                                               std::vector<float>& voxels)
{
  Internals& in = *this->Internal;
  int timeIndex = 0;
  if (info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()) &&
      in.NiftiGeometry.TimePoints > 1)
  {
    const double t = info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
    timeIndex = std::clamp(static_cast<int>(std::lround(t / in.NiftiGeometry.TimeStep)), 0,
                           in.NiftiGeometry.TimePoints - 1);
    output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(),
                                  timeIndex * in.NiftiGeometry.TimeStep);
  }
  std::string error;
  if (!af::ReadNiftiVolume(this->FileName, in.NiftiHeader, timeIndex, voxels, error, firstSlice,
                           slices))
  {
    vtkErrorMacro("Medical Volume Reader: " << error);
    return false;
  }
  return true;
}

bool vtkAFMedicalVolumeReader::ReadDicomSlices(int firstSlice, int slices,
                                               std::vector<float>& voxels)
{
  Internals& in = *this->Internal;
  const auto progress = [this](double fraction)
  {
    this->UpdateProgress(fraction);
    return !this->GetAbortExecute();
  };
  std::string error;
  if (!af::ReadDicomVoxels(in.Dicom, error, progress, firstSlice, slices))
  {
    if (!this->GetAbortExecute())
    {
      vtkErrorMacro("Medical Volume Reader: " << error);
    }
    return false;
  }
  voxels.swap(in.Dicom.Voxels);
  return true;
}

void vtkAFMedicalVolumeReader::FillVolume(vtkImageData* output, int extent[6],
                                          const std::vector<float>& voxels) const
{
  const Internals& in = *this->Internal;
  output->SetExtent(extent);
  output->SetOrigin(in.Origin.data());
  output->SetSpacing(in.Spacing.data());
  output->SetDirectionMatrix(in.Direction(0, 0), in.Direction(0, 1), in.Direction(0, 2),
                             in.Direction(1, 0), in.Direction(1, 1), in.Direction(1, 2),
                             in.Direction(2, 0), in.Direction(2, 1), in.Direction(2, 2));
  vtkNew<vtkFloatArray> scalars;
  scalars->SetName("Intensity");
  const vtkIdType count = static_cast<vtkIdType>(voxels.size());
  scalars->SetNumberOfTuples(count);
  std::copy(voxels.begin(), voxels.end(), scalars->GetPointer(0));
  output->GetPointData()->SetScalars(scalars);
}

void vtkAFMedicalVolumeReader::AddFieldData(vtkImageData* output) const
{
  const Internals& in = *this->Internal;
  vtkFieldData* fd = output->GetFieldData();
  afvtk::AddString(fd, "GeometrySource", in.Source);
  afvtk::AddValues(fd, "GantryTilt", &this->GantryTilt, 1);
  afvtk::AddValues(fd, "SliceStep", in.Step.data(), 3);
  afvtk::AddValues(fd, "SliceNormal", in.Normal.data(), 3);
  if (in.Format == Internals::Kind::Dicom)
  {
    afvtk::AddString(fd, "Modality", in.Dicom.Modality);
    afvtk::AddString(fd, "SeriesDescription", in.Dicom.SeriesDescription);
    afvtk::AddString(fd, "SeriesInstanceUID", in.Dicom.SeriesInstanceUid);
    afvtk::AddValues(fd, "RescaleSlope", &in.Dicom.RescaleSlope, 1);
    afvtk::AddValues(fd, "RescaleIntercept", &in.Dicom.RescaleIntercept, 1);
  }
}

void vtkAFMedicalVolumeReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << this->FileName << "\n";
  os << indent << "SeriesUID: " << this->SeriesUID << "\n";
  os << indent << "GantryTilt: " << this->GantryTilt << "\n";
  os << indent << "SliceStep: " << this->SliceStep[0] << " " << this->SliceStep[1] << " "
     << this->SliceStep[2] << "\n";
}

