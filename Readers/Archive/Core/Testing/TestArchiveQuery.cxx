#include "afArchiveQuery.h"

#include <gtest/gtest.h>

using namespace af;

TEST(ArchiveQuery, AETitlesAreOneToSixteenPrintableCharacters)
{
  std::string error;
  EXPECT_TRUE(CheckAETitle("ORTHANC", "CalledAETitle", error));
  EXPECT_TRUE(CheckAETitle("  ANGIOFUSION  ", "CallingAETitle", error));
  EXPECT_FALSE(CheckAETitle("   ", "CalledAETitle", error));
  EXPECT_NE(error.find("CalledAETitle is empty"), std::string::npos);
  EXPECT_FALSE(CheckAETitle("SEVENTEEN_CHARS_X", "CalledAETitle", error));
  EXPECT_NE(error.find("longer than 16"), std::string::npos);
  EXPECT_FALSE(CheckAETitle("A\\B", "CalledAETitle", error));
  EXPECT_FALSE(CheckAETitle(std::string("A\nB"), "CalledAETitle", error));
}

TEST(ArchiveQuery, UidsAreDigitsAndDotsSoTheyCannotLeaveTheCache)
{
  EXPECT_TRUE(IsValidUid("1.2.840.10008.5.1.4.1.1.2"));
  EXPECT_TRUE(IsValidUid("1.2.0.3"));
  EXPECT_FALSE(IsValidUid(""));
  EXPECT_FALSE(IsValidUid(".."));
  EXPECT_FALSE(IsValidUid("../../etc"));
  EXPECT_FALSE(IsValidUid("1..2"));
  EXPECT_FALSE(IsValidUid("1.2."));
  EXPECT_FALSE(IsValidUid("1.02"));
  EXPECT_FALSE(IsValidUid("1.2/3"));
  EXPECT_FALSE(IsValidUid(std::string(65, '1')));
}

TEST(ArchiveQuery, DatesAcceptBothSpellingsAndRefuseImpossibleDays)
{
  std::string date, error;
  EXPECT_TRUE(NormalizeDicomDate("2024-02-29", date, error));
  EXPECT_EQ(date, "20240229");
  EXPECT_TRUE(NormalizeDicomDate("20231231", date, error));
  EXPECT_EQ(date, "20231231");
  EXPECT_TRUE(NormalizeDicomDate("", date, error));
  EXPECT_EQ(date, "");
  EXPECT_FALSE(NormalizeDicomDate("20230229", date, error));
  EXPECT_FALSE(NormalizeDicomDate("2023-13-01", date, error));
  EXPECT_FALSE(NormalizeDicomDate("1/2/2023", date, error));
  EXPECT_NE(error.find("YYYYMMDD"), std::string::npos);
}

TEST(ArchiveQuery, DateRangesFollowDicomRangeMatching)
{
  std::string range, error;
  ASSERT_TRUE(BuildDateRange("2020-01-01", "20201231", range, error));
  EXPECT_EQ(range, "20200101-20201231");
  ASSERT_TRUE(BuildDateRange("20200101", "", range, error));
  EXPECT_EQ(range, "20200101-");
  ASSERT_TRUE(BuildDateRange("", "20200101", range, error));
  EXPECT_EQ(range, "-20200101");
  ASSERT_TRUE(BuildDateRange("20200101", "20200101", range, error));
  EXPECT_EQ(range, "20200101");
  ASSERT_TRUE(BuildDateRange("", "", range, error));
  EXPECT_EQ(range, "");
  EXPECT_FALSE(BuildDateRange("20201231", "20200101", range, error));
  EXPECT_NE(error.find("swap"), std::string::npos);
}

TEST(ArchiveQuery, MatchingKeysRefuseBackslashesControlsAndOverlongValues)
{
  std::string error;
  EXPECT_TRUE(CheckMatchingKey("DOE^J*", "PatientName", true, error));
  EXPECT_FALSE(CheckMatchingKey("A\\B", "PatientName", true, error));
  EXPECT_NE(error.find("backslash"), std::string::npos);
  EXPECT_FALSE(CheckMatchingKey(std::string(65, 'A'), "PatientID", true, error));
  EXPECT_FALSE(CheckMatchingKey("C*", "Modality", false, error));
  ArchiveQuery q;
  q.StudyInstanceUID = "1.2.x";
  EXPECT_FALSE(CheckArchiveQuery(q, error));
  q.StudyInstanceUID = "1.2.3";
  EXPECT_TRUE(CheckArchiveQuery(q, error));
}

TEST(ArchiveQuery, WildcardsMatchAsDicomSays)
{
  EXPECT_TRUE(MatchesWildcard("", "ANY"));
  EXPECT_TRUE(MatchesWildcard("*", ""));
  EXPECT_TRUE(MatchesWildcard("DOE^*", "DOE^JOHN"));
  EXPECT_TRUE(MatchesWildcard("D?E*N", "DOE^JOHN"));
  EXPECT_TRUE(MatchesWildcard("*JO*N", "DOE^JOHN"));
  EXPECT_FALSE(MatchesWildcard("DOE^?", "DOE^JOHN"));
  EXPECT_FALSE(MatchesWildcard("SMITH*", "DOE^JOHN"));
  EXPECT_TRUE(MatchesWildcard("DOE^JOHN", "DOE^JOHN"));
  EXPECT_FALSE(MatchesWildcard("DOE", "DOE^JOHN"));
}

TEST(ArchiveQuery, QidoUrlsCarryTheEncodedKeys)
{
  ArchiveQuery q;
  q.PatientName = "DOE^J*";
  q.StudyDateFrom = "2020-01-01";
  q.Modality = "CT";
  const std::string url = QidoStudiesUrl("http://127.0.0.1:8042/dicom-web/", q);
  EXPECT_EQ(url.rfind("http://127.0.0.1:8042/dicom-web/studies?", 0), 0u) << url;
  EXPECT_NE(url.find("PatientName=DOE^J*"), std::string::npos) << url;
  EXPECT_EQ(QidoValueEncode("A B&C=?"), "A%20B%26C%3D?");
  EXPECT_NE(url.find("StudyDate=20200101-"), std::string::npos) << url;
  EXPECT_NE(url.find("ModalitiesInStudy=CT"), std::string::npos) << url;
  EXPECT_EQ(QidoSeriesUrl("http://h/dw", "1.2.3", q)
              .rfind("http://h/dw/studies/1.2.3/series?Modality=CT", 0),
            0u);
  EXPECT_EQ(WadoSeriesUrl("http://h/dw/", "1.2", "1.3"), "http://h/dw/studies/1.2/series/1.3");
}
