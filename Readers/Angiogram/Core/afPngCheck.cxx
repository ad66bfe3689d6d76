#include "afPngCheck.h"

#include "afText.h"

#include <zlib.h>

#include <array>

namespace af
{
namespace
{
std::uint32_t U32(const std::vector<unsigned char>& b, std::size_t pos)
{
  return std::uint32_t(b[pos]) << 24 | std::uint32_t(b[pos + 1]) << 16 |
    std::uint32_t(b[pos + 2]) << 8 | b[pos + 3];
}

bool ValidDepth(int colourType, int depth)
{
  switch (colourType)
  {
    case 0:
      return depth == 1 || depth == 2 || depth == 4 || depth == 8 || depth == 16;
    case 3:
      return depth == 1 || depth == 2 || depth == 4 || depth == 8;
    case 2:
    case 4:
    case 6:
      return depth == 8 || depth == 16;
    default:
      return false;
  }
}

/// The rows libpng will ask zlib for: one segment per (Adam7) pass, each row a filter byte and
/// its samples.
struct RowWalker
{
  struct Pass
  {
    std::uint64_t Rows = 0, RowBytes = 0;
  };
  std::vector<Pass> Passes;
  std::size_t PassIndex = 0;
  std::uint64_t Row = 0, InRow = 0; ///< position within the current pass
  std::uint64_t Expected = 0, Seen = 0;
  bool BadFilter = false;

  explicit RowWalker(const PngHeader& h)
  {
    const std::uint64_t bitsPerPixel = std::uint64_t(h.Channels()) * h.BitDepth;
    const auto add = [&](std::uint64_t width, std::uint64_t height)
    {
      if (width > 0 && height > 0)
      {
        Pass p{ height, (width * bitsPerPixel + 7) / 8 };
        Expected += p.Rows * (1 + p.RowBytes);
        Passes.push_back(p);
      }
    };
    if (!h.Interlaced)
    {
      add(h.Width, h.Height);
      return;
    }
    const int adam7[7][4] = { { 0, 0, 8, 8 }, { 4, 0, 8, 8 }, { 0, 4, 4, 8 }, { 2, 0, 4, 4 },
                              { 0, 2, 2, 4 }, { 1, 0, 2, 2 }, { 0, 1, 1, 2 } };
    for (const auto& p : adam7)
    {
      const auto count = [](std::uint64_t size, int start, int step)
      { return size > std::uint64_t(start) ? (size - start + step - 1) / step : 0; };
      add(count(h.Width, p[0], p[2]), count(h.Height, p[1], p[3]));
    }
  }

  /// Account for `n` inflated bytes; false once past the image or at a bad filter byte.
  bool Feed(const unsigned char* data, std::size_t n)
  {
    for (std::size_t i = 0; i < n; ++i)
    {
      if (PassIndex >= Passes.size())
      {
        return false; // more data than the image holds
      }
      if (InRow == 0 && data[i] > 4)
      {
        BadFilter = true;
        return false;
      }
      ++Seen;
      if (++InRow == 1 + Passes[PassIndex].RowBytes)
      {
        InRow = 0;
        if (++Row == Passes[PassIndex].Rows)
        {
          Row = 0;
          ++PassIndex;
        }
      }
    }
    return true;
  }
};
} // namespace

int PngHeader::Channels() const
{
  switch (ColourType)
  {
    case 2:
      return 3;
    case 4:
      return 2;
    case 6:
      return 4;
    default:
      return 1; // grey, and indexed (one index per pixel)
  }
}

bool CheckPngBytes(const std::vector<unsigned char>& b, const std::string& name, PngHeader& h,
                   std::string& error, std::uint64_t maximumBytes)
{
  const std::string what = "'" + name + "' ";
  const auto fail = [&](const std::string& message)
  {
    error = what + message;
    return false;
  };
  static const unsigned char signature[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
  if (b.size() < 8 || !std::equal(signature, signature + 8, b.begin()))
  {
    return fail("is not a PNG file (no PNG signature)");
  }
  h = PngHeader();
  bool haveHeader = false, havePalette = false, haveEnd = false, idatEnded = false;
  std::vector<std::pair<std::size_t, std::uint32_t>> idat; // offset, length
  std::size_t pos = 8;
  while (pos < b.size() && !haveEnd)
  {
    if (b.size() - pos < 12)
    {
      return fail("is truncated (a chunk header is cut off at byte " + std::to_string(pos) + ")");
    }
    const std::uint32_t length = U32(b, pos);
    const std::string type(reinterpret_cast<const char*>(&b[pos + 4]), 4);
    if (length > 0x7FFFFFFFu || b.size() - pos - 12 < length)
    {
      return fail("is truncated (chunk '" + type + "' runs past the end of the file)");
    }
    for (char c : type)
    {
      if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z')))
      {
        return fail("is corrupt (a chunk type is not four letters at byte " + std::to_string(pos) +
                    ")");
      }
    }
    const std::size_t data = pos + 8;
    const uLong crc = crc32(crc32(0L, Z_NULL, 0), &b[pos + 4], 4 + length);
    if (crc != U32(b, data + length))
    {
      return fail("is corrupt (chunk '" + type + "' fails its CRC check)");
    }
    const bool critical = (type[0] & 0x20) == 0;
    if (!haveHeader && type != "IHDR")
    {
      return fail("is corrupt (it does not start with an IHDR chunk)");
    }
    if (type == "IHDR")
    {
      if (haveHeader || length != 13)
      {
        return fail("is corrupt (a second or malformed IHDR chunk)");
      }
      haveHeader = true;
      h.Width = U32(b, data);
      h.Height = U32(b, data + 4);
      h.BitDepth = b[data + 8];
      h.ColourType = b[data + 9];
      h.Interlaced = b[data + 12] == 1;
      if (h.Width == 0 || h.Height == 0 || h.Width > 0x7FFFFFFFu || h.Height > 0x7FFFFFFFu)
      {
        return fail("has an invalid size " + std::to_string(h.Width) + " x " +
                    std::to_string(h.Height));
      }
      if (!ValidDepth(h.ColourType, h.BitDepth) || b[data + 10] != 0 || b[data + 11] != 0 ||
          b[data + 12] > 1)
      {
        return fail("has an invalid IHDR (colour type " + std::to_string(h.ColourType) +
                    ", bit depth " + std::to_string(h.BitDepth) + ")");
      }
      const std::uint64_t samples = std::uint64_t(h.Width) * h.Height *
        (h.ColourType == 3 ? 3 : h.Channels()) * (h.BitDepth == 16 ? 2 : 1);
      if (samples > maximumBytes)
      {
        return fail("claims " + std::to_string(h.Width) + " x " + std::to_string(h.Height) +
                    " pixels, more than this reader decodes (" +
                    std::to_string(maximumBytes >> 20) + " MiB)");
      }
    }
    else if (type == "PLTE")
    {
      if (length == 0 || length % 3 != 0 || length > 768 || !idat.empty() || h.ColourType == 0 ||
          h.ColourType == 4)
      {
        return fail("has an invalid PLTE chunk");
      }
      havePalette = true;
    }
    else if (type == "IDAT")
    {
      if (idatEnded)
      {
        return fail("is corrupt (its IDAT chunks are not consecutive)");
      }
      if (h.ColourType == 3 && !havePalette)
      {
        return fail("is corrupt (an indexed-colour image without a palette)");
      }
      idat.emplace_back(data, length);
    }
    else if (type == "IEND")
    {
      haveEnd = true;
    }
    else if (critical)
    {
      return fail("has a critical chunk '" + type + "' this reader does not know");
    }
    if (!idat.empty() && type != "IDAT")
    {
      idatEnded = true;
    }
    pos = data + length + 4;
  }
  if (!haveEnd)
  {
    return fail("is truncated (no IEND chunk)");
  }
  if (idat.empty())
  {
    return fail("holds no image data (no IDAT chunk)");
  }

  // Inflate the image data, counting rows and checking each row's filter type.
  RowWalker walker(h);
  z_stream z{};
  if (inflateInit(&z) != Z_OK)
  {
    return fail("cannot be checked (zlib failed to start)");
  }
  std::array<unsigned char, 1 << 16> out;
  int status = Z_OK;
  bool overflow = false;
  for (std::size_t k = 0; k < idat.size() && status == Z_OK && !overflow; ++k)
  {
    z.next_in = const_cast<Bytef*>(&b[idat[k].first]);
    z.avail_in = idat[k].second;
    do
    {
      z.next_out = out.data();
      z.avail_out = static_cast<uInt>(out.size());
      status = inflate(&z, Z_NO_FLUSH);
      if (status == Z_BUF_ERROR)
      {
        status = Z_OK; // no progress without more input: the next chunk
        break;
      }
      if (status != Z_OK && status != Z_STREAM_END)
      {
        break;
      }
      overflow = !walker.Feed(out.data(), out.size() - z.avail_out);
    } while (status == Z_OK && !overflow && (z.avail_in > 0 || z.avail_out == 0));
  }
  inflateEnd(&z);
  if (walker.BadFilter)
  {
    return fail("is corrupt (a row has an invalid filter type)");
  }
  if (status != Z_OK && status != Z_STREAM_END)
  {
    return fail("is corrupt (its compressed image data does not inflate: " +
                std::string(z.msg ? z.msg : "zlib error") + ")");
  }
  if (overflow)
  {
    return fail("is corrupt (it holds more image data than its size needs)");
  }
  if (walker.Seen != walker.Expected)
  {
    return fail("is truncated (its image data ends after " + std::to_string(walker.Seen) + " of " +
                std::to_string(walker.Expected) + " bytes)");
  }
  return true;
}

bool CheckPngFile(const std::string& path, PngHeader& header, std::string& error,
                  std::uint64_t maximumBytes)
{
  std::vector<unsigned char> bytes;
  return ReadFileBytes(path, bytes, error) &&
    CheckPngBytes(bytes, path, header, error, maximumBytes);
}
} // namespace af
