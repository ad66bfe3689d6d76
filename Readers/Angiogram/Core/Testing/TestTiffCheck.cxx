#include "afTiffCheck.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

namespace af
{
namespace
{
// A classic TIFF assembled byte by byte, little endian: one strip per page, the pixels after the
// directories.
struct TiffBytes
{
  struct Entry
  {
    std::uint16_t Tag, Type;
    std::uint32_t Count, Value;
  };
  std::uint32_t Width = 4, Height = 3;
  int Bits = 16, Compression = 1, Photometric = 1;
  int Pages = 1;
  std::int64_t StripShortBy = 0; ///< bytes fewer than the page needs

  std::vector<unsigned char> Make() const
  {
    std::vector<unsigned char> out = { 'I', 'I', 42, 0 };
    const std::uint32_t pageBytes = Width * Height * (Bits / 8);
    const std::uint32_t directory = 11 * 12 + 6; // count, entries, next offset
    const std::uint32_t first = 8;
    U32(out, first);
    for (int p = 0; p < Pages; ++p)
    {
      const std::uint32_t here = first + p * directory;
      const std::uint32_t pixels = first + Pages * directory + p * pageBytes;
      const std::vector<Entry> entries = {
        { 256, 4, 1, Width },
        { 257, 4, 1, Height },
        { 258, 3, 1, std::uint32_t(Bits) },
        { 259, 3, 1, std::uint32_t(Compression) },
        { 262, 3, 1, std::uint32_t(Photometric) },
        { 273, 4, 1, pixels },
        { 277, 3, 1, 1 },
        { 278, 4, 1, Height },
        { 279, 4, 1, std::uint32_t(pageBytes - StripShortBy) },
        { 284, 3, 1, 1 },
        { 339, 3, 1, 1 },
      };
      U16(out, static_cast<std::uint16_t>(entries.size()));
      for (const Entry& e : entries)
      {
        U16(out, e.Tag);
        U16(out, e.Type);
        U32(out, e.Count);
        if (e.Type == 3)
        {
          U16(out, static_cast<std::uint16_t>(e.Value));
          U16(out, 0);
        }
        else
        {
          U32(out, e.Value);
        }
      }
      U32(out, p + 1 < Pages ? here + directory : 0);
    }
    out.resize(out.size() + std::size_t(pageBytes) * Pages - StripShortBy, 7);
    return out;
  }
  static void U16(std::vector<unsigned char>& out, std::uint16_t v)
  {
    out.push_back(v & 0xFF);
    out.push_back(v >> 8);
  }
  static void U32(std::vector<unsigned char>& out, std::uint32_t v)
  {
    for (int i = 0; i < 4; ++i)
    {
      out.push_back((v >> (8 * i)) & 0xFF);
    }
  }
};
} // namespace

TEST(TiffCheck, GreyPagesOfEightAndSixteenBitsPass)
{
  TiffBytes t;
  t.Pages = 3;
  TiffHeader h;
  std::string error;
  ASSERT_TRUE(CheckTiffBytes(t.Make(), "run.tif", h, error)) << error;
  EXPECT_EQ(h.Width, 4u);
  EXPECT_EQ(h.Height, 3u);
  EXPECT_EQ(h.BitsPerSample, 16);
  EXPECT_EQ(h.Pages, 3);
  t.Bits = 8;
  t.Compression = 5;
  ASSERT_TRUE(CheckTiffBytes(t.Make(), "lzw.tif", h, error)) << error;
  EXPECT_EQ(h.Compression, 5);
}

TEST(TiffCheck, AnUnknownCompressionIsNamedNotMistakenForColour)
{
  TiffBytes t;
  t.Compression = 9999;
  TiffHeader h;
  std::string error;
  EXPECT_FALSE(CheckTiffBytes(t.Make(), "odd.tif", h, error));
  EXPECT_NE(error.find("TIFF compression 9999"), std::string::npos) << error;
  EXPECT_EQ(error.find("colour"), std::string::npos) << error;
}

TEST(TiffCheck, TruncatedLoopedAndForeignFilesAreRefused)
{
  TiffBytes t;
  TiffHeader h;
  std::string error;
  t.StripShortBy = 2;
  EXPECT_FALSE(CheckTiffBytes(t.Make(), "short.tif", h, error));
  EXPECT_NE(error.find("need 24"), std::string::npos) << error;

  TiffBytes loop;
  loop.Pages = 2;
  std::vector<unsigned char> bytes = loop.Make();
  // The second directory's next offset points back at the first directory.
  const std::size_t next = 8 + 2 * (11 * 12 + 6) - 4;
  bytes[next] = 8;
  EXPECT_FALSE(CheckTiffBytes(bytes, "loop.tif", h, error));
  EXPECT_NE(error.find("a loop"), std::string::npos) << error;

  std::vector<unsigned char> cut = TiffBytes().Make();
  cut.resize(40);
  EXPECT_FALSE(CheckTiffBytes(cut, "cut.tif", h, error));
  EXPECT_NE(error.find("beyond the end of the file"), std::string::npos) << error;

  EXPECT_FALSE(CheckTiffBytes({ 'P', 'K', 3, 4, 0, 0, 0, 0 }, "zip.tif", h, error));
  EXPECT_NE(error.find("not a TIFF file"), std::string::npos) << error;

  TiffBytes palette;
  palette.Photometric = 3;
  EXPECT_FALSE(CheckTiffBytes(palette.Make(), "palette.tif", h, error));
  EXPECT_NE(error.find("PhotometricInterpretation is 3"), std::string::npos) << error;

  // Decoded size beyond the limit the reader gives.
  EXPECT_FALSE(CheckTiffBytes(TiffBytes().Make(), "big.tif", h, error, 16));
  EXPECT_NE(error.find("more than this reader decodes"), std::string::npos) << error;
}
} // namespace af
