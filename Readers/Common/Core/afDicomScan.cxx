#include "afDicomScan.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <sys/stat.h>

namespace af
{
namespace
{
class Reader
{
public:
  explicit Reader(std::vector<unsigned char> bytes)
    : Bytes(std::move(bytes))
  {
  }
  std::size_t Size() const { return Bytes.size(); }
  bool Has(std::size_t pos, std::size_t n) const
  {
    return pos <= Bytes.size() && n <= Bytes.size() - pos;
  }
  std::uint16_t U16(std::size_t pos, bool big) const
  {
    return big ? static_cast<std::uint16_t>(Bytes[pos] << 8 | Bytes[pos + 1])
               : static_cast<std::uint16_t>(Bytes[pos] | Bytes[pos + 1] << 8);
  }
  std::uint32_t U32(std::size_t pos, bool big) const
  {
    return big ? (std::uint32_t(Bytes[pos]) << 24 | std::uint32_t(Bytes[pos + 1]) << 16 |
                  std::uint32_t(Bytes[pos + 2]) << 8 | Bytes[pos + 3])
               : (Bytes[pos] | std::uint32_t(Bytes[pos + 1]) << 8 |
                  std::uint32_t(Bytes[pos + 2]) << 16 | std::uint32_t(Bytes[pos + 3]) << 24);
  }
  std::string Text(std::size_t pos, std::size_t n) const
  {
    return TrimDicomText(std::string(reinterpret_cast<const char*>(Bytes.data() + pos), n));
  }

private:
  std::vector<unsigned char> Bytes;
};

/// Whether `vr` is one of the value representations DICOM defines.
bool KnownVR(const char* vr)
{
  static const char* const vrs[] = { "AE", "AS", "AT", "CS", "DA", "DS", "DT", "FD", "FL",
                                     "IS", "LO", "LT", "OB", "OD", "OF", "OL", "OV", "OW",
                                     "PN", "SH", "SL", "SQ", "SS", "ST", "SV", "TM", "UC",
                                     "UI", "UL", "UN", "UR", "US", "UT", "UV" };
  return std::any_of(std::begin(vrs), std::end(vrs),
                     [&](const char* v) { return vr[0] == v[0] && vr[1] == v[1]; });
}

bool LongLengthVR(const char* vr)
{
  static const char* const vrs[] = { "OB", "OD", "OF", "OL", "OV", "OW", "SQ",
                                     "SV", "UC", "UN", "UR", "UT", "UV" };
  for (const char* v : vrs)
  {
    if (vr[0] == v[0] && vr[1] == v[1])
    {
      return true;
    }
  }
  return false;
}

std::vector<double> Numbers(const std::string& text)
{
  std::vector<double> values;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, '\\'))
  {
    std::istringstream number(item);
    double v = 0;
    if (number >> v)
    {
      values.push_back(v);
    }
  }
  return values;
}

/// An integer string's value, or `fallback` when it is beyond int (a cast would be undefined).
int ToInt(double value, int fallback)
{
  return value >= std::numeric_limits<int>::min() && value <= std::numeric_limits<int>::max()
    ? static_cast<int>(value)
    : fallback;
}

/// The image attributes that toolkits read by their dictionary VR, with that VR: GDCM asserts
/// and ends the process when an explicit VR file gives one of them another VR (UN, the VR of an
/// unknown element, it converts).
const char* ImageAttributeVR(std::uint32_t tag)
{
  static const std::map<std::uint32_t, const char*> vrs = {
    { 0x00080060u, "CS" }, { 0x00180050u, "DS" }, { 0x00180088u, "DS" }, { 0x00181110u, "DS" },
    { 0x00181111u, "DS" }, { 0x00181164u, "DS" }, { 0x00181510u, "DS" }, { 0x00181511u, "DS" },
    { 0x00200013u, "IS" }, { 0x00200032u, "DS" }, { 0x00200037u, "DS" }, { 0x00280002u, "US" },
    { 0x00280004u, "CS" }, { 0x00280006u, "US" }, { 0x00280008u, "IS" }, { 0x00280010u, "US" },
    { 0x00280011u, "US" }, { 0x00280030u, "DS" }, { 0x00280034u, "IS" }, { 0x00280100u, "US" },
    { 0x00280101u, "US" }, { 0x00280102u, "US" }, { 0x00280103u, "US" }, { 0x00281050u, "DS" },
    { 0x00281051u, "DS" }, { 0x00281052u, "DS" }, { 0x00281053u, "DS" }, { 0x00280009u, "AT" },
    { 0x00181063u, "DS" }, { 0x00181065u, "DS" }, { 0x00282110u, "CS" }, { 0x00280051u, "CS" },
    { 0x00283003u, "LO" }, { 0x00181521u, "DS" },
  };
  const auto it = vrs.find(tag);
  return it == vrs.end() ? nullptr : it->second;
}

struct Parser
{
  const Reader& R;
  bool Explicit = true;
  bool Big = false;
  DicomScanEntry& Entry;
  int Elements = 0;
  std::string Refusal; ///< why the data set is refused though well-formed so far ("" none)

  /// Real data sets nest sequences a few levels deep and hold a few thousand elements before the
  /// pixel data; beyond these a file is hostile (GDCM's recursive reader overflows its stack on
  /// sequences nested 100,000 deep).
  static constexpr int MaximumSequenceDepth = 16;
  static constexpr int MaximumDepth = 2 * MaximumSequenceDepth; ///< a sequence and its item each
  static constexpr int MaximumElements = 200000;

  /// Where a step of the walk leaves it: at Pos, the next element, or (Done) at the end of the
  /// level, Pos being then what ParseElements returns (npos on malformed data).
  struct Step
  {
    std::size_t Pos = std::string::npos;
    bool Done = true;
  };

  // Parse elements from pos until end (or a sequence/item delimiter when end is npos); returns the
  // position after them, or npos on malformed data. Only depth 0 records attributes.
  std::size_t ParseElements(std::size_t pos, std::size_t end, int depth, bool& stop)
  {
    while (pos < end && !stop)
    {
      if (!CountElement(depth))
      {
        return std::string::npos;
      }
      if (!R.Has(pos, 8))
      {
        // Fewer than an element header's 8 bytes left: the data set is cut inside an element.
        return std::string::npos;
      }
      const std::uint16_t group = R.U16(pos, Big);
      const Step next =
        group == 0xFFFE ? ParseItem(pos, depth, stop) : ParseElement(pos, depth, stop);
      if (next.Done)
      {
        return next.Pos;
      }
      pos = next.Pos;
    }
    return pos;
  }

  /// Counts an element at `depth`; false, with the refusal, beyond the limits of a real data set.
  bool CountElement(int depth)
  {
    if (depth > MaximumDepth || ++Elements > MaximumElements)
    {
      Refusal = (depth > MaximumDepth
                   ? "nests sequences more than " + std::to_string(MaximumSequenceDepth) + " deep"
                   : "holds more than " + std::to_string(MaximumElements) +
                     " elements before its pixel data") +
        ", which no image needs";
      return false;
    }
    return true;
  }

  /// An element of group FFFE at pos: an item, whose elements are parsed, or a delimiter, which
  /// ends the level.
  Step ParseItem(std::size_t pos, int depth, bool& stop)
  {
    const std::uint16_t element = R.U16(pos + 2, Big);
    const std::uint32_t length = R.U32(pos + 4, Big);
    pos += 8;
    if (element == 0xE00D || element == 0xE0DD)
    {
      // An item or sequence delimiter ends its level. At the top level no sequence is open: a
      // stray one (some writers leave one) is passed over, as DICOM toolkits do, so that it does
      // not end the data set early and hide the attributes after it.
      return { pos, depth > 0 };
    }
    if (element == 0xE000)
    {
      if (length == 0xFFFFFFFFu)
      {
        pos = ParseElements(pos, std::string::npos, depth + 1, stop);
      }
      else if (R.Has(pos, length))
      {
        pos = ParseElements(pos, pos + length, depth + 1, stop);
      }
      else
      {
        return { std::string::npos, true };
      }
      if (pos == std::string::npos)
      {
        return { pos, true };
      }
      return { pos, false };
    }
    return { std::string::npos, true };
  }

  /// The value length of the element at pos, and the length of its header (12 for an explicit
  /// VR with a 4-byte length, else 8); false when the header is cut by the end of the data.
  bool ReadValueLength(std::size_t pos, std::size_t& header, std::uint32_t& length) const
  {
    header = 8;
    length = 0;
    char vr[3] = { 0, 0, 0 };
    if (Explicit)
    {
      vr[0] = static_cast<char>(R.U16(pos + 4, false) & 0xFF);
      vr[1] = static_cast<char>(R.U16(pos + 4, false) >> 8);
      if (LongLengthVR(vr))
      {
        if (!R.Has(pos, 12))
        {
          return false;
        }
        length = R.U32(pos + 8, Big);
        header = 12;
      }
      else
      {
        length = R.U16(pos + 6, Big);
      }
    }
    else
    {
      length = R.U32(pos + 4, Big);
    }
    return true;
  }

  std::set<std::uint32_t> Seen; ///< the top-level elements' tags so far

  /// Whether a top-level element's tag is not one seen before (GDCM reads one of a repeated
  /// image attribute, the scan the other); else the data set is refused.
  bool CheckOrder(std::uint32_t tag)
  {
    if ((tag >> 16) != 0xFFFE && !Seen.insert(tag).second)
    {
      Refusal = "holds element " + TagName(tag) + " twice (a corrupt header)";
      return false;
    }
    return true;
  }

  /// Whether the element at pos is well formed as GDCM reads it: a VR DICOM defines, UL for a
  /// group length, an undefined length only on a sequence (or UN, or the pixel data), and an image
  /// attribute's own VR (CheckImageAttributeVR); else the data set is refused.
  bool CheckElementForm(std::size_t pos, std::uint32_t tag, std::uint32_t length, int depth)
  {
    const char vr[3] = { static_cast<char>(R.U16(pos + 4, false) & 0xFF),
                         static_cast<char>(R.U16(pos + 4, false) >> 8), 0 };
    const std::string quoted = "'" + std::string(vr, std::strlen(vr)) + "'";
    if (!KnownVR(vr))
    {
      Refusal = "gives element " + TagName(tag) + " the value representation " + quoted +
        ", which DICOM does not define (a corrupt header)";
      return false;
    }
    if ((tag & 0xFFFF) == 0 && std::strcmp(vr, "UL") != 0)
    {
      Refusal = "gives the group length " + TagName(tag) + " the value representation " + quoted +
        " where DICOM has UL (a corrupt header)";
      return false;
    }
    const bool pixels = tag == 0x7FE00010u && depth == 0;
    const bool open = pixels
      ? (std::strcmp(vr, "OB") == 0 || std::strcmp(vr, "OW") == 0 || std::strcmp(vr, "UN") == 0)
      : (std::strcmp(vr, "SQ") == 0 || (std::strcmp(vr, "UN") == 0 && !ImageAttributeVR(tag)));
    if (length == 0xFFFFFFFFu && !open)
    {
      Refusal = "gives element " + TagName(tag) + " (" + quoted +
        ") an undefined length, which only a sequence or encapsulated pixel data can have (a "
        "corrupt header)";
      return false;
    }
    return depth > 0 || CheckImageAttributeVR(pos, tag);
  }

  static std::string TagName(std::uint32_t tag)
  {
    char name[16];
    std::snprintf(name, sizeof(name), "(%04X,%04X)", tag >> 16, tag & 0xFFFF);
    return name;
  }

  /// Whether the explicit VR of the element at pos, of tag `tag`, is the one its image
  /// attribute has (ImageAttributeVR) or UN; else the data set is refused (Refusal).
  bool CheckImageAttributeVR(std::size_t pos, std::uint32_t tag)
  {
    const char* expected = ImageAttributeVR(tag);
    const char vr[3] = { static_cast<char>(R.U16(pos + 4, false) & 0xFF),
                         static_cast<char>(R.U16(pos + 4, false) >> 8), 0 };
    if (!expected || std::strcmp(vr, expected) == 0 || std::strcmp(vr, "UN") == 0)
    {
      return true;
    }
    char name[16];
    std::snprintf(name, sizeof(name), "(%04X,%04X)", tag >> 16, tag & 0xFFFF);
    Refusal = std::string("gives its image attribute ") + name + " the value representation '" +
      std::string(vr, std::strlen(vr)) + "' where DICOM has " + expected + " (a corrupt header)";
    return false;
  }

  /// A data element at pos: the pixel data (at depth 0, which stops the walk), a sequence of
  /// undefined length, whose items are parsed, or a value, recorded at depth 0 and passed over.
  Step ParseElement(std::size_t pos, int depth, bool& stop)
  {
    const std::uint16_t group = R.U16(pos, Big), element = R.U16(pos + 2, Big);
    const std::uint32_t tag = std::uint32_t(group) << 16 | element;
    std::size_t header = 8;
    std::uint32_t length = 0;
    if (!ReadValueLength(pos, header, length))
    {
      return { std::string::npos, true };
    }
    if (Explicit && !CheckElementForm(pos, tag, length, depth))
    {
      return { std::string::npos, true };
    }
    if (depth == 0 && !CheckOrder(tag))
    {
      return { std::string::npos, true };
    }
    pos += header;
    if (depth == 0 && tag == 0x7FE00010u)
    {
      Entry.HasPixelData = true;
      Entry.PixelDataEncapsulated = length == 0xFFFFFFFFu;
      Entry.PixelDataOffset = pos;
      Entry.PixelDataLength = Entry.PixelDataEncapsulated ? 0 : length;
      stop = true;
      return { pos, true };
    }
    if (length == 0xFFFFFFFFu)
    {
      // A sequence (or encapsulated data) of undefined length: its items end with a delimiter.
      // Inside a UN of undefined length they are implicit VR little endian (PS3.5 6.2.2).
      const bool wasExplicit = Explicit, wasBig = Big;
      if (Explicit && R.U16(pos - header + 4, false) == ('U' | 'N' << 8))
      {
        Explicit = Big = false;
      }
      pos = ParseElements(pos, std::string::npos, depth + 1, stop);
      Explicit = wasExplicit;
      Big = wasBig;
      if (pos == std::string::npos)
      {
        return { pos, true };
      }
      return { pos, false };
    }
    if (!R.Has(pos, length))
    {
      return { std::string::npos, true };
    }
    if (depth == 0)
    {
      Record(tag, pos, length);
    }
    return { pos + length, false };
  }

  void Record(std::uint32_t tag, std::size_t pos, std::uint32_t length)
  {
    switch (tag)
    {
      case 0x00080016u:
        Entry.SopClassUid = R.Text(pos, length);
        break;
      case 0x00080060u:
        Entry.Modality = R.Text(pos, length);
        break;
      case 0x0008103Eu:
        Entry.SeriesDescription = R.Text(pos, length);
        break;
      case 0x0020000Eu:
        Entry.SeriesInstanceUid = R.Text(pos, length);
        break;
      case 0x00200013u:
      {
        const std::vector<double> v = Numbers(R.Text(pos, length));
        Entry.InstanceNumber = v.empty() ? 0 : ToInt(v[0], 0);
        break;
      }
      case 0x00200032u:
      {
        const std::vector<double> v = Numbers(R.Text(pos, length));
        if (v.size() == 3)
        {
          std::copy(v.begin(), v.end(), Entry.Position.begin());
          Entry.HasPosition = true;
        }
        break;
      }
      case 0x00200037u:
      {
        const std::vector<double> v = Numbers(R.Text(pos, length));
        if (v.size() == 6)
        {
          std::copy(v.begin(), v.end(), Entry.Orientation.begin());
        }
        break;
      }
      case 0x00280008u:
      {
        const std::vector<double> v = Numbers(R.Text(pos, length));
        Entry.HasFrames = true;
        Entry.Frames = v.empty() ? 1 : ToInt(v[0], 1);
        break;
      }
      case 0x00280002u:
        Entry.SamplesPerPixel = length >= 2 ? R.U16(pos, Big) : 1;
        break;
      case 0x00280004u:
        Entry.PhotometricInterpretation = R.Text(pos, length);
        break;
      case 0x00280006u:
        Entry.PlanarConfiguration = length >= 2 ? R.U16(pos, Big) : -1;
        break;
      case 0x00280009u:
        Entry.HasFrameIncrementPointer = true;
        break;
      case 0x00280101u:
        Entry.BitsStored = length >= 2 ? R.U16(pos, Big) : -1;
        break;
      case 0x00280102u:
        Entry.HighBit = length >= 2 ? R.U16(pos, Big) : -1;
        break;
      case 0x00280103u:
        Entry.PixelRepresentation = length >= 2 ? R.U16(pos, Big) : -1;
        break;
      case 0x00280100u:
        Entry.BitsAllocated = length >= 2 ? R.U16(pos, Big) : 0;
        break;
      case 0x00280010u:
        Entry.Rows = length >= 2 ? R.U16(pos, Big) : 0;
        break;
      case 0x00280011u:
        Entry.Columns = length >= 2 ? R.U16(pos, Big) : 0;
        break;
      default:
        break;
    }
  }
};
} // namespace

std::string TrimDicomText(std::string value)
{
  while (!value.empty() && (value.back() == ' ' || value.back() == '\0'))
  {
    value.pop_back();
  }
  return value.substr(std::min(value.find_first_not_of(' '), value.size()));
}

bool LooksLikeDicom(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  char magic[132] = {};
  return in.read(magic, 132) && std::memcmp(magic + 128, "DICM", 4) == 0;
}

namespace
{
/// The meta group from `pos` (always explicit VR little endian): the transfer syntax, and `pos`
/// moved past it; false, with `error` (and the entry refused), when the group is cut short.
bool ReadMetaGroup(const Reader& r, const std::string& path, std::size_t& pos, std::string& syntax,
                   DicomScanEntry& entry, std::string& error)
{
  while (r.Has(pos, 8) && r.U16(pos, false) == 0x0002)
  {
    const std::uint16_t element = r.U16(pos + 2, false);
    const char vr[3] = { static_cast<char>(r.U16(pos + 4, false) & 0xFF),
                         static_cast<char>(r.U16(pos + 4, false) >> 8), 0 };
    std::size_t header = 8;
    std::uint32_t length = r.U16(pos + 6, false);
    if (LongLengthVR(vr))
    {
      if (!r.Has(pos, 12))
      {
        break;
      }
      length = r.U32(pos + 8, false);
      header = 12;
    }
    if (!r.Has(pos + header, length))
    {
      // GDCM fails an assertion on such a file and ends the process.
      entry.Refused = true;
      error = "'" + path + "' has a truncated meta header";
      return false;
    }
    if (element == 0x0010)
    {
      syntax = r.Text(pos + header, length);
    }
    pos += header + length;
  }
  return true;
}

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
  if (entry.HasPixelData && !entry.PixelDataEncapsulated && entry.Rows > 0 &&
      entry.Columns > 0 && entry.BitsAllocated > 0)
  {
    const double frames = std::max(entry.Frames, 1);
    const double expected = std::ceil(double(entry.Rows) * entry.Columns * frames *
                                      std::max(entry.SamplesPerPixel, 1) * entry.BitsAllocated /
                                      8.0);
    const double declared = static_cast<double>(entry.PixelDataLength);
    if (declared < expected || declared > expected + 1)
    {
      std::ostringstream msg;
      msg << "'" << path << "': its PixelData (7FE0,0010) holds " << entry.PixelDataLength
          << " bytes, but Rows x Columns x NumberOfFrames x SamplesPerPixel x BitsAllocated / 8 = "
          << entry.Rows << " x " << entry.Columns << " x " << frames << " x "
          << std::max(entry.SamplesPerPixel, 1) << " x " << entry.BitsAllocated << " / 8 = "
          << expected << " bytes: BitsAllocated (0028,0100) or the image size does not match "
          << "the pixel data, which would be read as the wrong pixels; fix the header or export "
             "the image again";
      entry.Refused = true;
      return msg.str();
    }
  }
  return "";
}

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

/// Reads `n` bytes of the file from byte `pos` into `out`; false when they are not all there.
using ReadRange =
  std::function<bool(unsigned long long pos, std::size_t n, std::vector<unsigned char>& out)>;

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
    const std::string rle = CheckRleSegments(read, first, entry, path);
    if (!rle.empty())
    {
      return rle;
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

/// The scan of a file's first bytes (ScanDicomBytes); `read` reads any part of the file.
bool ScanBytes(std::vector<unsigned char> bytes, unsigned long long fileSize,
               const std::string& path, DicomScanEntry& entry, std::string& error,
               const ReadRange& read)
{
  entry = DicomScanEntry();
  entry.File = path;
  entry.FileSize = std::max<unsigned long long>(fileSize, bytes.size());
  const Reader r(std::move(bytes));
  if (!r.Has(0, 132) || r.Text(128, 4) != "DICM")
  {
    error = "'" + path + "' is not a DICOM Part 10 file (no DICM preamble)";
    return false;
  }
  std::size_t pos = 132;
  std::string syntax;
  if (!ReadMetaGroup(r, path, pos, syntax, entry, error))
  {
    return false;
  }
  if (syntax == "1.2.840.10008.1.2.1.99")
  {
    error = "'" + path + "' is deflated, which the folder scan does not read";
    return false;
  }
  entry.TransferSyntaxUid = syntax;
  // Some writers encode the data set implicit VR under an explicit transfer syntax; toolkits then
  // read it as implicit, as the first element's VR bytes tell.
  const bool implicitData = syntax != "1.2.840.10008.1.2" && r.Has(pos, 6) &&
    !KnownVR(std::string{ static_cast<char>(r.U16(pos + 4, false) & 0xFF),
                          static_cast<char>(r.U16(pos + 4, false) >> 8) }
               .c_str());
  Parser parser{ r,
                 syntax != "1.2.840.10008.1.2" && !implicitData,
                 syntax == "1.2.840.10008.1.2.2" && !implicitData,
                 entry,
                 0,
                 "",
                 {} };
  bool stop = false;
  if (parser.ParseElements(pos, r.Size(), 0, stop) == std::string::npos && !stop)
  {
    // A data set that ends or breaks before any pixel data holds no image, and GDCM fails an
    // assertion on some such files (cut short after the meta header) and ends the process.
    entry.Refused = !parser.Refusal.empty() || !entry.HasPixelData;
    error = "'" + path + "' " +
      (parser.Refusal.empty() ? "has a malformed or truncated data set"
                              : parser.Refusal + "; it is not read");
    return false;
  }
  error = CheckPixelDataLength(entry, path);
  if (error.empty() && entry.HasPixelData)
  {
    error = CheckImageAttributes(entry, path);
  }
  if (error.empty() && entry.HasPixelData)
  {
    error = CheckAfterPixelData(read, parser, entry, path);
  }
  return error.empty();
}
} // namespace

bool ScanDicomBytes(std::vector<unsigned char> bytes, unsigned long long fileSize,
                    const std::string& path, DicomScanEntry& entry, std::string& error)
{
  // Only these bytes are at hand: what lies beyond them (a file's tail) counts as absent.
  const std::vector<unsigned char> copy = bytes;
  const ReadRange read =
    [&copy](unsigned long long pos, std::size_t n, std::vector<unsigned char>& out)
  {
    if (pos > copy.size() || n > copy.size() - pos)
    {
      return false;
    }
    out.assign(copy.begin() + static_cast<std::ptrdiff_t>(pos),
               copy.begin() + static_cast<std::ptrdiff_t>(pos + n));
    return true;
  };
  return ScanBytes(std::move(bytes), fileSize, path, entry, error, read);
}

bool ScanDicomFile(const std::string& path, DicomScanEntry& entry, std::string& error)
{
  entry = DicomScanEntry();
  entry.File = path;
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in)
  {
    error = "cannot open '" + path + "'";
    return false;
  }
  const auto fileSize = static_cast<unsigned long long>(in.tellg());
  in.seekg(0);
  // Headers are small; 4 MiB is more than any real one needs before the pixel data.
  std::vector<unsigned char> bytes(4 << 20);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  const ReadRange read =
    [&in](unsigned long long pos, std::size_t n, std::vector<unsigned char>& out)
  {
    in.clear();
    in.seekg(static_cast<std::streamoff>(pos));
    out.resize(n);
    in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(n));
    return in && static_cast<std::size_t>(in.gcount()) == n;
  };
  return ScanBytes(std::move(bytes), fileSize, path, entry, error, read);
}

std::vector<DicomSeriesSummary> ScanDicomFolder(const std::string& folder,
                                                std::vector<std::string>* skipped)
{
  std::vector<std::string> names;
  if (DIR* dir = opendir(folder.c_str()))
  {
    while (dirent* e = readdir(dir))
    {
      const std::string name = e->d_name;
      if (name == "." || name == "..")
      {
        continue;
      }
      const std::string path = folder + "/" + name;
      struct stat info;
      if (stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode))
      {
        names.push_back(path);
      }
    }
    closedir(dir);
  }
  std::sort(names.begin(), names.end());
  std::vector<DicomSeriesSummary> series;
  std::map<std::string, std::size_t> index;
  for (const std::string& path : names)
  {
    DicomScanEntry entry;
    std::string error;
    if (!ScanDicomFile(path, entry, error))
    {
      if (skipped && LooksLikeDicom(path))
      {
        skipped->push_back(error);
      }
      continue;
    }
    if (!entry.HasPixelData || entry.Rows < 1 || entry.Columns < 1)
    {
      continue;
    }
    auto found = index.find(entry.SeriesInstanceUid);
    if (found == index.end())
    {
      found = index.emplace(entry.SeriesInstanceUid, series.size()).first;
      DicomSeriesSummary s;
      s.Uid = entry.SeriesInstanceUid.empty() ? "(no SeriesInstanceUID)" : entry.SeriesInstanceUid;
      std::ostringstream text;
      text << entry.Modality << " '" << entry.SeriesDescription << "', " << entry.Columns << " x "
           << entry.Rows;
      s.Description = text.str();
      series.push_back(s);
    }
    series[found->second].Files.push_back(path);
  }
  for (DicomSeriesSummary& s : series)
  {
    std::ostringstream text;
    text << s.Description << ", " << s.Files.size() << (s.Files.size() == 1 ? " file" : " files");
    s.Description = text.str();
  }
  return series;
}
} // namespace af
