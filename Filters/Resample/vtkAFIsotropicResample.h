/**
 * @class vtkAFIsotropicResample
 * @brief Resamples a volume to cubic voxels over the same physical extent.
 *
 * Input: vtkImageData with an orthonormal direction matrix (correct a gantry tilt first). Output:
 * cubic voxels of VoxelSize mm (0, the default, means the smallest input spacing), centred on the
 * input's centre; with the cell convention (a voxel covers half a spacing on each side of its
 * centre) each axis of length n d gets round(n d / VoxelSize) voxels. Interpolation: nearest,
 * linear, cubic B-spline (default; made interpolating by its recursive prefilter), Catmull-Rom
 * (interpolating cubic), Lanczos windowed sinc (a = 3). With AntiAlias (default on) an axis that is
 * downsampled is filtered by the kernel stretched to the output spacing.
 *
 * @sa vtkAFGantryTiltCorrection, afVolumeResampling.h
 */
#ifndef vtkAFIsotropicResample_h
#define vtkAFIsotropicResample_h

#include "AngioFusionResampleModule.h"

#include <vtkImageAlgorithm.h>

#include <string>

namespace af
{
struct GridGeometry;
struct IsotropicPlan;
struct IsotropicPiece;
} // namespace af

class ANGIOFUSIONRESAMPLE_EXPORT vtkAFIsotropicResample : public vtkImageAlgorithm
{
public:
  static vtkAFIsotropicResample* New();
  vtkTypeMacro(vtkAFIsotropicResample, vtkImageAlgorithm);
  /// The pipeline's requests, as the superclass handles them: the filter computes the extent it is
  /// asked for (each of ParaView's pieces on MPI ranks its own) from the input samples it needs,
  /// where the input gives the extents it is asked for; an input that AngioFusion computes whole
  /// on the first piece, or that a trivial producer holds, is resampled whole there
  /// (vtkAFPieces.h). An exception in a request (an allocation that fails, say) becomes an error
  /// and empty outputs (afvtk::GuardRequest).
  vtkTypeBool ProcessRequest(vtkInformation* request, vtkInformationVector** inputs,
                             vtkInformationVector* outputs) override;
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Edge of the cubic output voxels in mm; 0 (default) takes the smallest input spacing.
  vtkSetMacro(VoxelSize, double);
  vtkGetMacro(VoxelSize, double);
  ///@}

  ///@{
  /// Interpolation (vtkAFGantryTiltCorrection::InterpolationType values); default cubic B-spline.
  vtkSetMacro(Interpolation, int);
  vtkGetMacro(Interpolation, int);
  ///@}

  ///@{
  /// Low-pass an axis that is downsampled (default on).
  vtkSetMacro(AntiAlias, bool);
  vtkGetMacro(AntiAlias, bool);
  ///@}

protected:
  vtkAFIsotropicResample();
  ~vtkAFIsotropicResample() override = default;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// The resampling of the whole input `grid` and the piece of it that the output's request asks
  /// for (with `translate`, a piece of several as the executive will translate it to an extent);
  /// an error otherwise.
  std::string PlanPiece(const af::GridGeometry& grid, vtkInformation* out, bool translate,
                        af::IsotropicPlan& plan, af::IsotropicPiece& piece);

  double VoxelSize = 0.0;
  bool InPieces = false; ///< the input gives the extents it is asked for: compute the one asked
  int Interpolation = 2;
  bool AntiAlias = true;

private:
  vtkAFIsotropicResample(const vtkAFIsotropicResample&) = delete;
  void operator=(const vtkAFIsotropicResample&) = delete;
};

#endif
