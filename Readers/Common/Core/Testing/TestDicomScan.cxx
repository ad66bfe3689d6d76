#include "afDicomScan.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <functional>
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
    PixelDataHeader("OW", 12);
    Bytes.insert(Bytes.end(), 12, 0);
  }
  /// The header of an element of a VR with a 4-byte `length` (OB, OW, SQ, UN ...).
  void LongHeader(std::uint16_t group, std::uint16_t element, const char* vr, std::uint32_t length)
  {
    U16(group);
    U16(element);
    Bytes.push_back(vr[0]);
    Bytes.push_back(vr[1]);
    U16(0);
    U32(length);
  }
  /// The header of the top-level PixelData (7FE0,0010): VR `vr` and a 4-byte `length`.
  void PixelDataHeader(const char* vr, std::uint32_t length)
  {
    LongHeader(0x7FE0, 0x0010, vr, length);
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
    d.LongHeader(0x0008, 0x1140, "SQ", 0xFFFFFFFFu);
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

namespace
{
/// Encapsulated (RLE) pixel data of Rows 2, Columns 3: an empty basic offset table, `fragments`
/// fragments of 70 bytes and, with `delimiter`, the sequence delimiter that ends them.
DicomBytes CompressedImage(int fragments, bool delimiter = true)
{
  DicomBytes d;
  d.Short(0x0002, 0x0010, "UI", "1.2.840.10008.1.2.5");
  d.Short(0x0008, 0x0060, "CS", "XA");
  d.UShort(0x0028, 0x0010, 2);
  d.UShort(0x0028, 0x0011, 3);
  d.PixelDataHeader("OB", 0xFFFFFFFFu);
  d.U16(0xFFFE); // the basic offset table, empty
  d.U16(0xE000);
  d.U32(0);
  for (int f = 0; f < fragments; ++f)
  {
    // An RLE fragment: its 64-byte header (one segment, at byte 64), then 6 bytes of it.
    d.U16(0xFFFE);
    d.U16(0xE000);
    d.U32(70);
    d.U32(1);
    d.U32(64);
    d.Bytes.insert(d.Bytes.end(), 56 + 6, static_cast<unsigned char>(f));
  }
  if (delimiter)
  {
    d.U16(0xFFFE);
    d.U16(0xE0DD);
    d.U32(0);
  }
  return d;
}

/// Data set trailing padding (FFFC,FFFC), OB of `bytes` bytes, after whatever is there.
void TrailingPadding(DicomBytes& d, std::uint32_t bytes)
{
  d.LongHeader(0xFFFC, 0xFFFC, "OB", bytes);
  d.Bytes.insert(d.Bytes.end(), bytes, 0);
}

/// An explicit VR little endian image: the attributes `add` writes, then Rows 2, Columns 3 and
/// their native pixel data.
DicomBytes ImageWith(const std::function<void(DicomBytes&)>& add)
{
  DicomBytes d;
  d.Short(0x0002, 0x0010, "UI", "1.2.840.10008.1.2.1");
  add(d);
  d.SmallPixelData();
  return d;
}

/// The scan of `d`'s bytes refuses it, saying `expected`.
void ExpectRefused(const DicomBytes& d, const std::string& expected)
{
  DicomScanEntry e;
  std::string error;
  EXPECT_FALSE(ScanDicomBytes(d.Bytes, d.Bytes.size(), "refused.dcm", e, error));
  EXPECT_TRUE(e.Refused) << expected;
  EXPECT_NE(error.find(expected), std::string::npos) << error << " (expected: " << expected << ")";
}
} // namespace

TEST(DicomScan, CompressedPixelDataCutInItsFragmentsIsRefusedBeforeGdcmSeesIt)
{
  // GDCM asserts, and ends the process, on compressed pixel data cut inside its fragments.
  const DicomBytes whole = CompressedImage(2);
  DicomScanEntry e;
  std::string error;
  ASSERT_TRUE(ScanDicomBytes(whole.Bytes, whole.Bytes.size(), "rle.dcm", e, error)) << error;
  EXPECT_TRUE(e.PixelDataEncapsulated);
  const std::size_t start = static_cast<std::size_t>(e.PixelDataOffset);
  for (std::size_t size = start; size < whole.Bytes.size(); ++size)
  {
    const std::vector<unsigned char> cut(whole.Bytes.begin(),
                                         whole.Bytes.begin() + static_cast<std::ptrdiff_t>(size));
    EXPECT_FALSE(ScanDicomBytes(cut, cut.size(), "cut.dcm", e, error)) << size;
    EXPECT_TRUE(e.Refused) << size;
    EXPECT_NE(error.find("compressed PixelData (7FE0,0010) is cut short or malformed"),
              std::string::npos)
      << size << ": " << error;
  }
  // The offset table alone (no fragment), an item of the wrong tag, no delimiter at all.
  const DicomBytes none = CompressedImage(0);
  EXPECT_FALSE(ScanDicomBytes(none.Bytes, none.Bytes.size(), "none.dcm", e, error));
  DicomBytes foreign = CompressedImage(2);
  foreign.Bytes[start + 8 + 2] = 0x01; // the first fragment's element E000 becomes E001
  EXPECT_FALSE(ScanDicomBytes(foreign.Bytes, foreign.Bytes.size(), "foreign.dcm", e, error));
  const DicomBytes open = CompressedImage(2, false);
  EXPECT_FALSE(ScanDicomBytes(open.Bytes, open.Bytes.size(), "open.dcm", e, error));
  EXPECT_TRUE(e.Refused);
}

TEST(DicomScan, AnElementCutShortAfterThePixelDataIsRefused)
{
  // A whole trailing element after native or compressed pixel data is read.
  for (int compressed = 0; compressed < 2; ++compressed)
  {
    DicomBytes padded = compressed ? CompressedImage(1) : Image();
    const std::size_t before = padded.Bytes.size();
    TrailingPadding(padded, 8);
    DicomScanEntry e;
    std::string error;
    ASSERT_TRUE(ScanDicomBytes(padded.Bytes, padded.Bytes.size(), "padded.dcm", e, error)) << error;
    // Cut anywhere inside it (GDCM asserts on such a file), it is refused, naming where.
    for (std::size_t size = before + 1; size < padded.Bytes.size(); ++size)
    {
      const std::vector<unsigned char> cut(
        padded.Bytes.begin(), padded.Bytes.begin() + static_cast<std::ptrdiff_t>(size));
      EXPECT_FALSE(ScanDicomBytes(cut, cut.size(), "cut.dcm", e, error)) << size;
      EXPECT_TRUE(e.Refused);
      EXPECT_NE(error.find("is cut short or malformed after its pixel data (byte " +
                           std::to_string(before) + " of " + std::to_string(size) + ")"),
                std::string::npos)
        << error;
    }
  }
}

TEST(DicomScan, AFileLargerThanTheHeaderReadIsCheckedAfterItsPixelDataToo)
{
  // 1500 x 1500 16-bit pixels: 4.5 MB, more than the 4 MiB the scan reads of the header; the part
  // after the pixel data is read from the file.
  DicomBytes big;
  big.Short(0x0002, 0x0010, "UI", "1.2.840.10008.1.2.1");
  big.Short(0x0008, 0x0060, "CS", "XA");
  big.UShort(0x0028, 0x0010, 1500);
  big.UShort(0x0028, 0x0011, 1500);
  big.UShort(0x0028, 0x0100, 16);
  big.PixelDataHeader("OW", 1500u * 1500u * 2u);
  big.Bytes.insert(big.Bytes.end(), 1500u * 1500u * 2u, 7);
  TrailingPadding(big, 16);
  DicomScanEntry e;
  std::string error;
  EXPECT_TRUE(ScanDicomFile(big.Write("scan_big_padded.dcm"), e, error)) << error;
  EXPECT_FALSE(ScanDicomFile(big.Write("scan_big_cut.dcm", 5), e, error));
  EXPECT_TRUE(e.Refused);
  EXPECT_NE(error.find("after its pixel data"), std::string::npos) << error;
}

TEST(DicomScan, SamplesPerPixelNoImageHasAndPaletteColourAreRefused)
{
  // GDCM asserts on both (SamplesPerPixel 0, PALETTE COLOR), ending the process.
  for (std::uint16_t samples : { 0, 2, 5 })
  {
    ExpectRefused(ImageWith([&](DicomBytes& d) { d.UShort(0x0028, 0x0002, samples); }),
                  "SamplesPerPixel (0028,0002) is " + std::to_string(samples));
  }
  const DicomBytes palette = ImageWith(
    [](DicomBytes& d)
    {
      d.Short(0x0028, 0x0004, "CS", "PALETTE COLOR");
      d.UShort(0x0028, 0x0100, 16);
    });
  ExpectRefused(palette, "is a PALETTE COLOR image");
  DicomScanEntry e;
  std::string error;
  ScanDicomBytes(palette.Bytes, palette.Bytes.size(), "palette.dcm", e, error);
  EXPECT_EQ(e.PhotometricInterpretation, "PALETTE COLOR");
}

TEST(DicomScan, AnImageAttributeInAnotherValueRepresentationIsRefused)
{
  // A mutated tag gave ImagePositionPatient the VR TM of the acquisition time it was; GDCM asserts
  // on an attribute it reads in a VR its dictionary does not give it.
  ExpectRefused(ImageWith([](DicomBytes& d) { d.Short(0x0020, 0x0032, "TM", "185059"); }),
                "(0020,0032) the value representation 'TM' where DICOM has DS");
  // UN (an element a converter did not know) is read, as toolkits read it by their dictionary.
  const DicomBytes unknown = ImageWith(
    [](DicomBytes& d)
    {
      d.LongHeader(0x0020, 0x0032, "UN", 6);
      for (char c : std::string("1\\2\\3 "))
      {
        d.Bytes.push_back(static_cast<unsigned char>(c));
      }
    });
  DicomScanEntry e;
  std::string error;
  EXPECT_TRUE(ScanDicomBytes(unknown.Bytes, unknown.Bytes.size(), "un.dcm", e, error)) << error;
}
TEST(DicomScan, TheFormsGdcmAbortsOnAreRefusedAndTheOddOnesItReadsAreRead)
{
  // Each of these made GDCM fail an assertion (or divide by zero) and end the process.
  ExpectRefused(ImageWith(
                  [](DicomBytes& d)
                  {
                    d.Short(0x0008, 0x0016, "UI", "1.2.840.10008.5.1.4.1.1.12.1");
                    d.Short(0x0008, 0x0050, "ZZ", "1");
                  }),
                "(0008,0050) the value representation 'ZZ', which DICOM does not define");
  ExpectRefused(ImageWith([](DicomBytes& d) { d.Short(0x0020, 0x0000, "OD", "12345678"); }),
                "the group length (0020,0000)");
  ExpectRefused(ImageWith(
                  [](DicomBytes& d)
                  {
                    d.UShort(0x0028, 0x0002, 1);
                    d.UShort(0x0028, 0x0002, 3);
                  }),
                "holds element (0028,0002) twice");
  ExpectRefused(ImageWith([](DicomBytes& d) { d.UShort(0x0028, 0x0006, 2); }),
                "PlanarConfiguration (0028,0006) is 2");
  ExpectRefused(ImageWith([](DicomBytes& d) { d.UShort(0x0028, 0x0103, 5); }),
                "PixelRepresentation (0028,0103) is 5");
  ExpectRefused(ImageWith(
                  [](DicomBytes& d)
                  {
                    d.UShort(0x0028, 0x0100, 16);
                    d.UShort(0x0028, 0x0101, 17);
                  }),
                "BitsStored (0028,0101) is 17 with BitsAllocated 16");
  ExpectRefused(ImageWith([](DicomBytes& d) { d.Short(0x0028, 0x0004, "CS", "RGB"); }),
                "PhotometricInterpretation (0028,0004) RGB has 3 sample(s)");
  ExpectRefused(ImageWith([](DicomBytes& d) { d.Short(0x0028, 0x0009, "AT", "\x54\x30\x0C\x00"); }),
                "FrameIncrementPointer (0028,0009) but no NumberOfFrames");
  // An undefined length on an element that is not a sequence.
  DicomBytes open = ImageWith(
    [](DicomBytes& d)
    {
      d.LongHeader(0x0028, 0x0030, "UN", 0xFFFFFFFFu);
      d.U16(0xFFFE);
      d.U16(0xE0DD);
      d.U32(0);
    });
  ExpectRefused(open, "(0028,0030) ('UN') an undefined length");
  // RLE whose segment count is 0 (GDCM divides by it) or not the samples' bytes.
  for (std::uint32_t segments : { 0u, 3u, 0x3B000001u })
  {
    DicomBytes rle = CompressedImage(1);
    const std::size_t at = rle.Bytes.size() - 8 - 70; // the fragment's value, before the delimiter
    for (int i = 0; i < 4; ++i)
    {
      rle.Bytes[at + i] = static_cast<unsigned char>((segments >> (8 * i)) & 0xFF);
    }
    ExpectRefused(rle, "its RLE pixel data declares " + std::to_string(segments) + " segments");
  }
  // The closing delimiter of the fragments has no value.
  DicomBytes delimiter = CompressedImage(1);
  delimiter.Bytes[delimiter.Bytes.size() - 4] = 4;
  ExpectRefused(delimiter, "compressed PixelData (7FE0,0010) is cut short or malformed");

  // What toolkits read is read: a data set written implicit VR under an explicit transfer syntax,
  // and a sequence encoded as UN of undefined length (its items implicit VR).
  DicomBytes implicit;
  implicit.Short(0x0002, 0x0010, "UI", "1.2.840.10008.1.2.1");
  for (std::uint16_t element : { 0x0010, 0x0011 })
  {
    implicit.U16(0x0028);
    implicit.U16(element);
    implicit.U32(2);
    implicit.U16(element == 0x0010 ? 2 : 3);
  }
  implicit.U16(0x7FE0);
  implicit.U16(0x0010);
  implicit.U32(12);
  implicit.Bytes.insert(implicit.Bytes.end(), 12, 0);
  DicomScanEntry e;
  std::string error;
  EXPECT_TRUE(ScanDicomBytes(implicit.Bytes, implicit.Bytes.size(), "implicit.dcm", e, error))
    << error;
  EXPECT_EQ(e.Rows, 2);
  const DicomBytes unSequence = ImageWith(
    [](DicomBytes& d)
    {
      d.LongHeader(0x0008, 0x1115, "UN", 0xFFFFFFFFu);
      d.U16(0xFFFE); // an item of undefined length, its element implicit VR
      d.U16(0xE000);
      d.U32(0xFFFFFFFFu);
      d.U16(0x0008);
      d.U16(0x1150);
      d.U32(6);
      for (char c : std::string("1.2.3 "))
      {
        d.Bytes.push_back(static_cast<unsigned char>(c));
      }
      d.U16(0xFFFE);
      d.U16(0xE00D);
      d.U32(0);
      d.U16(0xFFFE);
      d.U16(0xE0DD);
      d.U32(0);
    });
  EXPECT_TRUE(ScanDicomBytes(unSequence.Bytes, unSequence.Bytes.size(), "un_sq.dcm", e, error))
    << error;
}

TEST(DicomScan, AJpeg2000CodestreamOfAnotherSizeThanItsHeaderIsRefused)
{
  // openjp2 overflows its buffer on a codestream larger than the header's Rows and Columns, after
  // which the process can hang; the SIZ segment of the first fragment must match them.
  const auto image = [](std::uint32_t width, std::uint32_t height)
  {
    DicomBytes d;
    d.Short(0x0002, 0x0010, "UI", "1.2.840.10008.1.2.4.90");
    d.UShort(0x0028, 0x0010, 2);
    d.UShort(0x0028, 0x0011, 3);
    d.PixelDataHeader("OB", 0xFFFFFFFFu);
    d.U16(0xFFFE); // the basic offset table, empty
    d.U16(0xE000);
    d.U32(0);
    d.U16(0xFFFE);
    d.U16(0xE000);
    d.U32(44);
    const auto big = [&](std::uint32_t v, int bytes)
    {
      for (int k = bytes - 1; k >= 0; --k)
      {
        d.Bytes.push_back(static_cast<unsigned char>((v >> (8 * k)) & 0xFF));
      }
    };
    big(0xFF4F, 2); // SOC
    big(0xFF51, 2); // SIZ: Lsiz, Rsiz, Xsiz, Ysiz, XOsiz, YOsiz, XTsiz, YTsiz, XTOsiz, YTOsiz, Csiz
    big(41, 2);
    big(0, 2);
    big(width, 4);
    big(height, 4);
    for (int k = 0; k < 6; ++k)
    {
      big(0, 4);
    }
    big(1, 2);
    d.U16(0); // the rest of the fragment
    d.U16(0xFFFE);
    d.U16(0xE0DD);
    d.U32(0);
    return d;
  };
  const DicomBytes same = image(3, 2);
  DicomScanEntry e;
  std::string error;
  EXPECT_TRUE(ScanDicomBytes(same.Bytes, same.Bytes.size(), "j2k.dcm", e, error)) << error;
  ExpectRefused(image(256, 2),
                "its JPEG 2000 codestream holds 256 x 2 pixels of 1 component(s), "
                "its header Columns x Rows 3 x 2");
}

} // namespace af
