#include "afDicomPixelChecks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace af
{
namespace dicom
{
/// Why the native PixelData's declared length cannot be read as the image the header describes
/// (beyond the end of the file, or not rows x columns x frames x samples x bits / 8), the entry
/// then refused; "" when it can.
std::string CheckPixelDataLength(DicomScanEntry& entry, const std::string& path)
{
  // A toolkit allocates what PixelData declares before it reads it (GDCM: 4 GiB, several times, for
  // a length of 0xFFFFFFF0), so a length the file cannot hold is refused here.
  if (entry.HasPixelData && !entry.PixelDataEncapsulated &&
      entry.PixelDataLength > entry.FileSize - std::min(entry.FileSize, entry.PixelDataOffset))
  {
    entry.Refused = true;
    return "'" + path + "': its PixelData (7FE0,0010) declares " +
      std::to_string(entry.PixelDataLength) + " bytes at byte " +
      std::to_string(entry.PixelDataOffset) + ", beyond the end of the file (" +
      std::to_string(entry.FileSize) + " bytes); the file is truncated or corrupt and is not read";
  }
  // Native pixel data is exactly what the image attributes describe (plus one byte of padding
  // to an even length); any other length would be decoded as the wrong pixels.
  if (entry.HasPixelData && !entry.PixelDataEncapsulated && entry.Rows > 0 && entry.Columns > 0 &&
      entry.BitsAllocated > 0)
  {
    const double frames = std::max(entry.Frames, 1);
    const double expected =
      std::ceil(double(entry.Rows) * entry.Columns * frames * std::max(entry.SamplesPerPixel, 1) *
                entry.BitsAllocated / 8.0);
    const double declared = static_cast<double>(entry.PixelDataLength);
    if (declared < expected || declared > expected + 1)
    {
      std::ostringstream msg;
      msg << "'" << path << "': its PixelData (7FE0,0010) holds " << entry.PixelDataLength
          << " bytes, but Rows x Columns x NumberOfFrames x SamplesPerPixel x BitsAllocated / 8 = "
          << entry.Rows << " x " << entry.Columns << " x " << frames << " x "
          << std::max(entry.SamplesPerPixel, 1) << " x " << entry.BitsAllocated
          << " / 8 = " << expected
          << " bytes: BitsAllocated (0028,0100) or the image size does not match "
          << "the pixel data, which would be read as the wrong pixels; fix the header or export "
             "the image again";
      entry.Refused = true;
      return msg.str();
    }
  }
  return "";
}

namespace
{
/// What in the pixel attributes GDCM fails an assertion on, ending the process: a
/// PlanarConfiguration or PixelRepresentation other than 0 or 1, a BitsAllocated other than 1, 8,
/// 16, 32 or 64, BitsStored beyond BitsAllocated (or below it at 32 bits, or under 4 at 8), a
/// HighBit beyond BitsAllocated, 1-bit colour, a photometric interpretation for another number of
/// samples, a FrameIncrementPointer without NumberOfFrames; "" for none.
std::string PixelLayoutProblem(const DicomScanEntry& e)
{
  const int allocated = e.BitsAllocated, stored = e.BitsStored;
  std::ostringstream why;
  const std::string& pi = e.PhotometricInterpretation;
  const int samples = pi.rfind("MONOCHROME", 0) == 0        ? 1
    : pi == "RGB" || pi == "HSV" || pi.rfind("YBR", 0) == 0 ? 3
    : pi == "ARGB" || pi == "CMYK"                          ? 4
                                                            : 0;
  if (e.PlanarConfiguration > 1)
  {
    why << "its PlanarConfiguration (0028,0006) is " << e.PlanarConfiguration << " (0 or 1)";
  }
  else if (e.PixelRepresentation > 1)
  {
    why << "its PixelRepresentation (0028,0103) is " << e.PixelRepresentation << " (0 or 1)";
  }
  else if (allocated > 0 && allocated != 1 && allocated != 8 && allocated != 16 &&
           allocated != 32 && allocated != 64)
  {
    why << "its BitsAllocated (0028,0100) is " << allocated << " (1, 8, 16, 32 or 64)";
  }
  else if (allocated > 0 && stored >= 0 &&
           (stored < 1 || stored > allocated || (allocated == 32 && stored != 32) ||
            (allocated == 8 && stored < 4)))
  {
    why << "its BitsStored (0028,0101) is " << stored << " with BitsAllocated " << allocated;
  }
  else if (allocated > 0 && e.HighBit >= allocated)
  {
    why << "its HighBit (0028,0102) is " << e.HighBit << " with BitsAllocated " << allocated;
  }
  else if (allocated == 1 && e.SamplesPerPixel != 1)
  {
    why << "it has 1-bit pixels of " << e.SamplesPerPixel << " samples";
  }
  else if (samples != 0 && samples != e.SamplesPerPixel)
  {
    why << "its PhotometricInterpretation (0028,0004) " << pi << " has " << samples
        << " sample(s) a pixel, its SamplesPerPixel (0028,0002) " << e.SamplesPerPixel;
  }
  else if (e.HasFrameIncrementPointer && !e.HasFrames)
  {
    why << "it has a FrameIncrementPointer (0028,0009) but no NumberOfFrames (0028,0008)";
  }
  return why.str();
}

} // namespace

/// Why the image attributes would make a toolkit fail (GDCM asserts and ends the process on a
/// SamplesPerPixel other than 1, 3 or 4, and on a PALETTE COLOR image without its tables), the
/// entry then refused; "" when they do not.
std::string CheckImageAttributes(DicomScanEntry& entry, const std::string& path)
{
  if (entry.SamplesPerPixel != 1 && entry.SamplesPerPixel != 3 && entry.SamplesPerPixel != 4)
  {
    entry.Refused = true;
    return "'" + path + "': its SamplesPerPixel (0028,0002) is " +
      std::to_string(entry.SamplesPerPixel) +
      ", which no image has (1 for grey, 3 for colour); the header is corrupt and the file is not "
      "read";
  }
  const std::string layout = PixelLayoutProblem(entry);
  if (!layout.empty())
  {
    entry.Refused = true;
    return "'" + path + "': " + layout +
      "; GDCM cannot decode such pixel data (the header is corrupt) and the file is not read";
  }
  if (entry.PhotometricInterpretation == "PALETTE COLOR")
  {
    entry.Refused = true;
    return "'" + path +
      "' is a PALETTE COLOR image (colours from a lookup table), not the grey "
      "levels of an angiogram, CT or MR slice; it is not read";
  }
  return "";
}

namespace
{
/// Where the encapsulated (compressed) pixel data starting at `pos` ends: its items (the basic
/// offset table, then one or more fragments), each whole in the file of `size` bytes, closed by a
/// sequence delimiter of no value; npos when they are cut short or malformed. `firstFragment`, when
/// given, gets where the first fragment's value starts.
unsigned long long EndOfFragments(const ReadRange& read, unsigned long long size,
                                  unsigned long long pos, unsigned long long* firstFragment)
{
  constexpr auto none = std::numeric_limits<unsigned long long>::max();
  std::vector<unsigned char> header;
  for (int items = 0; read(pos, 8, header); ++items)
  {
    const Reader item(header);
    const std::uint16_t group = item.U16(0, false), element = item.U16(2, false);
    const std::uint32_t length = item.U32(4, false);
    if (group != 0xFFFE || (element != 0xE000 && element != 0xE0DD))
    {
      return none;
    }
    pos += 8;
    if (element == 0xE0DD)
    {
      // The offset table and a fragment at least; the delimiter has no value.
      return items >= 2 && length == 0 ? pos : none;
    }
    if (items == 1 && firstFragment)
    {
      *firstFragment = pos;
    }
    if (length == 0xFFFFFFFFu || length > size - std::min(size, pos))
    {
      return none;
    }
    pos += length;
  }
  return none;
}

/// RLE: why the first fragment's segment count (its first 4 bytes) cannot be decoded: not
/// SamplesPerPixel x BitsAllocated / 8 segments, 1 to 15 (GDCM divides by it, and indexes by it);
/// A big-endian number of `n` bytes at `at` of `b`.
unsigned long BigEndian(const std::vector<unsigned char>& b, std::size_t at, int n)
{
  unsigned long v = 0;
  for (int k = 0; k < n; ++k)
  {
    v = v << 8 | b[at + k];
  }
  return v;
}

/// JPEG 2000 and JPEG-LS: why the first fragment's codestream (its SIZ or SOF55 segment) is not
/// the image the header describes (Columns, Rows, SamplesPerPixel): openjp2 overflows its buffer on
/// a JPEG 2000 image larger than the header says, after which the process can hang, and GDCM
/// fails an assertion on a JPEG-LS one; "" when it is, when no such segment is found in the
/// fragment's first 512 bytes, or for another transfer syntax.
std::string CheckCodestreamSize(const ReadRange& read, unsigned long long first,
                                DicomScanEntry& entry, const std::string& path)
{
  const std::string& ts = entry.TransferSyntaxUid;
  const bool j2k = ts == "1.2.840.10008.1.2.4.90" || ts == "1.2.840.10008.1.2.4.91";
  const bool jls = ts == "1.2.840.10008.1.2.4.80" || ts == "1.2.840.10008.1.2.4.81";
  // The fragment's own bytes only (its length is the item header's last 4 bytes): a codestream
  // split over fragments goes on in the next one, after an item header.
  std::vector<unsigned char> b, length;
  if ((!j2k && !jls) || first < 4 || !read(first - 4, 4, length))
  {
    return "";
  }
  const unsigned long long fragment = Reader(length).U32(0, false);
  if (!read(first, static_cast<std::size_t>(std::min(512ull, fragment)), b))
  {
    return "";
  }
  // SIZ (FF51) after SOC (FF4F): Lsiz, Rsiz, Xsiz, Ysiz, XOsiz, YOsiz, 4 tile fields, Csiz. SOF55
  // (FFF7): Lf, P, Y, X, Nf.
  const unsigned char marker = j2k ? 0x51 : 0xF7;
  const std::size_t need = j2k ? 2 + 38 : 2 + 8;
  for (std::size_t at = 0; at + need <= b.size(); ++at)
  {
    if (b[at] != 0xFF || b[at + 1] != marker || (j2k && (at < 2 || b[at - 1] != 0x4F)))
    {
      continue;
    }
    const unsigned long columns =
      j2k ? BigEndian(b, at + 6, 4) - BigEndian(b, at + 14, 4) : BigEndian(b, at + 7, 2);
    const unsigned long rows =
      j2k ? BigEndian(b, at + 10, 4) - BigEndian(b, at + 18, 4) : BigEndian(b, at + 5, 2);
    const unsigned long samples = j2k ? BigEndian(b, at + 38, 2) : b[at + 9];
    // Sizes beyond DICOM's 16-bit Rows and Columns are not a codestream's real size (pydicom's
    // test file with a delimiter's bytes in its SIZ decodes): such a segment says nothing.
    if (columns > 65535 || rows > 65535 ||
        (columns == static_cast<unsigned long>(entry.Columns) &&
         rows == static_cast<unsigned long>(entry.Rows) &&
         samples == static_cast<unsigned long>(std::max(entry.SamplesPerPixel, 1))))
    {
      return "";
    }
    entry.Refused = true;
    return "'" + path + "': its " + (j2k ? "JPEG 2000" : "JPEG-LS") + " codestream holds " +
      std::to_string(columns) + " x " + std::to_string(rows) + " pixels of " +
      std::to_string(samples) + " component(s), its header Columns x Rows " +
      std::to_string(entry.Columns) + " x " + std::to_string(entry.Rows) + " of " +
      std::to_string(std::max(entry.SamplesPerPixel, 1)) +
      " sample(s); the header is corrupt and the file is not read";
  }
  return "";
}

/// "" when it can, or for another transfer syntax.
std::string CheckRleSegments(const ReadRange& read, unsigned long long first, DicomScanEntry& entry,
                             const std::string& path)
{
  std::vector<unsigned char> count;
  if (entry.TransferSyntaxUid != "1.2.840.10008.1.2.5" || !read(first, 4, count))
  {
    return "";
  }
  const std::uint32_t segments = Reader(count).U32(0, false);
  const int expected = std::max(entry.SamplesPerPixel, 1) * std::max(entry.BitsAllocated, 8) / 8;
  if (segments >= 1 && segments <= 15 && static_cast<int>(segments) == expected)
  {
    return "";
  }
  entry.Refused = true;
  return "'" + path + "': its RLE pixel data declares " + std::to_string(segments) +
    " segments where SamplesPerPixel x BitsAllocated / 8 = " + std::to_string(expected) +
    " (1 to 15); the file is corrupt and is not read";
}

} // namespace

/// Why what follows the data set's pixel data cannot be read (compressed fragments cut short or
/// malformed, an element after the pixel data cut short), the entry then refused; "" when it can.
std::string CheckAfterPixelData(const ReadRange& read, const Parser& parser, DicomScanEntry& entry,
                                const std::string& path)
{
  const unsigned long long size = entry.FileSize;
  unsigned long long end = entry.PixelDataOffset + entry.PixelDataLength;
  if (entry.PixelDataEncapsulated)
  {
    unsigned long long first = 0;
    end = EndOfFragments(read, size, entry.PixelDataOffset, &first);
    if (end == std::numeric_limits<unsigned long long>::max())
    {
      entry.Refused = true;
      return "'" + path +
        "': its compressed PixelData (7FE0,0010) is cut short or malformed (its "
        "fragments do not end within the file's " +
        std::to_string(size) + " bytes); the file is truncated or corrupt and is not read";
    }
    for (const std::string& problem : { CheckRleSegments(read, first, entry, path),
                                        CheckCodestreamSize(read, first, entry, path) })
    {
      if (!problem.empty())
      {
        return problem;
      }
    }
  }
  // The elements after the pixel data (a trailing padding, a signature), walked as the data set
  // before it was, without recording them; beyond 4 MiB of them the file is not a plain image
  // and they are left to the toolkit.
  std::vector<unsigned char> tail;
  if (end >= size || size - end > (4u << 20) ||
      !read(end, static_cast<std::size_t>(size - end), tail))
  {
    return "";
  }
  const Reader r(std::move(tail));
  DicomScanEntry trailing;
  Parser after{ r, parser.Explicit, parser.Big, trailing, 0, "", {} };
  bool stop = false;
  if (after.ParseElements(0, r.Size(), 0, stop) == std::string::npos || stop)
  {
    entry.Refused = true;
    return "'" + path + "' is cut short or malformed after its pixel data (byte " +
      std::to_string(end) + " of " + std::to_string(size) +
      "); the file is truncated or corrupt and is not read";
  }
  return "";
}

} // namespace dicom
} // namespace af
