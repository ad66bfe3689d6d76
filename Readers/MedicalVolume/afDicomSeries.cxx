#include "afDicomSeries.h"

#include <cmath>

namespace af
{
bool ReadDicomGeometry(const std::vector<std::string>& files, DicomVolume& volume,
                       std::string& error)
{
  std::vector<SliceHeader> slices;
  DicomFileHeader h;
  for (const std::string& file : files)
  {
    if (!ReadDicomFileHeader(file, h, error))
    {
      return false;
    }
    if (slices.empty())
    {
      volume.Modality = h.Modality;
      volume.SeriesDescription = h.SeriesDescription;
      volume.SeriesInstanceUid = h.SeriesInstanceUid;
      volume.RescaleSlope = h.RescaleSlope;
      volume.RescaleIntercept = h.RescaleIntercept;
    }
    if (h.Dimensions[2] > 1)
    {
      if (files.size() > 1)
      {
        error = "'" + file + "' holds " + std::to_string(h.Dimensions[2]) +
          " frames inside a series of several files; open it on its own";
        return false;
      }
      // A multi-frame image: GDCM gives the grid of its frames.
      StackGeometry& g = volume.Geometry;
      g = StackGeometry();
      g.Files = { file };
      g.Dimensions = { h.Dimensions[0], h.Dimensions[1], h.Dimensions[2] };
      g.Origin = Vec3(h.Origin);
      g.Spacing = Vec3(h.Spacing);
      for (int r = 0; r < 3; ++r)
      {
        for (int c = 0; c < 3; ++c)
        {
          g.Direction(r, c) = h.Direction[r][c];
        }
      }
      if (!g.Spacing.allFinite() || g.Spacing.minCoeff() <= 0 || !g.Direction.allFinite())
      {
        error = "'" + file + "' has a zero or missing pixel or frame spacing";
        return false;
      }
      g.Normal = g.Direction.col(0).cross(g.Direction.col(1)).normalized();
      g.Step = g.Direction.col(2) * g.Spacing[2];
      g.TiltDegrees = Degrees(std::atan2(g.Step.cross(g.Normal).norm(), g.Step.dot(g.Normal)));
      volume.MultiFrame = true;
      return true;
    }
    if (!h.HasPositionAndOrientation)
    {
      error = "'" + file +
        "' has no ImagePositionPatient or ImageOrientationPatient; its slices cannot be placed in "
        "the scanner";
      return false;
    }
    SliceHeader s;
    s.File = file;
    s.Position = Vec3(h.Origin);
    s.RowDirection = Vec3(h.Direction[0][0], h.Direction[1][0], h.Direction[2][0]);
    s.ColumnDirection = Vec3(h.Direction[0][1], h.Direction[1][1], h.Direction[2][1]);
    s.ColumnSpacing = h.Spacing[0];
    s.RowSpacing = h.Spacing[1];
    s.Columns = h.Dimensions[0];
    s.Rows = h.Dimensions[1];
    s.SliceThickness = h.SliceThickness;
    slices.push_back(s);
  }
  volume.MultiFrame = false;
  return ComputeStackGeometry(slices, volume.Geometry, error);
}

bool ReadDicomVoxels(DicomVolume& volume, std::string& error,
                     const std::function<bool(double)>& progress, int firstSlice, int slices)
{
  const StackGeometry& g = volume.Geometry;
  const std::size_t frame = static_cast<std::size_t>(g.Dimensions[0]) * g.Dimensions[1];
  if (slices < 0)
  {
    firstSlice = 0;
    slices = g.Dimensions[2];
  }
  if (firstSlice < 0 || slices < 1 || firstSlice + slices > g.Dimensions[2])
  {
    error = "slices " + std::to_string(firstSlice) + ".." +
      std::to_string(firstSlice + slices - 1) + " are outside the series' 0.." +
      std::to_string(g.Dimensions[2] - 1);
    return false;
  }
  if (volume.MultiFrame || g.Files.size() != static_cast<std::size_t>(g.Dimensions[2]))
  {
    // One file holds every frame: read it whole, keep the slab.
    volume.Voxels.assign(frame * g.Dimensions[2], 0.0f);
    if (!ReadDicomPixels(g.Files, frame, volume.Voxels, error, progress))
    {
      return false;
    }
    if (slices != g.Dimensions[2])
    {
      volume.Voxels.erase(volume.Voxels.begin() +
                            static_cast<std::ptrdiff_t>(frame * (firstSlice + slices)),
                          volume.Voxels.end());
      volume.Voxels.erase(volume.Voxels.begin(),
                          volume.Voxels.begin() + static_cast<std::ptrdiff_t>(frame * firstSlice));
      volume.Voxels.shrink_to_fit();
    }
    return true;
  }
  const std::vector<std::string> files(g.Files.begin() + firstSlice,
                                       g.Files.begin() + firstSlice + slices);
  volume.Voxels.assign(frame * static_cast<std::size_t>(slices), 0.0f);
  return ReadDicomPixels(files, frame, volume.Voxels, error, progress);
}
} // namespace af
