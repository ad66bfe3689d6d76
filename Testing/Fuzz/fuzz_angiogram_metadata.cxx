// libFuzzer harness: an angiogram's metadata (afAngiogramMetadata): the JSON sidecar, the DICOM
// attributes as a toolkit gives them, how the two combine, and the sidecar written back. The
// input's first byte picks the sidecar or the DICOM path; a sidecar that parses is written and
// must parse again to the same values.
#include "afAngiogramMetadata.h"

#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace
{
void Check(bool ok, const char* what)
{
  if (!ok)
  {
    std::fprintf(stderr, "%s\n", what);
    std::abort();
  }
}

void CheckMetadata(const af::AngiogramMetadataResult& r)
{
  if (!r.Ok)
  {
    Check(!r.Error.empty(), "a refused angiogram's metadata has no message");
    return;
  }
  const af::AngiogramMetadata& m = r.Metadata;
  if (m.PixelSpacing)
  {
    Check(std::isfinite((*m.PixelSpacing)[0]) && (*m.PixelSpacing)[0] > 0 &&
            std::isfinite((*m.PixelSpacing)[1]) && (*m.PixelSpacing)[1] > 0,
          "an accepted pixel spacing is not positive and finite");
  }
  for (const auto* distance : { &m.SourceToDetector, &m.SourceToPatient })
  {
    if (*distance)
    {
      Check(std::isfinite(**distance) && **distance > 0, "an accepted distance is not positive");
    }
  }
  if (m.ProjectionMatrix)
  {
    for (const double p : *m.ProjectionMatrix)
    {
      Check(std::isfinite(p), "an accepted projection matrix is not finite");
    }
  }
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  if (size == 0)
  {
    return 0;
  }
  if (data[0] & 1)
  {
    const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
    const af::AngiogramMetadataResult sidecar = af::ParseAngiogramSidecar(text, "fuzz.json");
    CheckMetadata(sidecar);
    if (sidecar.Ok)
    {
      const af::AngiogramMetadataResult again =
        af::ParseAngiogramSidecar(af::WriteAngiogramSidecar(sidecar.Metadata), "written.json");
      Check(again.Ok, "a sidecar written from accepted metadata is refused");
      Check(again.Metadata.PixelSpacing == sidecar.Metadata.PixelSpacing &&
              again.Metadata.ProjectionMatrix.has_value() ==
                sidecar.Metadata.ProjectionMatrix.has_value(),
            "a written sidecar reads back different values");
      af::AngiogramMetadataResult header;
      CheckMetadata(af::CombineAngiogramMetadata(header, &sidecar));
    }
    return 0;
  }
  FuzzedDataProvider in(data + 1, size - 1);
  af::DicomAngiogramTags tags;
  for (std::string* field : { &tags.ImagerPixelSpacing, &tags.PixelSpacing, &tags.SourceToDetector,
                              &tags.SourceToPatient, &tags.PrimaryAngle, &tags.SecondaryAngle,
                              &tags.Modality, &tags.ViewPosition })
  {
    *field = in.ConsumeRandomLengthString(64);
  }
  const af::AngiogramMetadataResult header = af::AngiogramMetadataFromDicom(tags, "fuzz.dcm");
  CheckMetadata(header);
  const af::AngiogramMetadataResult sidecar =
    af::ParseAngiogramSidecar(in.ConsumeRemainingBytesAsString(), "fuzz.json");
  CheckMetadata(af::CombineAngiogramMetadata(header, sidecar.Ok ? &sidecar : nullptr));
  std::vector<double> values;
  af::ParseDicomDecimals(tags.PixelSpacing, values);
  return 0;
}
