// libFuzzer harness: the defensive DICOM header scan (afDicomScan's ScanDicomBytes) on a file's
// bytes. It must refuse or read any input without reading past it, and what it accepts must
// place the pixel data inside the file.
#include "afDicomScan.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  af::DicomScanEntry entry;
  std::string error;
  if (!af::ScanDicomBytes(std::vector<unsigned char>(data, data + size), size, "fuzz.dcm", entry,
                          error))
  {
    if (error.empty())
    {
      std::fprintf(stderr, "a refused file has no message\n");
      std::abort();
    }
    return 0;
  }
  if (entry.HasPixelData &&
      (entry.PixelDataOffset > size ||
       (!entry.PixelDataEncapsulated && entry.PixelDataLength > size - entry.PixelDataOffset)))
  {
    std::fprintf(stderr, "accepted pixel data at %llu (+%llu) in a file of %zu bytes\n",
                 entry.PixelDataOffset, entry.PixelDataLength, size);
    std::abort();
  }
  af::TrimDicomText(entry.SeriesDescription);
  return 0;
}
