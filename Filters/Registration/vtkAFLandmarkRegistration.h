/**
 * @class vtkAFLandmarkRegistration
 * @brief Point-pair registration by label: rigid, similarity or affine, with FRE and predicted TRE.
 *
 * Inputs: port 0 the moving points and port 1 the fixed points, each a vtkPointSet with a point
 * array "Label" (strings) that pairs them; port 2 (optional) target points in the moving space.
 * Outputs: port 0 a vtkTable, one row per pair (Label, moving and fixed positions, Residual in mm),
 * with field data "FixedFromMoving" (4x4 row-major), "FRE" (RMS, mm), "FLE" (estimated, mm),
 * "Scale" and "Model"; port 1 the targets mapped into the fixed space with point array
 * "PredictedTRE" (mm, Fitzpatrick-West-Maurer for the rigid fit).
 *
 * @warning Labels found in only one set are ignored with a warning; duplicated labels are an error.
 * @sa afLandmarkRegistration.h
 */
#ifndef vtkAFLandmarkRegistration_h
#define vtkAFLandmarkRegistration_h

#include "AngioFusionRegistrationModule.h"

#include "vtkAFAlgorithm.h"

class ANGIOFUSIONREGISTRATION_EXPORT vtkAFLandmarkRegistration : public vtkAFAlgorithm
{
public:
  static vtkAFLandmarkRegistration* New();
  vtkTypeMacro(vtkAFLandmarkRegistration, vtkAFAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum ModelType
  {
    RIGID = 0,
    SIMILARITY = 1,
    AFFINE = 2
  };

  ///@{
  /// Transform model: rigid (default), similarity (rigid + isotropic scale) or affine.
  vtkSetMacro(Model, int);
  vtkGetMacro(Model, int);
  ///@}

  /// The fixed points (port 1) and the optional targets (port 2).
  void SetFixedConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }
  void SetTargetsConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(2, output); }

protected:
  vtkAFLandmarkRegistration();
  ~vtkAFLandmarkRegistration() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Model = RIGID;

private:
  vtkAFLandmarkRegistration(const vtkAFLandmarkRegistration&) = delete;
  void operator=(const vtkAFLandmarkRegistration&) = delete;
};

#endif
