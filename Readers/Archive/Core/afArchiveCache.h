/**
 * @file afArchiveCache.h
 * @brief The local cache of retrieved series: one folder per series, filled in a staging folder
 * and renamed into place only after the series passed the readers' checks, with a completion
 * marker that lists every instance.
 *
 * Layout: CACHE/<StudyInstanceUID>/<SeriesInstanceUID>/ holds the instances (<SOPInstanceUID>.dcm)
 * and ".angiofusion-series.json" (the marker). A retrieval writes into
 * CACHE/<StudyInstanceUID>/.staging-<SeriesInstanceUID>-<random>/ and is renamed into place in one
 * step, so a series that was interrupted, refused or failed its checks never appears as
 * complete: a folder without its marker, or whose marker names a missing or shorter file, is not
 * a cached series and is retrieved again.
 *
 * @warning Every UID that names a folder must pass af::IsValidUid (digits and dots), so that a
 * server cannot steer a path out of the cache.
 */
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace af
{
/// The name of the completion marker in a series folder.
extern const char* const SeriesMarkerName;

/// One stored instance of a cached series.
struct CachedInstance
{
  std::string FileName; ///< inside the series folder
  std::string SopInstanceUID;
  int InstanceNumber = 0; ///< (0020,0013), 0 when absent
  std::uint64_t Bytes = 0;
};

/// A complete series in the cache.
struct CachedSeries
{
  std::string Folder; ///< absolute path of the series folder
  std::string StudyInstanceUID, SeriesInstanceUID, Modality;
  std::vector<CachedInstance> Instances; ///< in InstanceNumber order
};

/// CACHE/<study>/<series>; empty (and error set) when a UID is not valid.
std::string SeriesCacheFolder(const std::string& cacheRoot, const std::string& studyUid,
                              const std::string& seriesUid, std::string& error);

/// True when the series is complete in the cache: its marker parses, names this series, and
/// every file it lists exists with its recorded size. Fills series.
bool FindCachedSeries(const std::string& cacheRoot, const std::string& studyUid,
                      const std::string& seriesUid, CachedSeries& series);

/// A staging folder for one retrieval. Removed with everything in it unless Commit succeeded.
class SeriesStaging
{
public:
  SeriesStaging() = default;
  ~SeriesStaging();
  SeriesStaging(const SeriesStaging&) = delete;
  SeriesStaging& operator=(const SeriesStaging&) = delete;

  /// Create the cache folders and an empty staging folder for this series.
  bool Begin(const std::string& cacheRoot, const std::string& studyUid,
             const std::string& seriesUid, std::string& error);

  const std::string& Folder() const { return this->StagingFolder; }

  /// The path an instance is written to; empty when its UID is not valid.
  std::string InstancePath(const std::string& sopInstanceUid) const;

  /// Record an instance written to InstancePath (its size is taken from the file).
  bool AddInstance(const std::string& sopInstanceUid, int instanceNumber, std::string& error);

  const std::vector<CachedInstance>& Instances() const { return this->Stored; }

  /// Write the marker and rename the staging folder into place (replacing an incomplete one).
  bool Commit(const std::string& modality, CachedSeries& series, std::string& error);

  /// Remove the staging folder now (also done by the destructor).
  void Discard();

private:
  std::string Root, StudyUid, SeriesUid, StagingFolder;
  std::vector<CachedInstance> Stored;
  bool Committed = false;
};
} // namespace af
