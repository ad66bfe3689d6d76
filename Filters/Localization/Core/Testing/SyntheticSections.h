// Rod sections of synthetic CT acquisitions of a frame model, for the localisation tests.
#pragma once

#include "afFrameLocalization.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

namespace aftest
{
using af::Mat3;
using af::Mat4;
using af::Vec3;

struct Acquisition
{
  Mat4 ScannerFromFrame = Mat4::Identity();
  Vec3 Origin = Vec3(0, 0, -70); ///< scanner mm, centre of slice 0
  Vec3 Normal = Vec3(0, 0, 1);
  double Spacing = 2.0;
  int Slices = 70;
  double Noise = 0.0; ///< in-plane section noise, mm (each axis)
  unsigned Seed = 1;
  std::vector<std::string> Skip; ///< localizers not imaged
  /// > 0: where a localizer's first rod has ended but its diagonal and second rod are still cut,
  /// a blob (a head rest) this far (mm) outward from the rod's line, on the line of the others
  double BlobOffset = 0.0;
};

/// A slice stack that holds the acquisition: 1 mm pixels, 320 x 320, centred on the slice line.
inline af::SliceStack Stack(const Acquisition& a)
{
  const Vec3 n = a.Normal.normalized();
  const Vec3 e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  af::SliceStack stack;
  stack.ScannerFromIndex.col(0) = e1;
  stack.ScannerFromIndex.col(1) = e2;
  stack.ScannerFromIndex.col(2) = a.Spacing * n;
  const Vec3 centre = af::TransformPoint(a.ScannerFromFrame, Vec3::Zero());
  const Vec3 inPlane = centre - n * n.dot(centre - a.Origin);
  stack.Origin = inPlane - 159.5 * e1 - 159.5 * e2;
  stack.Dimensions = { 320, 320, a.Slices };
  return stack;
}

inline af::FrameModel Phantom()
{
  af::FrameModel model;
  std::string error;
  EXPECT_TRUE(af::GetEmbeddedFrameModel("AngioFusionPhantom", model, error)) << error;
  return model;
}

inline std::vector<int> CtLocalizers(const af::FrameModel& model)
{
  std::vector<int> ids;
  for (std::size_t i = 0; i < model.Localizers.size(); ++i)
  {
    if (model.Localizers[i].UsedBy("CT"))
    {
      ids.push_back(static_cast<int>(i));
    }
  }
  return ids;
}

/// Rod sections of a stack of parallel slices: each rod's crossing of each slice plane, away from
/// the rod's ends, with Gaussian noise in the plane.
inline std::vector<af::RodPoint> Sections(const af::FrameModel& model, const Acquisition& a)
{
  std::mt19937 rng(a.Seed);
  std::normal_distribution<double> noise(0.0, a.Noise);
  const Vec3 n = a.Normal.normalized();
  const Vec3 e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  std::vector<af::RodPoint> points;
  for (int k = 0; k < a.Slices; ++k)
  {
    const Vec3 o = a.Origin + k * a.Spacing * n;
    for (const af::FrameLocalizer& l : model.Localizers)
    {
      if (!l.UsedBy("CT") || std::find(a.Skip.begin(), a.Skip.end(), l.Name) != a.Skip.end())
      {
        continue;
      }
      std::vector<Vec3> crossings;
      std::vector<double> ts;
      for (const af::FrameRod& rod : l.Rods)
      {
        const Vec3 s = af::TransformPoint(a.ScannerFromFrame, rod.Start);
        const Vec3 e = af::TransformPoint(a.ScannerFromFrame, rod.End);
        ts.push_back(n.dot(o - s) / n.dot(e - s));
        crossings.push_back(s + ts.back() * (e - s));
      }
      const auto inside = [&](int r) { return ts[r] >= 0.03 && ts[r] <= 0.97; };
      if (!inside(0) && inside(1) && inside(2) && a.BlobOffset > 0 && ts[0] > 1.0 && ts[0] < 1.3)
      {
        crossings[0] += a.BlobOffset * (crossings[0] - crossings[2]).normalized();
      }
      else if (!inside(0) || !inside(1) || !inside(2))
      {
        continue;
      }
      for (const Vec3& c : crossings)
      {
        points.push_back({ k, c + noise(rng) * e1 + noise(rng) * e2 });
      }
    }
  }
  return points;
}

inline af::FrameLocalizationParams Params(const af::FrameModel& model, double spacing = 2.0)
{
  af::FrameLocalizationParams p;
  p.Localizers = CtLocalizers(model);
  p.SliceSpacing = spacing;
  p.HasNominal = af::NominalFrameFromPatient(model, p.NominalFrameFromScanner);
  return p;
}

/// A CT of `model` near its nominal orientation in patient coordinates, the frame centre near the
/// scanner origin, turned by `angles` (degrees), 0.1 mm section noise.
inline Acquisition NominalCt(const af::FrameModel& model, const Vec3& angles, int slices = 100)
{
  Mat3 frameFromPatient;
  EXPECT_TRUE(af::NominalFrameFromPatient(model, frameFromPatient));
  Vec3 centre = Vec3::Zero();
  int n = 0;
  for (const af::FrameLocalizer& l : model.Localizers)
  {
    for (const af::FrameRod& rod : l.Rods)
    {
      centre += rod.Start + rod.End;
      n += 2;
    }
  }
  centre /= n;
  Acquisition a;
  const Mat3 r = af::RotationFromAnglesXYZ(angles) * frameFromPatient.transpose();
  a.ScannerFromFrame = af::MakeRigid(r, Vec3(2, -3, 5) - r * centre);
  a.Origin = Vec3(0, 0, -0.5 * 2.0 * slices);
  a.Slices = slices;
  a.Noise = 0.1;
  return a;
}
} // namespace aftest
