/**
 * @class vtkAFRenderingPSF
 * @brief Measures the point spread function and modulation transfer function of AngioFusion's
 * rendering (Perspective Pyramid + Over Projection, Additive), as the thesis's chapter 5 measures
 * its own: single voxels at random sub-voxel positions through a given geometry, the 2D PSF, its
 * profiles, FWHM and FWTM (direct and Gaussian fit), the 2D MTF from the PSF and from random-field
 * projections, the 3 dB points, and the widths against a turn of 0-90 degrees.
 *
 * Geometry: the voxel grid (VoxelSpacing, turned by Rotation about the camera's u, v and viewing
 * axes) placed at Centre and seen by the camera on the optional input (an Angiogram Camera output
 * or an angiogram with "ProjectionMatrix"); without it, a camera SourceDistance mm from Centre
 * looking along +z, focal length set so that one voxel spans PixelsPerVoxel pixels (the thesis
 * measures at one pixel per voxel). The pyramid's Interpolation, SliceSpacing and Antialiasing are
 * those of Perspective Pyramid.
 *
 * Outputs: 0 the 2D PSF (vtkImageData, spacing 1 / Oversampling px, point (0, 0) the voxel
 * centre's exact projection, array "PSF" peak-normalised); 1 its profiles (vtkTable); 2 the 2D MTF
 * (vtkImageData over -0.5..0.5 cycles/px, arrays "MTF (PSF)" and "MTF (fields)"); 3 the MTF
 * profiles (vtkTable); 4 the widths against the sweep angle (vtkTable); 5 a summary (vtkTable:
 * widths, 3 dB points, each voxel's centroid less P X (RMS and largest), pixels per mm, samples).
 *
 * @warning A singular camera, a centre behind the source, non-positive or NaN spacing, and counts
 * out of range are errors with empty outputs.
 * @sa afRenderingPSF.h, vtkAFPerspectivePyramid, vtkAFOverProjection
 */
#ifndef vtkAFRenderingPSF_h
#define vtkAFRenderingPSF_h

#include "AngioFusionRenderingModule.h"

#include "vtkAFAlgorithm.h"

class ANGIOFUSIONRENDERING_EXPORT vtkAFRenderingPSF : public vtkAFAlgorithm
{
public:
  static vtkAFRenderingPSF* New();
  vtkTypeMacro(vtkAFRenderingPSF, vtkAFAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum OutputPorts
  {
    PSF_IMAGE = 0,
    PSF_PROFILES = 1,
    MTF_IMAGE = 2,
    MTF_PROFILES = 3,
    WIDTHS_BY_ANGLE = 4,
    SUMMARY = 5,
    NUMBER_OF_OUTPUTS = 6
  };

  ///@{
  /// Where the voxels are placed (frame mm; default 0 0 0), their spacing (mm; default 1 1 1) and
  /// the grid's turn about the camera's u, v and viewing axes (degrees, applied in that order;
  /// default 0 0 0).
  vtkSetVector3Macro(Centre, double);
  vtkGetVector3Macro(Centre, double);
  vtkSetVector3Macro(VoxelSpacing, double);
  vtkGetVector3Macro(VoxelSpacing, double);
  vtkSetVector3Macro(Rotation, double);
  vtkGetVector3Macro(Rotation, double);
  ///@}

  ///@{
  /// The built-in camera (no camera connected): source SourceDistance mm from Centre (default
  /// 750), one voxel (its first spacing) spanning PixelsPerVoxel pixels there (default 1).
  vtkSetMacro(SourceDistance, double);
  vtkGetMacro(SourceDistance, double);
  vtkSetMacro(PixelsPerVoxel, double);
  vtkGetMacro(PixelsPerVoxel, double);
  ///@}

  ///@{
  /// The pyramid's settings: Interpolation (0 nearest, 1 linear (default), 2 cubic B-spline,
  /// 3 Catmull-Rom), SliceSpacing (mm; 0: the smallest voxel spacing), Antialiasing (0 off, 1
  /// Gaussian, 2 supersampled (default); vtkAFPerspectivePyramid).
  vtkSetClampMacro(Interpolation, int, 0, 3);
  vtkGetMacro(Interpolation, int);
  vtkSetMacro(SliceSpacing, double);
  vtkGetMacro(SliceSpacing, double);
  vtkSetClampMacro(Antialiasing, int, 0, 2);
  vtkGetMacro(Antialiasing, int);
  ///@}

  ///@{
  /// Voxels averaged (default 200), random fields (default 32, as the thesis; 0: none) and their
  /// analysis window (pixels, default 64), PSF bins per pixel (default 4) and half size (pixels,
  /// default 4), MTF samples from 0 to 0.5 cycles/px (default 32), the sweep's axis (-1 none, 0 u,
  /// 1 v (default), 2 viewing) and voxels per angle (default 48), the random seed (default 1).
  vtkSetMacro(NumberOfVoxels, int);
  vtkGetMacro(NumberOfVoxels, int);
  vtkSetMacro(NumberOfFields, int);
  vtkGetMacro(NumberOfFields, int);
  vtkSetMacro(FieldSize, int);
  vtkGetMacro(FieldSize, int);
  vtkSetMacro(Oversampling, int);
  vtkGetMacro(Oversampling, int);
  vtkSetMacro(Radius, int);
  vtkGetMacro(Radius, int);
  vtkSetMacro(FrequencySteps, int);
  vtkGetMacro(FrequencySteps, int);
  vtkSetMacro(SweepAxis, int);
  vtkGetMacro(SweepAxis, int);
  vtkSetMacro(SweepVoxels, int);
  vtkGetMacro(SweepVoxels, int);
  vtkSetMacro(RandomSeed, int);
  vtkGetMacro(RandomSeed, int);
  ///@}


protected:
  vtkAFRenderingPSF();
  ~vtkAFRenderingPSF() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double Centre[3] = { 0.0, 0.0, 0.0 };
  double VoxelSpacing[3] = { 1.0, 1.0, 1.0 };
  double Rotation[3] = { 0.0, 0.0, 0.0 };
  double SourceDistance = 750.0;
  double PixelsPerVoxel = 1.0;
  int Interpolation = 1;
  double SliceSpacing = 0.0;
  int Antialiasing = 2;
  int NumberOfVoxels = 200;
  int NumberOfFields = 32;
  int FieldSize = 64;
  int Oversampling = 4;
  int Radius = 4;
  int FrequencySteps = 32;
  int SweepAxis = 1;
  int SweepVoxels = 48;
  int RandomSeed = 1;

private:
  vtkAFRenderingPSF(const vtkAFRenderingPSF&) = delete;
  void operator=(const vtkAFRenderingPSF&) = delete;
};

#endif
