#include "afDicomScan.h"
#include "afDicomElements.h"
#include "afDicomPixelChecks.h"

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
using namespace dicom;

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
