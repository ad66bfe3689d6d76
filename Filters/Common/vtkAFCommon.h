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
#include <map>
#include <string>
#include <vector>

class vtkAlgorithm;
class vtkFieldData;
class vtkFloatArray;
class vtkInformation;
class vtkInformationVector;

class vtkDataObject;
class vtkPointSet;

namespace afvtk
{
/// A float array of `count` values (uninitialised) for a large output: on Linux its memory is
/// aligned to 2 MB and asks for transparent huge pages, so that its first touch takes one page
/// fault per 2 MB instead of one per 4 kB (a 250 MB pyramid: 0.2 s instead of 1 s here). Null
/// when the memory cannot be had.
ANGIOFUSIONCOMMON_EXPORT vtkFloatArray* NewLargeFloatArray(vtkIdType count);

/// Select the STDThread backend once, unless VTK_SMP_BACKEND_IN_USE names another.
ANGIOFUSIONCOMMON_EXPORT void UseThreadedBackend();

/// vtkSMPTools::For(begin, end, grain, work) with no exception lost: an exception thrown by work
/// in any thread (std::bad_alloc, say) stops the chunks not yet started and is thrown again on the
/// calling thread once every thread has finished, where the request guard (GuardRequest) reports
/// it. vtkSMPTools itself would end the process (std::terminate) for one thrown in a worker thread.
/// grain 0: vtkSMPTools' own choice.
ANGIOFUSIONCOMMON_EXPORT void ParallelFor(vtkIdType begin, vtkIdType end, vtkIdType grain,
                                          const std::function<void(vtkIdType, vtkIdType)>& work);
inline void ParallelFor(vtkIdType begin, vtkIdType end,
                        const std::function<void(vtkIdType, vtkIdType)>& work)
{
  ParallelFor(begin, end, 0, work);
}

/// Run work(begin, end) over [0, count) with ParallelFor in chunks, reporting progress from
/// progressStart to progressEnd between chunks. Returns false if the user aborted.
ANGIOFUSIONCOMMON_EXPORT bool ParallelForWithProgress(
  vtkAlgorithm* algorithm, vtkIdType count, double progressStart, double progressEnd,
  const std::function<void(vtkIdType, vtkIdType)>& work);

/// Announce a float volume on an output's pipeline information: whole extent, origin, spacing
/// and direction (unit columns).
ANGIOFUSIONCOMMON_EXPORT void AnnounceVolume(vtkInformation* info, const int dims[3],
                                             const af::Vec3& origin, const af::Vec3& spacing,
                                             const af::Mat3& direction);

/// Announce that an image output holds nothing (an empty whole extent) and empty its data, so
/// that a reader whose file failed leaves no stale image of an earlier, valid file behind.
ANGIOFUSIONCOMMON_EXPORT void AnnounceNothing(vtkInformationVector* outputs);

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

/// The first tuple of a numeric field-data array of `data` (empty when it has none).
ANGIOFUSIONCOMMON_EXPORT std::vector<double> FieldValues(vtkDataObject* data, const char* name);

/// A camera's 3x4 projection matrix (frame mm to pixels), as stored (a mirrored image's keeps its
/// sign), checked to be finite and of full rank: the first
/// row of a vtkTable's column "ProjectionMatrix" (Angiogram Camera's "Camera" output) or the field
/// data "ProjectionMatrix" of any data object (its "Geometry" output, the phantom's angiograms, a
/// reader's sidecar), 12 values row-major. "" on success, else what is wrong.
ANGIOFUSIONCOMMON_EXPORT std::string ReadProjectionMatrix(vtkDataObject* data, af::Mat34& P);

/// Points of a point set by their "Label" string array; "" or what to fix (no points, no labels,
/// a label used twice). `which` names the set in the message ("moving", "3D marker", ...).
ANGIOFUSIONCOMMON_EXPORT std::string ReadLabelledPoints(vtkPointSet* set, const std::string& which,
                                                        std::map<std::string, af::Vec3>& points);

/// The sentence every AngioFusion message reads as: "<label>: <problem>." (the period added
/// unless `problem` ends a sentence already). `label` is the proxy's name in the GUI ("Over
/// Projection"), so that a message in ParaView's output window says which filter wrote it.
ANGIOFUSIONCOMMON_EXPORT std::string Sentence(const char* label, const std::string& problem);
/// The GUI name of an AngioFusion class, from its class name: "vtkAFOverProjection" -> "Over
/// Projection", "vtkAFDICOMArchive" -> "DICOM Archive" (the labels of Plugin/*.xml).
ANGIOFUSIONCOMMON_EXPORT std::string LabelOfClass(const char* className);

/// What to tell the user of the exception being handled (call it inside a catch block): an
/// allocation that failed, or a std::exception's message, with what to do.
ANGIOFUSIONCOMMON_EXPORT std::string ProblemOfCurrentException();

/// One pipeline request of `algorithm` (`request` runs it: the superclass's ProcessRequest, or the
/// class's own steps), with no exception let through to VTK and ParaView, whose session it would
/// end: an allocation that cannot be had (std::bad_alloc, a size a file or a setting asked for)
/// and any other std::exception become an error naming the algorithm, through the algorithm's
/// vtkErrorMacro, every output is emptied (Initialize) and the request fails (0).
ANGIOFUSIONCOMMON_EXPORT vtkTypeBool GuardRequest(vtkAlgorithm* algorithm,
                                                  vtkInformationVector* outputs,
                                                  const std::function<vtkTypeBool()>& request);
} // namespace afvtk

/// vtkErrorMacro / vtkWarningMacro with afvtk::Sentence(label, problem).
#define vtkAFErrorMacro(label, problem) vtkErrorMacro(<< afvtk::Sentence(label, problem))
#define vtkAFWarningMacro(label, problem) vtkWarningMacro(<< afvtk::Sentence(label, problem))
