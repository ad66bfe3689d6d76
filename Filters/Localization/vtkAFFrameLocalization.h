/**
 * @class vtkAFFrameLocalization
 * @brief Gives a CT or MR volume frame coordinates from the N-localizer rods of a stereotactic frame.
 *
 * Inputs: port 0 the volume (vtkImageData, one scalar component, true geometry: origin, spacing,
 * direction; a sheared gantry-tilt direction is fine, the slices are used as acquired); port 1
 * (optional) picked rod sections (vtkPointSet, scanner mm, each on a slice of the volume) that
 * replace the automatic detection, for frames it cannot detect.
 *
 * In each slice (the volume's third axis) the rod sections are found (histogram threshold for the
 * modality, 8-connected components filtered by size and shape, sub-pixel intensity centroid),
 * assigned to the frame model's N-localizers, and turned into frame points by the N-localizer
 * equation; frameFromScanner is fitted by least squares over all slices (rigid, similarity or
 * affine) with outlier rejection. See afFrameLocalization.h.
 *
 * A fit is refused (an error and empty outputs) unless every localizer of the modality is found in
 * the slices that cut it (but for a few), the used diagonal sections lie within a rod diameter
 * (RMS) of the model, and the frame lies within 60 degrees of the model's nominal orientation;
 * when another shipped frame model fits the same sections, the error names it. A section whose
 * parallel-rod sections lie farther from their rods than the radius plus CollinearityTolerance is
 * never used (afFrameAcceptance.h).
 *
 * Outputs:
 * - port 0, "Volume": the input volume in frame coordinates, either with its origin, spacing and
 *   direction rewritten (no interpolation; default) or resampled (cubic B-spline) onto a grid
 *   aligned with the frame axes that covers the model's localizers;
 * - port 1, "Rod Sections": every section found, at its frame position, with point arrays Label
 *   ("<localizer>/<rod>"), Localizer, Rod, Slice, ScannerPosition (mm), ModelPosition (mm: the
 *   diagonal section's frame point by the N-localizer equation, or the nearest point of a
 *   parallel rod), Residual (mm, between the two), Used, Excluded (why a section is not used:
 *   an outlier, or off its rod with the distance; empty when used), Assigned;
 * - port 2, "Slices": a table with one row per slice holding sections: Slice, Sections, Used,
 *   OffRod (sections not used because they lie off their rods), RMSResidual (mm), HasTransform, DeviationMm, DeviationDegrees, Translation (3) and
 *   FrameFromScanner (16, row-major) of the slice's own fit.
 * Every output carries field data FrameFromScanner and ScannerFromFrame (4x4 row-major),
 * RMSResidual, MaxResidual, RodRMSResidual (mm), SlicesUsed, SectionsUsed, Outliers, OffRod, Scale,
 * Threshold, Modality, FrameModelName, TransformModel, and LocalizationWarnings.
 *
 * Announced before the data (RequestInformation): the frame-axes grid whole (it follows from the
 * model); for the rewritten geometry the extent only, with vtkAFPipelineKeys::GEOMETRY_FROM_DATA,
 * since its origin, spacing and direction follow the fit.
 *
 * @warning ParaView's own slice and volume views draw an image along its grid axes; the rewritten
 * direction is honoured by AngioFusion's filters. Pick "Resample To Frame Axes" to see frame axes
 * in ParaView's views.
 * @sa afFrameLocalization.h, afRodDetection.h, afLocalizationInputs.h, afFrameGrid.h,
 * afLocalizationReport.h, vtkAFLandmarkRegistration
 */
#ifndef vtkAFFrameLocalization_h
#define vtkAFFrameLocalization_h

#include "AngioFusionLocalizationModule.h"

#include "vtkAFAlgorithm.h"

#include <string>
#include <vector>

namespace af
{
struct FrameLocalizationResult;
struct RodPoint;
}
struct vtkAFFrameLocalizationParams;
class vtkImageData;

class ANGIOFUSIONLOCALIZATION_EXPORT vtkAFFrameLocalization : public vtkAFAlgorithm
{
public:
  static vtkAFFrameLocalization* New();
  vtkTypeMacro(vtkAFFrameLocalization, vtkAFAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum ModalityType
  {
    AUTOMATIC_MODALITY = 0,
    CT = 1,
    MR = 2
  };
  enum ModelType
  {
    RIGID = 0,
    SIMILARITY = 1,
    AFFINE = 2
  };
  enum GeometryType
  {
    REWRITE_GEOMETRY = 0,
    RESAMPLE_TO_FRAME_AXES = 1
  };

  ///@{
  /// Frame model: "Automatic" (default: the model named in the input's field data, as the
  /// Stereotactic Phantom writes it), the name of a model shipped with the plugin, or "File".
  vtkSetStdStringFromCharMacro(FrameModel);
  vtkGetCharFromStdStringMacro(FrameModel);
  ///@}

  ///@{
  /// Frame model JSON file, used when FrameModel is "File".
  vtkSetStdStringFromCharMacro(FrameModelFile);
  vtkGetCharFromStdStringMacro(FrameModelFile);
  ///@}

  ///@{
  /// Modality: automatic (default; the field data "Modality", else CT when the volume reaches
  /// below -500), CT or MR. It picks the localizers and the threshold rule.
  vtkSetClampMacro(Modality, int, AUTOMATIC_MODALITY, MR);
  vtkGetMacro(Modality, int);
  ///@}

  ///@{
  /// Threshold from the histogram (default on) or Threshold (image units).
  vtkSetMacro(AutomaticThreshold, bool);
  vtkGetMacro(AutomaticThreshold, bool);
  vtkSetMacro(Threshold, double);
  vtkGetMacro(Threshold, double);
  ///@}

  ///@{
  /// Transform model of the fit: rigid (default), similarity or affine.
  vtkSetClampMacro(TransformModel, int, RIGID, AFFINE);
  vtkGetMacro(TransformModel, int);
  ///@}

  ///@{
  /// Outlier rejection (default on): sections whose residual exceeds OutlierFactor (default 4)
  /// robust standard deviations are left out of the fit.
  vtkSetMacro(RejectOutliers, bool);
  vtkGetMacro(RejectOutliers, bool);
  vtkSetMacro(OutlierFactor, double);
  vtkGetMacro(OutlierFactor, double);
  ///@}

  ///@{
  /// Largest distance (mm, default 1) of a diagonal section from the line through the two
  /// parallel-rod sections of its N-localizer.
  vtkSetMacro(CollinearityTolerance, double);
  vtkGetMacro(CollinearityTolerance, double);
  ///@}

  ///@{
  /// Largest angle (degrees, default 45) between the localizer rods and the slice normal.
  vtkSetMacro(MaxObliquity, double);
  vtkGetMacro(MaxObliquity, double);
  ///@}

  ///@{
  /// Output volume: rewritten geometry (default) or resampled to frame axes.
  vtkSetClampMacro(OutputGeometry, int, REWRITE_GEOMETRY, RESAMPLE_TO_FRAME_AXES);
  vtkGetMacro(OutputGeometry, int);
  ///@}

  ///@{
  /// Voxel size (mm) of the frame-axes grid; 0 (default) means the smallest input spacing.
  vtkSetMacro(OutputSpacing, double);
  vtkGetMacro(OutputSpacing, double);
  ///@}

  /// A summary of the last localisation (for the GUI's information panel).
  vtkGetCharFromStdStringMacro(LocalizationInfo);

  /// The picked rod sections (port 1).
  void SetPickedSectionsConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }

protected:
  vtkAFFrameLocalization();
  ~vtkAFFrameLocalization() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::string FrameModel = "Automatic";
  std::string FrameModelFile;
  int Modality = AUTOMATIC_MODALITY;
  bool AutomaticThreshold = true;
  double Threshold = 0.0;
  int TransformModel = RIGID;
  bool RejectOutliers = true;
  double OutlierFactor = 4.0;
  double CollinearityTolerance = 1.0;
  double MaxObliquity = 45.0;
  int OutputGeometry = REWRITE_GEOMETRY;
  double OutputSpacing = 0.0;
  std::string LocalizationInfo;

private:
  ///@{
  /// RequestData's phases: read and check every property and input once, find the rod sections
  /// (picked or detected), locate the frame, write the volume in frame coordinates. Each returns
  /// "" or what to fix; FindSections and WriteVolume set `aborted` when the user stopped them.
  std::string ReadParams(vtkInformationVector** inputs, vtkAFFrameLocalizationParams& p) const;
  std::string FindSections(const vtkAFFrameLocalizationParams& p,
                           std::vector<af::RodPoint>& points, bool& aborted);
  std::string Localize(const vtkAFFrameLocalizationParams& p,
                       const std::vector<af::RodPoint>& points, af::FrameLocalizationResult& result);
  void WriteVolume(const vtkAFFrameLocalizationParams& p, const af::FrameLocalizationResult& result,
                   vtkImageData* volumeOut, bool& aborted);
  ///@}

  vtkAFFrameLocalization(const vtkAFFrameLocalization&) = delete;
  void operator=(const vtkAFFrameLocalization&) = delete;
};

#endif
