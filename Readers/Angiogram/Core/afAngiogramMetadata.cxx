#include "afAngiogramMetadata.h"

#include "afProjection.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>

namespace af
{
namespace
{
using Json = nlohmann::json;

const char* const SidecarFormat = "angiofusion-angiogram-sidecar";
constexpr int SidecarVersion = 1;

std::string Quote(const std::string& s)
{
  return "'" + s + "'";
}

std::string Number(double value)
{
  std::ostringstream out;
  out << std::setprecision(std::numeric_limits<double>::max_digits10) << value;
  return out.str();
}

/// Line and column (1-based) of a byte offset, for JSON syntax errors.
std::string Where(const std::string& text, std::size_t byte)
{
  byte = std::min(byte, text.size());
  int line = 1, column = 1;
  for (std::size_t i = 0; i + 1 < byte; ++i)
  {
    if (text[i] == '\n')
    {
      ++line;
      column = 1;
    }
    else
    {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

/// A finite number, or an error naming the key and what it should be.
double ReadNumber(const Json& value, const std::string& key, const std::string& what)
{
  if (!value.is_number())
  {
    throw std::runtime_error(Quote(key) + " must be " + what + ", not " + value.dump());
  }
  const double v = value.get<double>();
  if (!std::isfinite(v))
  {
    throw std::runtime_error(Quote(key) + " is not finite");
  }
  return v;
}

double ReadPositive(const Json& value, const std::string& key, const std::string& unit)
{
  const double v = ReadNumber(value, key, "a positive number (" + unit + ")");
  if (v <= 0)
  {
    throw std::runtime_error(Quote(key) + " is " + Number(v) + "; it must be positive (" + unit +
                             ")");
  }
  return v;
}

double ReadAngle(const Json& value, const std::string& key)
{
  const double v = ReadNumber(value, key, "a number (degrees)");
  if (std::abs(v) > 360)
  {
    throw std::runtime_error(Quote(key) + " is " + Number(v) +
                             " degrees; give an angle between -360 and 360");
  }
  return v;
}

std::string ReadText(const Json& value, const std::string& key)
{
  if (!value.is_string())
  {
    throw std::runtime_error(Quote(key) + " must be a string, not " + value.dump());
  }
  return value.get<std::string>();
}

/// Normalise P to the project's convention; warn when that changed it.
std::array<double, 12> NormalisedProjection(const std::array<double, 12>& values,
                                            std::vector<std::string>& warnings)
{
  Mat34 P;
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      P(r, c) = values[4 * r + c];
    }
  }
  Mat34 normalised = P;
  if (!NormalizeProjection(normalised))
  {
    throw std::runtime_error("'projection_matrix' is degenerate: its left 3x3 block is singular; "
                             "give the 3x4 matrix that maps frame mm to pixels");
  }
  // A matrix already in the convention passes through unchanged, to the last bit.
  if ((normalised - P).cwiseAbs().maxCoeff() <= 1e-12 * P.cwiseAbs().maxCoeff())
  {
    return values;
  }
  warnings.push_back("the sidecar's projection matrix was scaled so that its last row's first "
                     "three entries have unit length and det(P[:, 0:3]) > 0");
  std::array<double, 12> out;
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      out[4 * r + c] = normalised(r, c);
    }
  }
  return out;
}

std::array<double, 12> ReadProjection(const Json& value, std::vector<std::string>& warnings)
{
  const std::string key = "projection_matrix";
  const std::string shape =
    Quote(key) + " must be 12 numbers (3x4, row-major) or three rows of four numbers";
  std::vector<Json> entries;
  if (value.is_array() && value.size() == 3 && value[0].is_array())
  {
    for (const Json& row : value)
    {
      if (!row.is_array() || row.size() != 4)
      {
        throw std::runtime_error(shape);
      }
      entries.insert(entries.end(), row.begin(), row.end());
    }
  }
  else if (value.is_array() && value.size() == 12)
  {
    entries.assign(value.begin(), value.end());
  }
  else
  {
    throw std::runtime_error(
      shape + "; it has " +
      (value.is_array() ? std::to_string(value.size()) + " entries" : std::string("no array")));
  }
  std::array<double, 12> p;
  for (int i = 0; i < 12; ++i)
  {
    p[i] = ReadNumber(entries[i], key + "[" + std::to_string(i) + "]", "a number");
  }
  return NormalisedProjection(p, warnings);
}

/// Positive values (mm) from a DICOM "a\b" string; `count` of them.
std::optional<std::string> DicomPositive(const std::string& text, std::size_t count,
                                         const char* tag, std::vector<double>& out)
{
  if (!ParseDicomDecimals(text, out) || out.size() != count)
  {
    return std::string(tag) + " is '" + text + "'; it must be " +
      (count == 1 ? "one number" : std::to_string(count) + " numbers separated by '\\'") + " (mm)";
  }
  for (double v : out)
  {
    if (!(v > 0) || !std::isfinite(v))
    {
      return std::string(tag) + " is '" + text + "'; spacings and distances must be positive";
    }
  }
  return std::nullopt;
}

/// The sidecar's JSON; false, with the message, when it is not JSON a double can hold.
bool ParseSidecarJson(const std::string& text, const std::string& name, Json& root,
                      std::string& error)
{
  try
  {
    root = Json::parse(text);
  }
  catch (const Json::parse_error& e)
  {
    error = Quote(name) + " is not valid JSON at " + Where(text, e.byte) +
      "; fix the syntax (an object of keys such as \"pixel_spacing_mm\": [0.3, 0.3])";
    return false;
  }
  catch (const Json::out_of_range&)
  {
    // A number beyond a double's range (1e999): the parser refuses it before any key is read.
    error = Quote(name) + " holds a number too large for a double (such as 1e999); write " +
      "finite values";
    return false;
  }
  return true;
}

/// The file is one object of this format; unknown keys and a newer version are warned about.
void CheckSidecarKeys(const Json& root, const std::string& name, std::vector<std::string>& warnings)
{
  if (!root.is_object())
  {
    throw std::runtime_error("the file must hold one JSON object, not " +
                             std::string(root.type_name()));
  }
  static const std::set<std::string> known = { "format",
                                               "version",
                                               "description",
                                               "comment",
                                               "pixel_spacing_mm",
                                               "source_to_detector_mm",
                                               "source_to_patient_mm",
                                               "primary_angle_deg",
                                               "secondary_angle_deg",
                                               "view_name",
                                               "modality",
                                               "image_size_px",
                                               "projection_matrix" };
  for (const auto& item : root.items())
  {
    if (!known.count(item.key()))
    {
      warnings.push_back(Quote(name) + ": unknown key " + Quote(item.key()) +
                         " ignored (see AngiogramReader.md for the keys)");
    }
  }
  if (root.contains("format") && root["format"] != SidecarFormat)
  {
    throw std::runtime_error("\"format\" is " + root["format"].dump() + ", not \"" + SidecarFormat +
                             "\"");
  }
  if (root.contains("version") &&
      (!root["version"].is_number_integer() || root["version"].get<int>() > SidecarVersion))
  {
    warnings.push_back(Quote(name) + ": version " + root["version"].dump() +
                       " is newer than this reader's (1); keys it knows are read");
  }
}

/// The pixel spacing: [du, dv] or one number for both (mm).
void ReadSidecarSpacing(const Json& root, AngiogramMetadata& m)
{
  if (!root.contains("pixel_spacing_mm"))
  {
    return;
  }
  const Json& v = root["pixel_spacing_mm"];
  std::array<double, 2> spacing{};
  if (v.is_number())
  {
    spacing[0] = spacing[1] = ReadPositive(v, "pixel_spacing_mm", "mm");
  }
  else if (v.is_array() && v.size() == 2)
  {
    spacing[0] = ReadPositive(v[0], "pixel_spacing_mm[0]", "mm between columns");
    spacing[1] = ReadPositive(v[1], "pixel_spacing_mm[1]", "mm between rows");
  }
  else
  {
    throw std::runtime_error(
      "'pixel_spacing_mm' must be [du, dv] (mm between columns, between rows) or one number");
  }
  m.PixelSpacing = spacing;
  m.PixelSpacingSource = "sidecar";
}

/// The distances, the positioner's angles and the names of the view and the modality.
void ReadSidecarAcquisition(const Json& root, AngiogramMetadata& m)
{
  if (root.contains("source_to_detector_mm"))
  {
    m.SourceToDetector = ReadPositive(root["source_to_detector_mm"], "source_to_detector_mm", "mm");
  }
  if (root.contains("source_to_patient_mm"))
  {
    m.SourceToPatient = ReadPositive(root["source_to_patient_mm"], "source_to_patient_mm", "mm");
  }
  if (root.contains("primary_angle_deg"))
  {
    m.PrimaryAngle = ReadAngle(root["primary_angle_deg"], "primary_angle_deg");
  }
  if (root.contains("secondary_angle_deg"))
  {
    m.SecondaryAngle = ReadAngle(root["secondary_angle_deg"], "secondary_angle_deg");
  }
  if (root.contains("view_name"))
  {
    m.ViewName = ReadText(root["view_name"], "view_name");
  }
  if (root.contains("modality"))
  {
    m.Modality = ReadText(root["modality"], "modality");
  }
}

/// The image size the metadata belongs to, and the projection matrix (normalised).
void ReadSidecarImage(const Json& root, AngiogramMetadata& m, std::vector<std::string>& warnings)
{
  if (root.contains("image_size_px"))
  {
    const Json& v = root["image_size_px"];
    if (!v.is_array() || v.size() != 2 || !v[0].is_number_integer() || !v[1].is_number_integer() ||
        v[0].get<long long>() < 1 || v[1].get<long long>() < 1 || v[0].get<long long>() > 1 << 20 ||
        v[1].get<long long>() > 1 << 20)
    {
      throw std::runtime_error("'image_size_px' must be [columns, rows], two positive integers");
    }
    m.ImageSize = std::array<int, 2>{ v[0].get<int>(), v[1].get<int>() };
  }
  if (root.contains("projection_matrix"))
  {
    m.ProjectionMatrix = ReadProjection(root["projection_matrix"], warnings);
  }
}
} // namespace

bool ParseDicomDecimals(const std::string& text, std::vector<double>& values)
{
  values.clear();
  if (!text.empty() && text.back() == '\\')
  {
    return false; // an empty last value
  }
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, '\\'))
  {
    const auto first = item.find_first_not_of(" \t\r\n");
    const auto last = item.find_last_not_of(std::string(" \t\r\n\0", 5));
    if (first == std::string::npos)
    {
      return false;
    }
    item = item.substr(first, last - first + 1);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(item.c_str(), &end);
    if (end != item.c_str() + item.size() || errno == ERANGE || !std::isfinite(v))
    {
      return false;
    }
    values.push_back(v);
  }
  return !values.empty();
}

AngiogramMetadataResult ParseAngiogramSidecar(const std::string& text, const std::string& name)
{
  AngiogramMetadataResult result;
  AngiogramMetadata& m = result.Metadata;
  Json root;
  if (!ParseSidecarJson(text, name, root, result.Error))
  {
    result.Ok = false;
    return result;
  }
  try
  {
    CheckSidecarKeys(root, name, result.Warnings);
    ReadSidecarSpacing(root, m);
    ReadSidecarAcquisition(root, m);
    ReadSidecarImage(root, m, result.Warnings);
  }
  catch (const std::exception& e)
  {
    result.Ok = false;
    result.Error = Quote(name) + ": " + e.what();
    return result;
  }
  if (m.SourceToDetector && m.SourceToPatient && *m.SourceToPatient >= *m.SourceToDetector)
  {
    result.Warnings.push_back(Quote(name) + ": the source-to-patient distance (" +
                              Number(*m.SourceToPatient) +
                              " mm) is not shorter than the source-to-detector distance (" +
                              Number(*m.SourceToDetector) + " mm)");
  }
  m.Source = "sidecar";
  return result;
}

AngiogramMetadataResult ReadAngiogramSidecar(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    AngiogramMetadataResult result;
    result.Ok = false;
    result.Error = "cannot open the sidecar " + Quote(path);
    return result;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return ParseAngiogramSidecar(text.str(), path);
}

std::vector<std::string> AngiogramSidecarCandidates(const std::string& imagePath)
{
  std::vector<std::string> candidates{ imagePath + ".json" };
  const std::size_t slash = imagePath.find_last_of('/');
  const std::size_t dot = imagePath.find_last_of('.');
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash + 1))
  {
    candidates.push_back(imagePath.substr(0, dot) + ".json");
  }
  return candidates;
}

AngiogramMetadataResult AngiogramMetadataFromDicom(const DicomAngiogramTags& tags,
                                                   const std::string& name)
{
  AngiogramMetadataResult result;
  AngiogramMetadata& m = result.Metadata;
  m.Source = "DICOM";
  std::vector<double> v;
  const auto invalid = [&](const char* field, const std::string& message)
  { result.InvalidFields.emplace_back(field, Quote(name) + ": " + message); };

  // Detector-plane spacing first; Pixel Spacing may be calibrated to the patient.
  if (!tags.ImagerPixelSpacing.empty())
  {
    if (auto error = DicomPositive(tags.ImagerPixelSpacing, 2, "ImagerPixelSpacing (0018,1164)", v))
    {
      invalid("pixel_spacing_mm", *error);
    }
    else
    {
      m.PixelSpacing = std::array<double, 2>{ v[1], v[0] };
      m.PixelSpacingSource = "ImagerPixelSpacing";
    }
  }
  else if (!tags.PixelSpacing.empty())
  {
    if (auto error = DicomPositive(tags.PixelSpacing, 2, "PixelSpacing (0028,0030)", v))
    {
      invalid("pixel_spacing_mm", *error);
    }
    else
    {
      m.PixelSpacing = std::array<double, 2>{ v[1], v[0] };
      m.PixelSpacingSource = "PixelSpacing";
    }
  }
  if (!tags.SourceToDetector.empty())
  {
    if (auto error =
          DicomPositive(tags.SourceToDetector, 1, "DistanceSourceToDetector (0018,1110)", v))
    {
      invalid("source_to_detector_mm", *error);
    }
    else
    {
      m.SourceToDetector = v[0];
    }
  }
  if (!tags.SourceToPatient.empty())
  {
    if (auto error =
          DicomPositive(tags.SourceToPatient, 1, "DistanceSourceToPatient (0018,1111)", v))
    {
      invalid("source_to_patient_mm", *error);
    }
    else
    {
      m.SourceToPatient = v[0];
    }
  }
  const auto angle =
    [&](const std::string& text, const char* tag, const char* field, std::optional<double>& out)
  {
    if (text.empty())
    {
      return;
    }
    if (!ParseDicomDecimals(text, v) || v.size() != 1 || std::abs(v[0]) > 360)
    {
      invalid(field, std::string(tag) + " is '" + text + "'; it must be one angle in degrees");
    }
    else
    {
      out = v[0];
    }
  };
  angle(tags.PrimaryAngle, "PositionerPrimaryAngle (0018,1510)", "primary_angle_deg",
        m.PrimaryAngle);
  angle(tags.SecondaryAngle, "PositionerSecondaryAngle (0018,1511)", "secondary_angle_deg",
        m.SecondaryAngle);
  if (!tags.Modality.empty())
  {
    m.Modality = tags.Modality;
  }
  if (!tags.ViewPosition.empty())
  {
    m.ViewName = tags.ViewPosition;
  }
  return result;
}

AngiogramMetadataResult CombineAngiogramMetadata(const AngiogramMetadataResult& header,
                                                 const AngiogramMetadataResult* sidecar)
{
  AngiogramMetadataResult result;
  result.Warnings = header.Warnings;
  if (sidecar)
  {
    result.Warnings.insert(result.Warnings.end(), sidecar->Warnings.begin(),
                           sidecar->Warnings.end());
  }
  if (!header.Ok || (sidecar && !sidecar->Ok))
  {
    result.Ok = false;
    result.Error = !header.Ok ? header.Error : sidecar->Error;
    return result;
  }
  const AngiogramMetadata* s = sidecar ? &sidecar->Metadata : nullptr;
  for (const auto& [field, message] : header.InvalidFields)
  {
    const bool replaced = s &&
      ((field == "pixel_spacing_mm" && s->PixelSpacing) ||
       (field == "source_to_detector_mm" && s->SourceToDetector) ||
       (field == "source_to_patient_mm" && s->SourceToPatient) ||
       (field == "primary_angle_deg" && s->PrimaryAngle) ||
       (field == "secondary_angle_deg" && s->SecondaryAngle));
    if (!replaced)
    {
      result.Ok = false;
      result.Error = message + "; correct the header or give \"" + field + "\" in a JSON sidecar";
      return result;
    }
    result.Warnings.push_back(message + "; the sidecar's \"" + field + "\" is used instead");
  }
  AngiogramMetadata& m = result.Metadata;
  m = header.Metadata;
  if (s)
  {
    if (s->PixelSpacing)
    {
      m.PixelSpacing = s->PixelSpacing;
      m.PixelSpacingSource = s->PixelSpacingSource;
    }
    const auto take = [](auto& into, const auto& from)
    {
      if (from)
      {
        into = from;
      }
    };
    take(m.SourceToDetector, s->SourceToDetector);
    take(m.SourceToPatient, s->SourceToPatient);
    take(m.PrimaryAngle, s->PrimaryAngle);
    take(m.SecondaryAngle, s->SecondaryAngle);
    take(m.Modality, s->Modality);
    take(m.ViewName, s->ViewName);
    take(m.ImageSize, s->ImageSize);
    take(m.ProjectionMatrix, s->ProjectionMatrix);
  }
  const bool fromHeader = !header.Metadata.Source.empty() && header.Metadata.Source != "none";
  m.Source = fromHeader ? (s ? "DICOM+sidecar" : header.Metadata.Source) : (s ? "sidecar" : "none");
  return result;
}

std::string WriteAngiogramSidecar(const AngiogramMetadata& m)
{
  Json root = Json::object();
  root["format"] = SidecarFormat;
  root["version"] = SidecarVersion;
  if (m.PixelSpacing)
  {
    root["pixel_spacing_mm"] = { (*m.PixelSpacing)[0], (*m.PixelSpacing)[1] };
  }
  if (m.SourceToDetector)
  {
    root["source_to_detector_mm"] = *m.SourceToDetector;
  }
  if (m.SourceToPatient)
  {
    root["source_to_patient_mm"] = *m.SourceToPatient;
  }
  if (m.PrimaryAngle)
  {
    root["primary_angle_deg"] = *m.PrimaryAngle;
  }
  if (m.SecondaryAngle)
  {
    root["secondary_angle_deg"] = *m.SecondaryAngle;
  }
  if (m.ViewName)
  {
    root["view_name"] = *m.ViewName;
  }
  if (m.Modality)
  {
    root["modality"] = *m.Modality;
  }
  if (m.ImageSize)
  {
    root["image_size_px"] = { (*m.ImageSize)[0], (*m.ImageSize)[1] };
  }
  if (m.ProjectionMatrix)
  {
    root["projection_matrix"] = *m.ProjectionMatrix;
  }
  return root.dump(2) + "\n";
}
} // namespace af
