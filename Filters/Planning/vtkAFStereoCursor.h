/**
 * @class vtkAFStereoCursor
 * @brief A 3D cursor in frame coordinates and its position in every calibrated view.
 *
 * Inputs (repeatable, at least one): cameras (Angiogram Camera's Camera output, or angiograms
 * carrying their "ProjectionMatrix"). Output 0: the cursor (vtkPolyData): its point and three
 * lines of Size mm along the frame axes through it. Output 1: a vtkTable with one row per camera:
 * "View" (the camera's ViewName, else "Camera N"), "u", "v" (pixels, P X) and "Depth" (mm in front
 * of the source). Moving Position updates both, so the cursor's mark follows in every fused view.
 *
 * @warning No camera, a camera without a projection matrix, a position behind a camera's source,
 * or a non-finite position or size are errors with empty outputs.
 */
#ifndef vtkAFStereoCursor_h
#define vtkAFStereoCursor_h

#include "AngioFusionPlanningModule.h"

#include "vtkAFAlgorithm.h"

class ANGIOFUSIONPLANNING_EXPORT vtkAFStereoCursor : public vtkAFAlgorithm
{
public:
  static vtkAFStereoCursor* New();
  vtkTypeMacro(vtkAFStereoCursor, vtkAFAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The cursor's position, frame mm (default 0 0 0), and the length of its three arms (mm,
  /// default 10).
  vtkSetVector3Macro(Position, double);
  vtkGetVector3Macro(Position, double);
  vtkSetMacro(Size, double);
  vtkGetMacro(Size, double);
  ///@}


protected:
  vtkAFStereoCursor();
  ~vtkAFStereoCursor() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double Position[3] = { 0.0, 0.0, 0.0 };
  double Size = 10.0;

private:
  vtkAFStereoCursor(const vtkAFStereoCursor&) = delete;
  void operator=(const vtkAFStereoCursor&) = delete;
};

#endif
