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

/// A chunk that passed its checks: its length, its type and where its data start.
struct ChunkHead
{
  std::uint32_t Length = 0;
  std::string Type;
  std::size_t Data = 0;
};

/// The chunk at `pos`: inside the file, its type four letters and its CRC right; else the
/// problem.
std::string ReadChunkHead(const std::vector<unsigned char>& b, std::size_t pos, ChunkHead& chunk)
{
  if (b.size() - pos < 12)
  {
    return "is truncated (a chunk header is cut off at byte " + std::to_string(pos) + ")";
  }
  const std::uint32_t length = U32(b, pos);
  const std::string type(reinterpret_cast<const char*>(&b[pos + 4]), 4);
  if (length > 0x7FFFFFFFu || b.size() - pos - 12 < length)
  {
    return "is truncated (chunk '" + type + "' runs past the end of the file)";
  }
  for (char c : type)
  {
    if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z')))
    {
      return "is corrupt (a chunk type is not four letters at byte " + std::to_string(pos) + ")";
    }
  }
  const std::size_t data = pos + 8;
  const uLong crc = crc32(crc32(0L, Z_NULL, 0), &b[pos + 4], 4 + length);
  if (crc != U32(b, data + length))
  {
    return "is corrupt (chunk '" + type + "' fails its CRC check)";
  }
  chunk.Length = length;
  chunk.Type = type;
  chunk.Data = data;
  return "";
}

/// The IHDR chunk's size, depth, colour type and interlace into `h`; else the problem.
std::string ReadHeader(const std::vector<unsigned char>& b, const ChunkHead& chunk,
                       std::uint64_t maximumBytes, bool& haveHeader, PngHeader& h)
{
  if (haveHeader || chunk.Length != 13)
  {
    return "is corrupt (a second or malformed IHDR chunk)";
  }
  haveHeader = true;
  const std::size_t data = chunk.Data;
  h.Width = U32(b, data);
  h.Height = U32(b, data + 4);
  h.BitDepth = b[data + 8];
  h.ColourType = b[data + 9];
  h.Interlaced = b[data + 12] == 1;
  if (h.Width == 0 || h.Height == 0 || h.Width > 0x7FFFFFFFu || h.Height > 0x7FFFFFFFu)
  {
    return "has an invalid size " + std::to_string(h.Width) + " x " + std::to_string(h.Height);
  }
  if (!ValidDepth(h.ColourType, h.BitDepth) || b[data + 10] != 0 || b[data + 11] != 0 ||
      b[data + 12] > 1)
  {
    return "has an invalid IHDR (colour type " + std::to_string(h.ColourType) + ", bit depth " +
      std::to_string(h.BitDepth) + ")";
  }
  const std::uint64_t samples = std::uint64_t(h.Width) * h.Height *
    (h.ColourType == 3 ? 3 : h.Channels()) * (h.BitDepth == 16 ? 2 : 1);
  if (samples > maximumBytes)
  {
    return "claims " + std::to_string(h.Width) + " x " + std::to_string(h.Height) +
      " pixels, more than this reader decodes (" + std::to_string(maximumBytes >> 20) + " MiB)";
  }
  return "";
}

/// What the walk over the chunks has seen so far.
struct ChunkWalk
{
  bool HaveHeader = false, HavePalette = false, HaveEnd = false, IdatEnded = false;
  std::vector<std::pair<std::size_t, std::uint32_t>> Idat; // offset, length
};

/// Account for one chunk in the walk; the problem, or "".
std::string WalkChunk(const std::vector<unsigned char>& b, const ChunkHead& chunk,
                      std::uint64_t maximumBytes, ChunkWalk& walk, PngHeader& h)
{
  const std::string& type = chunk.Type;
  const std::uint32_t length = chunk.Length;
  const bool critical = (type[0] & 0x20) == 0;
  if (!walk.HaveHeader && type != "IHDR")
  {
    return "is corrupt (it does not start with an IHDR chunk)";
  }
  if (type == "IHDR")
  {
    const std::string problem = ReadHeader(b, chunk, maximumBytes, walk.HaveHeader, h);
    if (!problem.empty())
    {
      return problem;
    }
  }
  else if (type == "PLTE")
  {
    if (length == 0 || length % 3 != 0 || length > 768 || !walk.Idat.empty() || h.ColourType == 0 ||
        h.ColourType == 4)
    {
      return "has an invalid PLTE chunk";
    }
    walk.HavePalette = true;
  }
  else if (type == "IDAT")
  {
    if (walk.IdatEnded)
    {
      return "is corrupt (its IDAT chunks are not consecutive)";
    }
    if (h.ColourType == 3 && !walk.HavePalette)
    {
      return "is corrupt (an indexed-colour image without a palette)";
    }
    walk.Idat.emplace_back(chunk.Data, length);
  }
  else if (type == "IEND")
  {
    walk.HaveEnd = true;
  }
  else if (critical)
  {
    return "has a critical chunk '" + type + "' this reader does not know";
  }
  if (!walk.Idat.empty() && type != "IDAT")
  {
    walk.IdatEnded = true;
  }
  return "";
}

/// Walk the chunks up to IEND, the header into `h` and the image data's chunks into `walk`; the
/// problem, or "".
std::string WalkChunks(const std::vector<unsigned char>& b, std::uint64_t maximumBytes,
                       ChunkWalk& walk, PngHeader& h)
{
  std::size_t pos = 8;
  while (pos < b.size() && !walk.HaveEnd)
  {
    ChunkHead chunk;
    std::string problem = ReadChunkHead(b, pos, chunk);
    if (problem.empty())
    {
      problem = WalkChunk(b, chunk, maximumBytes, walk, h);
    }
    if (!problem.empty())
    {
      return problem;
    }
    pos = chunk.Data + chunk.Length + 4;
  }
  if (!walk.HaveEnd)
  {
    return "is truncated (no IEND chunk)";
  }
  if (walk.Idat.empty())
  {
    return "holds no image data (no IDAT chunk)";
  }
  return "";
}

/// How the inflation of the image data ended.
struct Inflation
{
  int Status = Z_OK;
  bool Overflow = false;
  const char* Message = nullptr; ///< zlib's
};

/// Inflate the image data into `walker`; false when zlib does not start.
bool InflateImageData(const std::vector<unsigned char>& b,
                      const std::vector<std::pair<std::size_t, std::uint32_t>>& idat,
                      RowWalker& walker, Inflation& inflation)
{
  z_stream z{};
  if (inflateInit(&z) != Z_OK)
  {
    return false;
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
  inflation.Status = status;
  inflation.Overflow = overflow;
  inflation.Message = z.msg;
  return true;
}

/// What is wrong with the inflated image data, or "".
std::string ImageDataProblem(const RowWalker& walker, const Inflation& inflation)
{
  if (walker.BadFilter)
  {
    return "is corrupt (a row has an invalid filter type)";
  }
  if (inflation.Status != Z_OK && inflation.Status != Z_STREAM_END)
  {
    return "is corrupt (its compressed image data does not inflate: " +
      std::string(inflation.Message ? inflation.Message : "zlib error") + ")";
  }
  if (inflation.Overflow)
  {
    return "is corrupt (it holds more image data than its size needs)";
  }
  if (walker.Seen != walker.Expected)
  {
    return "is truncated (its image data ends after " + std::to_string(walker.Seen) + " of " +
      std::to_string(walker.Expected) + " bytes)";
  }
  return "";
}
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
  ChunkWalk walk;
  const std::string problem = WalkChunks(b, maximumBytes, walk, h);
  if (!problem.empty())
  {
    return fail(problem);
  }

  // Inflate the image data, counting rows and checking each row's filter type.
  RowWalker walker(h);
  Inflation inflation;
  if (!InflateImageData(b, walk.Idat, walker, inflation))
  {
    return fail("cannot be checked (zlib failed to start)");
  }
  const std::string damage = ImageDataProblem(walker, inflation);
  if (!damage.empty())
  {
    return fail(damage);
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
