/**
 * @file vtkAFPipelineKeys.h
 * @brief Information keys by which AngioFusion's producers announce, in RequestInformation, the
 * geometry their data will have beyond VTK's own keys (WHOLE_EXTENT, ORIGIN, SPACING, DIRECTION),
 * so that a filter downstream announces its own output from pipeline information alone, without
 * executing its inputs.
 *
 * - PROJECTION_MATRIX (12 doubles, 3x4 row-major, frame mm to pixels): the camera an output's data
 *   will carry as its field data "ProjectionMatrix", when it is known before the data exists (the
 *   Stereotactic Phantom's angiograms: their cameras follow from its properties). A camera fitted
 *   to the data (Angiogram Camera) is not announced: it exists only once the fit has run.
 * - FRAME_MODEL (string): the frame model document (JSON) an output's data will carry as its field
 *   data "FrameModel" (the Stereotactic Phantom's volume), so that Frame Localization with the
 *   "Automatic" model announces its frame-axes grid before the volume exists.
 * - GEOMETRY_FROM_DATA (integer 1): the output image's WHOLE_EXTENT is announced, but its origin,
 *   spacing and direction follow from the data (Frame Localization's rewritten geometry follows
 *   the fitted frameFromScanner) and are therefore not announced; filters downstream inherit it, as
 * vtkResampleToImage announces only the extent when its bounds come from its input's data.
 * - WHOLE_ON_FIRST_PIECE (integer 1): the output is computed whole on the first of ParaView's
 *   pieces and is empty on the others, however many pieces are asked (vtkAFPieces.h).
 *
 * @sa vtkAFFrameLocalization, vtkAFPerspectivePyramid, vtkAFStereotacticPhantom
 */
#ifndef vtkAFPipelineKeys_h
#define vtkAFPipelineKeys_h

#include "AngioFusionCommonModule.h"

#include "afProjection.h"

class vtkDataObject;
class vtkInformation;
class vtkInformationKey;
class vtkInformationDoubleVectorKey;
class vtkInformationIntegerKey;
class vtkInformationStringKey;

class ANGIOFUSIONCOMMON_EXPORT vtkAFPipelineKeys
{
public:
  static vtkInformationDoubleVectorKey* PROJECTION_MATRIX();
  static vtkInformationStringKey* FRAME_MODEL();
  static vtkInformationIntegerKey* GEOMETRY_FROM_DATA();
  /// Set by every AngioFusion output: it computes everything on the first piece whatever the
  /// number of pieces asked (vtkAFPieces.h).
  static vtkInformationIntegerKey* WHOLE_ON_FIRST_PIECE();

  /// The information that announces `key` for the data arriving on `info` (an input's): `info`
  /// itself, or, past ParaView's vtkPVPostFilter, its input's. ParaView puts that filter after a
  /// source's outputs; it passes the data and VTK's own keys on unchanged, but not these keys.
  /// `info` when neither has the key.
  static vtkInformation* Announcing(vtkInformation* info, vtkInformationKey* key);

  /// The data arriving on `info` (an input's) when it is held by a trivial producer
  /// (vtkTrivialProducer, ParaView's vtkPVTrivialProducer), looking past vtkPVPostFilter as
  /// Announcing does; nullptr otherwise. Such a producer's output is the data it was given: it is
  /// its own announcement, read without executing anything (VTK's trivial producer announces an
  /// image's extent from it the same way). A camera table made in Python, or the representation's
  /// view camera, reaches Perspective Pyramid so.
  static vtkDataObject* HeldData(vtkInformation* info);

  /// Announce a camera on an output's information (PROJECTION_MATRIX).
  static void AnnounceProjection(vtkInformation* info, const af::Mat34& P);

  /// The camera announced for the data on `info` (Announcing), checked as ReadProjectionMatrix
  /// checks a camera's data (finite, left 3x3 block of full rank); false when none or a bad one is
  /// announced.
  static bool AnnouncedProjection(vtkInformation* info, af::Mat34& P);
};

#endif
