/**
 * @class vtkAFGantryTiltCorrection
 * @brief Puts a gantry-tilted (sheared) CT/MR stack on a rectilinear grid with its true geometry.
 *
 * Input: vtkImageData whose slice step is not along the slice normal, as the Medical Volume Reader
 * gives for a tilted DICOM series (the step is the direction matrix's third column times the third
 * spacing), or an orthogonal volume with a known tilt (TiltSource = User: TiltAngle about the row
 * or column axis, the third spacing being the table step). Output: the same slices on the grid
 * with axes (rows, columns, normal) and slice spacing step . normal; each slice is shifted in its
 * own plane (thesis 4.3.1), so only in-plane interpolation is needed, and a zero tilt is an exact
 * copy. Field data: "CorrectedGantryTilt" (degrees) and "CorrectedSliceStep" (mm).
 *
 * @sa vtkAFIsotropicResample, afVolumeResampling.h
 */
#ifndef vtkAFGantryTiltCorrection_h
#define vtkAFGantryTiltCorrection_h

#include "AngioFusionResampleModule.h"

#include <vtkImageAlgorithm.h>

#include <string>

class ANGIOFUSIONRESAMPLE_EXPORT vtkAFGantryTiltCorrection : public vtkImageAlgorithm
{
public:
  static vtkAFGantryTiltCorrection* New();
  vtkTypeMacro(vtkAFGantryTiltCorrection, vtkImageAlgorithm);
  /// The pipeline's requests, as the superclass handles them: the filter computes the extent it is
  /// asked for (each of ParaView's pieces on MPI ranks its own) from the input slices it needs,
  /// where the input gives the extents it is asked for; an input that AngioFusion computes whole
  /// on the first piece, or that a trivial producer holds, is corrected whole there
  /// (vtkAFPieces.h). An exception in a request (an allocation that fails, say) becomes an error
  /// and empty outputs (afvtk::GuardRequest).
  vtkTypeBool ProcessRequest(vtkInformation* request, vtkInformationVector** inputs,
                             vtkInformationVector* outputs) override;
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum InterpolationType
  {
    NEAREST = 0,
    LINEAR = 1,
    CUBIC_BSPLINE = 2,
    CATMULL_ROM = 3,
    WINDOWED_SINC = 4
  };
  enum ExtentType
  {
    KEEP_GRID = 0,
    CROP_TO_DATA = 1,
    PAD_TO_DATA = 2
  };

  ///@{
  /// In-plane interpolation: nearest, linear, cubic B-spline (default), Catmull-Rom, windowed sinc.
  vtkSetMacro(Interpolation, int);
  vtkGetMacro(Interpolation, int);
  ///@}

  ///@{
  /// Output extent: keep the input's in-plane grid (default), crop to what every slice covers, or
  /// pad to hold every slice.
  vtkSetMacro(OutputExtent, int);
  vtkGetMacro(OutputExtent, int);
  ///@}

  ///@{
  /// Take the tilt from the input's geometry (false, default) or from TiltAngle and TiltAxis.
  vtkSetMacro(UserTilt, bool);
  vtkGetMacro(UserTilt, bool);
  ///@}

  ///@{
  /// User tilt in degrees (default 0) about the row axis (TiltAxis 0, default) or the column axis
  /// (1).
  vtkSetMacro(TiltAngle, double);
  vtkGetMacro(TiltAngle, double);
  vtkSetMacro(TiltAxis, int);
  vtkGetMacro(TiltAxis, int);
  ///@}

  ///@{
  /// Value of samples no slice covers. Default: the input's minimum (FillWithMinimum on).
  vtkSetMacro(FillWithMinimum, bool);
  vtkGetMacro(FillWithMinimum, bool);
  vtkSetMacro(FillValue, double);
  vtkGetMacro(FillValue, double);
  ///@}

protected:
  vtkAFGantryTiltCorrection();
  ~vtkAFGantryTiltCorrection() override = default;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// The input slices (index range, inclusive, from the whole extent's start) that output slices
  /// [first, last] of a volume of `slices` read: the same slices, or all of them when the fill is
  /// the volume's minimum.
  void InputSlices(int first, int last, int slices, int range[2]) const;

  int Interpolation = CUBIC_BSPLINE;
  int OutputExtent = KEEP_GRID;
  bool UserTilt = false;
  double TiltAngle = 0.0;
  int TiltAxis = 0;
  bool FillWithMinimum = true;
  double FillValue = 0.0;
  bool InPieces = false; ///< the input gives the extents it is asked for: compute the one asked

private:
  /// "" when Interpolation, OutputExtent and FillValue are valid, else what to fix.
  std::string CheckProperties() const;
  vtkAFGantryTiltCorrection(const vtkAFGantryTiltCorrection&) = delete;
  void operator=(const vtkAFGantryTiltCorrection&) = delete;
};

#endif
