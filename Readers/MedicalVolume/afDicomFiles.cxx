#include "afDicomFiles.h"

#include "afDicomScan.h"
#include "afDicomTag.h"

#include <itkGDCMImageIO.h>
#include <itkImage.h>
#include <itkImageFileReader.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace af
{
namespace
{
bool OpenHeader(const std::string& file, itk::GDCMImageIO::Pointer& io, std::string& error)
{
  // AngioFusion's own header scan first: a file it refuses as hostile (sequences nested deeper
  // than any image needs) would overflow GDCM's recursive reader and kill the process.
  DicomScanEntry scan;
  std::string scanError;
  const bool scanned = ScanDicomFile(file, scan, scanError);
  if (!scanned && scan.Refused)
  {
    error = scanError;
    return false;
  }
  io = itk::GDCMImageIO::New();
  if (!io->CanReadFile(file.c_str()))
  {
    if (!LooksLikeDicom(file))
    {
      error = "'" + file +
        "' is not a DICOM file (no 'DICM' at byte 128, and GDCM cannot read it as a bare data "
        "set); choose a DICOM image, a folder of them or a NIfTI file";
    }
    else if (scanned && !scan.HasPixelData)
    {
      error = "'" + file +
        "' is not a DICOM image: it holds no pixel data (plans, structure sets and reports hold "
        "none); choose an image";
    }
    else
    {
      error = "'" + file + "' is not a DICOM image GDCM can read" +
        (scanned ? std::string() : " (" + scanError + ")");
    }
    return false;
  }
  io->SetFileName(file);
  try
  {
    io->ReadImageInformation();
  }
  catch (const itk::ExceptionObject& e)
  {
    error = "'" + file + "' is not a DICOM image (" + std::string(e.GetDescription()) + ")";
    return false;
  }
  if (io->GetNumberOfComponents() != 1)
  {
    error = "'" + file + "' holds " + std::to_string(io->GetNumberOfComponents()) +
      "-component (colour) pixels; a CT or MR series has one";
    return false;
  }
  // Uncompressed pixel data must be complete; GDCM would otherwise decode a short file silently.
  // The header scan knows where the pixel data starts.
  if (scanned && scan.HasPixelData && !scan.PixelDataEncapsulated)
  {
    const double available = static_cast<double>(scan.FileSize - scan.PixelDataOffset);
    double pixels = 1.0;
    for (unsigned int i = 0; i < io->GetNumberOfDimensions(); ++i)
    {
      pixels *= io->GetDimensions(i);
    }
    const double needed =
      pixels * DicomTagNumber(io->GetMetaDataDictionary(), "0028|0100", 16.0) / 8.0;
    if (available + 1 < needed)
    {
      std::ostringstream msg;
      msg << "'" << file << "' is truncated: its " << pixels << " pixels need " << needed
          << " bytes of pixel data, it holds " << available;
      error = msg.str();
      return false;
    }
  }
  return true;
}

/// The numbers of a decimal-string attribute (backslash-separated); false when the attribute is
/// present but a value is not a finite number. `values` is empty when it is absent.
bool DecimalValues(const itk::MetaDataDictionary& d, const char* key, std::vector<double>& values)
{
  values.clear();
  const std::string text = DicomTag(d, key);
  std::size_t start = 0;
  while (!text.empty() && start <= text.size())
  {
    const std::size_t end = std::min(text.find('\\', start), text.size());
    const std::string item = TrimDicomText(text.substr(start, end - start));
    char* stop = nullptr;
    const double value = std::strtod(item.c_str(), &stop);
    if (item.empty() || *stop != '\0' || !std::isfinite(value))
    {
      return false;
    }
    values.push_back(value);
    start = end + 1;
  }
  return true;
}

/// What is wrong with the attributes that place and scale a CT or MR slice, which ITK would
/// otherwise replace silently (a spacing of 1 mm, an identity orientation, a slope of 1): "" when
/// they are sound.
std::string CheckPlacingAttributes(const itk::MetaDataDictionary& d, const std::string& file)
{
  const std::string where = " in '" + file + "'";
  std::vector<double> v;
  if (!DecimalValues(d, "0028|0030", v) || v.size() != 2 || !(v[0] > 0) || !(v[1] > 0))
  {
    return v.empty() && DicomTag(d, "0028|0030").empty()
      ? "PixelSpacing (0028,0030) is missing" + where + ": the pixel size is unknown"
      : "PixelSpacing (0028,0030) '" + DicomTag(d, "0028|0030") + "'" + where +
        " is not two positive numbers (mm)";
  }
  const std::string position = DicomTag(d, "0020|0032");
  if (!position.empty() && (!DecimalValues(d, "0020|0032", v) || v.size() != 3))
  {
    return "ImagePositionPatient (0020,0032) '" + position + "'" + where +
      " is not three finite numbers (mm): the slice cannot be placed";
  }
  const std::string orientation = DicomTag(d, "0020|0037");
  if (!orientation.empty())
  {
    if (!DecimalValues(d, "0020|0037", v) || v.size() != 6)
    {
      return "ImageOrientationPatient (0020,0037) '" + orientation + "'" + where +
        " is not six numbers";
    }
    const double rowNorm = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    const double columnNorm = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5]);
    const double dot = v[0] * v[3] + v[1] * v[4] + v[2] * v[5];
    if (std::abs(rowNorm - 1.0) > 1e-3 || std::abs(columnNorm - 1.0) > 1e-3 ||
        std::abs(dot) > 1e-3)
    {
      return "ImageOrientationPatient (0020,0037) '" + orientation + "'" + where +
        " is not two orthogonal unit vectors (row and column directions)";
    }
  }
  if (!DecimalValues(d, "0028|1053", v) || (!v.empty() && (v.size() != 1 || v[0] == 0.0)))
  {
    return "RescaleSlope (0028,1053) '" + DicomTag(d, "0028|1053") + "'" + where +
      " is not a finite, non-zero number: the stored values cannot be scaled";
  }
  if (!DecimalValues(d, "0028|1052", v) || v.size() > 1)
  {
    return "RescaleIntercept (0028,1052) '" + DicomTag(d, "0028|1052") + "'" + where +
      " is not a finite number: the stored values cannot be scaled";
  }
  return "";
}
} // namespace

bool ListDicomSeries(const std::string& folder, std::vector<DicomSeriesInfo>& series,
                     std::string& error, std::vector<std::string>* skipped)
{
  // The folder is listed by AngioFusion's own header scan, which skips what it cannot read; GDCM
  // only ever sees the files of the series that is read.
  series.clear();
  std::vector<std::string> left;
  for (const DicomSeriesSummary& s : ScanDicomFolder(folder, &left))
  {
    series.push_back(DicomSeriesInfo{ s.Uid, s.Description, s.Files });
  }
  if (skipped)
  {
    *skipped = left;
  }
  if (series.empty())
  {
    error = "'" + folder + "' holds no DICOM image series" +
      (left.empty() ? std::string()
                    : " it can read (" + std::to_string(left.size()) +
           " DICOM file(s) were left out as damaged; the first: " + left.front() + ")");
    return false;
  }
  return true;
}

bool ReadDicomFileHeader(const std::string& file, DicomFileHeader& h, std::string& error)
{
  itk::GDCMImageIO::Pointer io;
  if (!OpenHeader(file, io, error))
  {
    return false;
  }
  const auto& d = io->GetMetaDataDictionary();
  const std::string attributeProblem = CheckPlacingAttributes(d, file);
  if (!attributeProblem.empty())
  {
    error = attributeProblem + "; fix the header or leave the file out of the series";
    return false;
  }
  h = DicomFileHeader();
  h.File = file;
  h.HasPositionAndOrientation =
    !DicomTag(d, "0020|0032").empty() && !DicomTag(d, "0020|0037").empty();
  const unsigned int axes = std::min(3u, io->GetNumberOfDimensions());
  for (unsigned int i = 0; i < axes; ++i)
  {
    h.Origin[i] = io->GetOrigin(i);
    h.Spacing[i] = io->GetSpacing(i);
    h.Dimensions[i] = static_cast<int>(io->GetDimensions(i));
    const std::vector<double> axis = io->GetDirection(i);
    for (unsigned int r = 0; r < 3 && r < axis.size(); ++r)
    {
      h.Direction[r][i] = axis[r];
    }
  }
  h.SliceThickness = DicomTagNumber(d, "0018|0050", 0.0);
  h.Modality = DicomTag(d, "0008|0060");
  h.SeriesDescription = DicomTag(d, "0008|103e");
  h.SeriesInstanceUid = DicomTag(d, "0020|000e");
  h.RescaleSlope = DicomTagNumber(d, "0028|1053", 1.0);
  h.RescaleIntercept = DicomTagNumber(d, "0028|1052", 0.0);
  return true;
}

bool ReadDicomPixels(const std::vector<std::string>& files, std::size_t pixelsPerFrame,
                     std::vector<float>& voxels, std::string& error,
                     const std::function<bool(double)>& progress)
{
  using Image = itk::Image<float, 3>;
  std::size_t offset = 0;
  for (const std::string& file : files)
  {
    auto reader = itk::ImageFileReader<Image>::New();
    reader->SetImageIO(itk::GDCMImageIO::New());
    reader->SetFileName(file);
    try
    {
      reader->Update();
    }
    catch (const itk::ExceptionObject& e)
    {
      error = "cannot decode the pixels of '" + file + "': " + e.GetDescription();
      return false;
    }
    const Image* image = reader->GetOutput();
    const std::size_t count = image->GetLargestPossibleRegion().GetNumberOfPixels();
    if (offset + count > voxels.size() || count % pixelsPerFrame != 0)
    {
      error = "'" + file + "' holds " + std::to_string(count) + " pixels, not whole frames of " +
        std::to_string(pixelsPerFrame);
      return false;
    }
    std::copy(image->GetBufferPointer(), image->GetBufferPointer() + count,
              voxels.begin() + offset);
    offset += count;
    if (progress && !progress(static_cast<double>(offset) / voxels.size()))
    {
      error = "reading was aborted";
      return false;
    }
  }
  if (offset != voxels.size())
  {
    error = "the series' files hold fewer pixels than its grid needs";
    return false;
  }
  return true;
}
} // namespace af
