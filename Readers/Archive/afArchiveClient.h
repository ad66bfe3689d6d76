/**
 * @file afArchiveClient.h
 * @brief The network side of the DICOM Archive source: C-ECHO, C-FIND and C-GET through DCMTK's
 * DcmSCU (afDimseClient.cxx), QIDO-RS and WADO-RS through libcurl (afDicomWebClient.cxx).
 *
 * Both transports fill the same af::ArchiveSeries records and store a retrieved series into an
 * af::SeriesStaging folder; every instance is parsed and checked (its study and series UIDs are
 * the ones asked for, its SOP Instance UID is a UID) before it is written there. Nothing here
 * knows VTK or ITK: the readers' own checks run afterwards, in vtkAFDICOMArchive.
 *
 * Retrieval is C-GET, not C-MOVE: C-GET brings the instances back over the association we
 * opened, so the client needs no storage SCP of its own, no listening port and no entry for its
 * host and port in the server's table of destinations (which C-MOVE needs, and which a hospital
 * firewall usually blocks in the server-to-workstation direction).
 *
 * @warning Errors name what to fix: the server is unreachable (host, port, server not running),
 * the association was rejected (AE titles), the server refused the query or the retrieval.
 */
#pragma once

#include "afArchiveCache.h"
#include "afArchiveQuery.h"

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace af
{
enum class ArchiveTransport
{
  Dimse = 0,   ///< DICOM upper layer: C-ECHO, C-FIND, C-GET
  DicomWeb = 1 ///< HTTP: QIDO-RS, WADO-RS
};

/// Where the archive is and how long to wait for it.
struct ArchiveEndpoint
{
  ArchiveTransport Transport = ArchiveTransport::Dimse;
  std::string Host = "127.0.0.1";
  int Port = 4242;
  std::string CalledAETitle = "ORTHANC";
  std::string CallingAETitle = "ANGIOFUSION";
  std::string Url;              ///< DICOMweb root, such as http://127.0.0.1:8042/dicom-web
  double TimeoutSeconds = 30.0; ///< connecting, and the longest silence while a series arrives
};

/// Progress while a series arrives: instances stored, instances expected (-1 unknown), bytes
/// received. Returning false cancels the retrieval.
using RetrieveProgress = std::function<bool(int stored, int expected, std::uint64_t bytes)>;

/// The outcome of one exchange.
struct ArchiveResult
{
  bool Ok = false;
  bool Canceled = false;
  std::string Error;       ///< what went wrong and what to fix
  double Seconds = 0.0;    ///< wall time of the exchange
  std::uint64_t Bytes = 0; ///< payload received
  std::string Modality;    ///< of the retrieved instances, as their files state it
};

/// C-ECHO (DIMSE) or a QIDO-RS request for no study (DICOMweb): is the server there, does it
/// accept us. status gets a line such as "ORTHANC at 127.0.0.1:4242 answered C-ECHO".
ArchiveResult EchoArchive(const ArchiveEndpoint& endpoint, std::string& status);

/// The patients, studies and series matching query (patient, study and series level C-FIND, or
/// QIDO-RS /studies then /studies/{uid}/series). At most maxStudies studies are expanded.
ArchiveResult FindArchiveSeries(const ArchiveEndpoint& endpoint, const ArchiveQuery& query,
                                std::vector<ArchiveSeries>& patients,
                                std::vector<ArchiveSeries>& studies,
                                std::vector<ArchiveSeries>& series, int maxStudies = 500);

/// Every instance of one series into staging (C-GET at series level, or WADO-RS).
ArchiveResult RetrieveArchiveSeries(const ArchiveEndpoint& endpoint, const ArchiveSeries& series,
                                    SeriesStaging& staging, const RetrieveProgress& progress);

namespace detail
{
using Clock = std::chrono::steady_clock;

/// Close a transport call begun at `start`: its duration, and success when no error was said.
inline void Finish(ArchiveResult& result, Clock::time_point start)
{
  result.Seconds = std::chrono::duration<double>(Clock::now() - start).count();
  result.Ok = result.Error.empty();
}

/// "<who> answered <service> in N ms", the status line of a successful echo.
inline std::string Answered(const std::string& who, const char* service, double seconds)
{
  return who + " answered " + service + " in " + std::to_string(static_cast<int>(seconds * 1000)) +
    " ms";
}

ArchiveResult DimseEcho(const ArchiveEndpoint&, std::string& status);
ArchiveResult DimseFind(const ArchiveEndpoint&, const ArchiveQuery&, std::vector<ArchiveSeries>&,
                        std::vector<ArchiveSeries>&, std::vector<ArchiveSeries>&, int);
ArchiveResult DimseRetrieve(const ArchiveEndpoint&, const ArchiveSeries&, SeriesStaging&,
                            const RetrieveProgress&);
ArchiveResult WebEcho(const ArchiveEndpoint&, std::string& status);
ArchiveResult WebFind(const ArchiveEndpoint&, const ArchiveQuery&, std::vector<ArchiveSeries>&,
                      std::vector<ArchiveSeries>&, std::vector<ArchiveSeries>&, int);
ArchiveResult WebRetrieve(const ArchiveEndpoint&, const ArchiveSeries&, SeriesStaging&,
                          const RetrieveProgress&);

/// Parse a stored instance file (DCMTK), check it belongs to series, and keep it in staging
/// under its SOP Instance UID. The file is removed when it does not pass.
bool AdoptInstanceFile(const std::string& path, const ArchiveSeries& series, SeriesStaging& staging,
                       std::string& modality, std::string& error);
} // namespace detail
} // namespace af
