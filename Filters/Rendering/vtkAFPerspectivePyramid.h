/**
 * @class vtkAFPerspectivePyramid
 * @brief Warps a volume into the truncated perspective viewing pyramid of an angiogram's camera,
 * so that compositing along the pyramid's third axis equals the angiogram's perspective view.
 *
 * Inputs: port 0 the volume (vtkImageData with one-component point scalars, frame or physical mm:
 * origin, spacing and direction are respected; the camera must map the same coordinates); port 1
 * ("Camera") the view's camera: Angiogram Camera's "Camera" table or "Geometry" output, or an
 * angiogram whose field data carries "ProjectionMatrix" (the Stereotactic Phantom's). The image
 * size comes from ImageSize, else the camera (the angiogram's dimensions, or its "ImageSize").
 *
 * Output: a vtkImageData in pyramid space. Point (i, j, k) is detector pixel (u, v) = (s i, s j) at
 * slice k, k = 0 the farthest from the source, s the PixelStep (1 by default); origin (0, 0, 0),
 * spacing (s, s, 1), so that a point's x and y are its detector pixel; the extent only the pixels
 * the volume covers (i0..i1, j0..j1) and the slices its depth range needs. Each slice is
 * the volume resampled once, from the source voxels, on the pixel grid scaled to its depth
 * (afPerspectivePyramid.h). Point scalars are float, named like the input array. Field data:
 * "ProjectionMatrix" (normalised: depth = x2 > 0 for the volume), "ImageSize", "PyramidDepths" (mm,
 * one per slice, far to near), "PyramidSliceSpacing" (mm), "AntialiasingSigma" (mm),
 * "Supersampling" (1, or 2 for half-pixel slices) and "PixelTent" (the tent's outer weight),
 * "PyramidInterpolation", "PixelStep", "SourcePosition" and the camera's "ViewName" when it has
 * one. "ProjectionMatrix" is the detector's camera whatever the PixelStep.
 *
 * The extent is announced from the inputs' pipeline information when they announce the volume's
 * grid and the camera (vtkAFPipelineKeys::PROJECTION_MATRIX, as the Stereotactic Phantom's
 * angiograms do); a volume whose geometry comes with its data (Frame Localization's rewritten
 * geometry) or a camera known only as data (Angiogram Camera's fitted table) is brought up to date
 * to learn it.
 *
 * @warning No camera, a camera without a projection matrix, an unknown image size, a volume
 * reaching behind the source or projecting outside the image, a non-finite or non-positive
 * spacing, or a pyramid too large for memory is an error with an empty output.
 * @sa afPerspectivePyramid.h, vtkAFAngiogramCamera
 */
#ifndef vtkAFPerspectivePyramid_h
#define vtkAFPerspectivePyramid_h

#include "AngioFusionRenderingModule.h"

#include <vtkImageAlgorithm.h>
#include <vtkSmartPointer.h>

#include <memory>
#include <string>

namespace af
{
struct PyramidGeometry;
struct PyramidParams;
}
struct vtkAFPreparedVolume;

class vtkFloatArray;
class vtkInformationIntegerVectorKey;

class ANGIOFUSIONRENDERING_EXPORT vtkAFPerspectivePyramid : public vtkImageAlgorithm
{
public:
  static vtkAFPerspectivePyramid* New();
  vtkTypeMacro(vtkAFPerspectivePyramid, vtkImageAlgorithm);
  /// The pipeline's requests, as the superclass handles them, for the first of ParaView's pieces
  /// (MPI ranks) only, the others holding empty outputs (vtkAFPieces.h); an exception in one (an
  /// allocation that fails, say) becomes an error and empty outputs (afvtk::GuardRequest).
  vtkTypeBool ProcessRequest(vtkInformation* request, vtkInformationVector** inputs,
                             vtkInformationVector* outputs) override;
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Output information: the detector's width and height in pixels, so that a filter downstream
  /// (Over Projection) announces a rendering that ends on the detector's last pixel.
  static vtkInformationIntegerVectorKey* IMAGE_SIZE();

  enum InterpolationType
  {
    NEAREST = 0,
    LINEAR = 1,
    CUBIC_BSPLINE = 2,
    CATMULL_ROM = 3
  };

  /// The camera (port 1).
  void SetCameraConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }

  ///@{
  /// Detector width and height in pixels; 0 0 (default) takes them from the camera.
  vtkSetVector2Macro(ImageSize, int);
  vtkGetVector2Macro(ImageSize, int);
  ///@}

  ///@{
  /// Slice spacing along the principal ray, mm; 0 (default) the volume's smallest voxel spacing.
  vtkSetMacro(SliceSpacing, double);
  vtkGetMacro(SliceSpacing, double);
  ///@}

  ///@{
  /// Near and far depth in mm in front of the source; 0 0 (default) the volume's own range.
  vtkSetVector2Macro(DepthRange, double);
  vtkGetVector2Macro(DepthRange, double);
  ///@}

  ///@{
  /// Interpolation kernel: nearest, linear (default), cubic B-spline (tricubic, interpolating
  /// through its prefilter) or Catmull-Rom.
  vtkSetClampMacro(Interpolation, int, NEAREST, CATMULL_ROM);
  vtkGetMacro(Interpolation, int);
  ///@}

  enum AntialiasingType
  {
    ANTIALIASING_OFF = 0, ///< none
    GAUSSIAN = 1,         ///< low-pass the volume to a blur of 0.7 footprints (centroids first)
    SUPERSAMPLED = 2      ///< half-pixel samples and the pixel tent, PSF within 1.3 px (default)
  };

  ///@{
  /// How pixels coarse against the voxels are kept from aliasing (afPerspectivePyramid.h):
  /// SUPERSAMPLED (default), GAUSSIAN or ANTIALIASING_OFF. Neither low-passes along the rays.
  vtkSetClampMacro(Antialiasing, int, ANTIALIASING_OFF, SUPERSAMPLED);
  vtkGetMacro(Antialiasing, int);
  ///@}

  enum VolumeEdgesType
  {
    VOXEL_FACES = 0,         ///< half a voxel beyond the outermost sample centres (cells)
    OUTER_SAMPLE_CENTRES = 1 ///< at the outermost sample centres (VTK's bounds)
  };

  ///@{
  /// Where the volume ends: at its voxels' outer faces (default; each sample stands for a cell of
  /// one spacing, so a slab of n slices is n spacings thick) or at its outermost sample centres
  /// (n - 1 spacings, as vtkImageData's bounds and ParaView's volume mappers have it). Only a
  /// volume cut through its subject (a CT slab ending inside the head) shows the difference.
  vtkSetClampMacro(VolumeEdges, int, VOXEL_FACES, OUTER_SAMPLE_CENTRES);
  vtkGetMacro(VolumeEdges, int);
  ///@}

  ///@{
  /// Value of samples outside the volume: the volume's minimum (default) or OutsideValue.
  vtkSetMacro(FillWithMinimum, bool);
  vtkGetMacro(FillWithMinimum, bool);
  vtkSetMacro(OutsideValue, double);
  vtkGetMacro(OutsideValue, double);
  ///@}

  ///@{
  /// FWHM in mm of a Gaussian the volume is blurred with before the warp (default 0): a label mask
  /// warped with a Feather is a matte with a soft edge for Over Projection's Mask input.
  vtkSetMacro(Feather, double);
  vtkGetMacro(Feather, double);
  ///@}

  ///@{
  /// Most slices allowed (default 4096): a guard against a pyramid that cannot fit in memory.
  /// Detector pixels per pyramid column and row (default 1: every pixel; 0: the largest step that
  /// needs no low-pass). A step s models s^2 times fewer samples; Over Projection interpolates its
  /// rendering back onto the detector's pixels. Worth it where the detector's pixels are much finer
  /// than the voxels.
  vtkSetClampMacro(PixelStep, int, 0, 64);
  vtkGetMacro(PixelStep, int);

  vtkSetMacro(MaximumSlices, int);
  vtkGetMacro(MaximumSlices, int);
  ///@}

protected:
  vtkAFPerspectivePyramid();
  ~vtkAFPerspectivePyramid() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int ImageSize[2] = { 0, 0 };
  double SliceSpacing = 0.0;
  double DepthRange[2] = { 0.0, 0.0 };
  int Interpolation = LINEAR;
  int Antialiasing = SUPERSAMPLED;
  int VolumeEdges = VOXEL_FACES;
  bool FillWithMinimum = true;
  double OutsideValue = 0.0;
  int MaximumSlices = 4096;
  int PixelStep = 1;
  double Feather = 0.0;

private:
  void FillParams(af::PyramidParams& params) const;
  // The samples of the last two executions, kept for the next ones: ParaView's pipeline still
  // holds the last output while the next is made, so the one before it is the one to reuse.
  vtkSmartPointer<vtkFloatArray> Buffers[2];
  /// The volume read as float samples, kept for the next views until its array, its values or
  /// its grid change; "" or what to fix.
  std::string ReadVolume(vtkImageData* input, vtkDataArray* chosen);
  /// The samples the kernel reads (low-passed, B-spline coefficients, or the volume's own), kept
  /// until the volume, the blur or the kernel change; null when the user aborted.
  const float* PreparedSamples(const af::PyramidGeometry& pyramid, const af::PyramidParams& params);
  std::unique_ptr<vtkAFPreparedVolume> Prepared;
  /// Read the volume and the camera and plan the pyramid; "" or what to fix.
  std::string PlanFromInputs(vtkImageData* input, vtkDataArray* chosen, vtkDataObject* camera,
                             af::PyramidParams& params, af::PyramidGeometry& pyramid);
  /// A buffer of `count` samples for the output: one of the last two when nothing else holds it
  /// and it has that size, else fresh memory; null when there is no memory for it.
  vtkFloatArray* SampleBuffer(vtkIdType count);
  vtkAFPerspectivePyramid(const vtkAFPerspectivePyramid&) = delete;
  void operator=(const vtkAFPerspectivePyramid&) = delete;
};

#endif
