#include "afNifti.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <new>
#include <sstream>

namespace af
{
namespace
{
struct GzCloser
{
  void operator()(gzFile_s* f) const
  {
    if (f)
    {
      gzclose(f);
    }
  }
};
using GzFile = std::unique_ptr<gzFile_s, GzCloser>;

// Read exactly `bytes` from the (possibly compressed) file; returns how many were read.
std::int64_t ReadFully(gzFile file, void* buffer, std::int64_t bytes)
{
  auto* out = static_cast<unsigned char*>(buffer);
  std::int64_t done = 0;
  while (done < bytes)
  {
    const unsigned int chunk =
      static_cast<unsigned int>(std::min<std::int64_t>(bytes - done, 1 << 30));
    const int got = gzread(file, out + done, chunk);
    if (got <= 0)
    {
      break;
    }
    done += got;
  }
  return done;
}

// Why a read ended early: "" at the end of the data, else zlib's complaint about corrupt
// compressed data (a damaged .nii.gz is not a short file).
std::string CompressionError(gzFile file)
{
  int code = Z_OK;
  const char* message = gzerror(file, &code);
  if (code == Z_OK || code == Z_STREAM_END || code == Z_BUF_ERROR)
  {
    return "";
  }
  return message && *message ? message : "zlib error " + std::to_string(code);
}

/// Beyond 2^53 bytes no file exists; below it, offsets plus the data's size fit in 64 bits.
constexpr double MaximumVoxOffset = 9007199254740992.0;

template <class T>
T Get(const unsigned char* bytes, std::size_t offset, bool swap)
{
  unsigned char raw[sizeof(T)];
  std::memcpy(raw, bytes + offset, sizeof(T));
  if (swap)
  {
    std::reverse(raw, raw + sizeof(T));
  }
  T value;
  std::memcpy(&value, raw, sizeof(T));
  return value;
}

bool EndsWith(const std::string& s, const std::string& suffix)
{
  return s.size() >= suffix.size() &&
    s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void ParseVersion1(const unsigned char* h, bool swap, NiftiHeader& out, std::string& problem)
{
  out.Version = 1;
  for (int i = 0; i < 8; ++i)
  {
    out.Dim[i] = Get<std::int16_t>(h, 40 + 2 * i, swap);
    out.PixDim[i] = Get<float>(h, 76 + 4 * i, swap);
  }
  out.DataType = Get<std::int16_t>(h, 70, swap);
  out.BitPix = Get<std::int16_t>(h, 72, swap);
  // vox_offset is a float in NIfTI-1: converted only once it is known to be a byte offset.
  const float voxOffset = Get<float>(h, 108, swap);
  if (!(std::abs(voxOffset) < MaximumVoxOffset))
  {
    std::ostringstream msg;
    msg << "vox_offset is " << voxOffset << ", not a byte offset; the header is corrupt";
    problem = msg.str();
  }
  else
  {
    out.VoxOffset = static_cast<std::int64_t>(voxOffset);
  }
  out.SclSlope = Get<float>(h, 112, swap);
  out.SclInter = Get<float>(h, 116, swap);
  out.XYZTUnits = h[123];
  out.Description.assign(reinterpret_cast<const char*>(h + 148),
                         strnlen(reinterpret_cast<const char*>(h + 148), 80));
  out.QFormCode = Get<std::int16_t>(h, 252, swap);
  out.SFormCode = Get<std::int16_t>(h, 254, swap);
  out.QuaternB = Get<float>(h, 256, swap);
  out.QuaternC = Get<float>(h, 260, swap);
  out.QuaternD = Get<float>(h, 264, swap);
  out.QOffset = Vec3(Get<float>(h, 268, swap), Get<float>(h, 272, swap), Get<float>(h, 276, swap));
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      out.SRow[r][c] = Get<float>(h, 280 + 16 * r + 4 * c, swap);
    }
  }
  out.SingleFile = std::memcmp(h + 344, "n+1", 4) == 0;
}

void ParseVersion2(const unsigned char* h, bool swap, NiftiHeader& out, std::string& problem)
{
  out.Version = 2;
  out.DataType = Get<std::int16_t>(h, 12, swap);
  out.BitPix = Get<std::int16_t>(h, 14, swap);
  for (int i = 0; i < 8; ++i)
  {
    out.Dim[i] = Get<std::int64_t>(h, 16 + 8 * i, swap);
    out.PixDim[i] = Get<double>(h, 104 + 8 * i, swap);
  }
  out.VoxOffset = Get<std::int64_t>(h, 168, swap);
  if (!(std::abs(static_cast<double>(out.VoxOffset)) < MaximumVoxOffset))
  {
    problem =
      "vox_offset is " + std::to_string(out.VoxOffset) + ", beyond any file; the header is corrupt";
  }
  out.SclSlope = Get<double>(h, 176, swap);
  out.SclInter = Get<double>(h, 184, swap);
  out.Description.assign(reinterpret_cast<const char*>(h + 240),
                         strnlen(reinterpret_cast<const char*>(h + 240), 80));
  out.QFormCode = Get<std::int32_t>(h, 344, swap);
  out.SFormCode = Get<std::int32_t>(h, 348, swap);
  out.QuaternB = Get<double>(h, 352, swap);
  out.QuaternC = Get<double>(h, 360, swap);
  out.QuaternD = Get<double>(h, 368, swap);
  out.QOffset =
    Vec3(Get<double>(h, 376, swap), Get<double>(h, 384, swap), Get<double>(h, 392, swap));
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      out.SRow[r][c] = Get<double>(h, 400 + 32 * r + 8 * c, swap);
    }
  }
  out.XYZTUnits = Get<std::int32_t>(h, 500, swap);
  out.SingleFile = std::memcmp(h + 4, "n+2", 4) == 0;
}

/// The fields of a NIfTI-1 or NIfTI-2 header in either byte order; false, with the message, for
/// a header cut short, a file without the magic of either, or a vox_offset beyond any file.
bool ReadNiftiFields(const unsigned char* h, std::size_t got, const std::string& path,
                     NiftiHeader& out, std::string& error)
{
  if (got < 348)
  {
    error =
      "'" + path + "' is too short for a NIfTI header (" + std::to_string(got) + " of 348 bytes)";
    return false;
  }
  const std::int32_t size = Get<std::int32_t>(h, 0, false);
  const std::int32_t swapped = Get<std::int32_t>(h, 0, true);
  const bool swap = size != 348 && size != 540;
  const std::int32_t sizeofHdr = swap ? swapped : size;
  out.SwapBytes = swap;
  std::string problem;
  if (sizeofHdr == 348 &&
      (std::memcmp(h + 344, "n+1", 4) == 0 || std::memcmp(h + 344, "ni1", 4) == 0))
  {
    ParseVersion1(h, swap, out, problem);
  }
  else if (sizeofHdr == 540 &&
           (std::memcmp(h + 4, "n+2", 4) == 0 || std::memcmp(h + 4, "ni2", 4) == 0))
  {
    if (got < 540)
    {
      error = "'" + path + "' is too short for a NIfTI-2 header (" + std::to_string(got) +
        " of 540 bytes)";
      return false;
    }
    ParseVersion2(h, swap, out, problem);
  }
  else
  {
    error = "'" + path + "' is not a NIfTI-1 or NIfTI-2 file (no NIfTI magic in its header)";
    return false;
  }
  if (!problem.empty())
  {
    error = "'" + path + "': " + problem;
    return false;
  }
  return true;
}

/// What is wrong with dim[] ("" when nothing): a rank outside 1..7, an axis not positive or with
/// more entries than an int holds, a fifth axis or beyond with more than one. Unused ones become 1.
std::string DimensionProblem(NiftiHeader& out)
{
  const std::int64_t rank = out.Dim[0];
  if (rank < 1 || rank > 7)
  {
    // The loops below index dim[] by it.
    return "dim[0] must be 1..7, got " + std::to_string(rank) + "; the header is corrupt";
  }
  std::ostringstream msg;
  for (int i = 1; msg.str().empty() && i <= rank; ++i)
  {
    if (out.Dim[i] < 1)
    {
      msg << "dim[" << i << "] must be positive, got " << out.Dim[i];
    }
  }
  for (int i = 1; msg.str().empty() && i <= rank; ++i)
  {
    if (out.Dim[i] > std::numeric_limits<int>::max())
    {
      msg << "dim[" << i << "] is " << out.Dim[i] << ", more than "
          << std::numeric_limits<int>::max() << " entries along one axis";
    }
  }
  for (int i = rank + 1; i < 8; ++i)
  {
    out.Dim[i] = 1; // unused dimensions count once
  }
  for (int i = 5; msg.str().empty() && i <= rank; ++i)
  {
    if (out.Dim[i] > 1)
    {
      msg << "dimension " << i << " has " << out.Dim[i]
          << " entries; only 3D volumes and 4D time series are supported";
    }
  }
  return msg.str();
}

/// What is wrong with the voxels the header describes ("" when nothing): a data type this reader
/// does not read, more than maxBytes of them, or (in a single file) an offset into the header.
std::string VoxelProblem(const NiftiHeader& out, double maxBytes)
{
  std::ostringstream msg;
  const int bytes = NiftiBytesPerVoxel(out.DataType);
  if (bytes == 0)
  {
    msg << "data type " << out.DataType << " is not supported (use integer or real scalars)";
    return msg.str();
  }
  // In double, so a header asking for terabytes cannot overflow the test.
  const double total =
    static_cast<double>(out.Dim[1]) * out.Dim[2] * out.Dim[3] * out.Dim[4] * bytes;
  if (total > maxBytes)
  {
    msg << "its dimensions " << out.Dim[1] << " x " << out.Dim[2] << " x " << out.Dim[3] << " x "
        << out.Dim[4] << " would need " << total / (1024.0 * 1024 * 1024)
        << " GiB; the header is corrupt or the image too large";
    return msg.str();
  }
  if (out.SingleFile && out.VoxOffset < (out.Version == 1 ? 348 : 540))
  {
    msg << "vox_offset " << out.VoxOffset << " points into the header";
  }
  return msg.str();
}

// Spatial units to millimetres (NIFTI_UNITS_METER 1, MM 2, MICRON 3; unknown 0 means mm).
double MillimetresPerUnit(int xyztUnits)
{
  switch (xyztUnits & 7)
  {
    case 1:
      return 1000.0;
    case 3:
      return 0.001;
    default:
      return 1.0;
  }
}
} // namespace

int NiftiBytesPerVoxel(int dataType)
{
  switch (dataType)
  {
    case 2:   // uint8
    case 256: // int8
      return 1;
    case 4:   // int16
    case 512: // uint16
      return 2;
    case 8:   // int32
    case 768: // uint32
    case 16:  // float32
      return 4;
    case 64:   // float64
    case 1024: // int64
    case 1280: // uint64
      return 8;
    default:
      return 0;
  }
}

std::string NiftiDataFile(const std::string& path, const NiftiHeader& header)
{
  if (header.SingleFile)
  {
    return path;
  }
  if (EndsWith(path, ".hdr.gz"))
  {
    return path.substr(0, path.size() - 7) + ".img.gz";
  }
  if (EndsWith(path, ".hdr"))
  {
    return path.substr(0, path.size() - 4) + ".img";
  }
  return path;
}

bool ReadNiftiHeader(const std::string& path, NiftiHeader& header, std::string& error,
                     double maxBytes)
{
  GzFile file(gzopen(path.c_str(), "rb"));
  if (!file)
  {
    error = "cannot open '" + path + "'";
    return false;
  }
  unsigned char h[540] = {};
  const std::int64_t got = ReadFully(file.get(), h, 540);
  const std::string compression = CompressionError(file.get());
  if (got < 540 && !compression.empty())
  {
    error = "'" + path + "' is compressed (gzip) but its compressed data is corrupt (" +
      compression + ", after " + std::to_string(got) +
      " bytes); the file is damaged, copy or export it again";
    return false;
  }
  return ParseNiftiHeader(h, static_cast<std::size_t>(got), path, header, error, maxBytes);
}

bool ParseNiftiHeader(const unsigned char* h, std::size_t got, const std::string& path,
                      NiftiHeader& header, std::string& error, double maxBytes)
{
  NiftiHeader out;
  if (!ReadNiftiFields(h, got, path, out, error))
  {
    return false;
  }
  std::string problem = DimensionProblem(out);
  if (problem.empty())
  {
    problem = VoxelProblem(out, maxBytes);
  }
  if (!problem.empty())
  {
    error = "'" + path + "': " + problem;
    return false;
  }
  header = out;
  return true;
}

bool ComputeNiftiGeometry(const NiftiHeader& h, NiftiGeometry& g, std::string& error)
{
  g.Dimensions = { static_cast<int>(h.Dim[1]), static_cast<int>(h.Dim[2]),
                   static_cast<int>(h.Dim[3]) };
  g.TimePoints = static_cast<int>(h.Dim[4]);
  g.TimeStep = std::isfinite(h.PixDim[4]) && h.PixDim[4] > 0 ? h.PixDim[4] : 1.0;
  const double unit = MillimetresPerUnit(h.XYZTUnits);

  // ijk -> RAS+ mm as a 3x4 affine.
  Eigen::Matrix<double, 3, 4> affine;
  if (h.SFormCode > 0)
  {
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 4; ++c)
      {
        affine(r, c) = h.SRow[r][c] * unit;
      }
    }
    g.Source = "sform";
  }
  else
  {
    for (int i = 1; i <= 3; ++i)
    {
      if (!std::isfinite(h.PixDim[i]) || h.PixDim[i] <= 0)
      {
        error = "pixdim[" + std::to_string(i) + "] (the voxel size) is " +
          std::to_string(h.PixDim[i]) + "; it must be positive and finite";
        return false;
      }
    }
    const Vec3 zooms(h.PixDim[1] * unit, h.PixDim[2] * unit, h.PixDim[3] * unit);
    if (h.QFormCode > 0)
    {
      const double b = h.QuaternB, c = h.QuaternC, d = h.QuaternD;
      // (b, c, d) is the vector part of a unit quaternion: beyond unit length (allowing the
      // header's float rounding) R would not be a rotation and would scale the spacing.
      const double vectorPart = b * b + c * c + d * d;
      if (!(vectorPart <= 1.0 + 1e-6))
      {
        std::ostringstream msg;
        msg << "the qform quaternion (quatern_b, c, d) = (" << b << ", " << c << ", " << d
            << ") has length " << std::sqrt(vectorPart)
            << ", more than 1: it is not a rotation; fix the header (or set qform_code 0)";
        error = msg.str();
        return false;
      }
      const double a = std::sqrt(std::max(0.0, 1.0 - vectorPart));
      Mat3 R;
      R << a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c),
        2 * (b * c + a * d), a * a + c * c - b * b - d * d, 2 * (c * d - a * b),
        2 * (b * d - a * c), 2 * (c * d + a * b), a * a + d * d - c * c - b * b;
      const double qfac = h.PixDim[0] < 0 ? -1.0 : 1.0;
      affine.leftCols<3>() = R * Vec3(zooms[0], zooms[1], qfac * zooms[2]).asDiagonal();
      affine.col(3) = h.QOffset * unit;
      g.Source = "qform";
    }
    else
    {
      // Analyze convention (as nibabel): x flipped, the volume centred on the origin.
      const Vec3 diag(-zooms[0], zooms[1], zooms[2]);
      affine.leftCols<3>() = diag.asDiagonal();
      for (int i = 0; i < 3; ++i)
      {
        affine(i, 3) = -diag[i] * (g.Dimensions[i] - 1) / 2.0;
      }
      g.Source = "pixdim";
    }
  }
  if (!affine.allFinite())
  {
    error = "the " + g.Source + " holds non-finite values";
    return false;
  }

  // RAS+ to LPS: negate x and y.
  const Vec3 flip(-1.0, -1.0, 1.0);
  const Mat3 linear = flip.asDiagonal() * affine.leftCols<3>();
  for (int i = 0; i < 3; ++i)
  {
    g.Spacing[i] = linear.col(i).norm();
    if (!(g.Spacing[i] > 0))
    {
      error = "the " + g.Source + " gives axis " + std::to_string(i) +
        " zero length (degenerate voxel size)";
      return false;
    }
    g.Direction.col(i) = linear.col(i) / g.Spacing[i];
  }
  if (std::abs(g.Direction.determinant()) < 1e-6)
  {
    error = "the " + g.Source + " axes are (nearly) coplanar";
    return false;
  }
  g.Origin = flip.asDiagonal() * affine.col(3);
  return true;
}

namespace
{
/// What ReadNiftiVolume is asked for, checked against the header, and its sizes.
struct VolumeRequest
{
  int Volume = 0;             ///< the time point
  int FirstSlice = 0;         ///< the first slice read
  int Slices = 0;             ///< how many slices are read
  std::int64_t Frame = 0;     ///< voxels per slice
  std::int64_t TimePoint = 0; ///< voxels per time point
  int Bytes = 0;              ///< bytes per voxel
  std::int64_t Count = 0;     ///< voxels read
};

/// The time point and slices asked for, inside the volume; all slices for slices < 0.
bool CheckRequest(const NiftiHeader& h, int volume, int firstSlice, int slices, VolumeRequest& r,
                  std::string& error)
{
  r.Frame = h.Dim[1] * h.Dim[2];
  r.TimePoint = r.Frame * h.Dim[3];
  r.Bytes = NiftiBytesPerVoxel(h.DataType);
  if (volume < 0 || volume >= h.Dim[4])
  {
    error =
      "time point " + std::to_string(volume) + " is outside 0.." + std::to_string(h.Dim[4] - 1);
    return false;
  }
  if (slices < 0)
  {
    firstSlice = 0;
    slices = static_cast<int>(h.Dim[3]);
  }
  if (firstSlice < 0 || slices < 1 || firstSlice + slices > h.Dim[3])
  {
    error = "slices " + std::to_string(firstSlice) + ".." +
      std::to_string(firstSlice + slices - 1) + " are outside the volume's 0.." +
      std::to_string(h.Dim[3] - 1);
    return false;
  }
  r.Volume = volume;
  r.FirstSlice = firstSlice;
  r.Slices = slices;
  r.Count = r.Frame * slices;
  return true;
}

/// The image data file, open at the first voxel asked for.
struct VoxelFile
{
  std::string Path;
  GzFile File;
  std::int64_t Start = 0; ///< byte of the time point's first voxel
};

/// Open the data file and seek to the first slice asked for; false when it ends before it.
bool OpenVoxelData(const std::string& path, const NiftiHeader& h, const VolumeRequest& r,
                   VoxelFile& f, std::string& error)
{
  f.Path = NiftiDataFile(path, h);
  f.File.reset(gzopen(f.Path.c_str(), "rb"));
  if (!f.File)
  {
    error = "cannot open the image data file '" + f.Path + "'";
    return false;
  }
  f.Start = (h.SingleFile ? h.VoxOffset : std::max<std::int64_t>(h.VoxOffset, 0)) +
    static_cast<std::int64_t>(r.Volume) * r.TimePoint * r.Bytes;
  const std::int64_t offset = f.Start + r.FirstSlice * r.Frame * r.Bytes;
  if (gzseek(f.File.get(), static_cast<z_off_t>(offset), SEEK_SET) != static_cast<z_off_t>(offset))
  {
    error = "'" + f.Path + "' is truncated: it ends before the voxel data at byte " +
      std::to_string(offset);
    return false;
  }
  return true;
}

/// An uncompressed data file holds the whole time point the header declares; the voxels are
/// emptied and their room reserved.
bool PrepareVoxels(const NiftiHeader& h, const VolumeRequest& r, const VoxelFile& f,
                   std::vector<float>& voxels, std::string& error)
{
  // An uncompressed file must hold what the header declares before anything is allocated; a
  // compressed one is read in chunks, so that memory grows only with the data that arrives.
  // (The whole time point, whichever slices are read: every slab of a file gets the same answer.)
  const std::int64_t needed = r.TimePoint * r.Bytes;
  std::error_code sizeError;
  const bool compressed = gzdirect(f.File.get()) == 0;
  const std::uintmax_t fileSize = std::filesystem::file_size(f.Path, sizeError);
  if (!compressed && !sizeError && static_cast<double>(fileSize) < double(f.Start) + double(needed))
  {
    error = "'" + f.Path + "' is truncated: its header (dim[1..4] " + std::to_string(h.Dim[1]) +
      " x " + std::to_string(h.Dim[2]) + " x " + std::to_string(h.Dim[3]) + " x " +
      std::to_string(h.Dim[4]) + ", datatype " + std::to_string(h.DataType) + ", vox_offset " +
      std::to_string(h.VoxOffset) + ") declares " + std::to_string(needed) +
      " bytes for time point " + std::to_string(r.Volume) + " at byte " + std::to_string(f.Start) +
      ", the file holds " + std::to_string(fileSize) + " bytes";
    return false;
  }
  voxels.clear();
  try
  {
    voxels.reserve(static_cast<std::size_t>(r.Count)); // address space only, touched as filled
  }
  catch (const std::bad_alloc&)
  {
    error = "'" + f.Path + "' declares " + std::to_string(r.Count) +
      " voxels, more than this machine's memory can hold";
    return false;
  }
  return true;
}

/// Append `n` stored values of type T, as float.
template <class T>
void Convert(const unsigned char* raw, std::int64_t n, bool swap, std::vector<float>& voxels)
{
  for (std::int64_t q = 0; q < n; ++q)
  {
    voxels.push_back(
      static_cast<float>(Get<T>(raw, static_cast<std::size_t>(q * sizeof(T)), swap)));
  }
}

/// Append `n` stored values of the header's data type, as float; false for an unsupported type.
bool ConvertChunk(const NiftiHeader& h, const unsigned char* raw, std::int64_t n,
                  std::vector<float>& voxels)
{
  const bool swap = h.SwapBytes;
  switch (h.DataType)
  {
    case 2:
      Convert<std::uint8_t>(raw, n, swap, voxels);
      return true;
    case 256:
      Convert<std::int8_t>(raw, n, swap, voxels);
      return true;
    case 4:
      Convert<std::int16_t>(raw, n, swap, voxels);
      return true;
    case 512:
      Convert<std::uint16_t>(raw, n, swap, voxels);
      return true;
    case 8:
      Convert<std::int32_t>(raw, n, swap, voxels);
      return true;
    case 768:
      Convert<std::uint32_t>(raw, n, swap, voxels);
      return true;
    case 16:
      Convert<float>(raw, n, swap, voxels);
      return true;
    case 64:
      Convert<double>(raw, n, swap, voxels);
      return true;
    case 1024:
      Convert<std::int64_t>(raw, n, swap, voxels);
      return true;
    case 1280:
      Convert<std::uint64_t>(raw, n, swap, voxels);
      return true;
    default:
      return false;
  }
}

/// The voxels asked for, read chunk by chunk and converted; false, with the voxels freed, when
/// the data ends early or its compressed stream is corrupt.
bool ReadVoxels(const NiftiHeader& h, const VolumeRequest& r, VoxelFile& f,
                std::vector<float>& voxels, std::string& error)
{
  const int bytes = r.Bytes;
  const std::int64_t count = r.Count, needed = r.TimePoint * bytes;
  constexpr std::int64_t ChunkVoxels = 1 << 22;
  std::vector<unsigned char> raw(static_cast<std::size_t>(std::min(count, ChunkVoxels) * bytes));
  for (std::int64_t done = 0; done < count;)
  {
    const std::int64_t n = std::min(ChunkVoxels, count - done);
    const std::int64_t got = ReadFully(f.File.get(), raw.data(), n * bytes);
    if (got < n * bytes)
    {
      const std::string compression = CompressionError(f.File.get());
      const std::string held =
        std::to_string((r.FirstSlice * r.Frame + done) * bytes + std::max<std::int64_t>(got, 0));
      error = compression.empty()
        ? "'" + f.Path + "' is truncated: time point " + std::to_string(r.Volume) + " needs " +
          std::to_string(needed) + " bytes of voxel data, the file holds " + held
        : "'" + f.Path + "' is compressed (gzip) but its compressed data is corrupt (" +
          compression + ", after " + held +
          " bytes of voxel data); the file is damaged, copy "
          "or export it again";
      voxels.clear();
      voxels.shrink_to_fit();
      return false;
    }
    if (!ConvertChunk(h, raw.data(), n, voxels))
    {
      error = "data type " + std::to_string(h.DataType) + " is not supported";
      return false;
    }
    done += n;
  }
  return true;
}

/// scl_slope and scl_inter applied, when the slope is finite and non-zero; false, with the
/// voxels emptied, for an intercept that is not finite.
bool ScaleVoxels(const NiftiHeader& h, const std::string& dataPath, std::vector<float>& voxels,
                 std::string& error)
{
  if (std::isfinite(h.SclSlope) && h.SclSlope != 0.0 && !std::isfinite(h.SclInter))
  {
    // NIfTI scales by a finite, non-zero slope; an intercept that is not a number cannot be left
    // out without shifting every value.
    error = "'" + dataPath + "': scl_slope is " + std::to_string(h.SclSlope) + " but scl_inter is " +
      std::to_string(h.SclInter) + "; the header is corrupt (fix scl_inter, or set scl_slope 0 for "
      "unscaled values)";
    voxels.clear();
    return false;
  }
  if (std::isfinite(h.SclSlope) && h.SclSlope != 0.0 && std::isfinite(h.SclInter) &&
      !(h.SclSlope == 1.0 && h.SclInter == 0.0))
  {
    const float slope = static_cast<float>(h.SclSlope), inter = static_cast<float>(h.SclInter);
    for (float& v : voxels)
    {
      v = v * slope + inter;
    }
  }
  return true;
}
} // namespace

bool ReadNiftiVolume(const std::string& path, const NiftiHeader& h, int volume,
                     std::vector<float>& voxels, std::string& error, int firstSlice, int slices)
{
  VolumeRequest request;
  if (!CheckRequest(h, volume, firstSlice, slices, request, error))
  {
    return false;
  }
  VoxelFile file;
  if (!OpenVoxelData(path, h, request, file, error) ||
      !PrepareVoxels(h, request, file, voxels, error) ||
      !ReadVoxels(h, request, file, voxels, error))
  {
    return false;
  }
  return ScaleVoxels(h, file.Path, voxels, error);
}
} // namespace af
