#include "afAngiogramDicom.h"

#include "afDicomScan.h"
#include "afDicomTag.h"

#include <gdcmTrace.h>
#include <itkGDCMImageIO.h>

#include <algorithm>
#include <iostream>
#include <new>
#include <sstream>

namespace af
{
namespace
{
/// GDCM prints its warnings and errors to std::cerr; keep them for our messages instead, for as
/// long as this lives (then GDCM prints to std::cerr again, its default).
class GdcmMessages
{
public:
  GdcmMessages()
  {
    gdcm::Trace::SetWarningStream(this->Stream);
    gdcm::Trace::SetErrorStream(this->Stream);
  }
  ~GdcmMessages()
  {
    gdcm::Trace::SetWarningStream(std::cerr);
    gdcm::Trace::SetErrorStream(std::cerr);
  }
  GdcmMessages(const GdcmMessages&) = delete;
  GdcmMessages& operator=(const GdcmMessages&) = delete;
  /// What GDCM said, as " (GDCM: ...)", or empty.
  std::string Text() const
  {
    std::string text = this->Stream.str();
    for (char& c : text)
    {
      c = c == '\n' ? ' ' : c;
    }
    const auto first = text.find_first_not_of(' ');
    return first == std::string::npos ? std::string() : " (GDCM: " + text.substr(first) + ")";
  }

private:
  std::ostringstream Stream;
};

const char* const EnhancedXA = "1.2.840.10008.5.1.4.1.1.12.1.1";
const char* const EnhancedXRF = "1.2.840.10008.5.1.4.1.1.12.2.1";

/// The projection radiographs (and their secondary captures) this reader hands to GDCM. Other
/// classes take other paths through GDCM (RT dose, for one, trips an assertion that aborts).
const char* const ProjectionClasses[] = {
  "1.2.840.10008.5.1.4.1.1.12.1",   // X-Ray Angiographic Image
  "1.2.840.10008.5.1.4.1.1.12.1.1", // Enhanced XA Image
  "1.2.840.10008.5.1.4.1.1.12.2",   // X-Ray Radiofluoroscopic Image
  "1.2.840.10008.5.1.4.1.1.12.2.1", // Enhanced XRF Image
  "1.2.840.10008.5.1.4.1.1.12.3",   // X-Ray Angiographic Bi-Plane Image (retired)
  "1.2.840.10008.5.1.4.1.1.1",      // Computed Radiography Image
  "1.2.840.10008.5.1.4.1.1.1.1",    // Digital X-Ray Image, For Presentation
  "1.2.840.10008.5.1.4.1.1.1.1.1",  // Digital X-Ray Image, For Processing
  "1.2.840.10008.5.1.4.1.1.7",      // Secondary Capture Image
  "1.2.840.10008.5.1.4.1.1.7.2",    // Multi-frame Grayscale Byte Secondary Capture
  "1.2.840.10008.5.1.4.1.1.7.3",    // Multi-frame Grayscale Word Secondary Capture
};

/// AngioFusion's own scan of the file: a whole DICOM image, of a class this reader hands to GDCM.
bool ScanAngiogram(const std::string& path, const std::string& name, DicomScanEntry& scan,
                   std::string& error)
{
  if (!ScanDicomFile(path, scan, error))
  {
    error = error.find("deflated") != std::string::npos
      ? name +
        " uses the deflated transfer syntax, which this reader does not read; save it "
        "with another transfer syntax (explicit VR little endian, say)"
      : error + "; the file is damaged, export the image again";
    return false;
  }
  if (!scan.HasPixelData || scan.Rows < 1 || scan.Columns < 1)
  {
    error = name + " is not a DICOM image (no pixel data" +
      (scan.Modality.empty() ? std::string() : ", modality " + scan.Modality) +
      "); choose an angiogram (XA, RF, CR or DX)";
    return false;
  }
  if (!IsProjectionRadiograph(scan.SopClassUid, scan.Modality))
  {
    error = name + " is not a projection radiograph (SOP class " + scan.SopClassUid +
      (scan.Modality.empty() ? std::string() : ", modality " + scan.Modality) +
      "); the Angiogram Reader reads XA, RF, CR, DX and secondary-capture images (read CT and "
      "MR with the Medical Volume Reader)";
    return false;
  }
  return true;
}

/// GDCM's reading of the header, what it said kept for the message when it fails.
bool ReadGdcmInformation(itk::GDCMImageIO& io, const std::string& path, const std::string& name,
                         const GdcmMessages& messages, std::string& error)
{
  if (!io.CanReadFile(path.c_str()))
  {
    error = name + " is not a DICOM image GDCM can read";
    return false;
  }
  io.SetFileName(path);
  try
  {
    io.ReadImageInformation();
  }
  catch (const itk::ExceptionObject& e)
  {
    error = name + " is not a readable DICOM image (" + std::string(e.GetDescription()) + ")" +
      messages.Text();
    return false;
  }
  return true;
}

/// The image's size as GDCM reads it: one component, the rows and columns the scan found.
bool ReadImageSize(const itk::GDCMImageIO& io, const DicomScanEntry& scan, const std::string& name,
                   AngiogramDicomHeader& h, std::string& error)
{
  if (io.GetNumberOfComponents() != 1)
  {
    error = name + " holds " + std::to_string(io.GetNumberOfComponents()) +
      "-component (colour) pixels; an angiogram has one (convert it to MONOCHROME2)";
    return false;
  }
  h.Columns = static_cast<int>(io.GetDimensions(0));
  h.Rows = io.GetNumberOfDimensions() > 1 ? static_cast<int>(io.GetDimensions(1)) : 1;
  h.Frames = io.GetNumberOfDimensions() > 2 ? static_cast<int>(io.GetDimensions(2)) : 1;
  if (h.Columns != scan.Columns || h.Rows != scan.Rows || h.Frames < 1)
  {
    error = name + " has inconsistent image dimensions (Rows, Columns, NumberOfFrames)";
    return false;
  }
  h.Compressed = scan.PixelDataEncapsulated;
  return true;
}

/// The pixel data against the image: no more than this reader decodes, and (uncompressed) all of
/// it in the file.
bool CheckPixelData(const itk::GDCMImageIO& io, const DicomScanEntry& scan, const std::string& name,
                    const AngiogramDicomHeader& h, std::string& error)
{
  // Refuse what no angiogram needs before GDCM allocates it: over 4 GiB decoded, or more frames
  // than compressed fragments could hold.
  const double available = static_cast<double>(scan.FileSize - scan.PixelDataOffset);
  if (static_cast<double>(io.GetImageSizeInBytes()) > 4.0 * (1 << 30) ||
      (h.Compressed && 8.0 * h.Frames > available))
  {
    std::ostringstream msg;
    msg << name << " claims " << h.Frames << " frame(s) of " << h.Columns << " x " << h.Rows
        << " pixels, more than its pixel data can hold or this reader decodes (4 GiB)";
    error = msg.str();
    return false;
  }
  // Uncompressed pixel data must be complete; GDCM would otherwise decode a short file silently.
  if (!h.Compressed)
  {
    const double pixels = double(h.Columns) * h.Rows * h.Frames;
    const double needed =
      pixels * DicomTagNumber(io.GetMetaDataDictionary(), "0028|0100", 16.0) / 8.0;
    if (available + 1 < needed)
    {
      std::ostringstream msg;
      msg << name << " is truncated: its " << h.Frames << " frame(s) of " << h.Columns << " x "
          << h.Rows << " pixels need " << needed << " bytes of pixel data, it holds " << available;
      error = msg.str();
      return false;
    }
  }
  return true;
}

/// The attributes the metadata is made of, and warnings for what the reader cannot honour.
void ReadAngiogramTags(const itk::GDCMImageIO& io, const std::string& name, AngiogramDicomHeader& h)
{
  const auto& d = io.GetMetaDataDictionary();
  using Component = itk::IOComponentEnum;
  const Component type = io.GetComponentType();
  h.FitsUnsigned16 = type == Component::UCHAR || type == Component::USHORT;
  h.Modality = DicomTag(d, "0008|0060");
  h.SopClassUid = DicomTag(d, "0008|0016");
  h.PhotometricInterpretation = DicomTag(d, "0028|0004");
  DicomAngiogramTags& t = h.Tags;
  t.ImagerPixelSpacing = DicomTag(d, "0018|1164");
  t.PixelSpacing = DicomTag(d, "0028|0030");
  t.SourceToDetector = DicomTag(d, "0018|1110");
  t.SourceToPatient = DicomTag(d, "0018|1111");
  t.PrimaryAngle = DicomTag(d, "0018|1510");
  t.SecondaryAngle = DicomTag(d, "0018|1511");
  t.Modality = h.Modality;
  t.ViewPosition = DicomTag(d, "0018|5101");
  if (h.Frames > 1 && (!DicomTag(d, "0018|1520").empty() || !DicomTag(d, "0018|1521").empty()))
  {
    h.Warnings.push_back(name +
                         " changes its positioner angles from frame to frame (0018,1520/1521);"
                         " the angles reported are the first frame's");
  }
  if (h.SopClassUid == EnhancedXA || h.SopClassUid == EnhancedXRF)
  {
    h.Warnings.push_back(name +
                         " is an enhanced multi-frame object: angles and distances kept in "
                         "its functional groups are not read; give them in a JSON sidecar");
  }
  if (h.PhotometricInterpretation == "MONOCHROME1")
  {
    h.Warnings.push_back(name +
                         " is MONOCHROME1: GDCM inverts its values to MONOCHROME2 (the "
                         "largest value minus the stored one), so that high is bright");
  }
}
} // namespace

bool IsProjectionRadiograph(const std::string& sopClassUid, const std::string& modality)
{
  if (sopClassUid.empty())
  {
    return modality == "XA" || modality == "RF" || modality == "CR" || modality == "DX";
  }
  for (const char* uid : ProjectionClasses)
  {
    if (sopClassUid == uid)
    {
      return true;
    }
  }
  return false;
}

bool ReadAngiogramDicomHeader(const std::string& path, AngiogramDicomHeader& h, std::string& error)
{
  h = AngiogramDicomHeader();
  const std::string name = "'" + path + "'";
  // Our own scan first: GDCM only sees files whose structure holds together.
  DicomScanEntry scan;
  if (!ScanAngiogram(path, name, scan, error))
  {
    return false;
  }
  GdcmMessages messages;
  auto io = itk::GDCMImageIO::New();
  if (!ReadGdcmInformation(*io, path, name, messages, error) ||
      !ReadImageSize(*io, scan, name, h, error) || !CheckPixelData(*io, scan, name, h, error))
  {
    return false;
  }
  ReadAngiogramTags(*io, name, h);
  return true;
}

bool ReadAngiogramDicomFrame(const std::string& path, const AngiogramDicomHeader& header, int frame,
                             std::vector<float>& pixels, std::string& error)
{
  if (frame < 0 || frame >= header.Frames)
  {
    error = "frame " + std::to_string(frame) + " is out of range";
    return false;
  }
  // Through the ImageIO rather than an itk::ImageFileReader: GDCM gives single-frame XA/RF a
  // frame spacing of 0, which an itk::Image refuses, and the frame axis means nothing here.
  GdcmMessages messages;
  auto io = itk::GDCMImageIO::New();
  io->SetFileName(path);
  std::vector<char> buffer;
  try
  {
    io->ReadImageInformation();
    buffer.resize(io->GetImageSizeInBytes());
    io->Read(buffer.data());
  }
  catch (const itk::ExceptionObject& e)
  {
    error = "cannot decode the pixels of '" + path + "': " + e.GetDescription() + messages.Text();
    return false;
  }
  catch (const std::bad_alloc&)
  {
    error = "'" + path + "' is too large to decode in memory";
    return false;
  }
  const std::size_t perFrame = static_cast<std::size_t>(header.Columns) * header.Rows;
  const std::size_t count = io->GetImageSizeInPixels();
  if (io->GetNumberOfComponents() != 1 || count != perFrame * header.Frames)
  {
    error = "'" + path + "' decoded to " + std::to_string(count) + " pixels, not " +
      std::to_string(header.Frames) + " frames of " + std::to_string(perFrame);
    return false;
  }
  pixels.resize(perFrame);
  const std::size_t first = perFrame * static_cast<std::size_t>(frame);
  const auto convert = [&](auto sample)
  {
    using T = decltype(sample);
    const T* values = reinterpret_cast<const T*>(buffer.data()) + first;
    std::copy(values, values + perFrame, pixels.begin());
  };
  using Component = itk::IOComponentEnum;
  switch (io->GetComponentType())
  {
    case Component::UCHAR:
      convert(static_cast<unsigned char>(0));
      break;
    case Component::CHAR:
      convert(static_cast<signed char>(0));
      break;
    case Component::USHORT:
      convert(static_cast<unsigned short>(0));
      break;
    case Component::SHORT:
      convert(static_cast<short>(0));
      break;
    case Component::UINT:
      convert(static_cast<unsigned int>(0));
      break;
    case Component::INT:
      convert(static_cast<int>(0));
      break;
    case Component::FLOAT:
      convert(0.0f);
      break;
    case Component::DOUBLE:
      convert(0.0);
      break;
    default:
      error = "'" + path + "' has a pixel type this reader does not convert (" +
        itk::ImageIOBase::GetComponentTypeAsString(io->GetComponentType()) + ")";
      return false;
  }
  return true;
}
} // namespace af
