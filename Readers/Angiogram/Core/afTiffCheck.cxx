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
  std::size_t Size() const { return Data.size(); }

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

constexpr int MaximumPages = 4096;

/// The byte order mark and the version; false, with the message, for what is not classic TIFF.
bool CheckSignature(const std::vector<unsigned char>& data, const std::string& quoted,
                    std::string& error)
{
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
  return true;
}

/// How the messages name a page.
struct PageNames
{
  std::string Page;
  /// What leaves the file unreadable as a whole (directories, tags, strips beyond its end).
  std::string Unreadable;
};

PageNames NamesOfPage(const std::string& quoted, int number)
{
  PageNames names;
  names.Page = quoted + " page " + std::to_string(number);
  names.Unreadable = "cannot read " + quoted + " as TIFF: page " + std::to_string(number);
  return names;
}

/// The directory at `ifd`: not seen before, within the page limit and inside the file.
bool CheckDirectory(const Bytes& b, std::uint64_t ifd, int pages, std::set<std::uint64_t>& seen,
                    const std::string& quoted, const PageNames& names, std::string& error)
{
  if (!seen.insert(ifd).second)
  {
    error = names.Unreadable + ": its directory offset " + std::to_string(ifd) +
      " points back to an earlier page (a loop); the file is corrupt";
    return false;
  }
  if (pages >= MaximumPages)
  {
    error = quoted + " holds more than " + std::to_string(MaximumPages) +
      " pages, more than any angiogram run; the file is corrupt";
    return false;
  }
  if (!b.Has(ifd, 2) || !b.Has(ifd + 2, std::uint64_t(b.Get(ifd, 2)) * 12 + 4))
  {
    error = names.Unreadable + ": its image file directory at byte " + std::to_string(ifd) +
      " lies beyond the end of the file (" + std::to_string(b.Size()) +
      " bytes); the file is truncated or corrupt";
    return false;
  }
  return true;
}

/// The fields of a directory that the check reads.
struct PageFields
{
  std::uint32_t Entries = 0;
  Field Width, Height, Bits, Samples, Compression, Photometric, Format, Offsets, Counts,
    TileOffsets, TileCounts;
};

/// Where `tag` is kept in `fields`; null for a tag the check does not read.
Field* FieldOfTag(PageFields& fields, std::uint32_t tag)
{
  switch (tag)
  {
    case 256:
      return &fields.Width;
    case 257:
      return &fields.Height;
    case 258:
      return &fields.Bits;
    case 259:
      return &fields.Compression;
    case 262:
      return &fields.Photometric;
    case 273:
      return &fields.Offsets;
    case 277:
      return &fields.Samples;
    case 279:
      return &fields.Counts;
    case 324:
      return &fields.TileOffsets;
    case 325:
      return &fields.TileCounts;
    case 339:
      return &fields.Format;
    default:
      return nullptr;
  }
}

/// The directory's entries, each with its values inside the file.
bool ReadFields(const Bytes& b, std::uint64_t ifd, const PageNames& names, PageFields& fields,
                std::string& error)
{
  fields.Entries = b.Get(ifd, 2);
  for (std::uint32_t e = 0; e < fields.Entries; ++e)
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
      error = names.Unreadable + ": tag " + std::to_string(b.Get(at, 2)) + " has " +
        std::to_string(f.Count) + " values at byte " + std::to_string(f.At) +
        ", beyond the end of the file (" + std::to_string(b.Size()) +
        " bytes); the file is truncated or corrupt";
      return false;
    }
    if (Field* kept = FieldOfTag(fields, b.Get(at, 2)))
    {
      *kept = f;
    }
  }
  return true;
}

/// The first value of an integer field (SHORT or LONG), or `absent`.
std::uint32_t FirstValue(const Bytes& b, const Field& f, std::uint32_t absent)
{
  if (f.Count == 0 || (f.Type != 3 && f.Type != 4 && f.Type != 1))
  {
    return absent;
  }
  return b.Get(f.At, TypeSize(f.Type));
}

/// What a page holds: its size, samples, compression, photometric interpretation and format.
struct PageFormat
{
  std::uint32_t Width, Height;
  int BitsPerSample, SamplesPerPixel, Compression, Photometric, SampleFormat;
};

PageFormat FormatOfPage(const Bytes& b, const PageFields& fields)
{
  PageFormat format;
  format.Width = FirstValue(b, fields.Width, 0);
  format.Height = FirstValue(b, fields.Height, 0);
  format.BitsPerSample = static_cast<int>(FirstValue(b, fields.Bits, 1));
  format.SamplesPerPixel = static_cast<int>(FirstValue(b, fields.Samples, 1));
  format.Compression = static_cast<int>(FirstValue(b, fields.Compression, 1));
  format.Photometric = static_cast<int>(FirstValue(b, fields.Photometric, 1));
  format.SampleFormat = static_cast<int>(FirstValue(b, fields.Format, 1));
  return format;
}

/// Why this reader cannot decode a page of the format, or "".
std::string FormatProblem(const PageFormat& format)
{
  const std::uint32_t w = format.Width, h = format.Height;
  const int bitsPerSample = format.BitsPerSample;
  const int samplesPerPixel = format.SamplesPerPixel;
  const int code = format.Compression;
  const int interpretation = format.Photometric;
  const int sampleFormat = format.SampleFormat;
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
  return problem.str();
}

/// Every strip or tile (`where` and `sizes`) inside the file; `stored` sums their bytes.
bool StripsInFile(const Bytes& b, const Field& where, const Field& sizes, bool tiled,
                  const PageNames& names, double& stored, std::string& error)
{
  for (std::uint64_t i = 0; i < where.Count; ++i)
  {
    const std::uint64_t start = b.Get(where.At + i * TypeSize(where.Type), TypeSize(where.Type));
    const std::uint64_t length = b.Get(sizes.At + i * TypeSize(sizes.Type), TypeSize(sizes.Type));
    if (!b.Has(start, length))
    {
      error = names.Unreadable + ": " + (tiled ? "tile " : "strip ") + std::to_string(i) + " (" +
        std::to_string(length) + " bytes at byte " + std::to_string(start) +
        ") lies beyond the end of the file (" + std::to_string(b.Size()) +
        " bytes); the file is truncated or corrupt";
      return false;
    }
    stored += static_cast<double>(length);
  }
  return true;
}

/// The pixel data: strips, or tiles, inside the file, and all of it for uncompressed pages;
/// `totalBytes`, the decoded bytes of the pages so far, within `maximumBytes`.
bool CheckPixelData(const Bytes& b, const PageFields& fields, const PageFormat& format,
                    const std::string& quoted, const PageNames& names, std::uint64_t maximumBytes,
                    double& totalBytes, std::string& error)
{
  const std::uint32_t w = format.Width, h = format.Height;
  const int bitsPerSample = format.BitsPerSample;
  const int samplesPerPixel = format.SamplesPerPixel;
  const bool tiled = fields.TileOffsets.Count > 0;
  const Field& where = tiled ? fields.TileOffsets : fields.Offsets;
  const Field& sizes = tiled ? fields.TileCounts : fields.Counts;
  if (where.Count == 0 || sizes.Count != where.Count || (where.Type != 3 && where.Type != 4) ||
      (sizes.Type != 3 && sizes.Type != 4))
  {
    error = names.Page + ": its " +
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
  if (!StripsInFile(b, where, sizes, tiled, names, stored, error))
  {
    return false;
  }
  if (format.Compression == 1 && !tiled && stored < pageBytes)
  {
    std::ostringstream msg;
    msg << names.Page << ": its strips hold " << stored << " bytes, but " << w << " x " << h
        << " x " << samplesPerPixel << " samples of " << bitsPerSample << " bits need " << pageBytes
        << "; the file is truncated or corrupt";
    error = msg.str();
    return false;
  }
  return true;
}
} // namespace

bool CheckTiffBytes(const std::vector<unsigned char>& data, const std::string& name,
                    TiffHeader& header, std::string& error, std::uint64_t maximumBytes)
{
  const std::string quoted = "'" + name + "'";
  header = TiffHeader();
  if (!CheckSignature(data, quoted, error))
  {
    return false;
  }
  const Bytes b(data, data[0] == 'M');
  std::uint64_t ifd = b.Get(4, 4);
  std::set<std::uint64_t> seen;
  double totalBytes = 0;
  while (ifd != 0)
  {
    const PageNames names = NamesOfPage(quoted, header.Pages + 1);
    PageFields fields;
    if (!CheckDirectory(b, ifd, header.Pages, seen, quoted, names, error) ||
        !ReadFields(b, ifd, names, fields, error))
    {
      return false;
    }
    const PageFormat format = FormatOfPage(b, fields);
    const std::string problem = FormatProblem(format);
    if (!problem.empty())
    {
      error = names.Page + ": " + problem;
      return false;
    }
    if (!CheckPixelData(b, fields, format, quoted, names, maximumBytes, totalBytes, error))
    {
      return false;
    }
    if (header.Pages == 0)
    {
      header.Width = format.Width;
      header.Height = format.Height;
      header.BitsPerSample = format.BitsPerSample;
      header.SamplesPerPixel = format.SamplesPerPixel;
      header.Compression = format.Compression;
      header.Photometric = format.Photometric;
      header.SampleFormat = format.SampleFormat;
    }
    ++header.Pages;
    ifd = b.Get(ifd + 2 + 12 * std::uint64_t(fields.Entries), 4);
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
