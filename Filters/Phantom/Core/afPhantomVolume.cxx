#include "afPhantomVolume.h"

#include "afCounterNoise.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace af
{
namespace
{
bool Finite(const Vec3& v)
{
  return v.allFinite();
}

bool PositiveFinite(double x)
{
  return std::isfinite(x) && x > 0;
}
} // namespace

std::string ValidateAcquisition(const AcquisitionParams& p)
{
  std::ostringstream msg;
  if (p.SliceDimensions[0] < 1 || p.SliceDimensions[1] < 1 || p.SliceDimensions[0] > 4096 ||
      p.SliceDimensions[1] > 4096)
  {
    msg << "SliceDimensions must be 1..4096 pixels each, got " << p.SliceDimensions[0] << " x "
        << p.SliceDimensions[1];
  }
  else if (p.NumberOfSlices < 1 || p.NumberOfSlices > 4096)
  {
    msg << "NumberOfSlices must be 1..4096, got " << p.NumberOfSlices;
  }
  else if (static_cast<double>(p.SliceDimensions[0]) * p.SliceDimensions[1] * p.NumberOfSlices >
           268435456.0)
  {
    msg << "the volume would hold more than 2^28 voxels; reduce SliceDimensions or NumberOfSlices";
  }
  else if (!PositiveFinite(p.PixelSpacing[0]) || !PositiveFinite(p.PixelSpacing[1]) ||
           p.PixelSpacing[0] > 100 || p.PixelSpacing[1] > 100)
  {
    msg << "PixelSpacing must be positive and at most 100 mm, got " << p.PixelSpacing[0] << ", "
        << p.PixelSpacing[1];
  }
  else if (!PositiveFinite(p.SliceSpacing) || p.SliceSpacing > 100)
  {
    msg << "SliceSpacing must be positive and at most 100 mm, got " << p.SliceSpacing;
  }
  else if (!PositiveFinite(p.SliceThickness) || p.SliceThickness > 100)
  {
    msg << "SliceThickness must be positive and at most 100 mm, got " << p.SliceThickness;
  }
  else if (!std::isfinite(p.GantryTilt) || std::abs(p.GantryTilt) > 45.0)
  {
    msg << "GantryTilt must be within -45..45 degrees, got " << p.GantryTilt;
  }
  else if (p.GantryTilt != 0.0 && p.Orientation != SliceOrientation::Axial)
  {
    msg << "GantryTilt applies to axial slices only; set it to 0 or choose the Axial orientation";
  }
  else if (!Finite(p.FrameRotation) || !Finite(p.FrameTranslation))
  {
    msg << "FrameRotation and FrameTranslation must be finite";
  }
  else if (p.PartialVolumeSamples < 1 || p.PartialVolumeSamples > 8)
  {
    msg << "PartialVolumeSamples must be 1..8, got " << p.PartialVolumeSamples;
  }
  else if (!std::isfinite(p.NoiseStandardDeviation) || p.NoiseStandardDeviation < 0)
  {
    msg << "NoiseStandardDeviation must be zero or positive, got " << p.NoiseStandardDeviation;
  }
  return msg.str();
}

VolumeGeometry MakeVolumeGeometry(const AcquisitionParams& p)
{
  VolumeGeometry g;
  g.Dimensions = { p.SliceDimensions[0], p.SliceDimensions[1], p.NumberOfSlices };
  g.Spacing = Vec3(p.PixelSpacing[0], p.PixelSpacing[1], p.SliceSpacing);

  // In-plane axes (row and column directions of DICOM's ImageOrientationPatient) and the table
  // axis.
  Vec3 iAxis, jAxis, tableAxis;
  switch (p.Orientation)
  {
    case SliceOrientation::Coronal:
      iAxis = Vec3::UnitX();
      jAxis = -Vec3::UnitZ();
      break;
    case SliceOrientation::Sagittal:
      iAxis = Vec3::UnitY();
      jAxis = -Vec3::UnitZ();
      break;
    case SliceOrientation::Axial:
    default:
      iAxis = Vec3::UnitX();
      jAxis = Vec3::UnitY();
      break;
  }
  tableAxis = iAxis.cross(jAxis);
  // A positive tilt turns the slice plane about +i (right-hand rule); the stack still follows the
  // table.
  jAxis = RotationAboutAxis(iAxis, p.GantryTilt) * jAxis;
  g.SliceNormal = iAxis.cross(jAxis).normalized();
  g.Direction.col(0) = iAxis;
  g.Direction.col(1) = jAxis;
  g.Direction.col(2) = tableAxis;

  const Vec3 halfExtent(0.5 * (g.Dimensions[0] - 1) * g.Spacing[0],
                        0.5 * (g.Dimensions[1] - 1) * g.Spacing[1],
                        0.5 * (g.Dimensions[2] - 1) * g.Spacing[2]);
  g.Origin = -(g.Direction * halfExtent);

  g.ScannerFromFrame = MakeRigid(RotationFromAnglesXYZ(p.FrameRotation), p.FrameTranslation);
  g.FrameFromScanner = InvertRigid(g.ScannerFromFrame);
  return g;
}

void SampleVolumeSlices(const PhantomScene& scene, const VolumeGeometry& g,
                        const AcquisitionParams& p, int kBegin, int kEnd, float* intensity,
                        std::uint8_t* labels)
{
  const int nx = g.Dimensions[0];
  const int ny = g.Dimensions[1];
  const Mat3 frameFromScannerR = g.FrameFromScanner.topLeftCorner<3, 3>();
  const Vec3 frameFromScannerT = g.FrameFromScanner.topRightCorner<3, 1>();

  // Sub-samples cover the pixel footprint in-plane and the slice thickness along the normal, at
  // about the same density along all three axes.
  const int s = p.PartialVolumeSamples;
  const double minPixel = std::min(g.Spacing[0], g.Spacing[1]);
  const int m =
    s == 1 ? 1 : std::clamp(static_cast<int>(std::ceil(p.SliceThickness * s / minPixel)), 1, 32);
  const Vec3 du = g.Direction.col(0) * g.Spacing[0];
  const Vec3 dv = g.Direction.col(1) * g.Spacing[1];
  const Vec3 dn = g.SliceNormal * p.SliceThickness;
  const double radius = 0.5 *
    std::sqrt(g.Spacing[0] * g.Spacing[0] + g.Spacing[1] * g.Spacing[1] +
              p.SliceThickness * p.SliceThickness);
  const double sampleWeight = 1.0 / (s * s * m);

  for (int k = kBegin; k < kEnd; ++k)
  {
    for (int j = 0; j < ny; ++j)
    {
      for (int i = 0; i < nx; ++i)
      {
        const std::size_t index = static_cast<std::size_t>(i) +
          static_cast<std::size_t>(nx) *
            (static_cast<std::size_t>(j) + static_cast<std::size_t>(ny) * k);
        const Vec3 centre = frameFromScannerR * g.ScannerFromIndex(i, j, k) + frameFromScannerT;
        const Tissue label = scene.Classify(centre);
        double value = TissueValue(label, p.Imaging);
        if (s > 1 && scene.NearSurface(centre, radius))
        {
          // Average the tissue values over the voxel's footprint and slice profile.
          const Vec3 fu = frameFromScannerR * du;
          const Vec3 fv = frameFromScannerR * dv;
          const Vec3 fn = frameFromScannerR * dn;
          double sum = 0.0;
          for (int c = 0; c < m; ++c)
          {
            const double wn = (c + 0.5) / m - 0.5;
            for (int b = 0; b < s; ++b)
            {
              const double wv = (b + 0.5) / s - 0.5;
              for (int a = 0; a < s; ++a)
              {
                const double wu = (a + 0.5) / s - 0.5;
                sum += TissueValue(scene.Classify(centre + wu * fu + wv * fv + wn * fn), p.Imaging);
              }
            }
          }
          value = sum * sampleWeight;
        }
        if (p.NoiseStandardDeviation > 0)
        {
          value += p.NoiseStandardDeviation * CounterGaussian(p.Seed, index);
        }
        intensity[index] = static_cast<float>(value);
        labels[index] = label;
      }
    }
  }
}
} // namespace af
