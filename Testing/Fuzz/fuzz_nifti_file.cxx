// libFuzzer harness: a whole NIfTI file, plain or gzip-compressed (afNifti's ReadNiftiHeader,
// ComputeNiftiGeometry and ReadNiftiVolume). The bytes go to a temporary file because the reader
// opens files through zlib, which is what decides whether they are compressed.
#include "afNifti.h"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace
{
// In memory where the machine has /dev/shm: a disk file costs 30 times the run itself.
std::string TemporaryPath()
{
  const char* folder = std::getenv("TMPDIR");
  const std::string where =
    folder && *folder ? folder : (access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp");
  return where + "/af_fuzz_nifti_" + std::to_string(getpid()) + ".nii";
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  static const std::string path = TemporaryPath();
  if (std::FILE* f = std::fopen(path.c_str(), "wb"))
  {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  else
  {
    return 0;
  }
  af::NiftiHeader header;
  af::NiftiGeometry geometry;
  std::string error;
  // 1 MiB of voxel data bounds what a decompression bomb can make the harness hold and keeps each
  // run fast.
  const bool read = af::ReadNiftiHeader(path, header, error, 1024.0 * 1024);
  if (!read)
  {
    std::remove(path.c_str());
    return 0;
  }
  af::ComputeNiftiGeometry(header, geometry, error);
  std::vector<float> voxels;
  for (const int volume : { 0, static_cast<int>(header.Dim[4] - 1) })
  {
    if (af::ReadNiftiVolume(path, header, volume, voxels, error) &&
        static_cast<std::int64_t>(voxels.size()) != header.Dim[1] * header.Dim[2] * header.Dim[3])
    {
      std::fprintf(stderr, "a volume read gives %zu voxels for %lld x %lld x %lld\n", voxels.size(),
                   static_cast<long long>(header.Dim[1]), static_cast<long long>(header.Dim[2]),
                   static_cast<long long>(header.Dim[3]));
      std::abort();
    }
  }
  std::remove(path.c_str());
  return 0;
}
