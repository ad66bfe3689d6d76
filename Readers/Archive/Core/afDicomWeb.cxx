#include "afDicomWeb.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace af
{
namespace
{
using Json = nlohmann::json;

// The first value of a DICOM JSON attribute as text: strings as they are, numbers without a
// fraction as integers, person names by their alphabetic group.
std::string FirstValue(const Json& record, const char* tag)
{
  const auto it = record.find(tag);
  if (it == record.end() || !it->is_object())
  {
    return std::string();
  }
  const auto value = it->find("Value");
  if (value == it->end() || !value->is_array() || value->empty())
  {
    return std::string();
  }
  const Json& v = value->front();
  if (v.is_string())
  {
    return v.get<std::string>();
  }
  if (v.is_number_integer())
  {
    return std::to_string(v.get<long long>());
  }
  if (v.is_number())
  {
    const double d = v.get<double>();
    return d == std::floor(d) && std::abs(d) < 1e15 ? std::to_string(static_cast<long long>(d))
                                                    : std::to_string(d);
  }
  if (v.is_object())
  {
    const auto name = v.find("Alphabetic");
    return name != v.end() && name->is_string() ? name->get<std::string>() : std::string();
  }
  return std::string();
}

bool ParseRecords(const std::string& text, Json& records, std::string& error)
{
  // A search that matched nothing may answer 204 with an empty body.
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
  {
    records = Json::array();
    return true;
  }
  records = Json::parse(text, nullptr, false);
  if (records.is_discarded() || !records.is_array())
  {
    error = "the DICOMweb server's search answer is not a DICOM JSON array; check the URL "
            "(it should end in the DICOMweb root, such as /dicom-web)";
    return false;
  }
  return true;
}
} // namespace

bool ParseQidoStudies(const std::string& json, std::vector<ArchiveSeries>& studies,
                      std::string& error)
{
  Json records;
  if (!ParseRecords(json, records, error))
  {
    return false;
  }
  studies.clear();
  for (const Json& r : records)
  {
    if (!r.is_object())
    {
      continue;
    }
    ArchiveSeries s;
    s.PatientID = FirstValue(r, "00100020");
    s.PatientName = FirstValue(r, "00100010");
    s.PatientBirthDate = FirstValue(r, "00100030");
    s.StudyInstanceUID = FirstValue(r, "0020000D");
    s.StudyDate = FirstValue(r, "00080020");
    s.StudyDescription = FirstValue(r, "00081030");
    s.AccessionNumber = FirstValue(r, "00080050");
    if (IsValidUid(s.StudyInstanceUID))
    {
      studies.push_back(s);
    }
  }
  return true;
}

bool ParseQidoSeries(const std::string& json, const ArchiveSeries& study,
                     std::vector<ArchiveSeries>& series, std::string& error)
{
  Json records;
  if (!ParseRecords(json, records, error))
  {
    return false;
  }
  series.clear();
  for (const Json& r : records)
  {
    if (!r.is_object())
    {
      continue;
    }
    ArchiveSeries s = study;
    s.SeriesInstanceUID = FirstValue(r, "0020000E");
    s.SeriesNumber = FirstValue(r, "00200011");
    s.Modality = FirstValue(r, "00080060");
    s.SeriesDescription = FirstValue(r, "0008103E");
    const std::string count = FirstValue(r, "00201209");
    s.NumberOfInstances = -1;
    if (!count.empty() && count.find_first_not_of("0123456789") == std::string::npos &&
        count.size() < 9)
    {
      s.NumberOfInstances = std::stoi(count);
    }
    if (IsValidUid(s.SeriesInstanceUID))
    {
      series.push_back(s);
    }
  }
  return true;
}

bool MultipartBoundary(const std::string& contentType, std::string& boundary, std::string& error)
{
  std::string lower = contentType;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const std::size_t at = lower.find("boundary=");
  if (lower.rfind("multipart/", lower.find_first_not_of(' ')) == std::string::npos ||
      at == std::string::npos)
  {
    error = "the DICOMweb server answered '" + contentType +
      "' instead of multipart/related DICOM; is the URL its WADO-RS root?";
    return false;
  }
  std::size_t begin = at + 9, end;
  if (begin < contentType.size() && contentType[begin] == '"')
  {
    ++begin;
    end = contentType.find('"', begin);
  }
  else
  {
    end = contentType.find_first_of("; \t\r\n", begin);
  }
  boundary = contentType.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
  if (boundary.empty() || boundary.size() > 70)
  {
    error = "the multipart answer's boundary '" + boundary + "' is empty or too long";
    return false;
  }
  return true;
}

MultipartReader::MultipartReader(std::string boundary, PartHandler handler,
                                 std::size_t maxPartBytes)
  : Delimiter("--" + boundary)
  , Handler(std::move(handler))
  , MaxPartBytes(maxPartBytes)
{
}

bool MultipartReader::Fail(const std::string& message)
{
  this->State = Phase::Failed;
  this->ErrorText = message;
  this->Buffer.clear();
  return false;
}

bool MultipartReader::Feed(const char* data, std::size_t size)
{
  if (this->State == Phase::Failed)
  {
    return false;
  }
  if (this->State == Phase::Done)
  {
    return true; // an epilogue is ignored
  }
  this->Buffer.append(data, size);
  for (Step step = Step::Progress; step == Step::Progress;)
  {
    switch (this->State)
    {
      case Phase::Preamble:
        step = this->Preamble();
        break;
      case Phase::AfterDelimiter:
        step = this->AfterDelimiter();
        break;
      case Phase::Headers:
        step = this->Headers();
        break;
      case Phase::Body:
        step = this->Body();
        break;
      case Phase::Done:
      case Phase::Failed:
        step = Step::Wait;
        break;
    }
    if (step == Step::Failed)
    {
      return false;
    }
  }
  return true;
}

MultipartReader::Step MultipartReader::FailStep(const std::string& message)
{
  this->Fail(message);
  return Step::Failed;
}

/// Up to the first delimiter.
MultipartReader::Step MultipartReader::Preamble()
{
  const std::size_t at = this->Buffer.find(this->Delimiter);
  if (at != std::string::npos)
  {
    this->Buffer.erase(0, at + this->Delimiter.size());
    this->State = Phase::AfterDelimiter;
    return Step::Progress;
  }
  if (this->Buffer.size() > 65536)
  {
    return this->FailStep("no multipart boundary in the first 64 kB of the answer");
  }
  return Step::Wait;
}

/// The rest of a delimiter's line: "--" closes the stream, else the line must end blank.
MultipartReader::Step MultipartReader::AfterDelimiter()
{
  if (this->Buffer.size() >= 2 && this->Buffer.compare(0, 2, "--") == 0)
  {
    this->State = Phase::Done;
    this->Buffer.clear();
    return Step::Finished;
  }
  const std::size_t eol = this->Buffer.find("\r\n");
  if (eol != std::string::npos)
  {
    if (this->Buffer.find_first_not_of(" \t") < eol)
    {
      return this->FailStep("text after a multipart boundary");
    }
    this->Buffer.erase(0, eol + 2);
    this->State = Phase::Headers;
    return Step::Progress;
  }
  if (this->Buffer.size() > 1024)
  {
    return this->FailStep("a multipart boundary line does not end");
  }
  return Step::Wait;
}

/// A part's headers, up to the blank line (none at all: the blank line alone).
MultipartReader::Step MultipartReader::Headers()
{
  std::size_t skip = std::string::npos;
  if (this->Buffer.compare(0, 2, "\r\n") == 0)
  {
    skip = 2; // a part without headers
  }
  else
  {
    const std::size_t end = this->Buffer.find("\r\n\r\n");
    skip = end == std::string::npos ? std::string::npos : end + 4;
  }
  if (skip != std::string::npos)
  {
    this->Buffer.erase(0, skip);
    this->Searched = 0;
    this->State = Phase::Body;
    return Step::Progress;
  }
  if (this->Buffer.size() > 65536)
  {
    return this->FailStep("a multipart part's headers are longer than 64 kB");
  }
  return Step::Wait;
}

/// A part's body, up to the next delimiter, handed to the handler whole.
MultipartReader::Step MultipartReader::Body()
{
  const std::string marker = "\r\n" + this->Delimiter;
  const std::size_t at = this->Buffer.find(marker, this->Searched);
  if (at != std::string::npos)
  {
    ++this->Parts;
    if (!this->Handler(this->Buffer.substr(0, at)))
    {
      return this->FailStep("stopped");
    }
    this->Buffer.erase(0, at + marker.size());
    this->State = Phase::AfterDelimiter;
    return Step::Progress;
  }
  if (this->Buffer.size() > this->MaxPartBytes)
  {
    return this->FailStep("a part of the answer is larger than " +
                          std::to_string(this->MaxPartBytes >> 20) + " MB");
  }
  this->Searched =
    this->Buffer.size() >= marker.size() ? this->Buffer.size() - marker.size() + 1 : 0;
  return Step::Wait;
}
} // namespace af
