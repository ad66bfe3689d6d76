/**
 * @file afDicomElements.h
 * @brief The element walk of the DICOM header scan (afDicomScan.h): the bytes of a file, the value
 * representations DICOM defines, and the parser that walks a data set's elements, records the
 * attributes the readers need and refuses what GDCM fails on. Internal to the afDicom core.
 */
#pragma once

#include "afDicomScan.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace af
{
namespace dicom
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
inline bool KnownVR(const char* vr)
{
  static const char* const vrs[] = { "AE", "AS", "AT", "CS", "DA", "DS", "DT", "FD", "FL",
                                     "IS", "LO", "LT", "OB", "OD", "OF", "OL", "OV", "OW",
                                     "PN", "SH", "SL", "SQ", "SS", "ST", "SV", "TM", "UC",
                                     "UI", "UL", "UN", "UR", "US", "UT", "UV" };
  return std::any_of(std::begin(vrs), std::end(vrs),
                     [&](const char* v) { return vr[0] == v[0] && vr[1] == v[1]; });
}

inline bool LongLengthVR(const char* vr)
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

inline std::vector<double> Numbers(const std::string& text)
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
inline int ToInt(double value, int fallback)
{
  return value >= std::numeric_limits<int>::min() && value <= std::numeric_limits<int>::max()
    ? static_cast<int>(value)
    : fallback;
}

/// The image attributes that toolkits read by their dictionary VR, with that VR: GDCM asserts
/// and ends the process when an explicit VR file gives one of them another VR (UN, the VR of an
/// unknown element, it converts).
inline const char* ImageAttributeVR(std::uint32_t tag)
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
} // namespace dicom
} // namespace af
