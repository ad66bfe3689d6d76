/**
 * @file vtkAFImageInput.h
 * @brief Reading and checking a volume input once, for every AngioFusion filter that reads a
 * volume, and the grid of an image or of its pipeline information.
 */
#pragma once

#include "AngioFusionCommonModule.h"
#include "afGridGeometry.h"

#include <vtkType.h>

#include <string>
#include <vector>

class vtkDataArray;
class vtkImageData;
class vtkInformation;

namespace afvtk
{
/// A scalar volume as the cores want it: float samples (x fastest) and its geometry.
/// Origin is the position of the first sample (an extent not starting at 0 is accounted for).
struct VolumeInput
{
  int Dimensions[3] = { 0, 0, 0 };
  af::Vec3 Origin = af::Vec3::Zero();
  af::Vec3 Spacing = af::Vec3::Ones();
  af::Mat3 Direction = af::Mat3::Identity();
  std::vector<float> Voxels;   ///< the samples as float, unless the input already was float
  const float* Data = nullptr; ///< the samples: Voxels' or the input float array's own buffer
  std::string ArrayName;
  double Minimum = 0.0;
};

/// The first component of a one-component array as float: the array's own buffer when it is float
/// (no copy), else `copy` filled with its values.
ANGIOFUSIONCOMMON_EXPORT const float* FloatSamples(vtkDataArray* scalars, std::vector<float>& copy);

/// Check a volume input and copy the chosen array (the active scalars when null) to float;
/// returns "" or what to fix.
ANGIOFUSIONCOMMON_EXPORT std::string ReadVolumeInput(vtkImageData* image, vtkDataArray* chosen, VolumeInput& input);

/// A volume input read once and kept: Read() reads and checks the image again (ReadVolumeInput)
/// only when its array, that array's values or its grid changed, so that a filter that runs again
/// for another reason (a new camera) neither converts the volume to float again nor rebuilds what
/// it derives from it (Changed() says when to).
class ANGIOFUSIONCOMMON_EXPORT VolumeInputCache
{
public:
  /// "" or what to fix (then nothing is kept).
  std::string Read(vtkImageData* image, vtkDataArray* chosen);
  /// Whether the last Read() read the volume anew.
  bool Changed() const { return this->Fresh; }
  const VolumeInput& Volume() const { return this->Input; }
  /// The volume's grid (GridOfImage of it).
  const af::GridGeometry& Grid() const { return this->Geometry; }

private:
  VolumeInput Input;
  af::GridGeometry Geometry;
  vtkDataArray* Array = nullptr;
  vtkMTimeType Time = 0; // the array's when read
  bool Valid = false;
  bool Fresh = false;
};

/// The grid an input's pipeline information announces (false when it announces none).
ANGIOFUSIONCOMMON_EXPORT bool GridFromInformation(vtkInformation* info, af::GridGeometry& grid);

/// Announce a grid on an output's pipeline information.
ANGIOFUSIONCOMMON_EXPORT void SetGridInformation(vtkInformation* info, const af::GridGeometry& grid);

/// The grid of an image as it is: its first sample's position (an extent not starting at 0 moves
/// it), spacing, direction and dimensions.
ANGIOFUSIONCOMMON_EXPORT af::GridGeometry GridOfImage(vtkImageData* image);

/// The grid of the whole volume of which `image` (read by ReadVolumeInput into `input`) holds a
/// part, its whole extent announced on `info` (the input's pipeline information): the data's own
/// spacing and direction over the whole extent, index 0 at its start. `held` receives the index
/// ranges the image holds, counted from that start. For a filter that computes one piece of
/// ParaView's from a piece of its input.
ANGIOFUSIONCOMMON_EXPORT af::GridGeometry WholeGridOf(vtkImageData* image, const VolumeInput& input,
                                                      vtkInformation* info, int held[6]);

/// The grid of a volume read by ReadVolumeInput.
ANGIOFUSIONCOMMON_EXPORT af::GridGeometry GridOf(const VolumeInput& input);

/// Geometry of an output image (origin, spacing, direction, extent).
ANGIOFUSIONCOMMON_EXPORT void SetImageGeometry(vtkImageData* image, const int dims[3], const af::Vec3& origin,
                      const af::Vec3& spacing, const af::Mat3& direction);
} // namespace afvtk
