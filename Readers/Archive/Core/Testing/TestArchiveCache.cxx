#include "afArchiveCache.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace af;
namespace fs = std::filesystem;

namespace
{
struct TempFolder
{
  fs::path Path;
  TempFolder()
  {
    Path = fs::temp_directory_path() /
      ("afArchiveCache-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(Path);
    fs::create_directories(Path);
  }
  ~TempFolder() { fs::remove_all(Path); }
};

void WriteInstance(SeriesStaging& staging, const std::string& uid, int number)
{
  std::ofstream(staging.InstancePath(uid)) << "instance " << uid;
  std::string error;
  ASSERT_TRUE(staging.AddInstance(uid, number, error)) << error;
}
} // namespace

TEST(ArchiveCache, ACommittedSeriesReadsBackInInstanceOrder)
{
  TempFolder tmp;
  std::string error;
  {
    SeriesStaging staging;
    ASSERT_TRUE(staging.Begin(tmp.Path.string(), "1.2", "1.2.3", error)) << error;
    WriteInstance(staging, "1.2.3.2", 2);
    WriteInstance(staging, "1.2.3.1", 1);
    CachedSeries series;
    ASSERT_TRUE(staging.Commit("CT", series, error)) << error;
    EXPECT_EQ(series.Instances.front().SopInstanceUID, "1.2.3.1");
  }
  CachedSeries found;
  ASSERT_TRUE(FindCachedSeries(tmp.Path.string(), "1.2", "1.2.3", found));
  EXPECT_EQ(found.Modality, "CT");
  EXPECT_EQ(found.Instances.size(), 2u);
  // No staging folder is left beside it.
  int entries = 0;
  for (const auto& e : fs::directory_iterator(tmp.Path / "1.2"))
  {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 1);
}

TEST(ArchiveCache, AnInterruptedRetrievalLeavesNothingThatLooksComplete)
{
  TempFolder tmp;
  std::string error;
  {
    SeriesStaging staging;
    ASSERT_TRUE(staging.Begin(tmp.Path.string(), "1.2", "1.2.3", error)) << error;
    WriteInstance(staging, "1.2.3.1", 1);
    // Destroyed without Commit, as when the server stops mid-transfer.
  }
  CachedSeries found;
  EXPECT_FALSE(FindCachedSeries(tmp.Path.string(), "1.2", "1.2.3", found));
  EXPECT_TRUE(fs::is_empty(tmp.Path / "1.2"));
}

TEST(ArchiveCache, ATruncatedOrMissingFileMakesTheSeriesIncomplete)
{
  TempFolder tmp;
  std::string error;
  SeriesStaging staging;
  ASSERT_TRUE(staging.Begin(tmp.Path.string(), "1.2", "1.2.3", error)) << error;
  WriteInstance(staging, "1.2.3.1", 1);
  WriteInstance(staging, "1.2.3.2", 2);
  CachedSeries series;
  ASSERT_TRUE(staging.Commit("MR", series, error)) << error;
  CachedSeries found;
  ASSERT_TRUE(FindCachedSeries(tmp.Path.string(), "1.2", "1.2.3", found));
  fs::resize_file(fs::path(series.Folder) / "1.2.3.2.dcm", 3);
  EXPECT_FALSE(FindCachedSeries(tmp.Path.string(), "1.2", "1.2.3", found));
  fs::remove(fs::path(series.Folder) / "1.2.3.2.dcm");
  EXPECT_FALSE(FindCachedSeries(tmp.Path.string(), "1.2", "1.2.3", found));
}

TEST(ArchiveCache, InvalidUidsNameNoFolder)
{
  TempFolder tmp;
  std::string error;
  SeriesStaging staging;
  EXPECT_FALSE(staging.Begin(tmp.Path.string(), "..", "1.2", error));
  EXPECT_TRUE(SeriesCacheFolder(tmp.Path.string(), "1.2", "../x", error).empty());
  EXPECT_TRUE(SeriesCacheFolder("", "1.2", "1.3", error).empty());
  EXPECT_NE(error.find("CacheFolder"), std::string::npos);
  ASSERT_TRUE(staging.Begin(tmp.Path.string(), "1.2", "1.3", error));
  EXPECT_TRUE(staging.InstancePath("../../evil").empty());
  EXPECT_FALSE(staging.AddInstance("1.3.9", 1, error)); // never written
}
