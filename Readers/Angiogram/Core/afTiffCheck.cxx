#include "afTiffCheck.h"

#include "afText.h"

#include <set>
#include <sstream>

namespace af
{
namespace
{
class Bytes
{
public:
  Bytes(const std::vector<unsigned char>& bytes, bool big)
    : Data(bytes)
    , Big(big)
  {
  }
  bool Has(std::uint64_t pos, std::uint64_t n) const
  {
    return pos <= Data.size() && n <= Data.size() - pos;
  }
  std::uint32_t Get(std::uint64_t pos, int size) const
  {
    std::uint32_t value = 0;
    for (int i = 0; i < size; ++i)
    {
      const std::uint32_t b = Data[static_cast<std::size_t>(pos) + (Big ? i : size - 1 - i)];
      value = value << 8 | b;
    }
    return value;
  }

private:
  const std::vector<unsigned char>& Data;
  bool Big;
};

/// Bytes of one value of a TIFF field type; 0 for types classic TIFF does not define.
int TypeSize(int type)
{
  switch (type)
  {
    case 1:
    case 2:
    case 6:
    case 7:
      return 1;
    case 3:
    case 8:
      return 2;
    case 4:
    case 9:
    case 11:
    case 13:
      return 4;
    case 5:
    case 10:
    case 12:
      return 8;
    default:
      return 0;
  }
}

struct Field
{
  int Type = 0;
  std::uint64_t Count = 0;
  std::uint64_t At = 0; ///< where the values are (inside the entry when they fit in 4 bytes)
};

std::string CompressionName(int code)
{
  switch (code)
  {
    case 1:
      return "none";
    case 5:
      return "LZW";
    case 7:
      return "JPEG";
    case 8:
    case 32946:
      return "Deflate";
    case 32773:
      return "PackBits";
    default:
      return "";
  }
}
} // namespace

bool CheckTiffBytes(const std::vector<unsigned char>& data, const std::string& name,
                    TiffHeader& header, std::string& error, std::uint64_t maximumBytes)
{
  const std::string quoted = "'" + name + "'";
  header = TiffHeader();
  if (data.size() < 8 ||
      !((data[0] == 'I' && data[1] == 'I') || (data[0] == 'M' && data[1] == 'M')))
  {
    error = quoted + " is not a TIFF file (no 'II' or 'MM' byte order mark)";
    return false;
  }
  const Bytes b(data, data[0] == 'M');
  const std::uint32_t magic = b.Get(2, 2);
  if (magic == 43)
  {
    error = quoted + " is a BigTIFF file, which this reader does not read; save it as classic TIFF";
    return false;
  }
  if (magic != 42)
  {
    error = quoted + " is not a TIFF file (its version is " + std::to_string(magic) + ", not 42)";
    return false;
  }
  std::uint64_t ifd = b.Get(4, 4);
  std::set<std::uint64_t> seen;
  double totalBytes = 0;
  constexpr int MaximumPages = 4096;
  while (ifd != 0)
  {
    const std::string page = quoted + " page " + std::to_string(header.Pages + 1);
    // What leaves the file unreadable as a whole (directories, tags, strips beyond its end).
    const std::string unreadable =
      "cannot read " + quoted + " as TIFF: page " + std::to_string(header.Pages + 1);
    if (!seen.insert(ifd).second)
    {
      error = unreadable + ": its directory offset " + std::to_string(ifd) +
        " points back to an earlier page (a loop); the file is corrupt";
      return false;
    }
    if (header.Pages >= MaximumPages)
    {
      error = quoted + " holds more than " + std::to_string(MaximumPages) +
        " pages, more than any angiogram run; the file is corrupt";
      return false;
    }
    if (!b.Has(ifd, 2) || !b.Has(ifd + 2, std::uint64_t(b.Get(ifd, 2)) * 12 + 4))
    {
      error = unreadable + ": its image file directory at byte " + std::to_string(ifd) +
        " lies beyond the end of the file (" + std::to_string(data.size()) +
        " bytes); the file is truncated or corrupt";
      return false;
    }
    const std::uint32_t entries = b.Get(ifd, 2);
    Field width, height, bits, samples, compression, photometric, format, offsets, counts,
      tileOffsets, tileCounts;
    for (std::uint32_t e = 0; e < entries; ++e)
    {
      const std::uint64_t at = ifd + 2 + 12 * std::uint64_t(e);
      Field f;
      f.Type = static_cast<int>(b.Get(at + 2, 2));
      f.Count = b.Get(at + 4, 4);
      const int size = TypeSize(f.Type);
      if (size == 0)
      {
        continue; // a type libtiff ignores too
      }
      f.At = f.Count * size <= 4 ? at + 8 : b.Get(at + 8, 4);
      if (!b.Has(f.At, f.Count * size))
      {
        error = unreadable + ": tag " + std::to_string(b.Get(at, 2)) + " has " +
          std::to_string(f.Count) + " values at byte " + std::to_string(f.At) +
          ", beyond the end of the file (" + std::to_string(data.size()) +
          " bytes); the file is truncated or corrupt";
        return false;
      }
      switch (b.Get(at, 2))
      {
        case 256:
          width = f;
          break;
        case 257:
          height = f;
          break;
        case 258:
          bits = f;
          break;
        case 259:
          compression = f;
          break;
        case 262:
          photometric = f;
          break;
        case 273:
          offsets = f;
          break;
        case 277:
          samples = f;
          break;
        case 279:
          counts = f;
          break;
        case 324:
          tileOffsets = f;
          break;
        case 325:
          tileCounts = f;
          break;
        case 339:
          format = f;
          break;
        default:
          break;
      }
    }
    // The first value of an integer field (SHORT or LONG), or `absent`.
    const auto value = [&](const Field& f, std::uint32_t absent) -> std::uint32_t
    {
      if (f.Count == 0 || (f.Type != 3 && f.Type != 4 && f.Type != 1))
      {
        return absent;
      }
      return b.Get(f.At, TypeSize(f.Type));
    };
    const std::uint32_t w = value(width, 0), h = value(height, 0);
    const int bitsPerSample = static_cast<int>(value(bits, 1));
    const int samplesPerPixel = static_cast<int>(value(samples, 1));
    const int code = static_cast<int>(value(compression, 1));
    const int interpretation = static_cast<int>(value(photometric, 1));
    const int sampleFormat = static_cast<int>(value(format, 1));
    std::ostringstream problem;
    if (w == 0 || h == 0)
    {
      problem << "its ImageWidth x ImageLength is " << w << " x " << h
              << " (missing or zero); the file is corrupt";
    }
    else if (CompressionName(code).empty())
    {
      problem << "it uses TIFF compression " << code
              << ", which this reader does not decode (it decodes none, LZW, PackBits, Deflate "
                 "and JPEG); save the angiogram uncompressed or with LZW";
    }
    else if (interpretation != 0 && interpretation != 1 && interpretation != 2)
    {
      problem << "its PhotometricInterpretation is " << interpretation
              << " (palette, CMYK, YCbCr, ...), not greyscale; save the angiogram as greyscale";
    }
    else if (bitsPerSample != 8 && bitsPerSample != 16 && bitsPerSample != 32)
    {
      problem << "it has " << bitsPerSample
              << " bits per sample; this reader reads 8- and 16-bit integers and 32-bit floats";
    }
    else if (samplesPerPixel < 1 || samplesPerPixel > 4)
    {
      problem << "it has " << samplesPerPixel
              << " samples per pixel; an angiogram has one (grey), or RGB with R = G = B";
    }
    else if (sampleFormat < 1 || sampleFormat > 3 || (sampleFormat == 3 && bitsPerSample != 32))
    {
      problem << "its SampleFormat " << sampleFormat << " with " << bitsPerSample
              << " bits is not an integer or 32-bit float sample";
    }
    if (!problem.str().empty())
    {
      error = page + ": " + problem.str();
      return false;
    }
    // The pixel data: strips, or tiles, inside the file, and all of it for uncompressed pages.
    const bool tiled = tileOffsets.Count > 0;
    const Field& where = tiled ? tileOffsets : offsets;
    const Field& sizes = tiled ? tileCounts : counts;
    if (where.Count == 0 || sizes.Count != where.Count || (where.Type != 3 && where.Type != 4) ||
        (sizes.Type != 3 && sizes.Type != 4))
    {
      error = page + ": its " +
        (tiled ? "TileOffsets and TileByteCounts" : "StripOffsets and StripByteCounts") +
        " are missing or do not match; the file is corrupt";
      return false;
    }
    const double pageBytes = double(w) * h * samplesPerPixel * (bitsPerSample / 8);
    totalBytes += pageBytes;
    if (totalBytes > static_cast<double>(maximumBytes))
    {
      std::ostringstream msg;
      msg << quoted << " holds more than " << (maximumBytes >> 20)
          << " MiB of decoded pixels, more than this reader decodes";
      error = msg.str();
      return false;
    }
    double stored = 0;
    for (std::uint64_t i = 0; i < where.Count; ++i)
    {
      const std::uint64_t start = b.Get(where.At + i * TypeSize(where.Type), TypeSize(where.Type));
      const std::uint64_t length = b.Get(sizes.At + i * TypeSize(sizes.Type), TypeSize(sizes.Type));
      if (!b.Has(start, length))
      {
        error = unreadable + ": " + (tiled ? "tile " : "strip ") + std::to_string(i) + " (" +
          std::to_string(length) + " bytes at byte " + std::to_string(start) +
          ") lies beyond the end of the file (" + std::to_string(data.size()) +
          " bytes); the file is truncated or corrupt";
        return false;
      }
      stored += static_cast<double>(length);
    }
    if (code == 1 && !tiled && stored < pageBytes)
    {
      std::ostringstream msg;
      msg << page << ": its strips hold " << stored << " bytes, but " << w << " x " << h << " x "
          << samplesPerPixel << " samples of " << bitsPerSample << " bits need " << pageBytes
          << "; the file is truncated or corrupt";
      error = msg.str();
      return false;
    }
    if (header.Pages == 0)
    {
      header.Width = w;
      header.Height = h;
      header.BitsPerSample = bitsPerSample;
      header.SamplesPerPixel = samplesPerPixel;
      header.Compression = code;
      header.Photometric = interpretation;
      header.SampleFormat = sampleFormat;
    }
    ++header.Pages;
    ifd = b.Get(ifd + 2 + 12 * std::uint64_t(entries), 4);
  }
  if (header.Pages == 0)
  {
    error = quoted + " holds no image (its first directory offset is 0)";
    return false;
  }
  return true;
}

bool CheckTiffFile(const std::string& path, TiffHeader& header, std::string& error,
                   std::uint64_t maximumBytes)
{
  std::vector<unsigned char> bytes;
  return ReadFileBytes(path, bytes, error) &&
    CheckTiffBytes(bytes, path, header, error, maximumBytes);
}
} // namespace af
