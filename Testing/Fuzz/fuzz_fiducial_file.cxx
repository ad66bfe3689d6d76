// libFuzzer harness: labelled point files (afFiducialFile): CSV, 3D Slicer .fcsv and .mrk.json,
// the input's first byte picking the format. An accepted set has finite positions and unique
// labels, also after the conversion to LPS.
#include "afFiducialFile.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  if (size == 0)
  {
    return 0;
  }
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  af::FiducialSet set;
  switch (data[0] % 3)
  {
    case 0:
      set = af::ParseFiducialCsv(text, "fuzz.csv");
      break;
    case 1:
      set = af::ParseFiducialFcsv(text, "fuzz.fcsv");
      break;
    default:
      set = af::ParseFiducialMarkupsJson(text, "fuzz.mrk.json");
      break;
  }
  if (!set.Ok)
  {
    if (set.Error.empty())
    {
      std::fprintf(stderr, "a refused point file has no message\n");
      std::abort();
    }
    return 0;
  }
  af::ConvertFiducialsToLps(set);
  std::set<std::string> labels;
  for (const af::Fiducial& f : set.Points)
  {
    if (!std::isfinite(f.Position[0]) || !std::isfinite(f.Position[1]) ||
        !std::isfinite(f.Position[2]) || !labels.insert(f.Label).second)
    {
      std::fprintf(stderr, "an accepted point '%s' is not finite or not unique\n", f.Label.c_str());
      std::abort();
    }
  }
  return 0;
}
