// Whether a PNG or TIFF header says greyscale: PNG colour types, TIFF photometric interpretation
// and samples per pixel in both byte orders and as BigTIFF (files laid out by hand as the TIFF 6.0
// and BigTIFF specifications give them, with the tags in the value field's left bytes), and
// headers that are cut short, inconsistent or not an image at all.
#include "afRasterKind.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace
{
using Bytes = std::vector<unsigned char>;

std::string Write(const std::string& name, const Bytes& bytes)
{
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return path;
}

void Put(Bytes& b, std::uint64_t v, int size, bool bigEndian)
{
  for (int i = 0; i < size; ++i)
  {
    const int shift = 8 * (bigEndian ? size - 1 - i : i);
    b.push_back(static_cast<unsigned char>(v >> shift));
  }
}

/// A PNG signature and IHDR of colour type `colourType` (the rest of the file does not matter).
Bytes Png(int colourType)
{
  Bytes b = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R' };
  Put(b, 64, 4, true);
  Put(b, 32, 4, true);
  b.push_back(8);
  b.push_back(static_cast<unsigned char>(colourType));
  b.insert(b.end(), { 0, 0, 0, 0, 0, 0, 0 });
  return b;
}

struct Entry
{
  std::uint16_t Tag, Type;
  std::uint32_t Value;
};

/// A TIFF whose first directory (right after the header) holds `entries`, with SHORT values
/// left-justified in the value field.
Bytes Tiff(const std::vector<Entry>& entries, bool bigEndian, bool bigTiff)
{
  Bytes b;
  b.push_back(bigEndian ? 'M' : 'I');
  b.push_back(bigEndian ? 'M' : 'I');
  if (bigTiff)
  {
    Put(b, 43, 2, bigEndian);
    Put(b, 8, 2, bigEndian); // offset size
    Put(b, 0, 2, bigEndian);
    Put(b, 16, 8, bigEndian);
    Put(b, entries.size(), 8, bigEndian);
  }
  else
  {
    Put(b, 42, 2, bigEndian);
    Put(b, 8, 4, bigEndian);
    Put(b, entries.size(), 2, bigEndian);
  }
  for (const Entry& e : entries)
  {
    Put(b, e.Tag, 2, bigEndian);
    Put(b, e.Type, 2, bigEndian);
    Put(b, 1, bigTiff ? 8 : 4, bigEndian);
    const int size = e.Type == 3 ? 2 : 4;
    Put(b, e.Value, size, bigEndian);
    Put(b, 0, (bigTiff ? 8 : 4) - size, bigEndian);
  }
  Put(b, 0, bigTiff ? 8 : 4, bigEndian); // no next directory
  return b;
}

constexpr std::uint16_t Width = 256, Photometric = 262, Samples = 277;
} // namespace

TEST(RasterKind, PngColourTypesGreyAndGreyAlphaAreGreyscaleTheOthersColour)
{
  EXPECT_EQ(af::ReadRasterKind(Write("grey.png", Png(0))), af::RasterKind::Greyscale);
  EXPECT_EQ(af::ReadRasterKind(Write("greyalpha.png", Png(4))), af::RasterKind::Greyscale);
  EXPECT_EQ(af::ReadRasterKind(Write("rgb.png", Png(2))), af::RasterKind::Colour);
  EXPECT_EQ(af::ReadRasterKind(Write("palette.png", Png(3))), af::RasterKind::Colour);
  EXPECT_EQ(af::ReadRasterKind(Write("rgba.png", Png(6))), af::RasterKind::Colour);
}

TEST(RasterKind, TiffPhotometricAndSamplesDecideInEitherByteOrderAndAsBigTiff)
{
  for (bool bigEndian : { false, true })
  {
    for (bool bigTiff : { false, true })
    {
      const std::string tag = std::string(bigEndian ? "mm" : "ii") + (bigTiff ? "big" : "");
      const auto kind = [&](const std::vector<Entry>& entries, const char* name)
      { return af::ReadRasterKind(Write(tag + name + ".tif", Tiff(entries, bigEndian, bigTiff))); };
      EXPECT_EQ(kind({ { Width, 3, 64 }, { Photometric, 3, 1 } }, "black"), af::RasterKind::Greyscale)
        << tag;
      EXPECT_EQ(kind({ { Photometric, 3, 0 }, { Samples, 3, 1 } }, "white"), af::RasterKind::Greyscale)
        << tag;
      EXPECT_EQ(kind({ { Photometric, 4, 1 }, { Samples, 3, 2 } }, "alpha"), af::RasterKind::Greyscale)
        << tag;
      EXPECT_EQ(kind({ { Photometric, 3, 2 }, { Samples, 3, 3 } }, "rgb"), af::RasterKind::Colour) << tag;
      EXPECT_EQ(kind({ { Photometric, 3, 3 } }, "palette"), af::RasterKind::Colour) << tag;
      EXPECT_EQ(kind({ { Photometric, 3, 1 }, { Samples, 3, 3 } }, "threegrey"), af::RasterKind::Colour)
        << tag;
      EXPECT_EQ(kind({ { Width, 3, 64 } }, "nophotometric"), af::RasterKind::Unreadable) << tag;
    }
  }
}

TEST(RasterKind, CutShortOrForeignFilesAreUnreadable)
{
  Bytes cut = Tiff({ { Photometric, 3, 1 } }, false, false);
  cut.resize(12); // the directory's entries are missing
  EXPECT_EQ(af::ReadRasterKind(Write("cut.tif", cut)), af::RasterKind::Unreadable);
  Bytes far = Tiff({ { Photometric, 3, 1 } }, false, false);
  far[4] = 0xff; // the directory offset points past the end
  far[5] = 0xff;
  EXPECT_EQ(af::ReadRasterKind(Write("far.tif", far)), af::RasterKind::Unreadable);
  Bytes png = Png(0);
  png.resize(20);
  EXPECT_EQ(af::ReadRasterKind(Write("cut.png", png)), af::RasterKind::Unreadable);
  EXPECT_EQ(af::ReadRasterKind(Write("text.txt", Bytes{ 'h', 'e', 'l', 'l', 'o', '\n' })),
            af::RasterKind::Unreadable);
  EXPECT_EQ(af::ReadRasterKind(::testing::TempDir() + "/does-not-exist.png"), af::RasterKind::Unreadable);
}
