/**
 * @class vtkAFOverProjection
 * @brief Renders a perspective pyramid into the angiogram's pixel grid with the "over" operator:
 * the volume exactly as the angiogram sees it, as data (for saving, fusing, measuring, testing).
 *
 * Input: the output of Perspective Pyramid (vtkImageData in pyramid space with its camera in the
 * field data: "ProjectionMatrix", "PyramidDepths", "ImageSize"). The array processed is the one
 * chosen with SetInputArrayToProcess, else the active scalars.
 *
 * Output: a 2D vtkImageData over the pyramid's pixel rectangle (point (u, v, 0) is angiogram
 * pixel (u, v): origin 0, spacing 1, the input's i and j extent; a pyramid of PixelStep s is
 * rendered at its own pixels and interpolated bilinearly onto every detector pixel from s i0 to
 * s i1, s j0 to s j1), point array "Rendering": float
 * premultiplied RGBA for the modes Opacity Only, Colour Opacity, Gradient and Shaded, one component
 * for Additive (the line integral of the scalar plus AdditiveOffset, units times mm); and, as
 * the active scalars, "RenderingRGBA": the same as straight-alpha RGBA bytes (C / A, A; Additive
 * white with the integral over its largest value as alpha), what a view draws. Field data:
 * the input's camera entries, "RenderingMode" and "GradientScale" (the one used).
 *
 * Classification uses ParaView's colour and opacity transfer functions (SetColorTransferFunction,
 * SetOpacityTransferFunction), sampled into TableSize entries over the colour function's range;
 * without them a grey ramp with a linear opacity ramp over the data range is used. The opacity is
 * per ScalarOpacityUnitDistance mm, corrected for each ray's segment length. A matte (a plane,
 * sphere or box implicit function, as ParaView's Clip uses) keeps the inside (MatteMode In) or the
 * outside (Out), feathered by a Gaussian edge of MatteFeather mm FWHM; DepthCueing darkens with
 * depth. Preintegrated classifies the segments between slices (afOverCompositing.h): for transfer
 * functions with narrow peaks or steps that coarse slices would step over.
 *
 * Changing the mode, a transfer function, the matte or the lighting re-renders only this filter:
 * the pyramid upstream is not warped again.
 *
 * @warning An input without its camera field data (not a Perspective Pyramid), a multi-component
 * array, a transfer function with an empty range, a matte that is not a plane, sphere or box, or
 * nonsense properties are errors with an empty output. A two-variable table has at most 512
 * entries a side: min(TableSize, 512).
 * @sa afOverCompositing.h, vtkAFPerspectivePyramid
 */
#ifndef vtkAFOverProjection_h
#define vtkAFOverProjection_h

#include "AngioFusionRenderingModule.h"

#include <vtkImageAlgorithm.h>
#include <vtkSmartPointer.h>

#include <array>
#include <string>
#include <vector>

namespace af
{
struct CompositeParams;
}
namespace afvtk
{
struct PyramidRecord;
}

class vtkFloatArray;
class vtkImageData;
class vtkImplicitFunction;
class vtkPiecewiseFunction;
class vtkScalarsToColors;
class vtkUnsignedCharArray;

class ANGIOFUSIONRENDERING_EXPORT vtkAFOverProjection : public vtkImageAlgorithm
{
public:
  static vtkAFOverProjection* New();
  vtkTypeMacro(vtkAFOverProjection, vtkImageAlgorithm);
  /// A rendering's `count` pixels of `components` floats each (as "Rendering" holds them) as
  /// straight-alpha RGBA bytes, named "RenderingRGBA": what a view draws over what lies behind
  /// it (af::StraightAlphaBytes; Additive windowed to its largest value).
  static vtkSmartPointer<vtkUnsignedCharArray> DisplayBytes(const float* rendering, int components,
                                                            vtkIdType count);
  /// The pipeline's requests, as the superclass handles them, for the first of ParaView's pieces
  /// (MPI ranks) only, the others holding empty outputs (vtkAFPieces.h); an exception in one (an
  /// allocation that fails, say) becomes an error and empty outputs (afvtk::GuardRequest).
  vtkTypeBool ProcessRequest(vtkInformation* request, vtkInformationVector** inputs,
                             vtkInformationVector* outputs) override;
  void PrintSelf(ostream& os, vtkIndent indent) override;
  vtkMTimeType GetMTime() override;

  enum ModeType
  {
    ADDITIVE = 0,
    OPACITY_ONLY = 1,
    COLOUR_OPACITY = 2,
    GRADIENT = 3,
    SHADED = 4
  };

  ///@{
  /// Compositing mode (default Colour Opacity).
  vtkSetClampMacro(Mode, int, ADDITIVE, SHADED);
  vtkGetMacro(Mode, int);
  ///@}

  ///@{
  /// ParaView's colour and opacity transfer functions; null for the default ramps.
  void SetColorTransferFunction(vtkScalarsToColors* function);
  vtkGetObjectMacro(ColorTransferFunction, vtkScalarsToColors);
  void SetOpacityTransferFunction(vtkPiecewiseFunction* function);
  vtkGetObjectMacro(OpacityTransferFunction, vtkPiecewiseFunction);
  ///@}

  enum ClassificationType
  {
    TRANSFER_FUNCTIONS = 0,
    MATERIALS = 1,
    TWO_VARIABLE_MATERIALS = 2
  };

  ///@{
  /// How samples are classified: ParaView's transfer functions (default) or material fractions
  /// (thesis 4.1.5): between two materials of neighbouring values a sample is their mixture; its
  /// colour the opacity-weighted mixture of theirs. Materials: value, red, green, blue, opacity
  /// each (default CT: air -1000, fat -100, soft tissue 40, bone 1000). Two-variable materials
  /// classify the pair (this pyramid's value, the SecondVariable pyramid's value), T1- and
  /// T2-weighted MR say (thesis 4.1.5, "use of several variables"): Materials2 gives each
  /// material's centre in that plane, red, green, blue and opacity; between the centres a sample is
  /// a continuous mixture (afOverCompositing.h, MaterialTable2). The default centres are a
  /// T1/T2 pair on a 0..255 scale: background, CSF, grey matter, white matter, fat.
  vtkSetClampMacro(Classification, int, TRANSFER_FUNCTIONS, TWO_VARIABLE_MATERIALS);
  vtkGetMacro(Classification, int);
  void AddMaterial(double value, double red, double green, double blue, double opacity);
  void RemoveAllMaterials();
  void AddMaterial2(double first, double second, double red, double green, double blue,
                    double opacity);
  void RemoveAllMaterials2();
  ///@}

  /// The second variable for Two-Variable Materials (port 2): a second volume of the same subject
  /// (registered to the first) warped by the same camera with the same Perspective Pyramid settings.
  void SetSecondVariableConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(2, output); }

  ///@{
  /// Length in mm the opacity function's values refer to (default 1).
  vtkSetMacro(ScalarOpacityUnitDistance, double);
  vtkGetMacro(ScalarOpacityUnitDistance, double);
  ///@}

  ///@{
  /// Entries of the classification table (default 1024, 2 to 65536). A two-variable table has at
  /// most af::MaximumTable2Entries (512) entries a side, 512 x 512 (65536 x 65536 would take
  /// 103 GB): min(TableSize, 512).
  vtkSetClampMacro(TableSize, int, 2, 65536);
  vtkGetMacro(TableSize, int);
  ///@}

  ///@{
  /// Added to the scalar in the Additive mode (default 0; 1000 turns HU into water-relative
  /// attenuation).
  vtkSetMacro(AdditiveOffset, double);
  vtkGetMacro(AdditiveOffset, double);
  ///@}

  ///@{
  /// Gradient mode: the gradient magnitude (units per mm) at full surface strength; 0 (default)
  /// takes half the largest gradient (99.5th percentile).
  vtkSetMacro(GradientScale, double);
  vtkGetMacro(GradientScale, double);
  ///@}

  ///@{
  /// Shaded mode: ambient, diffuse, specular coefficients and specular power (defaults 0.25,
  /// 0.75, 0, 20); a light at the viewer (default on) and any number of directional lights
  /// (frame axes, towards the light).
  vtkSetMacro(Ambient, double);
  vtkGetMacro(Ambient, double);
  vtkSetMacro(Diffuse, double);
  vtkGetMacro(Diffuse, double);
  vtkSetMacro(Specular, double);
  vtkGetMacro(Specular, double);
  vtkSetMacro(SpecularPower, double);
  vtkGetMacro(SpecularPower, double);
  vtkSetMacro(LightAtViewer, bool);
  vtkGetMacro(LightAtViewer, bool);
  void AddLightDirection(double x, double y, double z);
  void RemoveAllLightDirections();
  ///@}

  enum MatteModeType
  {
    NO_MATTE = 0,
    MATTE_IN = 1,
    MATTE_OUT = 2
  };

  ///@{
  /// A matte: a vtkPlane, vtkSphere or vtkBox (untransformed), used when MatteMode is In (keep its
  /// inside) or Out (keep its outside; default None), with a Gaussian edge of MatteFeather mm FWHM
  /// (default 0: sharp). The plane's inside is the side its normal points away from.
  void SetMatte(vtkImplicitFunction* function);
  vtkGetObjectMacro(Matte, vtkImplicitFunction);
  vtkSetClampMacro(MatteMode, int, NO_MATTE, MATTE_OUT);
  vtkGetMacro(MatteMode, int);
  vtkSetMacro(MatteFeather, double);
  vtkGetMacro(MatteFeather, double);
  ///@}

  ///@{
  /// A mask pyramid on port 1 (a label volume warped by the same camera, ideally with the
  /// pyramid's Feather): MaskMode In keeps where it is 1, Out where it is 0, None (default) ignores
  /// it.
  void SetMaskConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }
  vtkSetClampMacro(MaskMode, int, NO_MATTE, MATTE_OUT);
  vtkGetMacro(MaskMode, int);
  ///@}

  ///@{
  /// Depth cueing: the colour falls by this fraction from the pyramid's near to its far end
  /// (default 0, none).
  vtkSetClampMacro(DepthCueing, double, 0.0, 1.0);
  vtkGetMacro(DepthCueing, double);
  ///@}

  ///@{
  /// Pre-integrated classification of the segment between two slices, the scalar linear along it
  /// (default off: each slice classified at its sample). Better for transfer functions narrower
  /// than the change of the scalar from one slice to the next; for smooth ones sampling at the
  /// slices is as close or closer.
  vtkSetMacro(Preintegrated, bool);
  vtkGetMacro(Preintegrated, bool);
  vtkBooleanMacro(Preintegrated, bool);
  ///@}

  /// Port 3 (optional): the volume the pyramid was warped from. When it is connected, the
  /// Gradient and Shaded modes take their gradients from it (central differences on its own grid,
  /// interpolated trilinearly at each sample) instead of from differences of the pyramid's slices,
  /// which mix a secant along the ray with local derivatives across it and draw dark contour lines
  /// where an opaque surface crosses a slice. Its grid must be the pyramid's "VolumeGrid"; its
  /// array is the one named like the pyramid's, else its active scalars. Its gradients are kept
  /// until it changes.
  void SetSourceVolumeConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(3, output); }

protected:
  vtkAFOverProjection();
  ~vtkAFOverProjection() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// RequestData's phases. Each returns "" or what to fix.
  struct Job;
  /// The pyramid's camera and its array processed, as float.
  std::string ReadPyramid(vtkInformationVector** inputs, Job& job);
  /// The mode, the radiograph's volume, the lights and the source volume's gradients.
  std::string ReadCompositing(vtkInformationVector** inputs, Job& job);
  /// Check port 3's volume against the pyramid and point params at its (cached) gradients.
  std::string ReadSourceGradients(const afvtk::PyramidRecord& pyramid, vtkImageData* volume,
                                  const char* name, af::CompositeParams& params);
  /// The classification table of the transfer functions, the materials or the pairs of values.
  std::string BuildTables(vtkInformationVector** inputs, Job& job);
  std::string BuildTwoVariableTable(vtkInformationVector** inputs, Job& job);
  /// What weighs the samples: the matte, the mask and the depth ramp.
  std::string BuildMattes(vtkInformationVector** inputs, Job& job);
  /// The rendering over the detector's pixels, on `output`'s extent; null when aborted.
  vtkSmartPointer<vtkFloatArray> Composite(Job& job, vtkImageData* output);

  int Mode = COLOUR_OPACITY;
  int Classification = TRANSFER_FUNCTIONS;
  std::vector<double> Materials; // value, r, g, b, opacity per material
  std::vector<double> Materials2; // first, second, r, g, b, opacity per material
  vtkScalarsToColors* ColorTransferFunction = nullptr;
  vtkPiecewiseFunction* OpacityTransferFunction = nullptr;
  double ScalarOpacityUnitDistance = 1.0;
  int TableSize = 1024;
  double AdditiveOffset = 0.0;
  double GradientScale = 0.0;
  double Ambient = 0.25, Diffuse = 0.75, Specular = 0.0, SpecularPower = 20.0;
  bool LightAtViewer = true;
  std::vector<double> LightDirections;
  vtkImplicitFunction* Matte = nullptr;
  int MatteMode = NO_MATTE;
  int MaskMode = NO_MATTE;
  double MatteFeather = 0.0;
  double DepthCueing = 0.0;
  bool Preintegrated = false;

private:
  /// The source volume's gradients (3 per voxel), and what they were computed from.
  std::vector<float> SourceGradients;
  const void* SourceGradientsArray = nullptr;
  vtkMTimeType SourceGradientsTime = 0;
  std::array<int, 3> SourceGradientsDimensions{ 0, 0, 0 };

  vtkAFOverProjection(const vtkAFOverProjection&) = delete;
  void operator=(const vtkAFOverProjection&) = delete;
};

#endif
