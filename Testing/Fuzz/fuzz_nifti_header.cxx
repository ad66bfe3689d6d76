// libFuzzer harness: a NIfTI-1/2 header in memory (afNifti's ParseNiftiHeader) and the geometry
// it describes (ComputeNiftiGeometry). Any header is refused with a message or gives a finite,
// non-degenerate grid.
#include "afNifti.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  af::NiftiHeader header;
  std::string error;
  if (!af::ParseNiftiHeader(data, size, "fuzz.nii", header, error, 64.0 * 1024 * 1024))
  {
    if (error.empty())
    {
      std::fprintf(stderr, "a refused header has no message\n");
      std::abort();
    }
    return 0;
  }
  af::NiftiGeometry geometry;
  if (af::ComputeNiftiGeometry(header, geometry, error))
  {
    const bool finite = geometry.Spacing.allFinite() && geometry.Origin.allFinite() &&
      geometry.Direction.allFinite() && (geometry.Spacing.array() > 0).all();
    const bool sized = geometry.Dimensions[0] >= 1 && geometry.Dimensions[1] >= 1 &&
      geometry.Dimensions[2] >= 1 && geometry.TimePoints >= 1;
    if (!finite || !sized)
    {
      std::fprintf(stderr, "an accepted header gives a degenerate grid (%s)\n",
                   geometry.Source.c_str());
      std::abort();
    }
  }
  return 0;
}
