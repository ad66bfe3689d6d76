/**
 * @class vtkAFTransformResample
 * @brief Resamples a moving volume into a reference (fixed) grid through an affine transform.
 *
 * Inputs: port 0 "Input", the moving volume (vtkImageData with one-component point scalars; its
 * origin, spacing and direction are respected); port 1 "Reference" (optional), a vtkImageData
 * whose grid (origin, spacing, dimensions, direction) becomes the output grid, else the output
 * keeps the input's grid; port 2 "Transform" (optional), any vtkDataObject whose field data holds
 * the 4x4 row-major matrix FixedFromMoving in the array TransformArrayName (16 values), as the
 * Landmark Registration filter's table does. Without port 2 the Matrix property gives it.
 *
 * Output sample x_f (fixed mm) takes the moving volume's value at x_m = MovingFromFixed x_f,
 * MovingFromFixed = FixedFromMoving^-1 (with Invert, the given matrix is MovingFromFixed itself).
 * Kernels: nearest, linear, cubic B-spline (default; the moving samples are prefiltered into
 * B-spline coefficients, so it interpolates) and Catmull-Rom. Samples farther than half a voxel
 * beyond the moving volume get the input's minimum (FillWithMinimum, default) or OutsideValue.
 *
 * Output: float point scalars named like the input array, on the output grid; field data
 * "MovingFromFixed" (4x4 row-major, the map that was applied).
 *
 * @warning Only affine maps (last row 0 0 0 1) are accepted. A missing or empty volume, a matrix
 * array that is missing or does not hold 16 values, a non-finite or non-invertible matrix, or a
 * Reference with zero dimensions or a non-positive or NaN spacing is an error with an empty output.
 * @sa vtkAFLandmarkRegistration, vtkAFIsotropicResample, afAffineResample.h
 */
#ifndef vtkAFTransformResample_h
#define vtkAFTransformResample_h

#include "AngioFusionResampleModule.h"

#include <vtkImageAlgorithm.h>

#include <string>

class ANGIOFUSIONRESAMPLE_EXPORT vtkAFTransformResample : public vtkImageAlgorithm
{
public:
  static vtkAFTransformResample* New();
  vtkTypeMacro(vtkAFTransformResample, vtkImageAlgorithm);
  /// The pipeline's requests, as the superclass handles them, for the first of ParaView's pieces
  /// (MPI ranks) only, the others holding empty outputs (vtkAFPieces.h); an exception in one (an
  /// allocation that fails, say) becomes an error and empty outputs (afvtk::GuardRequest).
  vtkTypeBool ProcessRequest(vtkInformation* request, vtkInformationVector** inputs,
                             vtkInformationVector* outputs) override;
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Interpolation kernels; the values are af::Kernel's.
  enum KernelType
  {
    NEAREST = 0,
    LINEAR = 1,
    CUBIC_BSPLINE = 2,
    CATMULL_ROM = 3
  };

  ///@{
  /// Interpolation kernel (KernelType); default CUBIC_BSPLINE.
  vtkSetMacro(Kernel, int);
  vtkGetMacro(Kernel, int);
  ///@}

  ///@{
  /// Name of the Transform input's field-data array holding the 4x4 row-major matrix
  /// (16 values); default "FixedFromMoving", the array the Landmark Registration filter writes.
  vtkSetStdStringFromCharMacro(TransformArrayName);
  vtkGetCharFromStdStringMacro(TransformArrayName);
  ///@}

  ///@{
  /// The 4x4 row-major FixedFromMoving matrix (mm to mm) used when port 2 is not connected;
  /// default identity.
  vtkSetVectorMacro(Matrix, double, 16);
  vtkGetVectorMacro(Matrix, double, 16);
  ///@}

  ///@{
  /// The given matrix maps fixed to moving (MovingFromFixed) and is applied as it is; default off
  /// (it is FixedFromMoving and its inverse is applied).
  vtkSetMacro(Invert, bool);
  vtkGetMacro(Invert, bool);
  vtkBooleanMacro(Invert, bool);
  ///@}

  ///@{
  /// Samples outside the moving volume get its minimum (default on), else OutsideValue.
  vtkSetMacro(FillWithMinimum, bool);
  vtkGetMacro(FillWithMinimum, bool);
  vtkBooleanMacro(FillWithMinimum, bool);
  ///@}

  ///@{
  /// The value of samples outside the moving volume when FillWithMinimum is off; default 0.
  vtkSetMacro(OutsideValue, double);
  vtkGetMacro(OutsideValue, double);
  ///@}

  /// The reference grid (port 1) and the transform carrier (port 2).
  void SetReferenceConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }
  void SetTransformConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(2, output); }

protected:
  vtkAFTransformResample();
  ~vtkAFTransformResample() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// Everything RequestData needs, read and checked once.
  struct Request;
  std::string ReadRequest(vtkInformationVector** inputs, Request& request);

  int Kernel = CUBIC_BSPLINE;
  std::string TransformArrayName = "FixedFromMoving";
  double Matrix[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  bool Invert = false;
  bool FillWithMinimum = true;
  double OutsideValue = 0.0;

private:
  vtkAFTransformResample(const vtkAFTransformResample&) = delete;
  void operator=(const vtkAFTransformResample&) = delete;
};

#endif
