#include "afNifti.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <vector>

namespace af
{
namespace
{
// A NIfTI-1 single-file image written byte by byte, independent of the reader.
struct Nifti1Writer
{
  unsigned char Header[352] = {};
  std::vector<unsigned char> Data;
  bool BigEndian = false;

  template <class T>
  void Put(std::size_t offset, T value)
  {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    if (BigEndian)
    {
      std::reverse(raw, raw + sizeof(T));
    }
    std::memcpy(Header + offset, raw, sizeof(T));
  }

  Nifti1Writer(int nx, int ny, int nz, int nt = 1)
  {
    Put<std::int32_t>(0, 348);
    Put<std::int16_t>(40, nt > 1 ? 4 : 3);
    const std::int16_t dims[4] = { static_cast<std::int16_t>(nx), static_cast<std::int16_t>(ny),
                                   static_cast<std::int16_t>(nz), static_cast<std::int16_t>(nt) };
    for (int i = 0; i < 4; ++i)
    {
      Put<std::int16_t>(42 + 2 * i, dims[i]);
    }
    Put<std::int16_t>(70, 4); // int16
    Put<std::int16_t>(72, 16);
    for (int i = 0; i < 8; ++i)
    {
      Put<float>(76 + 4 * i, 1.0f);
    }
    Put<float>(108, 352.0f);
    std::memcpy(Header + 344, "n+1", 4);
  }

  void SetVoxels(const std::vector<std::int16_t>& values)
  {
    Data.resize(values.size() * 2);
    for (std::size_t n = 0; n < values.size(); ++n)
    {
      unsigned char raw[2];
      std::memcpy(raw, &values[n], 2);
      if (BigEndian)
      {
        std::swap(raw[0], raw[1]);
      }
      std::memcpy(Data.data() + 2 * n, raw, 2);
    }
  }

  std::string Write(const std::string& name, bool compress = false,
                    std::size_t truncateData = 0) const
  {
    const std::string path = ::testing::TempDir() + name;
    std::vector<unsigned char> bytes(Header, Header + 352);
    bytes.insert(bytes.end(), Data.begin(), Data.end() - static_cast<long>(truncateData));
    if (compress)
    {
      gzFile f = gzopen(path.c_str(), "wb");
      gzwrite(f, bytes.data(), static_cast<unsigned>(bytes.size()));
      gzclose(f);
    }
    else
    {
      std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    }
    return path;
  }
};

std::vector<std::int16_t> Ramp(int count)
{
  std::vector<std::int16_t> v(count);
  for (int n = 0; n < count; ++n)
  {
    v[n] = static_cast<std::int16_t>(n - count / 2);
  }
  return v;
}

bool Read(const std::string& path, NiftiHeader& h, NiftiGeometry& g, std::vector<float>& voxels,
          std::string& error)
{
  return ReadNiftiHeader(path, h, error) && ComputeNiftiGeometry(h, g, error) &&
    ReadNiftiVolume(path, h, 0, voxels, error);
}
} // namespace

TEST(Nifti, SformWinsAndRasBecomesLps)
{
  Nifti1Writer w(4, 3, 2);
  w.Put<std::int16_t>(254, 1); // sform_code
  w.Put<std::int16_t>(252, 1); // qform_code (ignored when the sform is set)
  const float srow[3][4] = { { 0, 0, 2.5f, -10 }, { -1.5f, 0, 0, 20 }, { 0, 1.25f, 0, 30 } };
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      w.Put<float>(280 + 16 * r + 4 * c, srow[r][c]);
    }
  }
  w.SetVoxels(Ramp(24));
  NiftiHeader h;
  NiftiGeometry g;
  std::vector<float> v;
  std::string error;
  ASSERT_TRUE(Read(w.Write("sform.nii"), h, g, v, error)) << error;
  EXPECT_EQ(g.Source, "sform");
  EXPECT_TRUE(g.Spacing.isApprox(Vec3(1.5, 1.25, 2.5)));
  // LPS = (-x, -y, z) of RAS.
  EXPECT_TRUE(g.Origin.isApprox(Vec3(10, -20, 30)));
  EXPECT_TRUE(g.Direction.col(0).isApprox(Vec3(0, 1, 0)));
  EXPECT_TRUE(g.Direction.col(1).isApprox(Vec3(0, 0, 1)));
  EXPECT_TRUE(g.Direction.col(2).isApprox(Vec3(-1, 0, 0)));
  EXPECT_EQ(v.size(), 24u);
  EXPECT_EQ(v[0], -12.0f);
}

TEST(Nifti, QformQuaternionAndQfacGiveTheRotation)
{
  Nifti1Writer w(2, 2, 2);
  w.Put<std::int16_t>(252, 1);
  // 90 degrees about z: b = c = 0, d = sin(45), a = cos(45); qfac = -1 flips k.
  w.Put<float>(264, static_cast<float>(std::sqrt(0.5)));
  w.Put<float>(76, -1.0f);
  w.Put<float>(80, 2.0f);
  w.Put<float>(84, 3.0f);
  w.Put<float>(88, 4.0f);
  w.Put<float>(268, 5.0f);
  w.Put<float>(272, 6.0f);
  w.Put<float>(276, 7.0f);
  w.SetVoxels(Ramp(8));
  NiftiHeader h;
  NiftiGeometry g;
  std::vector<float> v;
  std::string error;
  ASSERT_TRUE(Read(w.Write("qform.nii"), h, g, v, error)) << error;
  EXPECT_EQ(g.Source, "qform");
  EXPECT_TRUE(g.Spacing.isApprox(Vec3(2, 3, 4), 1e-6));
  // RAS axes: i -> +y, j -> -x, k -> -z (qfac); in LPS: i -> -y, j -> +x, k -> -z.
  EXPECT_LT((g.Direction.col(0) - Vec3(0, -1, 0)).norm(), 1e-6);
  EXPECT_LT((g.Direction.col(1) - Vec3(1, 0, 0)).norm(), 1e-6);
  EXPECT_LT((g.Direction.col(2) - Vec3(0, 0, -1)).norm(), 1e-6);
  EXPECT_TRUE(g.Origin.isApprox(Vec3(-5, -6, 7)));
}

TEST(Nifti, PixdimOnlyFollowsTheAnalyzeConvention)
{
  Nifti1Writer w(5, 4, 3);
  w.Put<float>(80, 2.0f);
  w.SetVoxels(Ramp(60));
  NiftiHeader h;
  NiftiGeometry g;
  std::vector<float> v;
  std::string error;
  ASSERT_TRUE(Read(w.Write("pixdim.nii"), h, g, v, error)) << error;
  EXPECT_EQ(g.Source, "pixdim");
  // RAS affine diag(-2, 1, 1), centred: LPS direction diag(1, -1, 1).
  EXPECT_TRUE(g.Direction.isApprox(Vec3(1, -1, 1).asDiagonal().toDenseMatrix()));
  EXPECT_TRUE(g.Origin.isApprox(Vec3(-4, 1.5, -1)));
}

TEST(Nifti, BigEndianCompressedAndScaledFilesRead)
{
  // The header again, in big-endian order.
  Nifti1Writer big(3, 3, 3);
  big.BigEndian = true;
  std::memset(big.Header, 0, sizeof(big.Header));
  big.Put<std::int32_t>(0, 348);
  big.Put<std::int16_t>(40, 3);
  for (int i = 0; i < 3; ++i)
  {
    big.Put<std::int16_t>(42 + 2 * i, 3);
  }
  big.Put<std::int16_t>(48, 1);
  big.Put<std::int16_t>(70, 4);
  big.Put<std::int16_t>(72, 16);
  for (int i = 0; i < 8; ++i)
  {
    big.Put<float>(76 + 4 * i, 1.0f);
  }
  big.Put<float>(108, 352.0f);
  big.Put<float>(112, 2.0f);     // scl_slope
  big.Put<float>(116, -1024.0f); // scl_inter
  std::memcpy(big.Header + 344, "n+1", 4);
  big.SetVoxels(Ramp(27));
  NiftiHeader h;
  NiftiGeometry g;
  std::vector<float> v;
  std::string error;
  ASSERT_TRUE(Read(big.Write("big.nii.gz", true), h, g, v, error)) << error;
  EXPECT_TRUE(h.SwapBytes);
  ASSERT_EQ(v.size(), 27u);
  EXPECT_EQ(v[0], 2.0f * -13 - 1024.0f);
  EXPECT_EQ(v[26], 2.0f * 13 - 1024.0f);
}

TEST(Nifti, TimeSeriesReadsEachVolume)
{
  Nifti1Writer w(2, 2, 1, 3);
  w.Put<float>(92, 2.5f); // pixdim[4], seconds
  w.SetVoxels(Ramp(12));
  const std::string path = w.Write("series.nii");
  NiftiHeader h;
  NiftiGeometry g;
  std::string error;
  ASSERT_TRUE(ReadNiftiHeader(path, h, error)) << error;
  ASSERT_TRUE(ComputeNiftiGeometry(h, g, error)) << error;
  EXPECT_EQ(g.TimePoints, 3);
  EXPECT_DOUBLE_EQ(g.TimeStep, 2.5);
  std::vector<float> v;
  ASSERT_TRUE(ReadNiftiVolume(path, h, 2, v, error)) << error;
  EXPECT_EQ(v[0], 2.0f); // -6 + 8
  EXPECT_FALSE(ReadNiftiVolume(path, h, 3, v, error));
}

TEST(Nifti, BadFilesFailWithWhatIsWrong)
{
  NiftiHeader h;
  NiftiGeometry g;
  std::vector<float> v;
  std::string error;
  const auto fails = [&](const std::string& path, const std::string& expected)
  {
    error.clear();
    const bool ok = Read(path, h, g, v, error);
    EXPECT_FALSE(ok) << path;
    EXPECT_NE(error.find(expected), std::string::npos) << "got: " << error;
  };

  Nifti1Writer truncated(8, 8, 8);
  truncated.SetVoxels(Ramp(512));
  fails(truncated.Write("truncated.nii", false, 100), "truncated");
  fails(truncated.Write("truncated.nii.gz", true, 100), "truncated");

  Nifti1Writer huge(32767, 32767, 32767);
  fails(huge.Write("huge.nii"), "GiB");

  Nifti1Writer nanSpacing(2, 2, 2);
  nanSpacing.Put<float>(80, std::numeric_limits<float>::quiet_NaN());
  nanSpacing.SetVoxels(Ramp(8));
  fails(nanSpacing.Write("nan.nii"), "pixdim[1]");

  Nifti1Writer zeroSpacing(2, 2, 2);
  zeroSpacing.Put<float>(88, 0.0f);
  zeroSpacing.SetVoxels(Ramp(8));
  fails(zeroSpacing.Write("zero.nii"), "pixdim[3]");

  Nifti1Writer degenerateSform(2, 2, 2);
  degenerateSform.Put<std::int16_t>(254, 1);
  degenerateSform.SetVoxels(Ramp(8));
  fails(degenerateSform.Write("sform0.nii"), "sform");

  Nifti1Writer complexType(2, 2, 2);
  complexType.Put<std::int16_t>(70, 32);
  fails(complexType.Write("complex.nii"), "data type 32");

  Nifti1Writer negativeDim(2, 2, 2);
  negativeDim.Put<std::int16_t>(44, -4);
  fails(negativeDim.Write("negdim.nii"), "dim[2]");

  const std::string text = ::testing::TempDir() + "not_nifti.nii";
  std::ofstream(text) << std::string(400, 'x');
  fails(text, "not a NIfTI");
  fails(::testing::TempDir() + "missing.nii", "cannot open");
}

TEST(Nifti, AHostileRankOrADeclaredSizeBeyondTheFileIsRefusedBeforeAnythingIsAllocated)
{
  NiftiHeader h;
  NiftiGeometry g;
  std::vector<float> v;
  std::string error;
  // dim[0] far outside 1..7 (it once indexed dim[] out of bounds).
  for (const std::int16_t rank : { std::int16_t(-13565), std::int16_t(0), std::int16_t(8),
                                   std::int16_t(32767) })
  {
    Nifti1Writer badRank(2, 2, 2);
    badRank.Put<std::int16_t>(40, rank);
    badRank.SetVoxels(Ramp(8));
    error.clear();
    EXPECT_FALSE(Read(badRank.Write("rank.nii"), h, g, v, error));
    EXPECT_NE(error.find("dim[0] must be 1..7, got " + std::to_string(rank)), std::string::npos)
      << error;
  }
  // 16384 x 16384 x 16 int16 voxels (8 GiB) declared by a file of a few kilobytes: refused by
  // the file's length, not after allocating them.
  Nifti1Writer liar(16384, 16384, 16);
  liar.SetVoxels(Ramp(2048));
  error.clear();
  ASSERT_TRUE(ReadNiftiHeader(liar.Write("liar.nii"), h, error)) << error;
  EXPECT_FALSE(ReadNiftiVolume(::testing::TempDir() + "liar.nii", h, 0, v, error));
  EXPECT_NE(error.find("declares 8589934592 bytes"), std::string::npos) << error;
  EXPECT_NE(error.find("dim[1..4] 16384 x 16384 x 16 x 1"), std::string::npos) << error;
  EXPECT_EQ(v.capacity(), 0u);
  // Compressed, the same lie is found when the data ends, with only what arrived held (or, on a
  // machine whose memory cannot even be reserved for it, at once).
  ASSERT_TRUE(ReadNiftiHeader(liar.Write("liar.nii.gz", true), h, error)) << error;
  EXPECT_FALSE(ReadNiftiVolume(::testing::TempDir() + "liar.nii.gz", h, 0, v, error));
  EXPECT_TRUE(error.find("truncated") != std::string::npos &&
                error.find("the file holds 4096") != std::string::npos ||
              error.find("more than this machine's memory") != std::string::npos)
    << error;
  EXPECT_TRUE(v.empty());
}

TEST(Nifti, AVolumeOfSeveralChunksReadsExactly)
{
  // 4.5 million voxels: more than one read chunk of the reader.
  const int nx = 300, ny = 250, nz = 60;
  Nifti1Writer big(nx, ny, nz);
  std::vector<std::int16_t> values(static_cast<std::size_t>(nx) * ny * nz);
  for (std::size_t n = 0; n < values.size(); ++n)
  {
    values[n] = static_cast<std::int16_t>((n * 7919) % 65536 - 32768);
  }
  big.SetVoxels(values);
  for (const bool compress : { false, true })
  {
    NiftiHeader h;
    NiftiGeometry g;
    std::vector<float> v;
    std::string error;
    ASSERT_TRUE(Read(big.Write(compress ? "big.nii.gz" : "big.nii", compress), h, g, v, error))
      << error;
    ASSERT_EQ(v.size(), values.size());
    std::size_t wrong = 0;
    for (std::size_t n = 0; n < values.size(); ++n)
    {
      wrong += v[n] != static_cast<float>(values[n]);
    }
    EXPECT_EQ(wrong, 0u);
  }
}

TEST(Nifti, AQuaternionLongerThanOneOrANanInterceptIsRefusedNotSilentlyUsed)
{
  NiftiHeader h;
  NiftiGeometry g;
  std::vector<float> v;
  std::string error;
  // |(b, c, d)| = 1.5: once read as a "rotation" that scaled the spacing by 2.4.
  Nifti1Writer longQuaternion(2, 2, 2);
  longQuaternion.Put<std::int16_t>(252, 1); // qform_code
  longQuaternion.Put<float>(256, 0.9f);
  longQuaternion.Put<float>(260, 0.9f);
  longQuaternion.Put<float>(264, 0.9f);
  longQuaternion.SetVoxels(Ramp(8));
  EXPECT_FALSE(Read(longQuaternion.Write("quaternion.nii"), h, g, v, error));
  EXPECT_NE(error.find("qform quaternion"), std::string::npos) << error;
  // A unit quaternion in float precision is a rotation.
  Nifti1Writer unitQuaternion(2, 2, 2);
  unitQuaternion.Put<std::int16_t>(252, 1);
  unitQuaternion.Put<float>(264, 1.0f); // 180 degrees about z
  unitQuaternion.SetVoxels(Ramp(8));
  error.clear();
  ASSERT_TRUE(Read(unitQuaternion.Write("unit.nii"), h, g, v, error)) << error;

  Nifti1Writer nanIntercept(2, 2, 2);
  nanIntercept.Put<float>(112, 2.0f);
  nanIntercept.Put<float>(116, std::numeric_limits<float>::quiet_NaN());
  nanIntercept.SetVoxels(Ramp(8));
  error.clear();
  EXPECT_FALSE(Read(nanIntercept.Write("naninter.nii"), h, g, v, error));
  EXPECT_NE(error.find("scl_inter"), std::string::npos) << error;
  // A NaN or zero slope means "unscaled" in NIfTI, whatever the intercept.
  Nifti1Writer unscaled(2, 2, 2);
  unscaled.Put<float>(112, std::numeric_limits<float>::quiet_NaN());
  unscaled.Put<float>(116, std::numeric_limits<float>::quiet_NaN());
  unscaled.SetVoxels(Ramp(8));
  error.clear();
  ASSERT_TRUE(Read(unscaled.Write("unscaled.nii"), h, g, v, error)) << error;
  EXPECT_EQ(v[0], -4.0f);
}
TEST(Nifti, ANanOrHugeVoxOffsetIsNamedAsItIsNotAsAWrappedInteger)
{
  for (const float offset :
       { std::numeric_limits<float>::quiet_NaN(), 1e30f, -std::numeric_limits<float>::infinity() })
  {
    Nifti1Writer w(2, 2, 2);
    w.Put<float>(108, offset);
    w.SetVoxels(Ramp(8));
    NiftiHeader h;
    std::string error;
    EXPECT_FALSE(ReadNiftiHeader(w.Write("vox_offset.nii"), h, error)) << offset;
    EXPECT_NE(error.find("vox_offset is "), std::string::npos) << error;
    EXPECT_NE(error.find("the header is corrupt"), std::string::npos) << error;
    EXPECT_EQ(error.find("-9223372036854775808"), std::string::npos) << error;
  }
}

TEST(Nifti, ACorruptCompressedFileIsToldSoNotThatItIsTooShort)
{
  Nifti1Writer w(8, 8, 8);
  w.SetVoxels(Ramp(512));
  const std::string path = w.Write("corrupt.nii.gz", true);
  std::vector<char> bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  ASSERT_GT(bytes.size(), 40u);
  // Scramble the deflate stream after gzip's 10-byte header.
  for (std::size_t i = 12; i < bytes.size() - 8; ++i)
  {
    bytes[i] = static_cast<char>(bytes[i] ^ 0x5A);
  }
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<long>(bytes.size()));
  NiftiHeader h;
  std::string error;
  EXPECT_FALSE(ReadNiftiHeader(path, h, error));
  EXPECT_NE(error.find("compressed data is corrupt"), std::string::npos) << error;
  EXPECT_EQ(error.find("too short"), std::string::npos) << error;
}

TEST(Nifti, AHeaderInMemoryParsesAsTheSameFileDoes)
{
  Nifti1Writer w(4, 3, 2);
  NiftiHeader fromFile, fromBytes;
  std::string error;
  ASSERT_TRUE(ReadNiftiHeader(w.Write("memory.nii"), fromFile, error)) << error;
  ASSERT_TRUE(ParseNiftiHeader(w.Header, sizeof(w.Header), "memory", fromBytes, error)) << error;
  EXPECT_EQ(fromBytes.Dim, fromFile.Dim);
  EXPECT_EQ(fromBytes.VoxOffset, 352);
  EXPECT_FALSE(ParseNiftiHeader(w.Header, 347, "short", fromBytes, error));
  EXPECT_NE(error.find("347 of 348 bytes"), std::string::npos) << error;
}

} // namespace af
