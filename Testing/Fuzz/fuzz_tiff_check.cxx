// libFuzzer harness: the TIFF check that guards libtiff (afTiffCheck's CheckTiffBytes). Any input
// is refused with a message or accepted with a first page of a size within the limit given.
#include "afTiffCheck.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::uint64_t limit = std::uint64_t(64) << 20;
  af::TiffHeader header;
  std::string error;
  if (!af::CheckTiffBytes(std::vector<unsigned char>(data, data + size), "fuzz.tif", header, error,
                          limit))
  {
    if (error.empty())
    {
      std::fprintf(stderr, "a refused TIFF has no message\n");
      std::abort();
    }
    return 0;
  }
  const double bytes =
    double(header.Width) * header.Height * header.SamplesPerPixel * (header.BitsPerSample / 8);
  if (header.Width == 0 || header.Height == 0 || header.Pages < 1 || bytes > double(limit))
  {
    std::fprintf(stderr, "an accepted TIFF of %u x %u (%d pages) breaks its limit\n", header.Width,
                 header.Height, header.Pages);
    std::abort();
  }
  return 0;
}
