#include "afRasterKind.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <vector>

namespace af
{
namespace
{
constexpr std::uint16_t PhotometricTag = 262;
constexpr std::uint16_t SamplesPerPixelTag = 277;
/// More directory entries than any real TIFF has: a corrupt count.
constexpr std::uint64_t MaximumEntries = 4096;

/// An unsigned integer of `size` bytes at `at`, in the file's byte order.
std::uint64_t Unsigned(const unsigned char* at, int size, bool bigEndian)
{
  std::uint64_t value = 0;
  for (int i = 0; i < size; ++i)
  {
    value |= static_cast<std::uint64_t>(at[bigEndian ? size - 1 - i : i]) << (8 * i);
  }
  return value;
}

bool ReadAt(std::ifstream& in, std::uint64_t offset, std::size_t count, std::vector<unsigned char>& bytes)
{
  bytes.assign(count, 0);
  in.clear();
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(count));
  return in.gcount() == static_cast<std::streamsize>(count);
}

RasterKind PngKind(const unsigned char* header, std::streamsize n)
{
  // Signature, IHDR length and type, width, height, bit depth, colour type.
  if (n < 26 || std::memcmp(header + 12, "IHDR", 4) != 0)
  {
    return RasterKind::Unreadable;
  }
  const int colourType = header[25];
  return colourType == 0 || colourType == 4 ? RasterKind::Greyscale : RasterKind::Colour;
}

RasterKind TiffKind(std::ifstream& in, const unsigned char* header, std::streamsize n)
{
  const bool bigEndian = header[0] == 'M';
  const bool big = Unsigned(header + 2, 2, bigEndian) == 43; // BigTIFF
  if (n < (big ? 16 : 8))
  {
    return RasterKind::Unreadable;
  }
  const std::uint64_t directory = big ? Unsigned(header + 8, 8, bigEndian) : Unsigned(header + 4, 4, bigEndian);
  const int countSize = big ? 8 : 2, entrySize = big ? 20 : 12, valueAt = big ? 12 : 8;
  std::vector<unsigned char> bytes;
  if (!ReadAt(in, directory, countSize, bytes))
  {
    return RasterKind::Unreadable;
  }
  const std::uint64_t entries = Unsigned(bytes.data(), countSize, bigEndian);
  if (entries == 0 || entries > MaximumEntries ||
      !ReadAt(in, directory + countSize, static_cast<std::size_t>(entries) * entrySize, bytes))
  {
    return RasterKind::Unreadable;
  }
  long photometric = -1, samples = 1; // SamplesPerPixel defaults to 1
  for (std::uint64_t e = 0; e < entries; ++e)
  {
    const unsigned char* entry = bytes.data() + e * entrySize;
    const std::uint64_t tag = Unsigned(entry, 2, bigEndian);
    const std::uint64_t type = Unsigned(entry + 2, 2, bigEndian);
    if (tag != PhotometricTag && tag != SamplesPerPixelTag)
    {
      continue;
    }
    // SHORT (3) or LONG (4), left-justified in the value field.
    const int size = type == 3 ? 2 : type == 4 ? 4 : 0;
    if (size == 0)
    {
      return RasterKind::Unreadable;
    }
    const long value = static_cast<long>(Unsigned(entry + valueAt, size, bigEndian));
    (tag == PhotometricTag ? photometric : samples) = value;
  }
  if (photometric < 0)
  {
    return RasterKind::Unreadable;
  }
  // WhiteIsZero or BlackIsZero, one sample (or grey + one extra sample, alpha).
  return (photometric == 0 || photometric == 1) && (samples == 1 || samples == 2)
    ? RasterKind::Greyscale
    : RasterKind::Colour;
}
} // namespace

RasterKind ReadRasterKind(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  unsigned char header[32] = {};
  in.read(reinterpret_cast<char*>(header), sizeof(header));
  const std::streamsize n = in.gcount();
  if (n >= 8 && std::memcmp(header, "\x89PNG\r\n\x1a\n", 8) == 0)
  {
    return PngKind(header, n);
  }
  if (n >= 4 && (std::memcmp(header, "II", 2) == 0 || std::memcmp(header, "MM", 2) == 0))
  {
    const std::uint64_t magic = Unsigned(header + 2, 2, header[0] == 'M');
    if (magic == 42 || magic == 43)
    {
      return TiffKind(in, header, n);
    }
  }
  return RasterKind::Unreadable;
}
} // namespace af
