/**
 * @file vtkAFCommon.h
 * @brief Helpers shared by AngioFusion's VTK classes: threads, chunked progress, field data.
 *
 * Loading the AngioFusion library selects vtkSMPTools' STDThread backend (ParaView's VTK on Debian
 * defaults to Sequential) unless the user chose one with VTK_SMP_BACKEND_IN_USE.
 */
#pragma once

#include "AngioFusionCommonModule.h"

#include "afProjection.h"

#include <vtkType.h>

#include <functional>
#include <string>

class vtkAlgorithm;
class vtkFieldData;
class vtkInformation;
class vtkInformationVector;

namespace afvtk
{
/// Select the STDThread backend once, unless VTK_SMP_BACKEND_IN_USE names another.
ANGIOFUSIONCOMMON_EXPORT void UseThreadedBackend();

/// Run work(begin, end) over [0, count) with vtkSMPTools in chunks, reporting progress from
/// progressStart to progressEnd between chunks. Returns false if the user aborted.
ANGIOFUSIONCOMMON_EXPORT bool ParallelForWithProgress(
  vtkAlgorithm* algorithm, vtkIdType count, double progressStart, double progressEnd,
  const std::function<void(vtkIdType, vtkIdType)>& work);

/// Announce a float volume on an output's pipeline information: whole extent, origin, spacing
/// and direction (unit columns).
ANGIOFUSIONCOMMON_EXPORT void AnnounceVolume(vtkInformation* info, const int dims[3],
                                             const af::Vec3& origin, const af::Vec3& spacing,
                                             const af::Mat3& direction);

/// Ask for the whole extent of input port 0 (for filters whose every output voxel may need any
/// input voxel).
ANGIOFUSIONCOMMON_EXPORT void RequestWholeInput(vtkInformationVector** inputs);

/// Field-data entries: a tuple of doubles, a 4x4 or 3x4 matrix (row-major), a string.
ANGIOFUSIONCOMMON_EXPORT void AddValues(vtkFieldData* fd, const char* name, const double* values,
                                        int count);
ANGIOFUSIONCOMMON_EXPORT void AddMatrix(vtkFieldData* fd, const char* name, const af::Mat4& m);
ANGIOFUSIONCOMMON_EXPORT void AddMatrix(vtkFieldData* fd, const char* name, const af::Mat34& m);
ANGIOFUSIONCOMMON_EXPORT void AddString(vtkFieldData* fd, const char* name,
                                        const std::string& value);
} // namespace afvtk
