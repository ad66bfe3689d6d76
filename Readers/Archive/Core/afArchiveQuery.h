/**
 * @file afArchiveQuery.h
 * @brief What a user asks a DICOM archive, checked before anything goes on the wire: AE titles,
 * UIDs, dates and date ranges, wildcard matching keys, and the QIDO-RS URLs of a query.
 *
 * Matching follows DICOM PS3.4 C.2.2.2: "*" matches any run of characters and "?" one character
 * (wildcard matching, for PatientName and the other string keys); a date range is "FROM-TO",
 * "FROM-" or "-TO" in YYYYMMDD (range matching). Empty keys match everything (universal
 * matching). Both transports (DIMSE C-FIND and QIDO-RS) send the same keys.
 *
 * @warning A backslash (DICOM's value separator, list matching) is refused in every key: one key
 * is one value here.
 */
#pragma once

#include <string>
#include <vector>

namespace af
{
/// The matching keys of one archive query; empty means "any".
struct ArchiveQuery
{
  std::string PatientID;        ///< (0010,0020), wildcards allowed
  std::string PatientName;      ///< (0010,0010), wildcards allowed ("DOE^J*")
  std::string StudyDateFrom;    ///< YYYYMMDD or YYYY-MM-DD; empty: no lower bound
  std::string StudyDateTo;      ///< YYYYMMDD or YYYY-MM-DD; empty: no upper bound
  std::string AccessionNumber;  ///< (0008,0050), wildcards allowed
  std::string Modality;         ///< (0008,0060) of the series, "CT", "MR", "XA"...; no wildcards
  std::string StudyInstanceUID; ///< restrict to one study; empty: every matching study
};

/// One series found, with its study and patient (both transports fill the same fields).
struct ArchiveSeries
{
  std::string PatientID, PatientName, PatientBirthDate;
  std::string StudyInstanceUID, StudyDate, StudyDescription, AccessionNumber;
  std::string SeriesInstanceUID, SeriesNumber, Modality, SeriesDescription;
  int NumberOfInstances = -1; ///< from the server; -1 when it did not say
};

/// An application entity title: 1 to 16 characters of printable ASCII, no backslash, not only
/// spaces (PS3.5 AE value representation). Leading and trailing spaces are not significant.
bool CheckAETitle(const std::string& title, const char* what, std::string& error);

/// A UID: 1 to 64 characters, digits and dots, no empty component, no leading zero in a
/// component (PS3.5 9.1). Every UID that names a folder in the cache passes this first.
bool IsValidUid(const std::string& uid);

/// A date as YYYYMMDD (a valid calendar date), from YYYYMMDD or YYYY-MM-DD. Empty stays empty.
bool NormalizeDicomDate(const std::string& text, std::string& date, std::string& error);

/// The DICOM range-matching value for [from, to]: "FROM-TO", "FROM-", "-TO", "FROM" when both
/// are the same day, or "" for no bound. Refuses a range whose end is before its start.
bool BuildDateRange(const std::string& from, const std::string& to, std::string& range,
                    std::string& error);

/// A matching key for a string attribute: at most 64 characters (PN and LO maximum), printable
/// characters, no backslash. "*" and "?" are wildcards.
bool CheckMatchingKey(const std::string& value, const char* what, bool allowWildcards,
                      std::string& error);

/// Every key of a query checked at once; the first problem is named in error.
bool CheckArchiveQuery(const ArchiveQuery& query, std::string& error);

/// DICOM wildcard matching of value against pattern ("*" any run, "?" one character), exact
/// otherwise; an empty pattern or "*" matches everything. For checking a server's answers.
bool MatchesWildcard(const std::string& pattern, const std::string& value);

/// Percent-encoding of one URL query value or path segment (RFC 3986 unreserved kept).
std::string UrlEncode(const std::string& text);

/// A QIDO-RS matching value in a URL: as UrlEncode, but the wildcards "*" and "?" and the person
/// name separator "^" are sent as they are (legal in a query, as the standard's examples write
/// them), because a server that does not decode them (Orthanc 1.10's DICOMweb plugin) would
/// otherwise match "%2A" literally.
std::string QidoValueEncode(const std::string& text);

/// The QIDO-RS URL that searches the studies of a query: base + "/studies?" with the keys.
std::string QidoStudiesUrl(const std::string& base, const ArchiveQuery& query);

/// The QIDO-RS URL that lists the series of one study matching the query's Modality.
std::string QidoSeriesUrl(const std::string& base, const std::string& studyUid,
                          const ArchiveQuery& query);

/// The WADO-RS URL that retrieves every instance of one series.
std::string WadoSeriesUrl(const std::string& base, const std::string& studyUid,
                          const std::string& seriesUid);

/// One line that names a series for a list widget: "CT  #2  head 1mm  (120 images)  DOE^JOHN
/// 20240105".
std::string DescribeSeries(const ArchiveSeries& series);
} // namespace af
