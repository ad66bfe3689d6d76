#include "vtkAFAngiogramReader.h"

#include "afAngiogramDicom.h"
#include "afAngiogramMetadata.h"
#include "afDicomScan.h"
#include "afFieldNames.h"
#include "afPngCheck.h"
#include "afRasterKind.h"
#include "afTiffCheck.h"
#include "vtkAFCommon.h"
#include "vtkAFPieces.h"

#include <vtkCommand.h>
#include <vtkDataObject.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkObjectFactory.h>
#include <vtkPNGReader.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkTIFFReader.h>
#include <vtkUnsignedShortArray.h>

#include <vtksys/SystemTools.hxx>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

vtkStandardNewMacro(vtkAFAngiogramReader);

vtkAFProcessRequestMacro(vtkAFAngiogramReader);

namespace
{
enum class FileKind
{
  Unknown,
  Dicom,
  Png,
  Tiff
};

/// The format from the file's first bytes, whatever its name.
FileKind Sniff(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  char bytes[132] = {};
  in.read(bytes, sizeof(bytes));
  const std::streamsize n = in.gcount();
  if (n >= 132 && std::memcmp(bytes + 128, "DICM", 4) == 0)
  {
    return FileKind::Dicom;
  }
  if (n >= 8 && std::memcmp(bytes, "\x89PNG\r\n\x1a\n", 8) == 0)
  {
    return FileKind::Png;
  }
  if (n >= 4 &&
      (std::memcmp(bytes, "II*\0", 4) == 0 || std::memcmp(bytes, "MM\0*", 4) == 0 ||
       std::memcmp(bytes, "II+\0", 4) == 0 || std::memcmp(bytes, "MM\0+", 4) == 0))
  {
    return FileKind::Tiff;
  }
  return FileKind::Unknown;
}

/// Collects what an inner VTK reader reports, instead of letting it print without context.
class MessageCatcher : public vtkCommand
{
public:
  static MessageCatcher* New() { return new MessageCatcher; }
  void Execute(vtkObject*, unsigned long, void* data) override
  {
    if (data)
    {
      // VTK's text is "ERROR: In file, line n\nclass (address): message"; keep the message.
      std::string text = static_cast<const char*>(data);
      const std::size_t start = text.rfind("): ");
      if (start != std::string::npos)
      {
        text = text.substr(start + 3);
      }
      while (!text.empty() && (text.back() == '\n' || text.back() == ' '))
      {
        text.pop_back();
      }
      this->Text += (this->Text.empty() ? "" : "; ") + text;
    }
  }
  std::string Text;
};

/// Decoded images larger than this are refused before anything allocates them.
constexpr std::uint64_t MaximumDecodedBytes = std::uint64_t(4) << 30;

bool ProjectionModality(const std::string& modality)
{
  return modality == "XA" || modality == "RF" || modality == "CR" || modality == "DX";
}
} // namespace

struct vtkAFAngiogramReader::Internals
{
  FileKind Format = FileKind::Unknown;
  af::AngiogramDicomHeader Dicom;
  vtkSmartPointer<vtkImageReader2> Raster; ///< PNG or TIFF
  vtkNew<MessageCatcher> Messages;
  int Columns = 0, Rows = 0;
  bool Unsigned16 = false;
  af::AngiogramMetadata Metadata;
  std::string Error; ///< why RequestInformation failed, repeated by RequestData
};

vtkAFAngiogramReader::vtkAFAngiogramReader()
  : Internal(new Internals)
{
  afvtk::UseThreadedBackend();
  this->SetNumberOfInputPorts(0);
}

vtkAFAngiogramReader::~vtkAFAngiogramReader() = default;

int vtkAFAngiogramReader::CanReadFile(const char* name)
{
  if (!name || !vtksys::SystemTools::FileExists(name, true))
  {
    return 0;
  }
  switch (Sniff(name))
  {
    case FileKind::Png:
    case FileKind::Tiff:
    {
      // File > Open asks every reader of the extension and takes the first that says yes: claim
      // only a greyscale image with an angiogram's sidecar, so that photos and screenshots still
      // open with ParaView's own image readers (pick this reader by name for any other).
      if (af::ReadRasterKind(name) != af::RasterKind::Greyscale)
      {
        return 0;
      }
      for (const std::string& candidate : af::AngiogramSidecarCandidates(name))
      {
        if (vtksys::SystemTools::FileExists(candidate, true))
        {
          return 1;
        }
      }
      return 0;
    }
    case FileKind::Dicom:
    {
      af::DicomScanEntry scan;
      std::string error;
      return af::ScanDicomFile(name, scan, error) && scan.HasPixelData &&
          af::IsProjectionRadiograph(scan.SopClassUid, scan.Modality) &&
          ProjectionModality(scan.Modality)
        ? 1
        : 0;
    }
    case FileKind::Unknown:
      break;
  }
  return 0;
}

/// What the image file's header gives the phases of RequestInformation after it.
struct vtkAFAngiogramReader::ImageHeader
{
  int Frames = 1;
  /// The metadata of the DICOM attributes (Source "none" for PNG and TIFF).
  af::AngiogramMetadataResult Metadata;
};

int vtkAFAngiogramReader::RequestInformation(vtkInformation*, vtkInformationVector**,
                                             vtkInformationVector* outputs)
{
  Internals& in = *this->Internal;
  in.Format = FileKind::Unknown;
  in.Dicom = af::AngiogramDicomHeader();
  in.Raster = nullptr;
  in.Metadata = af::AngiogramMetadata();
  in.Error.clear();
  this->NumberOfFrames = 0;
  this->FrameRange[0] = this->FrameRange[1] = 0;
  vtkInformation* info = outputs->GetInformationObject(0);
  const auto fail = [&](const std::string& message)
  {
    vtkErrorMacro("Angiogram Reader: " << message);
    in.Format = FileKind::Unknown;
    in.Error = message;
    afvtk::AnnounceNothing(outputs);
    return 0;
  };
  std::string error;
  if (!this->CheckFileName(error))
  {
    return fail(error);
  }

  // Read the header: image size, frames, pixel type, DICOM attributes.
  ImageHeader header;
  header.Metadata.Metadata.Source = "none";
  if (!this->ReadImageHeader(header, error))
  {
    return fail(error);
  }

  // The sidecar: named, else found next to the image.
  std::string sidecarPath;
  if (!this->FindSidecar(sidecarPath, error) ||
      !this->CombineMetadata(header.Metadata, sidecarPath, error) ||
      !this->SetFrames(header.Frames, error))
  {
    return fail(error);
  }

  // Pixel units: point (u, v, 0) is column u, row v.
  const int extent[6] = { 0, in.Columns - 1, 0, in.Rows - 1, 0, 0 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 };
  info->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  info->Set(vtkDataObject::ORIGIN(), origin, 3);
  info->Set(vtkDataObject::SPACING(), spacing, 3);
  vtkDataObject::SetPointDataActiveScalarInfo(info, in.Unsigned16 ? VTK_UNSIGNED_SHORT : VTK_FLOAT,
                                              1);
  return 1;
}

bool vtkAFAngiogramReader::CheckFileName(std::string& error) const
{
  const std::string& file = this->FileName;
  if (file.empty())
  {
    error = "no FileName; choose a DICOM (XA, RF, CR, DX), PNG or TIFF angiogram";
    return false;
  }
  if (!vtksys::SystemTools::FileExists(file))
  {
    error = "'" + file + "' does not exist";
    return false;
  }
  if (vtksys::SystemTools::FileIsDirectory(file))
  {
    error = "'" + file + "' is a folder; choose one angiogram file in it";
    return false;
  }
  return true;
}

bool vtkAFAngiogramReader::ReadImageHeader(ImageHeader& header, std::string& error)
{
  Internals& in = *this->Internal;
  in.Format = Sniff(this->FileName);
  switch (in.Format)
  {
    case FileKind::Dicom:
      return this->ReadDicomHeader(header, error);
    case FileKind::Png:
    case FileKind::Tiff:
      return this->OpenRaster(error) && this->ReadRasterHeader(header, error);
    case FileKind::Unknown:
      break;
  }
  error = "'" + this->FileName +
    "' is neither DICOM (Part 10, with the 'DICM' preamble), PNG nor TIFF; "
    "convert it to one of them";
  return false;
}

bool vtkAFAngiogramReader::ReadDicomHeader(ImageHeader& header, std::string& error)
{
  Internals& in = *this->Internal;
  const std::string& file = this->FileName;
  if (!af::ReadAngiogramDicomHeader(file, in.Dicom, error))
  {
    return false;
  }
  for (const std::string& w : in.Dicom.Warnings)
  {
    vtkWarningMacro("Angiogram Reader: " << w);
  }
  if (!ProjectionModality(in.Dicom.Modality))
  {
    vtkWarningMacro("Angiogram Reader: '" << file << "' has modality '" << in.Dicom.Modality
                                          << "', not XA, RF, CR or DX; it is read as an "
                                             "angiogram all the same");
  }
  in.Columns = in.Dicom.Columns;
  in.Rows = in.Dicom.Rows;
  header.Frames = in.Dicom.Frames;
  in.Unsigned16 = in.Dicom.FitsUnsigned16;
  header.Metadata = af::AngiogramMetadataFromDicom(in.Dicom.Tags, file);
  return true;
}

bool vtkAFAngiogramReader::OpenRaster(std::string& error)
{
  Internals& in = *this->Internal;
  const std::string& file = this->FileName;
  if (in.Format == FileKind::Png)
  {
    // vtkPNGReader crashes on any libpng error: hand it only files that are whole.
    af::PngHeader png;
    if (!af::CheckPngFile(file, png, error, MaximumDecodedBytes))
    {
      return false;
    }
    in.Raster = vtkSmartPointer<vtkPNGReader>::New();
  }
  else
  {
    // libtiff turns what it cannot decode into RGBA: hand it only pages it decodes.
    af::TiffHeader tiffHeader;
    if (!af::CheckTiffFile(file, tiffHeader, error, MaximumDecodedBytes))
    {
      return false;
    }
    auto tiff = vtkSmartPointer<vtkTIFFReader>::New();
    // Rows in the order they are stored: row 0 of the file is v = 0.
    tiff->SetOrientationType(1);
    in.Raster = tiff;
  }
  return true;
}

bool vtkAFAngiogramReader::ReadRasterHeader(ImageHeader& header, std::string& error)
{
  Internals& in = *this->Internal;
  const std::string& file = this->FileName;
  in.Messages->Text.clear();
  in.Raster->AddObserver(vtkCommand::ErrorEvent, in.Messages);
  in.Raster->AddObserver(vtkCommand::WarningEvent, in.Messages);
  in.Raster->SetFileName(file.c_str());
  in.Raster->UpdateInformation();
  const int* extent = in.Raster->GetDataExtent();
  if (!in.Messages->Text.empty() || extent[1] < extent[0] || extent[3] < extent[2])
  {
    error = "cannot read '" + file + "' as " + (in.Format == FileKind::Png ? "PNG" : "TIFF") +
      (in.Messages->Text.empty() ? std::string() : " (" + in.Messages->Text + ")");
    return false;
  }
  int& frames = header.Frames;
  in.Columns = extent[1] - extent[0] + 1;
  in.Rows = extent[3] - extent[2] + 1;
  frames = extent[5] - extent[4] + 1;
  const int type = in.Raster->GetDataScalarType();
  in.Unsigned16 = type == VTK_UNSIGNED_CHAR || type == VTK_UNSIGNED_SHORT;
  const double bytes = double(in.Columns) * in.Rows * frames *
    in.Raster->GetNumberOfScalarComponents() * vtkDataArray::GetDataTypeSize(type);
  if (bytes > double(MaximumDecodedBytes))
  {
    std::ostringstream msg;
    msg << "'" << file << "' claims " << in.Columns << " x " << in.Rows << " x " << frames
        << " pixels (" << bytes / (1 << 20) << " MiB), more than this reader decodes ("
        << (MaximumDecodedBytes >> 20) << " MiB)";
    error = msg.str();
    return false;
  }
  return true;
}

bool vtkAFAngiogramReader::FindSidecar(std::string& sidecarPath, std::string& error) const
{
  if (!this->SidecarFileName.empty())
  {
    if (!vtksys::SystemTools::FileExists(this->SidecarFileName, true))
    {
      error = "the sidecar '" + this->SidecarFileName +
        "' does not exist; fix SidecarFileName or clear it";
      return false;
    }
    sidecarPath = this->SidecarFileName;
  }
  else
  {
    for (const std::string& candidate : af::AngiogramSidecarCandidates(this->FileName))
    {
      if (vtksys::SystemTools::FileExists(candidate, true))
      {
        sidecarPath = candidate;
        break;
      }
    }
  }
  return true;
}

bool vtkAFAngiogramReader::CombineMetadata(const af::AngiogramMetadataResult& header,
                                           const std::string& sidecarPath, std::string& error)
{
  Internals& in = *this->Internal;
  af::AngiogramMetadataResult sidecar;
  if (!sidecarPath.empty())
  {
    sidecar = af::ReadAngiogramSidecar(sidecarPath);
  }
  const af::AngiogramMetadataResult combined =
    af::CombineAngiogramMetadata(header, sidecarPath.empty() ? nullptr : &sidecar);
  if (!combined.Ok)
  {
    error = combined.Error;
    return false;
  }
  for (const std::string& w : combined.Warnings)
  {
    vtkWarningMacro("Angiogram Reader: " << w);
  }
  in.Metadata = combined.Metadata;
  if (in.Metadata.ImageSize &&
      ((*in.Metadata.ImageSize)[0] != in.Columns || (*in.Metadata.ImageSize)[1] != in.Rows))
  {
    std::ostringstream msg;
    msg << "the sidecar '" << sidecarPath << "' describes a " << (*in.Metadata.ImageSize)[0]
        << " x " << (*in.Metadata.ImageSize)[1] << " image, but '" << this->FileName << "' is "
        << in.Columns << " x " << in.Rows << "; give this image's sidecar";
    error = msg.str();
    return false;
  }
  return true;
}

bool vtkAFAngiogramReader::SetFrames(int frames, std::string& error)
{
  this->NumberOfFrames = frames;
  this->FrameRange[1] = frames - 1;
  if (this->Frame < 0 || this->Frame >= frames)
  {
    error = "Frame " + std::to_string(this->Frame) + " is out of range: '" + this->FileName +
      "' holds " + std::to_string(frames) + (frames == 1 ? " frame" : " frames") + " (0 to " +
      std::to_string(frames - 1) + ")";
    return false;
  }
  return true;
}

int vtkAFAngiogramReader::RequestData(vtkInformation*, vtkInformationVector**,
                                      vtkInformationVector* outputs)
{
  Internals& in = *this->Internal;
  vtkImageData* output = vtkImageData::GetData(outputs, 0);
  const auto fail = [&](const std::string& message)
  {
    vtkErrorMacro("Angiogram Reader: " << message);
    if (output)
    {
      output->Initialize();
    }
    return 0;
  };
  if (!output || in.Format == FileKind::Unknown)
  {
    return fail(in.Error.empty() ? std::string("nothing to read; set a valid FileName") : in.Error);
  }
  std::vector<float> pixels;
  this->UpdateProgress(0.0);
  std::string error;
  if (!this->ReadPixels(pixels, error))
  {
    return fail(error);
  }
  this->UpdateProgress(0.8);

  this->FillImage(output, pixels);
  // Field data: what is known, and only that.
  this->AddFieldData(output);
  this->UpdateProgress(1.0);
  return 1;
}

bool vtkAFAngiogramReader::ReadPixels(std::vector<float>& pixels, std::string& error)
{
  Internals& in = *this->Internal;
  if (in.Format == FileKind::Dicom)
  {
    return af::ReadAngiogramDicomFrame(this->FileName, in.Dicom, this->Frame, pixels, error);
  }
  return this->ReadRasterPixels(pixels, error);
}

bool vtkAFAngiogramReader::ReadRasterPixels(std::vector<float>& pixels, std::string& error)
{
  Internals& in = *this->Internal;
  const std::size_t perFrame = static_cast<std::size_t>(in.Columns) * in.Rows;
  in.Messages->Text.clear();
  in.Raster->Update();
  vtkImageData* raster = in.Raster->GetOutput();
  vtkDataArray* values = raster ? raster->GetPointData()->GetScalars() : nullptr;
  if (!in.Messages->Text.empty() || !values ||
      static_cast<std::size_t>(values->GetNumberOfTuples()) <
        perFrame * static_cast<std::size_t>(this->NumberOfFrames))
  {
    error = "cannot decode the pixels of '" + this->FileName + "'" +
      (in.Messages->Text.empty() ? std::string() : " (" + in.Messages->Text + ")");
    return false;
  }
  // One grey value per pixel: grey + alpha keeps the grey; RGB(A) only when R = G = B.
  const int components = values->GetNumberOfComponents();
  const bool colour = components >= 3;
  pixels.resize(perFrame);
  // vtkPNGReader always puts the file's last row at y = 0; undo that.
  const bool flip = in.Format == FileKind::Png;
  const vtkIdType frameStart = static_cast<vtkIdType>(perFrame) * this->Frame;
  for (int v = 0; v < in.Rows; ++v)
  {
    const int y = flip ? in.Rows - 1 - v : v;
    for (int u = 0; u < in.Columns; ++u)
    {
      const vtkIdType id = frameStart + static_cast<vtkIdType>(y) * in.Columns + u;
      const double grey = values->GetComponent(id, 0);
      if (colour && (values->GetComponent(id, 1) != grey || values->GetComponent(id, 2) != grey))
      {
        error = "'" + this->FileName + "' is a colour image (pixel (" + std::to_string(u) + ", " +
          std::to_string(v) + ") has R, G, B differing); save the angiogram as greyscale";
        return false;
      }
      pixels[static_cast<std::size_t>(v) * in.Columns + u] = static_cast<float>(grey);
    }
  }
  // The decoded file is not kept: a new frame reads it again.
  in.Raster->GetOutput()->Initialize();
  return true;
}

void vtkAFAngiogramReader::FillImage(vtkImageData* output, const std::vector<float>& pixels) const
{
  const Internals& in = *this->Internal;
  const std::size_t perFrame = static_cast<std::size_t>(in.Columns) * in.Rows;
  output->SetExtent(0, in.Columns - 1, 0, in.Rows - 1, 0, 0);
  output->SetOrigin(0, 0, 0);
  output->SetSpacing(1, 1, 1);
  vtkSmartPointer<vtkDataArray> scalars;
  if (in.Unsigned16)
  {
    auto values = vtkSmartPointer<vtkUnsignedShortArray>::New();
    values->SetNumberOfTuples(static_cast<vtkIdType>(perFrame));
    for (std::size_t i = 0; i < perFrame; ++i)
    {
      values->SetValue(static_cast<vtkIdType>(i), static_cast<unsigned short>(pixels[i]));
    }
    scalars = values;
  }
  else
  {
    auto values = vtkSmartPointer<vtkFloatArray>::New();
    values->SetNumberOfTuples(static_cast<vtkIdType>(perFrame));
    std::copy(pixels.begin(), pixels.end(), values->GetPointer(0));
    scalars = values;
  }
  scalars->SetName("Intensity");
  output->GetPointData()->SetScalars(scalars);
}

void vtkAFAngiogramReader::AddFieldData(vtkImageData* output) const
{
  const Internals& in = *this->Internal;
  const af::AngiogramMetadata& m = in.Metadata;
  vtkFieldData* fd = output->GetFieldData();
  afvtk::AddString(fd, "Modality", m.Modality ? *m.Modality : std::string("unknown"));
  afvtk::AddString(fd, "MetadataSource", m.Source);
  const double frameCount = this->NumberOfFrames, frame = this->Frame;
  afvtk::AddValues(fd, "FrameCount", &frameCount, 1);
  afvtk::AddValues(fd, "Frame", &frame, 1);
  if (m.PixelSpacing)
  {
    afvtk::AddValues(fd, "PixelSpacing", m.PixelSpacing->data(), 2);
    afvtk::AddString(fd, "PixelSpacingSource", m.PixelSpacingSource);
    if (m.PixelSpacingSource != "PixelSpacing")
    {
      afvtk::AddValues(fd, "ImagerPixelSpacing", m.PixelSpacing->data(), 2);
    }
  }
  const auto addOptional = [fd](const char* name, const std::optional<double>& value)
  {
    if (value)
    {
      afvtk::AddValues(fd, name, &*value, 1);
    }
  };
  addOptional("SourceToDetectorDistance", m.SourceToDetector);
  addOptional("SourceToPatientDistance", m.SourceToPatient);
  addOptional("PrimaryAngle", m.PrimaryAngle);
  addOptional("SecondaryAngle", m.SecondaryAngle);
  if (m.ViewName)
  {
    afvtk::AddString(fd, af::field::ViewName, *m.ViewName);
  }
  if (in.Format == FileKind::Dicom && !in.Dicom.PhotometricInterpretation.empty())
  {
    afvtk::AddString(fd, "PhotometricInterpretation", in.Dicom.PhotometricInterpretation);
  }
  if (m.ProjectionMatrix)
  {
    afvtk::AddValues(fd, af::field::ProjectionMatrix, m.ProjectionMatrix->data(), 12);
  }
}

void vtkAFAngiogramReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << this->FileName << "\n";
  os << indent << "SidecarFileName: " << this->SidecarFileName << "\n";
  os << indent << "Frame: " << this->Frame << "\n";
  os << indent << "NumberOfFrames: " << this->NumberOfFrames << "\n";
}

