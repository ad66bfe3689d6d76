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
    // Leave no stale image of an earlier, valid file behind.
    if (vtkDataObject* output = vtkDataObject::GetData(outputs, 0))
    {
      output->Initialize();
    }
    const int empty[6] = { 0, -1, 0, -1, 0, -1 };
    info->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), empty, 6);
    return 0;
  };
  const std::string& file = this->FileName;
  if (file.empty())
  {
    return fail("no FileName; choose a DICOM (XA, RF, CR, DX), PNG or TIFF angiogram");
  }
  if (!vtksys::SystemTools::FileExists(file))
  {
    return fail("'" + file + "' does not exist");
  }
  if (vtksys::SystemTools::FileIsDirectory(file))
  {
    return fail("'" + file + "' is a folder; choose one angiogram file in it");
  }

  // Read the header: image size, frames, pixel type, DICOM attributes.
  int frames = 1;
  af::AngiogramMetadataResult header;
  header.Metadata.Source = "none";
  std::string error;
  in.Format = Sniff(file);
  switch (in.Format)
  {
    case FileKind::Dicom:
    {
      if (!af::ReadAngiogramDicomHeader(file, in.Dicom, error))
      {
        return fail(error);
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
      frames = in.Dicom.Frames;
      in.Unsigned16 = in.Dicom.FitsUnsigned16;
      header = af::AngiogramMetadataFromDicom(in.Dicom.Tags, file);
      break;
    }
    case FileKind::Png:
    case FileKind::Tiff:
    {
      if (in.Format == FileKind::Png)
      {
        // vtkPNGReader crashes on any libpng error: hand it only files that are whole.
        af::PngHeader png;
        if (!af::CheckPngFile(file, png, error, MaximumDecodedBytes))
        {
          return fail(error);
        }
        in.Raster = vtkSmartPointer<vtkPNGReader>::New();
      }
      else
      {
        // libtiff turns what it cannot decode into RGBA: hand it only pages it decodes.
        af::TiffHeader tiffHeader;
        if (!af::CheckTiffFile(file, tiffHeader, error, MaximumDecodedBytes))
        {
          return fail(error);
        }
        auto tiff = vtkSmartPointer<vtkTIFFReader>::New();
        // Rows in the order they are stored: row 0 of the file is v = 0.
        tiff->SetOrientationType(1);
        in.Raster = tiff;
      }
      in.Messages->Text.clear();
      in.Raster->AddObserver(vtkCommand::ErrorEvent, in.Messages);
      in.Raster->AddObserver(vtkCommand::WarningEvent, in.Messages);
      in.Raster->SetFileName(file.c_str());
      in.Raster->UpdateInformation();
      const int* extent = in.Raster->GetDataExtent();
      if (!in.Messages->Text.empty() || extent[1] < extent[0] || extent[3] < extent[2])
      {
        return fail("cannot read '" + file + "' as " +
                    (in.Format == FileKind::Png ? "PNG" : "TIFF") +
                    (in.Messages->Text.empty() ? std::string() : " (" + in.Messages->Text + ")"));
      }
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
        return fail(msg.str());
      }
      break;
    }
    case FileKind::Unknown:
      return fail("'" + file +
                  "' is neither DICOM (Part 10, with the 'DICM' preamble), PNG nor TIFF; "
                  "convert it to one of them");
  }

  // The sidecar: named, else found next to the image.
  std::string sidecarPath;
  if (!this->SidecarFileName.empty())
  {
    if (!vtksys::SystemTools::FileExists(this->SidecarFileName, true))
    {
      return fail("the sidecar '" + this->SidecarFileName +
                  "' does not exist; fix SidecarFileName or clear it");
    }
    sidecarPath = this->SidecarFileName;
  }
  else
  {
    for (const std::string& candidate : af::AngiogramSidecarCandidates(file))
    {
      if (vtksys::SystemTools::FileExists(candidate, true))
      {
        sidecarPath = candidate;
        break;
      }
    }
  }
  af::AngiogramMetadataResult sidecar;
  if (!sidecarPath.empty())
  {
    sidecar = af::ReadAngiogramSidecar(sidecarPath);
  }
  const af::AngiogramMetadataResult combined =
    af::CombineAngiogramMetadata(header, sidecarPath.empty() ? nullptr : &sidecar);
  if (!combined.Ok)
  {
    return fail(combined.Error);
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
        << " x " << (*in.Metadata.ImageSize)[1] << " image, but '" << file << "' is " << in.Columns
        << " x " << in.Rows << "; give this image's sidecar";
    return fail(msg.str());
  }

  this->NumberOfFrames = frames;
  this->FrameRange[1] = frames - 1;
  if (this->Frame < 0 || this->Frame >= frames)
  {
    return fail("Frame " + std::to_string(this->Frame) + " is out of range: '" + file + "' holds " +
                std::to_string(frames) + (frames == 1 ? " frame" : " frames") + " (0 to " +
                std::to_string(frames - 1) + ")");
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
  const std::size_t perFrame = static_cast<std::size_t>(in.Columns) * in.Rows;
  std::vector<float> pixels;
  this->UpdateProgress(0.0);
  if (in.Format == FileKind::Dicom)
  {
    std::string error;
    if (!af::ReadAngiogramDicomFrame(this->FileName, in.Dicom, this->Frame, pixels, error))
    {
      return fail(error);
    }
  }
  else
  {
    in.Messages->Text.clear();
    in.Raster->Update();
    vtkImageData* raster = in.Raster->GetOutput();
    vtkDataArray* values = raster ? raster->GetPointData()->GetScalars() : nullptr;
    if (!in.Messages->Text.empty() || !values ||
        static_cast<std::size_t>(values->GetNumberOfTuples()) <
          perFrame * static_cast<std::size_t>(this->NumberOfFrames))
    {
      return fail("cannot decode the pixels of '" + this->FileName + "'" +
                  (in.Messages->Text.empty() ? std::string() : " (" + in.Messages->Text + ")"));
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
          return fail("'" + this->FileName + "' is a colour image (pixel (" + std::to_string(u) +
                      ", " + std::to_string(v) +
                      ") has R, G, B differing); save the angiogram as greyscale");
        }
        pixels[static_cast<std::size_t>(v) * in.Columns + u] = static_cast<float>(grey);
      }
    }
    // The decoded file is not kept: a new frame reads it again.
    in.Raster->GetOutput()->Initialize();
  }
  this->UpdateProgress(0.8);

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

  // Field data: what is known, and only that.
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
  this->UpdateProgress(1.0);
  return 1;
}

void vtkAFAngiogramReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << this->FileName << "\n";
  os << indent << "SidecarFileName: " << this->SidecarFileName << "\n";
  os << indent << "Frame: " << this->Frame << "\n";
  os << indent << "NumberOfFrames: " << this->NumberOfFrames << "\n";
}

