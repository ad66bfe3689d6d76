/**
 * @file afNifti.h
 * @brief NIfTI-1 and NIfTI-2 reading with the geometry in DICOM patient coordinates (LPS, mm).
 *
 * Reads `.nii`, `.nii.gz` and `.hdr`/`.img` pairs, either byte order. The geometry comes from the
 * sform when sform_code > 0, else from the qform when qform_code > 0, else from pixdim with the
 * Analyze convention nibabel uses (x flipped, the volume centred on the origin). NIfTI's RAS+
 * coordinates become LPS by negating x and y. Voxel values are scaled by scl_slope and scl_inter
 * when scl_slope is non-zero and finite.
 */
#pragma once

#include "afRigidTransform.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace af
{
struct NiftiHeader
{
  int Version = 0;        ///< 1 or 2
  bool SwapBytes = false; ///< the file's byte order differs from this machine's
  bool SingleFile = true; ///< magic "n+1"/"n+2" (data in the same file) or "ni1"/"ni2"
  std::array<std::int64_t, 8> Dim{};
  std::array<double, 8> PixDim{};
  int DataType = 0;
  int BitPix = 0;
  std::int64_t VoxOffset = 0;
  double SclSlope = 0.0, SclInter = 0.0;
  int QFormCode = 0, SFormCode = 0;
  double QuaternB = 0, QuaternC = 0, QuaternD = 0;
  Vec3 QOffset = Vec3::Zero();
  std::array<std::array<double, 4>, 3> SRow{};
  int XYZTUnits = 0;
  std::string Description;
};

/// Voxel geometry in LPS mm: point(i, j, k) = Origin + Direction * (Spacing .* (i, j, k)).
struct NiftiGeometry
{
  std::array<int, 3> Dimensions{ 1, 1, 1 };
  int TimePoints = 1;                ///< dim[4] (1 for a 3D image)
  double TimeStep = 1.0;             ///< pixdim[4] in seconds when known, else 1
  Vec3 Spacing = Vec3::Ones();       ///< mm
  Vec3 Origin = Vec3::Zero();        ///< mm, LPS
  Mat3 Direction = Mat3::Identity(); ///< unit columns, LPS; not necessarily orthogonal (sform)
  std::string Source;                ///< "sform", "qform" or "pixdim"
};

/// Read and check a header. Fails (with a message saying what is wrong) on a file that is not
/// NIfTI, a truncated header, non-positive or non-finite dimensions or spacing, an unsupported
/// data type, or dimensions that would need more than maxBytes.
bool ReadNiftiHeader(const std::string& path, NiftiHeader& header, std::string& error,
                     double maxBytes = 32.0 * 1024 * 1024 * 1024);

/// Parse and check a header held in memory: the first `size` bytes of the (decompressed) file,
/// `name` naming it in messages. ReadNiftiHeader reads the first 540 bytes and calls it.
bool ParseNiftiHeader(const unsigned char* bytes, std::size_t size, const std::string& name,
                      NiftiHeader& header, std::string& error,
                      double maxBytes = 32.0 * 1024 * 1024 * 1024);

/// The geometry the header describes, or false with a message (non-finite or degenerate affine).
bool ComputeNiftiGeometry(const NiftiHeader& header, NiftiGeometry& geometry, std::string& error);

/// Read time point `volume` (0-based) as float, scaled, in file order (i fastest): its slices
/// [firstSlice, firstSlice + slices) (k, the third index), all of them for slices < 0. Only
/// those slices' bytes are read (a compressed file is decompressed up to them).
bool ReadNiftiVolume(const std::string& path, const NiftiHeader& header, int volume,
                     std::vector<float>& voxels, std::string& error, int firstSlice = 0,
                     int slices = -1);

/// The image file that holds the voxels (the .img of a .hdr/.img pair, else the path itself).
std::string NiftiDataFile(const std::string& path, const NiftiHeader& header);

/// Bytes per voxel of a NIfTI data type, 0 when unsupported (complex, RGB, ...).
int NiftiBytesPerVoxel(int dataType);
} // namespace af
