/**
 * @class vtkAFStereoTriangulation
 * @brief 3D points (frame mm) from labelled 2D points in two or more calibrated angiograms, with
 * reprojection residuals, covariance and depth uncertainty.
 *
 * Input: port 0, repeatable, one vtkPointSet per view (two or more): points (u, v, 0) in pixels
 * with a point array "Label" (strings) that matches them across views, and field data
 * "ProjectionMatrix" (12 values, 3x4 row-major, frame mm to pixels), as the Stereotactic
 * Phantom's angiograms carry it. An optional field string "ViewName" names the view. Port 1
 * ("Cameras", optional, repeatable): one camera per view, in the order of the views (Angiogram
 * Camera's "Camera" table or any data with field data "ProjectionMatrix"); when connected, the
 * cameras replace the points' own ProjectionMatrix.
 *
 * Outputs: port 0 a vtkPolyData, one vertex per label seen in two or more views, at the point
 * minimising the sum of squared reprojection errors, with point arrays "Label",
 * "ReprojectionRMS" (px), "Residuals" (px, one component per view, named by the view, NaN where
 * the view lacks the label), "DepthUncertainty" and "LateralUncertainty" (mm, 1 sigma for the
 * PixelNoise), "StereoAngle" (degrees), "Covariance" (9 components, mm^2, row-major) and
 * "ViewCount"; port 1 a vtkTable with the same per row plus X, Y, Z. Both carry field data
 * "PixelNoise" and "ViewNames".
 *
 * @warning Labels seen in one view only, and labels whose rays are (near) parallel or meet behind a
 * source, are left out with a warning naming them. No view, one view, a missing or non-finite
 * ProjectionMatrix, a missing "Label" array, a non-finite pixel, a duplicated label or no label
 * shared by two views is an error with empty outputs.
 * @sa afTriangulation.h
 */
#ifndef vtkAFStereoTriangulation_h
#define vtkAFStereoTriangulation_h

#include "AngioFusionTriangulationModule.h"

#include "vtkAFAlgorithm.h"

#include <string>

class ANGIOFUSIONTRIANGULATION_EXPORT vtkAFStereoTriangulation : public vtkAFAlgorithm
{
public:
  static vtkAFStereoTriangulation* New();
  vtkTypeMacro(vtkAFStereoTriangulation, vtkAFAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Empty one input port, for ParaView's clean commands (RemoveAllInputs would empty both).
  void RemoveAllViews() { this->RemoveAllInputConnections(0); }
  void RemoveAllCameras() { this->RemoveAllInputConnections(1); }
  ///@}

  ///@{
  /// Standard deviation of the pixel positions per image axis, px (default 0.3): scales the
  /// covariance, DepthUncertainty and LateralUncertainty. Must be positive.
  vtkSetMacro(PixelNoise, double);
  vtkGetMacro(PixelNoise, double);
  ///@}

  ///@{
  /// Rays closer to parallel than this are refused, degrees (default 0.5).
  vtkSetMacro(MinimumStereoAngle, double);
  vtkGetMacro(MinimumStereoAngle, double);
  ///@}

protected:
  vtkAFStereoTriangulation();
  ~vtkAFStereoTriangulation() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double PixelNoise = 0.3;
  double MinimumStereoAngle = 0.5;

private:
  /// "" when PixelNoise and MinimumStereoAngle are valid, else what to fix.
  std::string CheckProperties() const;
  vtkAFStereoTriangulation(const vtkAFStereoTriangulation&) = delete;
  void operator=(const vtkAFStereoTriangulation&) = delete;
};

#endif
