/**
 * @file afDicomWeb.h
 * @brief DICOMweb payloads, free of any HTTP library: QIDO-RS answers (the DICOM JSON model,
 * PS3.18 F.2) to series records, and a streaming reader of WADO-RS's multipart/related answer
 * (RFC 2046) that hands over one DICOM instance at a time.
 *
 * @warning Parts are held in memory one at a time, each up to MaxPartBytes; a larger part is an
 * error, not an allocation.
 */
#pragma once

#include "afArchiveQuery.h"

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace af
{
/// Studies from a QIDO-RS /studies answer: patient and study fields of each record.
bool ParseQidoStudies(const std::string& json, std::vector<ArchiveSeries>& studies,
                      std::string& error);

/// Series from a QIDO-RS /studies/{uid}/series answer; each record starts as a copy of study.
bool ParseQidoSeries(const std::string& json, const ArchiveSeries& study,
                     std::vector<ArchiveSeries>& series, std::string& error);

/// The boundary parameter of a multipart Content-Type header value (quoted or not).
bool MultipartBoundary(const std::string& contentType, std::string& boundary, std::string& error);

/// Splits a multipart/related body fed in arbitrary chunks into its parts' bodies.
class MultipartReader
{
public:
  /// Called with each complete part's body; return false to stop (the reader then fails).
  using PartHandler = std::function<bool(const std::string& body)>;

  MultipartReader(std::string boundary, PartHandler handler,
                  std::size_t maxPartBytes = std::size_t(1) << 30);

  /// Feed the next bytes. False on a malformed stream or when the handler stopped it.
  bool Feed(const char* data, std::size_t size);

  /// True once the closing delimiter has been seen.
  bool Finished() const { return this->State == Phase::Done; }
  std::size_t PartCount() const { return this->Parts; }
  const std::string& Error() const { return this->ErrorText; }

private:
  enum class Phase
  {
    Preamble,
    Headers,
    Body,
    AfterDelimiter,
    Done,
    Failed
  };
  /// What one step of the stream did: moved to the next phase, waits for more bytes, or ended it
  /// (the closing delimiter, or a failure).
  enum class Step
  {
    Progress,
    Wait,
    Finished,
    Failed
  };
  bool Fail(const std::string& message);
  Step FailStep(const std::string& message);
  Step Preamble();
  Step AfterDelimiter();
  Step Headers();
  Step Body();

  std::string Delimiter; ///< "--" + boundary
  PartHandler Handler;
  std::size_t MaxPartBytes;
  std::string Buffer;
  std::size_t Searched = 0; ///< bytes of Buffer already known not to start a delimiter
  Phase State = Phase::Preamble;
  std::size_t Parts = 0;
  std::string ErrorText;
};
} // namespace af
