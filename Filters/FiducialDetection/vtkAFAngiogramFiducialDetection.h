/**
 * @class vtkAFAngiogramFiducialDetection
 * @brief Finds the steel pellets of a stereotactic frame's DSA plates in an angiogram and labels
 * them with the frame model's pellets.
 *
 * Input: port 0 an angiogram (vtkImageData, 2D, in pixel coordinates: point (u, v, 0) is column u,
 * row v of the stored image). The array processed is the one chosen with SetInputArrayToProcess,
 * else "Unsubtracted" (the Stereotactic Phantom's), else the active scalars; it must have one
 * component. Field data read when present: "ViewDirection" (the view, "PA" or "LAT"),
 * "FrameModel" (the model's JSON, for the Automatic model), "ImagerPixelSpacing" or
 * "PixelSpacing" (mm), and "ProjectionMatrix" (only with the Input Projection Matrix prior).
 *
 * Blobs of the pellets' expected image size (pellet diameter x magnification / pixel spacing) are
 * found with a scale-normalised Laplacian of Gaussian and measured to sub-pixel accuracy
 * (afBlobDetection.h); they are labelled with the view's pellets by hypotheses from the plates'
 * quadrilaterals, verified with the normalised DLT (afPelletMatching.h).
 *
 * Output 0 "Fiducials": vtkPolyData, one vertex per blob at (u, v, 0) px, strongest first, with
 * point arrays "Label" (the pellet's label, "" for an unmatched blob), "Matched" (0/1),
 * "Confidence" (0..1, from contrast-to-noise and roundness), "Residual" (px, |P X - blob| under the
 * verifying DLT; NaN when unmatched), "ContrastToNoise", "Roundness", "Diameter" (px), "Response"
 * and "FramePosition" (the pellet's frame mm; NaN when unmatched). Field data: the input's, plus
 * "DetectionProjectionMatrix" (3x4 row-major, the verifying DLT, positive depth),
 * "DetectionRMSResidual", "DetectionMaxResidual" (px), "DetectionMatched", "DetectionMirrored"
 * (1 when det P[:, 0:3] < 0), "DetectionEquallyGood" (labellings that fit as well),
 * "DetectionView", "DetectionPolarity", "MissingPellets" (labels not found, comma-separated),
 * "DetectionWarnings", "FrameModelName" and "FrameModel" (the model used). Output 1 "Pellets": the
 * matched pellets only, at (u, v, 0) px, with "Label", "Residual" and "Confidence"; output 2 "Model
 * Pellets": the same pellets at their frame positions (mm) with "Label" and "Residual" (unique
 * labels: the markers Angiogram Camera pairs). Both carry output 0's field data.
 *
 * @warning A frame whose pellets are symmetric (the phantom's two aligned squares) fits several
 * labellings equally well; the orientation prior chooses (see SetOrientationPrior). A mirrored
 * image of such a frame is then labelled as its mirror image unless MirroredImage says so or the
 * prior is an input projection matrix that is mirrored too. The matching needs one plate with all 4 basis pellets
 * visible, and at least 6 pellets found.
 * @sa afBlobDetection.h, afPelletMatching.h, afFiducialDetection.h
 */
#ifndef vtkAFAngiogramFiducialDetection_h
#define vtkAFAngiogramFiducialDetection_h

#include "AngioFusionFiducialDetectionModule.h"

#include <vtkPolyDataAlgorithm.h>

#include <string>

class ANGIOFUSIONFIDUCIALDETECTION_EXPORT vtkAFAngiogramFiducialDetection
  : public vtkPolyDataAlgorithm
{
public:
  static vtkAFAngiogramFiducialDetection* New();
  vtkTypeMacro(vtkAFAngiogramFiducialDetection, vtkPolyDataAlgorithm);
  /// The pipeline's requests, as the superclass handles them, for the first of ParaView's pieces
  /// (MPI ranks) only, the others holding empty outputs (vtkAFPieces.h); an exception in one (an
  /// allocation that fails, say) becomes an error and empty outputs (afvtk::GuardRequest).
  vtkTypeBool ProcessRequest(vtkInformation* request, vtkInformationVector** inputs,
                             vtkInformationVector* outputs) override;
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum PolarityType
  {
    AUTOMATIC_POLARITY = 0,
    BRIGHT = 1,
    DARK = 2
  };
  enum PriorType
  {
    VIEW_CONVENTION = 0,
    INPUT_PROJECTION_MATRIX = 1,
    NO_PRIOR = 2
  };

  ///@{
  /// Frame model: "Automatic" (default: the model in the input's field data "FrameModel", as the
  /// Stereotactic Phantom writes it), the name of a model shipped with the plugin, or "File".
  vtkSetStdStringFromCharMacro(FrameModel);
  vtkGetCharFromStdStringMacro(FrameModel);
  ///@}

  ///@{
  /// Frame model JSON file, used when FrameModel is "File". Default empty.
  vtkSetStdStringFromCharMacro(FrameModelFile);
  vtkGetCharFromStdStringMacro(FrameModelFile);
  ///@}

  ///@{
  /// The view whose pellets to find: "Automatic" (default: field data "ViewDirection") or a view
  /// of the model ("PA", "LAT").
  vtkSetStdStringFromCharMacro(View);
  vtkGetCharFromStdStringMacro(View);
  ///@}

  ///@{
  /// Pellet polarity: automatic (default), bright (line integrals, log images: the phantom's
  /// "Unsubtracted") or dark (raw X-ray intensity).
  vtkSetClampMacro(Polarity, int, AUTOMATIC_POLARITY, DARK);
  vtkGetMacro(Polarity, int);
  ///@}

  ///@{
  /// Detector pixel spacing in mm; 0 (default) reads field data "ImagerPixelSpacing", else
  /// "PixelSpacing".
  vtkSetMacro(PixelSpacing, double);
  vtkGetMacro(PixelSpacing, double);
  ///@}

  ///@{
  /// Magnification range of the plates (source-to-detector over source-to-pellet distance);
  /// default 1.0 to 2.0.
  vtkSetVector2Macro(MagnificationRange, double);
  vtkGetVector2Macro(MagnificationRange, double);
  ///@}

  ///@{
  /// Expected pellet image diameters in px; 0 0 (default) derives them from the model's pellet
  /// diameter, the pixel spacing and the magnification range.
  vtkSetVector2Macro(PelletDiameterRange, double);
  vtkGetVector2Macro(PelletDiameterRange, double);
  ///@}

  ///@{
  /// Blobs with a smaller contrast-to-noise ratio are dropped (default 5).
  vtkSetMacro(MinimumContrastToNoise, double);
  vtkGetMacro(MinimumContrastToNoise, double);
  ///@}

  ///@{
  /// A pellet is matched when its projection under the verifying DLT lies within this many px of
  /// a blob (default 2).
  vtkSetMacro(MatchTolerance, double);
  vtkGetMacro(MatchTolerance, double);
  ///@}

  ///@{
  /// Strongest blobs tried as pellets of the hypotheses (default 16; every blob is matched).
  vtkSetClampMacro(MaximumCandidates, int, 6, 40);
  vtkGetMacro(MaximumCandidates, int);
  ///@}

  ///@{
  /// What chooses among labellings that fit equally well: the view convention (default: seen
  /// from the source, head up; PA source posterior, LAT source at the patient's right), the
  /// input's field data "ProjectionMatrix" (a nominal camera), or nothing (smallest residual).
  vtkSetClampMacro(OrientationPrior, int, VIEW_CONVENTION, NO_PRIOR);
  vtkGetMacro(OrientationPrior, int);
  ///@}

  ///@{
  /// The image is stored mirrored left-right (u grows towards the patient's left in a PA view, as
  /// seen from the detector side): the view convention is mirrored too. Default off. Only the
  /// View Convention prior uses it; a nominal projection matrix carries its own mirroring.
  vtkSetMacro(MirroredImage, bool);
  vtkGetMacro(MirroredImage, bool);
  vtkBooleanMacro(MirroredImage, bool);
  ///@}

  /// A summary of the last detection (for the GUI's information panel).
  vtkGetCharFromStdStringMacro(DetectionInfo);

protected:
  vtkAFAngiogramFiducialDetection();
  ~vtkAFAngiogramFiducialDetection() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::string FrameModel = "Automatic";
  std::string FrameModelFile;
  std::string View = "Automatic";
  int Polarity = AUTOMATIC_POLARITY;
  double PixelSpacing = 0.0;
  double MagnificationRange[2] = { 1.0, 2.0 };
  double PelletDiameterRange[2] = { 0.0, 0.0 };
  double MinimumContrastToNoise = 5.0;
  double MatchTolerance = 2.0;
  int MaximumCandidates = 16;
  int OrientationPrior = VIEW_CONVENTION;
  bool MirroredImage = false;
  std::string DetectionInfo;

private:
  vtkAFAngiogramFiducialDetection(const vtkAFAngiogramFiducialDetection&) = delete;
  void operator=(const vtkAFAngiogramFiducialDetection&) = delete;
};

#endif
