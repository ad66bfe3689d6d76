/**
 * @class vtkAFStereotacticPhantom
 * @brief Analytic stereotactic phantom: a CT or MR volume, simulated stereo angiograms, and truth.
 *
 * A head of nested ellipsoids (scalp, skull, brain, ventricles, a lesion) with a vessel tree, fixed
 * in a stereotactic frame with N-localizer rods (three plates for CT, five for MR) and DSA plates
 * of steel pellets (frame model "AngioFusionPhantom", Filters/Common/FrameModels). Everything is
 * computed analytically, so the phantom is independent of the filters it tests.
 *
 * Outputs:
 * - port 0 "Volume": vtkImageData in scanner (DICOM LPS) mm with origin, spacing and direction set;
 *   point arrays "Intensity" (float; HU for CT, T1-weighted a.u. for MR) and "TissueLabel" (uint8,
 *   the tissue at each voxel centre). With a gantry tilt the direction matrix is sheared: its third
 *   column is the table axis, not the slice normal.
 * - ports 1-4 "PA_Left", "PA_Right", "LAT_Left", "LAT_Right": the simulated angiograms, 2D
 *   vtkImageData with point (u, v) = pixel (column, row), (0, 0) the centre of the first pixel, and
 *   point arrays "Unsubtracted" (line integral of attenuation through anatomy, contrast-filled
 *   vessels and pellets), "Subtracted" (contrast only) and "Markers" (pellets only); field data
 *   "ProjectionMatrix" (3x4 row-major) and the view's distances, spacing and pellet projections.
 * - port 5 "Truth": vtkTable with one row per pellet, per localizer rod, per vessel joint and per
 *   vessel segment: positions in frame and scanner mm, radii (vessels), and each pellet's and
 *   joint's projection (u, v) in every view.
 * Every output carries the ground truth as field data: FrameFromScanner and ScannerFromFrame (4x4,
 * row-major), ProjectionMatrices (one 3x4 row-major tuple per view, ViewNames), PelletLabels with
 * PelletPositions, RodNames with RodSegments (frame mm), the frame model's name and JSON.
 *
 * @warning ParaView's own slice and volume views assume an orthogonal direction matrix; show a
 * gantry-tilted volume after "Gantry Tilt Correction".
 * @sa afPhantomScene.h, afPhantomVolume.h, afPhantomAngiograms.h
 */
#ifndef vtkAFStereotacticPhantom_h
#define vtkAFStereotacticPhantom_h

#include "AngioFusionPhantomModule.h"

#include "vtkAFAlgorithm.h"

#include <memory>

class ANGIOFUSIONPHANTOM_EXPORT vtkAFStereotacticPhantom : public vtkAFAlgorithm
{
public:
  static vtkAFStereotacticPhantom* New();
  vtkTypeMacro(vtkAFStereotacticPhantom, vtkAFAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum ModalityType
  {
    CT = 0,
    MR = 1
  };
  enum SliceOrientationType
  {
    AXIAL = 0,
    CORONAL = 1,
    SAGITTAL = 2
  };

  ///@{
  /// Imaging modality: CT (Hounsfield units, three localizer plates) or MR (five). Default CT.
  vtkSetMacro(Modality, int);
  vtkGetMacro(Modality, int);
  ///@}

  ///@{
  /// Slice orientation: axial, coronal or sagittal. Default axial.
  vtkSetMacro(SliceOrientation, int);
  vtkGetMacro(SliceOrientation, int);
  ///@}

  ///@{
  /// Pixels per slice, columns x rows. Default 256 x 256.
  vtkSetVector2Macro(SliceDimensions, int);
  vtkGetVector2Macro(SliceDimensions, int);
  ///@}

  ///@{
  /// In-plane pixel spacing (mm) along columns and rows. Default 1 x 1 mm.
  vtkSetVector2Macro(PixelSpacing, double);
  vtkGetVector2Macro(PixelSpacing, double);
  ///@}

  ///@{
  /// Number of slices. Default 64.
  vtkSetMacro(NumberOfSlices, int);
  vtkGetMacro(NumberOfSlices, int);
  ///@}

  ///@{
  /// Distance between slice centres along the table (mm). Default 2 mm.
  vtkSetMacro(SliceSpacing, double);
  vtkGetMacro(SliceSpacing, double);
  ///@}

  ///@{
  /// Slice thickness along the slice normal (mm), a rectangular profile. Default 2 mm.
  vtkSetMacro(SliceThickness, double);
  vtkGetMacro(SliceThickness, double);
  ///@}

  ///@{
  /// Gantry tilt (degrees, -45..45, axial only) about the slice's column axis. Default 0.
  vtkSetMacro(GantryTilt, double);
  vtkGetMacro(GantryTilt, double);
  ///@}

  ///@{
  /// The frame's pose in the scanner: rotation (degrees about x, then y, then z) and translation
  /// (mm) of scannerFromFrame. Defaults (2, -1.5, 3) degrees and (1.5, -4, 6) mm.
  vtkSetVector3Macro(FrameRotation, double);
  vtkGetVector3Macro(FrameRotation, double);
  vtkSetVector3Macro(FrameTranslation, double);
  vtkGetVector3Macro(FrameTranslation, double);
  ///@}

  ///@{
  /// Samples per pixel axis for partial-volume averaging near surfaces (1 = point sampling).
  /// Default 2.
  vtkSetMacro(PartialVolumeSamples, int);
  vtkGetMacro(PartialVolumeSamples, int);
  ///@}

  ///@{
  /// Gaussian noise added to the volume (image units) and its seed. Default 0, seed 1.
  vtkSetMacro(NoiseStandardDeviation, double);
  vtkGetMacro(NoiseStandardDeviation, double);
  vtkSetMacro(Seed, int);
  vtkGetMacro(Seed, int);
  ///@}

  ///@{
  /// Compute the angiograms (ports 1-4). Default on; turn off when only the volume is needed.
  vtkSetMacro(GenerateAngiograms, bool);
  vtkGetMacro(GenerateAngiograms, bool);
  vtkBooleanMacro(GenerateAngiograms, bool);
  ///@}

  ///@{
  /// Angiogram size in pixels, width x height. Default 512 x 512.
  vtkSetVector2Macro(AngiogramDimensions, int);
  vtkGetVector2Macro(AngiogramDimensions, int);
  ///@}

  ///@{
  /// Detector (imager) pixel spacing in mm. Default 0.4 mm.
  vtkSetMacro(DetectorPixelSpacing, double);
  vtkGetMacro(DetectorPixelSpacing, double);
  ///@}

  ///@{
  /// Source-to-detector and source-to-isocentre (patient) distances in mm. Defaults 1000 and 750.
  vtkSetMacro(SourceToDetectorDistance, double);
  vtkGetMacro(SourceToDetectorDistance, double);
  vtkSetMacro(SourceToIsocenterDistance, double);
  vtkGetMacro(SourceToIsocenterDistance, double);
  ///@}

  ///@{
  /// The C-arm's isocentre in frame mm. Default (0, 0, 0).
  vtkSetVector3Macro(Isocenter, double);
  vtkGetVector3Macro(Isocenter, double);
  ///@}

  ///@{
  /// Angle between the two views of a stereo pair (degrees, 0..30). Default 7.
  vtkSetMacro(StereoAngle, double);
  vtkGetMacro(StereoAngle, double);
  ///@}

  ///@{
  /// Rays per detector pixel axis (1..8) that average the pixel's area. Default 3.
  vtkSetMacro(DetectorSubsamples, int);
  vtkGetMacro(DetectorSubsamples, int);
  ///@}

  ///@{
  /// Gaussian noise added to the angiograms' line integrals. Default 0.
  vtkSetMacro(AngiogramNoise, double);
  vtkGetMacro(AngiogramNoise, double);
  ///@}

protected:
  vtkAFStereotacticPhantom();
  ~vtkAFStereotacticPhantom() override;

  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Modality = CT;
  int SliceOrientation = AXIAL;
  int SliceDimensions[2] = { 256, 256 };
  double PixelSpacing[2] = { 1.0, 1.0 };
  int NumberOfSlices = 64;
  double SliceSpacing = 2.0;
  double SliceThickness = 2.0;
  double GantryTilt = 0.0;
  double FrameRotation[3] = { 2.0, -1.5, 3.0 };
  double FrameTranslation[3] = { 1.5, -4.0, 6.0 };
  int PartialVolumeSamples = 2;
  double NoiseStandardDeviation = 0.0;
  int Seed = 1;
  bool GenerateAngiograms = true;
  int AngiogramDimensions[2] = { 512, 512 };
  double DetectorPixelSpacing = 0.4;
  double SourceToDetectorDistance = 1000.0;
  double SourceToIsocenterDistance = 750.0;
  double Isocenter[3] = { 0.0, 0.0, 0.0 };
  double StereoAngle = 7.0;
  int DetectorSubsamples = 3;
  double AngiogramNoise = 0.0;

private:
  vtkAFStereotacticPhantom(const vtkAFStereotacticPhantom&) = delete;
  void operator=(const vtkAFStereotacticPhantom&) = delete;

  struct Parameters;
  /// Read and check every property once; returns false when one is wrong, and when `report` is
  /// set, says what to fix.
  bool ReadParameters(Parameters& params, bool report);
};

#endif
