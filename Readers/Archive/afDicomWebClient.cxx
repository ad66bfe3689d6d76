// The DICOMweb transport (libcurl): QIDO-RS searches and WADO-RS retrieval of one series as a
// multipart/related stream, each part checked by DCMTK before it is kept.
#include "afArchiveClient.h"

#include "afDicomWeb.h"

#include <curl/curl.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>

namespace af
{
namespace
{
using detail::Clock;

void InitCurlOnce()
{
  static std::once_flag once;
  std::call_once(once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
}

struct Exchange
{
  std::string ContentType;
  std::string Body; ///< the whole answer (searches) when Sink is not set
  std::function<bool(const char*, std::size_t)> Sink; ///< streaming (retrieval)
  std::function<bool(std::uint64_t)> Progress;
  std::uint64_t Bytes = 0;
  long Status = 0;
  bool Stopped = false;
  CURL* Curl = nullptr;
};

std::size_t OnHeader(char* data, std::size_t size, std::size_t count, void* user)
{
  Exchange& x = *static_cast<Exchange*>(user);
  const std::string line(data, size * count);
  const std::string key = "content-type:";
  if (line.size() > key.size())
  {
    std::string head = line.substr(0, key.size());
    for (char& c : head)
    {
      c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    if (head == key)
    {
      std::string value = line.substr(key.size());
      const std::size_t b = value.find_first_not_of(" \t"), e = value.find_last_not_of(" \t\r\n");
      x.ContentType = b == std::string::npos ? std::string() : value.substr(b, e - b + 1);
    }
  }
  return size * count;
}

std::size_t OnBody(char* data, std::size_t size, std::size_t count, void* user)
{
  Exchange& x = *static_cast<Exchange*>(user);
  const std::size_t n = size * count;
  x.Bytes += n;
  if (!x.Sink)
  {
    if (x.Body.size() + n > (std::size_t(64) << 20))
    {
      x.Stopped = true; // a search answer larger than 64 MB is not a search answer
      return 0;
    }
    x.Body.append(data, n);
    return n;
  }
  curl_easy_getinfo(x.Curl, CURLINFO_RESPONSE_CODE, &x.Status);
  if (x.Status != 200 && x.Status != 206)
  {
    x.Body.append(data, std::min<std::size_t>(n, 4096));
    return n; // keep the error text; the status is reported
  }
  if (!x.Sink(data, n))
  {
    x.Stopped = true;
    return 0;
  }
  return n;
}

int OnProgress(void* user, curl_off_t, curl_off_t, curl_off_t, curl_off_t)
{
  Exchange& x = *static_cast<Exchange*>(user);
  if (x.Progress && !x.Progress(x.Bytes))
  {
    x.Stopped = true;
    return 1;
  }
  return 0;
}

/// One GET. Returns "" or what went wrong, phrased for the user.
std::string Get(const ArchiveEndpoint& e, const std::string& url, const char* accept, Exchange& x,
                bool streaming)
{
  InitCurlOnce();
  CURL* curl = curl_easy_init();
  if (!curl)
  {
    return "cannot start libcurl";
  }
  x.Curl = curl;
  curl_slist* headers = curl_slist_append(nullptr, (std::string("Accept: ") + accept).c_str());
  const long timeoutMs = static_cast<long>(std::max(1.0, e.TimeoutSeconds) * 1000.0);
  curl_easy_setopt(curl, CURLOPT_URL, url.c_str());
  curl_easy_setopt(curl, CURLOPT_HTTPHEADER, headers);
  curl_easy_setopt(curl, CURLOPT_PROTOCOLS_STR, "http,https");
  curl_easy_setopt(curl, CURLOPT_NOSIGNAL, 1L);
  curl_easy_setopt(curl, CURLOPT_CONNECTTIMEOUT_MS, timeoutMs);
  // A transfer may take long; silence may not: less than 1 byte/s for Timeout seconds fails.
  curl_easy_setopt(curl, CURLOPT_LOW_SPEED_LIMIT, 1L);
  curl_easy_setopt(curl, CURLOPT_LOW_SPEED_TIME, std::max(1L, timeoutMs / 1000));
  if (!streaming)
  {
    curl_easy_setopt(curl, CURLOPT_TIMEOUT_MS, 4 * timeoutMs);
  }
  curl_easy_setopt(curl, CURLOPT_HEADERFUNCTION, OnHeader);
  curl_easy_setopt(curl, CURLOPT_HEADERDATA, &x);
  curl_easy_setopt(curl, CURLOPT_WRITEFUNCTION, OnBody);
  curl_easy_setopt(curl, CURLOPT_WRITEDATA, &x);
  curl_easy_setopt(curl, CURLOPT_XFERINFOFUNCTION, OnProgress);
  curl_easy_setopt(curl, CURLOPT_XFERINFODATA, &x);
  curl_easy_setopt(curl, CURLOPT_NOPROGRESS, 0L);
  const CURLcode code = curl_easy_perform(curl);
  curl_easy_getinfo(curl, CURLINFO_RESPONSE_CODE, &x.Status);
  curl_slist_free_all(headers);
  curl_easy_cleanup(curl);
  x.Curl = nullptr;
  if (x.Stopped)
  {
    return std::string(); // the caller knows why it stopped
  }
  switch (code)
  {
    case CURLE_OK:
      break;
    case CURLE_COULDNT_CONNECT:
    case CURLE_COULDNT_RESOLVE_HOST:
      return "the DICOMweb server is unreachable at " + url + " (" + curl_easy_strerror(code) +
        "); check DICOMwebURL and that the server runs";
    case CURLE_OPERATION_TIMEDOUT:
    {
      char seconds[32];
      std::snprintf(seconds, sizeof seconds, "%g", e.TimeoutSeconds);
      return "the DICOMweb server at " + url + " did not answer within " + seconds +
        " s (Timeout); check DICOMwebURL and the server, or raise Timeout";
    }
    case CURLE_UNSUPPORTED_PROTOCOL:
    case CURLE_URL_MALFORMAT:
      return "'" + url + "' is not an http:// or https:// URL; set DICOMwebURL";
    default:
      return "the transfer from " + url + " broke off (" + curl_easy_strerror(code) +
        "); nothing was kept; retrieve again when the server is back";
  }
  if (x.Status == 401 || x.Status == 403)
  {
    return "the DICOMweb server refused access to " + url + " (HTTP " + std::to_string(x.Status) +
      "); this source sends no credentials: allow anonymous access or use DIMSE";
  }
  if (x.Status == 404)
  {
    return "no DICOMweb service at " + url +
      " (HTTP 404); check DICOMwebURL (for Orthanc it "
      "ends in /dicom-web)";
  }
  if (x.Status != 200 && x.Status != 204 && x.Status != 206)
  {
    return "the DICOMweb server answered HTTP " + std::to_string(x.Status) + " to " + url +
      (x.Body.empty() ? std::string() : ": " + x.Body.substr(0, 200));
  }
  return std::string();
}
} // namespace

namespace detail
{
ArchiveResult WebEcho(const ArchiveEndpoint& e, std::string& status)
{
  const auto start = Clock::now();
  ArchiveResult result;
  Exchange x;
  // A search that cannot match: the cheapest question every QIDO-RS server answers.
  result.Error =
    Get(e, QidoStudiesUrl(e.Url, ArchiveQuery{}) + "&limit=1", "application/dicom+json", x, false);
  Finish(result, start);
  if (result.Ok)
  {
    status = Answered("DICOMweb server at " + e.Url, "QIDO-RS", result.Seconds);
  }
  return result;
}

ArchiveResult WebFind(const ArchiveEndpoint& e, const ArchiveQuery& q,
                      std::vector<ArchiveSeries>& patients, std::vector<ArchiveSeries>& studies,
                      std::vector<ArchiveSeries>& series, int maxStudies)
{
  const auto start = Clock::now();
  ArchiveResult result;
  patients.clear();
  studies.clear();
  series.clear();
  Exchange x;
  result.Error = Get(e, QidoStudiesUrl(e.Url, q), "application/dicom+json", x, false);
  if (result.Error.empty() && !ParseQidoStudies(x.Body, studies, result.Error))
  {
    studies.clear();
  }
  if (static_cast<int>(studies.size()) > maxStudies)
  {
    studies.resize(maxStudies);
  }
  // QIDO-RS has no patient level: the patients are those of the matching studies.
  for (const ArchiveSeries& s : studies)
  {
    bool known = false;
    for (const ArchiveSeries& p : patients)
    {
      known = known || (p.PatientID == s.PatientID && p.PatientName == s.PatientName);
    }
    if (!known)
    {
      patients.push_back(s);
    }
  }
  for (std::size_t i = 0; result.Error.empty() && i < studies.size(); ++i)
  {
    Exchange y;
    std::vector<ArchiveSeries> found;
    result.Error = Get(e, QidoSeriesUrl(e.Url, studies[i].StudyInstanceUID, q),
                       "application/dicom+json", y, false);
    if (result.Error.empty() && ParseQidoSeries(y.Body, studies[i], found, result.Error))
    {
      for (const ArchiveSeries& s : found)
      {
        if (q.Modality.empty() || s.Modality == q.Modality)
        {
          series.push_back(s);
        }
      }
    }
  }
  Finish(result, start);
  return result;
}

ArchiveResult WebRetrieve(const ArchiveEndpoint& e, const ArchiveSeries& wanted,
                          SeriesStaging& staging, const RetrieveProgress& progress)
{
  namespace fs = std::filesystem;
  const auto start = Clock::now();
  ArchiveResult result;
  std::string modality, partError;
  bool canceled = false;
  const std::string incoming = (fs::path(staging.Folder()) / "incoming.part").string();
  std::unique_ptr<MultipartReader> parts;
  Exchange x;
  const auto report = [&](std::uint64_t bytes)
  {
    if (progress &&
        !progress(static_cast<int>(staging.Instances().size()), wanted.NumberOfInstances, bytes))
    {
      canceled = true;
    }
    return !canceled;
  };
  x.Progress = report;
  x.Sink = [&](const char* data, std::size_t size)
  {
    if (!parts)
    {
      std::string boundary;
      if (!MultipartBoundary(x.ContentType, boundary, partError))
      {
        return false;
      }
      parts.reset(new MultipartReader(
        boundary,
        [&](const std::string& body)
        {
          {
            std::ofstream out(incoming, std::ios::binary);
            out.write(body.data(), static_cast<std::streamsize>(body.size()));
            if (!out.flush())
            {
              partError = "cannot write into the cache folder '" + staging.Folder() + "'";
              return false;
            }
          }
          return AdoptInstanceFile(incoming, wanted, staging, modality, partError) &&
            report(x.Bytes);
        }));
    }
    if (!parts->Feed(data, size))
    {
      if (partError.empty() && !canceled)
      {
        partError = "the server's multipart answer is malformed: " + parts->Error();
      }
      return false;
    }
    return true;
  };
  result.Error = Get(e, WadoSeriesUrl(e.Url, wanted.StudyInstanceUID, wanted.SeriesInstanceUID),
                     "multipart/related; type=\"application/dicom\"; transfer-syntax=*", x, true);
  if (canceled)
  {
    result.Canceled = true;
    result.Error = "retrieval canceled";
  }
  else if (!partError.empty())
  {
    result.Error = partError;
  }
  else if (result.Error.empty() && (!parts || !parts->Finished()))
  {
    result.Error = "the transfer from " + e.Url + " ended after " +
      std::to_string(staging.Instances().size()) +
      " instances without the multipart end; nothing was kept; retrieve again";
  }
  result.Bytes = x.Bytes;
  result.Modality = modality;
  Finish(result, start);
  return result;
}
} // namespace detail
} // namespace af
