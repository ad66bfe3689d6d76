/**
 * @class vtkAFAngiogramCamera
 * @brief Recovers an angiogram's perspective projection from frame markers matched by label.
 *
 * Inputs: port 0 the markers' 3D positions (vtkPointSet, frame mm, point array "Label"); port 1
 * their positions in the angiogram (vtkPointSet, pixels (u, v, 0), "Label"); port 2 (optional)
 * the angiogram (vtkImageData) for its size and metadata: field data ImagerPixelSpacing or
 * PixelSpacing (mm), SourceToDetectorDistance (mm), PiercingPoint (px).
 *
 * The normalised DLT starts a Levenberg-Marquardt fit of the reprojection error with the camera
 * model's degrees of freedom: Projective (11), Pinhole (9: square pixels, no skew) or Known
 * Intrinsics (6: focal length from SID / pixel spacing, piercing point from the metadata or the
 * image centre, or the properties). Automatic keeps the least model that no larger one beats in a
 * likelihood-ratio test (afCameraModelSelection.h).
 *
 * Outputs:
 * - port 0, "Camera": a vtkTable with one row: ProjectionMatrix (12, row-major, normalised),
 *   CameraModel, ModelReason, RMSResidual (px), Markers, Inliers, FocalLengthPixels (2),
 *   FocalDistance (mm, with a pixel spacing), PixelAspect, Skew, PiercingPoint (2), SourcePosition
 *   (3, frame mm), Rotation (9), SourceStd (3, mm), PiercingStd (2, px), ConditionNumber,
 *   Mirrored, Warnings, and a ParaView view camera: ViewPosition, ViewFocalPoint, ViewUp,
 *   ViewAngle (degrees, vertical), WindowCenter (2);
 * - port 1, "Geometry": a vtkPolyData with the source, the frustum to the image corners at the
 *   detector and the back-projected ray of every marker (cell data Kind, Label, Residual, Inlier),
 *   with the table's values as field data;
 * - port 2, "Residuals": a vtkTable per marker: Label, Measured (2), Projected (2), Residual (px),
 *   Inlier.
 *
 * @warning A ParaView camera has square pixels and no skew: the view camera reproduces K[R|t] for
 * Pinhole and Known Intrinsics models (with WindowCenter for an off-centre piercing point), and
 * only approximately for a Projective camera with aspect or skew.
 * @sa afCameraCalibration.h
 */
#ifndef vtkAFAngiogramCamera_h
#define vtkAFAngiogramCamera_h

#include "AngioFusionCameraModule.h"

#include "vtkAFAlgorithm.h"

#include <string>

class ANGIOFUSIONCAMERA_EXPORT vtkAFAngiogramCamera : public vtkAFAlgorithm
{
public:
  static vtkAFAngiogramCamera* New();
  vtkTypeMacro(vtkAFAngiogramCamera, vtkAFAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum ModelType
  {
    PROJECTIVE = 0,
    PINHOLE = 1,
    KNOWN_INTRINSICS = 2,
    AUTOMATIC = 3
  };

  ///@{
  /// Camera model (default Automatic: the least model the markers support).
  vtkSetClampMacro(CameraModel, int, PROJECTIVE, AUTOMATIC);
  vtkGetMacro(CameraModel, int);
  ///@}

  ///@{
  /// RANSAC over 6-marker samples against mislabelled markers (default off), and its inlier
  /// threshold in pixels (default 3).
  vtkSetMacro(Robust, bool);
  vtkGetMacro(Robust, bool);
  vtkSetMacro(InlierThreshold, double);
  vtkGetMacro(InlierThreshold, double);
  ///@}

  ///@{
  /// Marker localisation noise in pixels (1 sigma) for the model choice and the covariances;
  /// 0 (default) estimates it from the residuals.
  vtkSetMacro(PixelNoise, double);
  vtkGetMacro(PixelNoise, double);
  ///@}

  ///@{
  /// Known intrinsics: focal length in pixels (0, the default, takes SID / pixel spacing from the
  /// angiogram's metadata) and, with UsePiercingPoint (default off), the piercing point (u0, v0)
  /// in pixels (otherwise the metadata's PiercingPoint or the image centre).
  vtkSetMacro(FocalLength, double);
  vtkGetMacro(FocalLength, double);
  vtkSetMacro(UsePiercingPoint, bool);
  vtkGetMacro(UsePiercingPoint, bool);
  vtkSetVector2Macro(PiercingPoint, double);
  vtkGetVector2Macro(PiercingPoint, double);
  ///@}

  ///@{
  /// Detector pixel spacing in mm for the focal distance in mm; 0 (default) from the metadata.
  vtkSetMacro(PixelSpacing, double);
  vtkGetMacro(PixelSpacing, double);
  ///@}

  ///@{
  /// Image width and height in pixels, for the view camera (view angle, window centre), the
  /// frustum and the image centre as a known piercing point; 0 0 (default) takes the angiogram's
  /// size from port 2. Needed when no angiogram is connected.
  vtkSetVector2Macro(ImageSize, int);
  vtkGetVector2Macro(ImageSize, int);
  ///@}

  /// The last fit in words (for the GUI's information panel).
  vtkGetCharFromStdStringMacro(CameraInfo);

  void SetMarkersConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }
  void SetAngiogramConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(2, output); }

protected:
  vtkAFAngiogramCamera();
  ~vtkAFAngiogramCamera() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int CameraModel = AUTOMATIC;
  bool Robust = false;
  double InlierThreshold = 3.0;
  double PixelNoise = 0.0;
  double FocalLength = 0.0;
  bool UsePiercingPoint = false;
  double PiercingPoint[2] = { 0.0, 0.0 };
  double PixelSpacing = 0.0;
  int ImageSize[2] = { 0, 0 };
  std::string CameraInfo;

private:
  vtkAFAngiogramCamera(const vtkAFAngiogramCamera&) = delete;
  void operator=(const vtkAFAngiogramCamera&) = delete;
};

#endif
