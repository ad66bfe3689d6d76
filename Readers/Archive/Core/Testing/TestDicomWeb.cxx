#include "afDicomWeb.h"

#include <gtest/gtest.h>

using namespace af;

TEST(DicomWeb, QidoAnswersBecomeSeriesRecords)
{
  const std::string studies = R"([{
    "00100010": {"vr": "PN", "Value": [{"Alphabetic": "DOE^JOHN"}]},
    "00100020": {"vr": "LO", "Value": ["AF001"]},
    "0020000D": {"vr": "UI", "Value": ["1.2.3"]},
    "00080020": {"vr": "DA", "Value": ["20240105"]}},
    {"0020000D": {"vr": "UI", "Value": ["../bad"]}}])";
  std::vector<ArchiveSeries> found;
  std::string error;
  ASSERT_TRUE(ParseQidoStudies(studies, found, error)) << error;
  ASSERT_EQ(found.size(), 1u); // the record whose UID is not a UID is dropped
  EXPECT_EQ(found[0].PatientName, "DOE^JOHN");
  EXPECT_EQ(found[0].PatientID, "AF001");
  EXPECT_EQ(found[0].StudyDate, "20240105");

  const std::string series = R"([{
    "0020000E": {"vr": "UI", "Value": ["1.2.3.4"]},
    "00080060": {"vr": "CS", "Value": ["CT"]},
    "00200011": {"vr": "IS", "Value": [2]},
    "00201209": {"vr": "IS", "Value": [12]}}])";
  std::vector<ArchiveSeries> list;
  ASSERT_TRUE(ParseQidoSeries(series, found[0], list, error)) << error;
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].SeriesInstanceUID, "1.2.3.4");
  EXPECT_EQ(list[0].SeriesNumber, "2");
  EXPECT_EQ(list[0].NumberOfInstances, 12);
  EXPECT_EQ(list[0].PatientID, "AF001");

  EXPECT_TRUE(ParseQidoStudies("", found, error));
  EXPECT_TRUE(found.empty());
  EXPECT_FALSE(ParseQidoStudies("<html>not found</html>", found, error));
  EXPECT_NE(error.find("/dicom-web"), std::string::npos);
}

TEST(DicomWeb, BoundaryIsReadQuotedOrNot)
{
  std::string b, error;
  ASSERT_TRUE(
    MultipartBoundary("multipart/related; type=\"application/dicom\"; boundary=abc123", b, error));
  EXPECT_EQ(b, "abc123");
  ASSERT_TRUE(
    MultipartBoundary("multipart/related; boundary=\"x y\"; type=application/dicom", b, error));
  EXPECT_EQ(b, "x y");
  EXPECT_FALSE(MultipartBoundary("application/json", b, error));
}

TEST(DicomWeb, MultipartPartsSurviveAnyChunkingAndBinaryBodies)
{
  std::string body1("DICM\r\n-\0binary", 15), body2 = "second part\r\n--almost";
  const std::string stream = "preamble\r\n--BND\r\nContent-Type: application/dicom\r\n\r\n" +
    body1 + "\r\n--BND\r\nContent-Type: application/dicom\r\n\r\n" + body2 +
    "\r\n--BND--\r\nepilogue";
  for (std::size_t chunk : { std::size_t(1), std::size_t(3), std::size_t(7), stream.size() })
  {
    std::vector<std::string> parts;
    MultipartReader reader("BND",
                           [&](const std::string& p)
                           {
                             parts.push_back(p);
                             return true;
                           });
    for (std::size_t i = 0; i < stream.size(); i += chunk)
    {
      ASSERT_TRUE(reader.Feed(stream.data() + i, std::min(chunk, stream.size() - i)))
        << reader.Error();
    }
    EXPECT_TRUE(reader.Finished());
    ASSERT_EQ(parts.size(), 2u) << "chunk " << chunk;
    EXPECT_EQ(parts[0], body1);
    EXPECT_EQ(parts[1], body2);
  }
}

TEST(DicomWeb, TruncatedOrOversizedStreamsAreNotFinished)
{
  std::vector<std::string> parts;
  MultipartReader truncated("B",
                            [&](const std::string& p)
                            {
                              parts.push_back(p);
                              return true;
                            });
  const std::string half = "--B\r\n\r\npart one\r\n--B\r\n\r\npart tw";
  ASSERT_TRUE(truncated.Feed(half.data(), half.size()));
  EXPECT_FALSE(truncated.Finished());
  EXPECT_EQ(parts.size(), 1u);

  MultipartReader small(
    "B", [](const std::string&) { return true; }, 16);
  const std::string big = "--B\r\n\r\n" + std::string(100, 'x');
  EXPECT_FALSE(small.Feed(big.data(), big.size()));
  EXPECT_NE(small.Error().find("larger"), std::string::npos);

  MultipartReader stopped("B", [](const std::string&) { return false; });
  const std::string one = "--B\r\n\r\nx\r\n--B--";
  EXPECT_FALSE(stopped.Feed(one.data(), one.size()));
}
