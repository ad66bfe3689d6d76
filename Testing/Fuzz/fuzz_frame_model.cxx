// libFuzzer harness: a stereotactic frame model's JSON (afFrameModel's ParseFrameModel). An
// accepted model has finite rods and pellets with unique labels.
#include "afFrameModel.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  af::FrameModel model;
  std::string error;
  if (!af::ParseFrameModel(std::string(reinterpret_cast<const char*>(data), size), model, error))
  {
    if (error.empty())
    {
      std::fprintf(stderr, "a refused frame model has no message\n");
      std::abort();
    }
    return 0;
  }
  std::set<std::string> labels;
  for (const af::FramePellet& p : model.Pellets)
  {
    if (!p.Position.allFinite() || !std::isfinite(p.Diameter) || !labels.insert(p.Label).second)
    {
      std::fprintf(stderr, "an accepted pellet '%s' is not finite or not unique\n",
                   p.Label.c_str());
      std::abort();
    }
  }
  for (const af::FrameLocalizer& l : model.Localizers)
  {
    for (const af::FrameRod& r : l.Rods)
    {
      if (!r.Start.allFinite() || !r.End.allFinite())
      {
        std::fprintf(stderr, "an accepted rod '%s' is not finite\n", r.Name.c_str());
        std::abort();
      }
    }
  }
  af::Mat3 frameFromPatient;
  af::NominalFrameFromPatient(model, frameFromPatient);
  return 0;
}
