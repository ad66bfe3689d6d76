// libFuzzer harness: the PNG check that guards libpng (afPngCheck's CheckPngBytes). Any input is
// refused with a message or accepted with a header whose size fits the limit it was given.
#include "afPngCheck.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::uint64_t limit = std::uint64_t(64) << 20;
  af::PngHeader header;
  std::string error;
  if (!af::CheckPngBytes(std::vector<unsigned char>(data, data + size), "fuzz.png", header, error,
                         limit))
  {
    if (error.empty())
    {
      std::fprintf(stderr, "a refused PNG has no message\n");
      std::abort();
    }
    return 0;
  }
  const std::uint64_t samples = std::uint64_t(header.Width) * header.Height * header.Channels();
  if (header.Width == 0 || header.Height == 0 || samples * ((header.BitDepth + 7) / 8) > limit)
  {
    std::fprintf(stderr, "an accepted PNG of %u x %u exceeds its limit\n", header.Width,
                 header.Height);
    std::abort();
  }
  return 0;
}
