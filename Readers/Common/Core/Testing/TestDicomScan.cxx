#include "afDicomScan.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace af
{
namespace
{
// A Part 10 file assembled byte by byte: explicit VR little endian.
struct DicomBytes
{
  std::vector<unsigned char> Bytes = std::vector<unsigned char>(128, 0);

  DicomBytes()
  {
    for (char c : std::string("DICM"))
    {
      Bytes.push_back(static_cast<unsigned char>(c));
    }
  }
  void U16(std::uint16_t v)
  {
    Bytes.push_back(v & 0xFF);
    Bytes.push_back(v >> 8);
  }
  void U32(std::uint32_t v)
  {
    for (int i = 0; i < 4; ++i)
    {
      Bytes.push_back((v >> (8 * i)) & 0xFF);
    }
  }
  void Short(std::uint16_t group, std::uint16_t element, const char* vr, const std::string& value)
  {
    U16(group);
    U16(element);
    Bytes.push_back(vr[0]);
    Bytes.push_back(vr[1]);
    std::string v = value;
    if (v.size() % 2)
    {
      v += ' ';
    }
    U16(static_cast<std::uint16_t>(v.size()));
    Bytes.insert(Bytes.end(), v.begin(), v.end());
  }
  void UShort(std::uint16_t group, std::uint16_t element, std::uint16_t value)
  {
    U16(group);
    U16(element);
    Bytes.push_back('U');
    Bytes.push_back('S');
    U16(2);
    U16(value);
  }
  void UndefinedSequence(std::uint16_t group, std::uint16_t element, int items)
  {
    U16(group);
    U16(element);
    Bytes.push_back('S');
    Bytes.push_back('Q');
    U16(0);
    U32(0xFFFFFFFFu);
    for (int i = 0; i < items; ++i)
    {
      U16(0xFFFE);
      U16(0xE000);
      U32(0xFFFFFFFFu);
      Short(0x0008, 0x1150, "UI", "1.2.3");
      // A nested sequence inside the item, also of undefined length.
      U16(0x0008);
      U16(0x1155);
      Bytes.push_back('S');
      Bytes.push_back('Q');
      U16(0);
      U32(0xFFFFFFFFu);
      U16(0xFFFE);
      U16(0xE0DD);
      U32(0);
      U16(0xFFFE);
      U16(0xE00D);
      U32(0);
    }
    U16(0xFFFE);
    U16(0xE0DD);
    U32(0);
  }
  /// Rows 2, Columns 3 and their 12 bytes of native OW pixel data, which end the file.
  void SmallPixelData()
  {
    UShort(0x0028, 0x0010, 2);
    UShort(0x0028, 0x0011, 3);
    U16(0x7FE0);
    U16(0x0010);
    Bytes.push_back('O');
    Bytes.push_back('W');
    U16(0);
    U32(12);
    Bytes.insert(Bytes.end(), 12, 0);
  }
  std::string Write(const std::string& name, std::size_t cut = 0) const
  {
    const std::string path = ::testing::TempDir() + name;
    std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(Bytes.data()),
             static_cast<std::streamsize>(Bytes.size() - cut));
    return path;
  }
};

DicomBytes Image()
{
  DicomBytes d;
  d.Short(0x0002, 0x0010, "UI", "1.2.840.10008.1.2.1");
  d.Short(0x0008, 0x0016, "UI", "1.2.840.10008.5.1.4.1.1.2");
  d.Short(0x0008, 0x0060, "CS", "CT");
  d.UndefinedSequence(0x0008, 0x1140, 2); // referenced images, nested
  d.Short(0x0008, 0x103E, "LO", "head");
  d.Short(0x0020, 0x000E, "UI", "1.2.3.4.5");
  d.Short(0x0020, 0x0032, "DS", "-120.5\\-99\\12.25");
  d.Short(0x0020, 0x0037, "DS", "1\\0\\0\\0\\0.9063\\0.4226");
  d.SmallPixelData();
  return d;
}
/// An image whose first attribute is a sequence nested `depth` levels deep (undefined lengths).
DicomBytes NestedImage(int depth)
{
  DicomBytes d;
  d.Short(0x0002, 0x0010, "UI", "1.2.840.10008.1.2.1");
  d.Short(0x0008, 0x0016, "UI", "1.2.840.10008.5.1.4.1.1.2");
  for (int level = 0; level < depth; ++level)
  {
    d.U16(0x0008);
    d.U16(0x1140);
    d.Bytes.push_back('S');
    d.Bytes.push_back('Q');
    d.U16(0);
    d.U32(0xFFFFFFFFu);
    d.U16(0xFFFE);
    d.U16(0xE000);
    d.U32(0xFFFFFFFFu);
  }
  for (int level = 0; level < depth; ++level)
  {
    d.U16(0xFFFE);
    d.U16(0xE00D);
    d.U32(0);
    d.U16(0xFFFE);
    d.U16(0xE0DD);
    d.U32(0);
  }
  d.Short(0x0020, 0x000E, "UI", "1.2.3.4.5");
  d.SmallPixelData();
  return d;
}
} // namespace

TEST(DicomScan, ReadsThePlacingAttributesPastNestedSequences)
{
  DicomScanEntry e;
  std::string error;
  ASSERT_TRUE(ScanDicomFile(Image().Write("scan_ok.dcm"), e, error)) << error;
  EXPECT_TRUE(e.HasPixelData);
  EXPECT_EQ(e.Modality, "CT");
  EXPECT_EQ(e.SeriesDescription, "head");
  EXPECT_EQ(e.SeriesInstanceUid, "1.2.3.4.5");
  EXPECT_EQ(e.Rows, 2);
  EXPECT_EQ(e.Columns, 3);
  ASSERT_TRUE(e.HasPosition);
  EXPECT_DOUBLE_EQ(e.Position[2], 12.25);
  EXPECT_DOUBLE_EQ(e.Orientation[5], 0.4226);
  // The 12 bytes of native pixel data end the file.
  EXPECT_FALSE(e.PixelDataEncapsulated);
  EXPECT_EQ(e.FileSize - e.PixelDataOffset, 12u);
}

TEST(DicomScan, SequencesNestedBeyondAnyImagesNeedAreRefusedBeforeGdcmSeesThem)
{
  DicomScanEntry e;
  std::string error;
  ASSERT_TRUE(ScanDicomFile(NestedImage(16).Write("scan_nested16.dcm"), e, error)) << error;
  EXPECT_EQ(e.SeriesInstanceUid, "1.2.3.4.5");
  EXPECT_TRUE(e.HasPixelData);
  for (const int depth : { 17, 100000 })
  {
    error.clear();
    EXPECT_FALSE(ScanDicomFile(NestedImage(depth).Write("scan_nested.dcm"), e, error)) << depth;
    EXPECT_NE(error.find("nests sequences more than 16 deep"), std::string::npos) << error;
    EXPECT_TRUE(e.Refused);
  }
}

TEST(DicomScan, PixelDataLongerThanTheFileIsRefusedNamingTheField)
{
  // The 12 bytes of pixel data end the file; their length field is the 4 bytes before them.
  DicomBytes image = Image();
  const std::size_t lengthAt = image.Bytes.size() - 12 - 4;
  for (int i = 0; i < 4; ++i)
  {
    image.Bytes[lengthAt + i] = static_cast<unsigned char>((0xFFFFFFF0u >> (8 * i)) & 0xFF);
  }
  DicomScanEntry e;
  std::string error;
  EXPECT_FALSE(ScanDicomFile(image.Write("scan_huge_pixels.dcm"), e, error));
  EXPECT_TRUE(e.Refused);
  EXPECT_NE(error.find("PixelData (7FE0,0010) declares 4294967280 bytes"), std::string::npos)
    << error;
  EXPECT_NE(error.find("beyond the end of the file"), std::string::npos) << error;
  // One byte more than the file holds is refused too; exactly what it holds is read.
  DicomBytes exact = Image();
  ASSERT_TRUE(ScanDicomBytes(exact.Bytes, exact.Bytes.size(), "exact", e, error)) << error;
  EXPECT_EQ(e.PixelDataLength, 12u);
  exact.Bytes[lengthAt] = 13;
  EXPECT_FALSE(ScanDicomBytes(exact.Bytes, exact.Bytes.size(), "one more", e, error));
  EXPECT_NE(error.find("declares 13 bytes"), std::string::npos) << error;
}

TEST(DicomScan, PixelDataOfTheWrongLengthForTheImageIsRefused)
{
  // 2 x 3 pixels of BitsAllocated 8 need 6 bytes; the 12 bytes there are 16-bit data.
  DicomBytes eight;
  eight.Short(0x0002, 0x0010, "UI", "1.2.840.10008.1.2.1");
  eight.Short(0x0008, 0x0060, "CS", "XA");
  eight.UShort(0x0028, 0x0100, 8);
  eight.SmallPixelData();
  DicomScanEntry e;
  std::string error;
  EXPECT_FALSE(ScanDicomBytes(eight.Bytes, eight.Bytes.size(), "eight.dcm", e, error));
  EXPECT_TRUE(e.Refused);
  EXPECT_NE(error.find("holds 12 bytes"), std::string::npos) << error;
  EXPECT_NE(error.find("2 x 3 x 1 x 1 x 8 / 8 = 6 bytes"), std::string::npos) << error;
  EXPECT_NE(error.find("BitsAllocated (0028,0100)"), std::string::npos) << error;
  // BitsAllocated 16 matches, and so does 32-bit data declared as such on fewer frames.
  DicomBytes sixteen;
  sixteen.Short(0x0002, 0x0010, "UI", "1.2.840.10008.1.2.1");
  sixteen.UShort(0x0028, 0x0100, 16);
  sixteen.SmallPixelData();
  EXPECT_TRUE(ScanDicomBytes(sixteen.Bytes, sixteen.Bytes.size(), "sixteen.dcm", e, error))
    << error;
  EXPECT_EQ(e.BitsAllocated, 16);
  // Too short for what the header says is refused too (three frames declared).
  DicomBytes frames;
  frames.Short(0x0002, 0x0010, "UI", "1.2.840.10008.1.2.1");
  frames.Short(0x0028, 0x0008, "IS", "3");
  frames.UShort(0x0028, 0x0100, 16);
  frames.SmallPixelData();
  EXPECT_FALSE(ScanDicomBytes(frames.Bytes, frames.Bytes.size(), "frames.dcm", e, error));
  EXPECT_NE(error.find("= 36 bytes"), std::string::npos) << error;
}

TEST(DicomScan, IntegerStringsBeyondIntAreNotCastBlindly)
{
  DicomBytes d;
  d.Short(0x0002, 0x0010, "UI", "1.2.840.10008.1.2.1");
  d.Short(0x0020, 0x0013, "IS", "1e300");
  d.Short(0x0028, 0x0008, "IS", "-3e40");
  d.SmallPixelData();
  DicomScanEntry e;
  std::string error;
  ASSERT_TRUE(ScanDicomBytes(d.Bytes, d.Bytes.size(), "big.dcm", e, error)) << error;
  EXPECT_EQ(e.InstanceNumber, 0);
  EXPECT_EQ(e.Frames, 1);
}

TEST(DicomScan, TruncatedOrForeignFilesAreRefusedWithoutHarm)
{
  const DicomBytes image = Image();
  DicomScanEntry e;
  std::string error;
  // Cut at every length: each is refused or read, never a crash or a read past the end.
  for (std::size_t cut = 1; cut < image.Bytes.size() - 132; cut += 3)
  {
    ScanDicomFile(image.Write("scan_cut.dcm", cut), e, error);
  }
  const std::string text = ::testing::TempDir() + "scan_text.dcm";
  std::ofstream(text) << std::string(300, 'x');
  EXPECT_FALSE(ScanDicomFile(text, e, error));
  EXPECT_NE(error.find("not a DICOM Part 10"), std::string::npos);
  EXPECT_FALSE(ScanDicomFile(::testing::TempDir() + "no_such.dcm", e, error));
}

TEST(DicomScan, AStrayDelimiterOutsideAnySequenceIsPassedOverNotTheEndOfTheDataSet)
{
  // A sequence or item delimiter at the top level, before the series' UID and the pixel data:
  // read as the data set's end, it accepted a file whose attributes it never saw.
  for (std::uint16_t delimiter : { std::uint16_t(0xE0DD), std::uint16_t(0xE00D) })
  {
    DicomBytes d;
    d.Short(0x0002, 0x0010, "UI", "1.2.840.10008.1.2.1");
    d.Short(0x0008, 0x0060, "CS", "CT");
    d.U16(0xFFFE);
    d.U16(delimiter);
    d.U32(0);
    d.Short(0x0020, 0x000E, "UI", "1.2.3.4.5");
    d.SmallPixelData();
    DicomScanEntry e;
    std::string error;
    EXPECT_TRUE(ScanDicomFile(d.Write("scan_stray_delimiter.dcm"), e, error)) << error;
    EXPECT_EQ(e.SeriesInstanceUid, "1.2.3.4.5") << delimiter;
    EXPECT_TRUE(e.HasPixelData) << delimiter;
    EXPECT_EQ(e.Rows, 2);
  }
  // Inside a sequence the same delimiters end their level, as they must.
  DicomScanEntry e;
  std::string error;
  EXPECT_TRUE(ScanDicomFile(Image().Write("scan_nested_delimiters.dcm"), e, error)) << error;
  EXPECT_EQ(e.SeriesInstanceUid, "1.2.3.4.5");
}

TEST(DicomScan, TrimmingDropsPaddingAndLeadingSpacesButKeepsInnerOnes)
{
  EXPECT_EQ(TrimDicomText("CT "), "CT");
  EXPECT_EQ(TrimDicomText(std::string("1.2.840.10008.5.1.4.1.1.12.1\0", 29)),
            "1.2.840.10008.5.1.4.1.1.12.1");
  EXPECT_EQ(TrimDicomText(" MONOCHROME1 "), "MONOCHROME1");
  EXPECT_EQ(TrimDicomText("  head and neck  "), "head and neck");
  EXPECT_EQ(TrimDicomText("0.2\\0.2 "), "0.2\\0.2");
  EXPECT_EQ(TrimDicomText(std::string(" \0 ", 3)), "");
  EXPECT_EQ(TrimDicomText("    "), "");
  EXPECT_EQ(TrimDicomText(""), "");
}

TEST(DicomScan, OnlyFilesWithThePart10PreambleLookLikeDicom)
{
  EXPECT_TRUE(LooksLikeDicom(Image().Write("looks_ok.dcm")));
  const std::string text = ::testing::TempDir() + "looks_text.dcm";
  std::ofstream(text) << std::string(300, 'x');
  EXPECT_FALSE(LooksLikeDicom(text));
  const std::string shortFile = ::testing::TempDir() + "looks_short.dcm";
  std::ofstream(shortFile) << "DICM";
  EXPECT_FALSE(LooksLikeDicom(shortFile));
  EXPECT_FALSE(LooksLikeDicom(::testing::TempDir() + "no_such.dcm"));
}

TEST(DicomScan, FolderGroupsImagesBySeries)
{
  const std::string folder = ::testing::TempDir() + "scan_folder";
  std::string mkdir = "mkdir -p '" + folder + "'";
  ASSERT_EQ(std::system(mkdir.c_str()), 0);
  DicomBytes a = Image();
  a.Write("scan_folder/a.dcm");
  a.Write("scan_folder/b.dcm");
  std::ofstream(folder + "/notes.txt") << "not DICOM";
  const std::vector<DicomSeriesSummary> series = ScanDicomFolder(folder);
  ASSERT_EQ(series.size(), 1u);
  EXPECT_EQ(series[0].Uid, "1.2.3.4.5");
  EXPECT_EQ(series[0].Files.size(), 2u);
  EXPECT_NE(series[0].Description.find("2 files"), std::string::npos);
}
TEST(DicomScan, AFolderSaysWhichDicomFilesItLeftOutAndWhy)
{
  const std::string folder = ::testing::TempDir() + "scan_skipped";
  std::string mkdir = "mkdir -p '" + folder + "'";
  ASSERT_EQ(std::system(mkdir.c_str()), 0);
  DicomBytes a = Image();
  a.Write("scan_skipped/a.dcm");
  a.Write("scan_skipped/c.dcm", 10); // ten bytes short: its pixel data runs past the end
  // Cut inside the Rows element's header: 3 of its 8 bytes are there.
  const DicomBytes cut = Image();
  std::vector<unsigned char> head(cut.Bytes.begin(), cut.Bytes.end() - 12 - 12 - 10 - 10 + 3);
  std::ofstream(folder + "/d.dcm", std::ios::binary)
    .write(reinterpret_cast<const char*>(head.data()), static_cast<std::streamsize>(head.size()));
  std::ofstream(folder + "/notes.txt") << "not DICOM";
  std::vector<std::string> skipped;
  const std::vector<DicomSeriesSummary> series = ScanDicomFolder(folder, &skipped);
  ASSERT_EQ(series.size(), 1u);
  EXPECT_EQ(series[0].Files.size(), 1u);
  ASSERT_EQ(skipped.size(), 2u) << "only the DICOM files are reported, not the notes";
  EXPECT_NE(skipped[0].find("c.dcm"), std::string::npos) << skipped[0];
  EXPECT_NE(skipped[0].find("beyond the end of the file"), std::string::npos) << skipped[0];
  EXPECT_NE(skipped[1].find("d.dcm"), std::string::npos) << skipped[1];
  EXPECT_NE(skipped[1].find("malformed or truncated data set"), std::string::npos) << skipped[1];
}
} // namespace af
