#include "afArchiveCache.h"

#include "afArchiveQuery.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>

namespace af
{
const char* const SeriesMarkerName = ".angiofusion-series.json";

namespace fs = std::filesystem;

namespace
{
std::string RandomSuffix()
{
  std::random_device device;
  std::mt19937_64 generator((static_cast<std::uint64_t>(device()) << 32) ^ device());
  static const char digits[] = "0123456789abcdefghijklmnopqrstuvwxyz";
  std::string s;
  for (int i = 0; i < 10; ++i)
  {
    s += digits[generator() % 36];
  }
  return s;
}
} // namespace

std::string SeriesCacheFolder(const std::string& cacheRoot, const std::string& studyUid,
                              const std::string& seriesUid, std::string& error)
{
  if (cacheRoot.empty())
  {
    error = "no cache folder; set CacheFolder to a folder the retrieved series may be kept in";
    return std::string();
  }
  if (!IsValidUid(studyUid) || !IsValidUid(seriesUid))
  {
    error = "'" + studyUid + "' / '" + seriesUid + "' is not a pair of valid UIDs";
    return std::string();
  }
  return (fs::absolute(fs::path(cacheRoot)) / studyUid / seriesUid).lexically_normal().string();
}

bool FindCachedSeries(const std::string& cacheRoot, const std::string& studyUid,
                      const std::string& seriesUid, CachedSeries& series)
{
  std::string error;
  const std::string folder = SeriesCacheFolder(cacheRoot, studyUid, seriesUid, error);
  if (folder.empty())
  {
    return false;
  }
  std::ifstream in(fs::path(folder) / SeriesMarkerName);
  if (!in)
  {
    return false;
  }
  const nlohmann::json marker = nlohmann::json::parse(in, nullptr, false);
  if (marker.is_discarded() || !marker.is_object() || marker.value("format", 0) != 1 ||
      marker.value("StudyInstanceUID", "") != studyUid ||
      marker.value("SeriesInstanceUID", "") != seriesUid || !marker.contains("Instances") ||
      !marker["Instances"].is_array() || marker["Instances"].empty())
  {
    return false;
  }
  CachedSeries found;
  found.Folder = folder;
  found.StudyInstanceUID = studyUid;
  found.SeriesInstanceUID = seriesUid;
  found.Modality = marker.value("Modality", "");
  for (const nlohmann::json& item : marker["Instances"])
  {
    if (!item.is_object())
    {
      return false;
    }
    CachedInstance instance;
    instance.SopInstanceUID = item.value("SOPInstanceUID", "");
    instance.FileName = item.value("File", "");
    instance.InstanceNumber = item.value("InstanceNumber", 0);
    instance.Bytes = item.value("Bytes", std::uint64_t(0));
    std::error_code ec;
    const fs::path file = fs::path(folder) / instance.FileName;
    // A file name from the marker must stay inside the folder.
    if (!IsValidUid(instance.SopInstanceUID) ||
        instance.FileName != instance.SopInstanceUID + ".dcm" ||
        fs::file_size(file, ec) != instance.Bytes || ec)
    {
      return false;
    }
    found.Instances.push_back(instance);
  }
  series = found;
  return true;
}

SeriesStaging::~SeriesStaging()
{
  this->Discard();
}

bool SeriesStaging::Begin(const std::string& cacheRoot, const std::string& studyUid,
                          const std::string& seriesUid, std::string& error)
{
  this->Discard();
  this->Stored.clear();
  this->Committed = false;
  const std::string folder = SeriesCacheFolder(cacheRoot, studyUid, seriesUid, error);
  if (folder.empty())
  {
    return false;
  }
  std::error_code ec;
  const fs::path study = fs::path(folder).parent_path();
  fs::create_directories(study, ec);
  if (ec)
  {
    error = "cannot create the cache folder '" + study.string() + "' (" + ec.message() +
      "); set CacheFolder to a folder you may write";
    return false;
  }
  const fs::path staging = study / (".staging-" + seriesUid + "-" + RandomSuffix());
  if (!fs::create_directory(staging, ec) || ec)
  {
    error = "cannot create '" + staging.string() + "' (" + ec.message() + ")";
    return false;
  }
  this->Root = cacheRoot;
  this->StudyUid = studyUid;
  this->SeriesUid = seriesUid;
  this->StagingFolder = staging.string();
  return true;
}

std::string SeriesStaging::InstancePath(const std::string& sopInstanceUid) const
{
  if (this->StagingFolder.empty() || !IsValidUid(sopInstanceUid))
  {
    return std::string();
  }
  return (fs::path(this->StagingFolder) / (sopInstanceUid + ".dcm")).string();
}

bool SeriesStaging::AddInstance(const std::string& sopInstanceUid, int instanceNumber,
                                std::string& error)
{
  const std::string path = this->InstancePath(sopInstanceUid);
  std::error_code ec;
  const std::uint64_t bytes = path.empty() ? 0 : fs::file_size(path, ec);
  if (path.empty() || ec)
  {
    error = "instance '" + sopInstanceUid + "' was not stored";
    return false;
  }
  for (const CachedInstance& i : this->Stored)
  {
    if (i.SopInstanceUID == sopInstanceUid)
    {
      error = "the server sent instance '" + sopInstanceUid + "' twice";
      return false;
    }
  }
  this->Stored.push_back({ sopInstanceUid + ".dcm", sopInstanceUid, instanceNumber, bytes });
  return true;
}

bool SeriesStaging::Commit(const std::string& modality, CachedSeries& series, std::string& error)
{
  if (this->StagingFolder.empty() || this->Stored.empty())
  {
    error = "nothing was retrieved";
    return false;
  }
  std::stable_sort(this->Stored.begin(), this->Stored.end(),
                   [](const CachedInstance& a, const CachedInstance& b)
                   { return a.InstanceNumber < b.InstanceNumber; });
  nlohmann::json marker = { { "format", 1 },
                            { "StudyInstanceUID", this->StudyUid },
                            { "SeriesInstanceUID", this->SeriesUid },
                            { "Modality", modality },
                            { "Instances", nlohmann::json::array() } };
  for (const CachedInstance& i : this->Stored)
  {
    marker["Instances"].push_back({ { "File", i.FileName },
                                    { "SOPInstanceUID", i.SopInstanceUID },
                                    { "InstanceNumber", i.InstanceNumber },
                                    { "Bytes", i.Bytes } });
  }
  {
    std::ofstream out(fs::path(this->StagingFolder) / SeriesMarkerName);
    out << marker.dump(1) << "\n";
    if (!out.flush())
    {
      error = "cannot write the completion marker in '" + this->StagingFolder + "'";
      return false;
    }
  }
  const std::string folder = SeriesCacheFolder(this->Root, this->StudyUid, this->SeriesUid, error);
  std::error_code ec;
  // An incomplete folder of an earlier, interrupted layout goes; a complete one is replaced.
  fs::remove_all(folder, ec);
  fs::rename(this->StagingFolder, folder, ec);
  if (ec)
  {
    error = "cannot move the retrieved series into '" + folder + "' (" + ec.message() + ")";
    return false;
  }
  this->Committed = true;
  this->StagingFolder.clear();
  return FindCachedSeries(this->Root, this->StudyUid, this->SeriesUid, series) ||
    (error = "the series in '" + folder + "' does not read back as complete", false);
}

void SeriesStaging::Discard()
{
  if (!this->StagingFolder.empty() && !this->Committed)
  {
    std::error_code ec;
    fs::remove_all(this->StagingFolder, ec);
  }
  this->StagingFolder.clear();
}
} // namespace af
