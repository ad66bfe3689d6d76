/**
 * @class vtkAFAngiogramFusion
 * @brief Lays an angiogram over its matched rendering (or the rendering over the angiogram), for
 * one view or a stereo pair, as an RGB image ready to view or save.
 *
 * Inputs: port 0 ("Input", repeatable: one angiogram, or the left and right of a stereo pair), the
 * angiograms as 2D vtkImageData in pixel coordinates; port 1 ("Rendering", repeatable, as many as
 * angiograms, in the same order) the Over Projection outputs of the same views. The angiogram's
 * array is AngiogramArray (default "Unsubtracted", else the active scalars); the vessels for the
 * Vessels In Colour mode are VesselArray (default "Subtracted") of the same image.
 *
 * Fusion modes (per view):
 * - Blend: the premultiplied rendering over the angiogram, RGB = w C + (1 - w A) g, with g the
 *   angiogram's grey (windowed to 0..1) and w = RenderingWeight;
 * - Colour Channels: the angiogram in green and blue, the rendering's luminance in red;
 * - Vessels In Colour: the rendering over black, with the subtracted vessels (windowed) laid over
 *   it in VesselColour.
 * An Additive (one-component) rendering is windowed to grey with its opacity equal to its grey.
 *
 * Stereo modes (two views): Side By Side (left | right), Cross-Eyed (right | left), Anaglyph
 * (red: the left view's luminance; green and blue: the right's). With one view: None.
 *
 * Output: a 2D vtkImageData on the angiogram's pixel grid (twice as wide side by side), point
 * arrays "Fused" (float RGB, 0..1) and "FusedRGB" (unsigned char, the active scalars: shown in
 * true colour after Apply (Map Scalars off by default), and what image writers store). Field data: the first
 * angiogram's, plus "FusionMode" and "StereoMode".
 *
 * @warning A rendering that does not fit its angiogram's pixel grid, unequal numbers of angiograms
 * and renderings, a stereo mode with one view, two angiograms of different sizes, or a missing
 * array is an error with an empty output.
 * @sa vtkAFOverProjection
 */
#ifndef vtkAFAngiogramFusion_h
#define vtkAFAngiogramFusion_h

#include "AngioFusionRenderingModule.h"

#include <vtkImageAlgorithm.h>

#include <string>

class ANGIOFUSIONRENDERING_EXPORT vtkAFAngiogramFusion : public vtkImageAlgorithm
{
public:
  static vtkAFAngiogramFusion* New();
  vtkTypeMacro(vtkAFAngiogramFusion, vtkImageAlgorithm);
  /// The pipeline's requests, as the superclass handles them, for the first of ParaView's pieces
  /// (MPI ranks) only, the others holding empty outputs (vtkAFPieces.h); an exception in one (an
  /// allocation that fails, say) becomes an error and empty outputs (afvtk::GuardRequest).
  vtkTypeBool ProcessRequest(vtkInformation* request, vtkInformationVector** inputs,
                             vtkInformationVector* outputs) override;
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum FusionType
  {
    BLEND = 0,
    COLOUR_CHANNELS = 1,
    VESSELS_IN_COLOUR = 2
  };
  enum StereoType
  {
    NO_STEREO = 0,
    SIDE_BY_SIDE = 1,
    CROSS_EYED = 2,
    ANAGLYPH = 3
  };

  /// Empty one input port, for ParaView's clean commands (RemoveAllInputs would empty both).
  void RemoveAllAngiograms() { this->RemoveAllInputConnections(0); }
  void RemoveAllRenderings() { this->RemoveAllInputConnections(1); }
  void AddRenderingConnection(vtkAlgorithmOutput* output) { this->AddInputConnection(1, output); }

  ///@{
  /// How each view is fused (default Blend).
  vtkSetClampMacro(FusionMode, int, BLEND, VESSELS_IN_COLOUR);
  vtkGetMacro(FusionMode, int);
  ///@}

  ///@{
  /// How two views are put together (default None: one view).
  vtkSetClampMacro(StereoMode, int, NO_STEREO, ANAGLYPH);
  vtkGetMacro(StereoMode, int);
  ///@}

  ///@{
  /// Weight of the rendering in Blend, 0..1 (default 1: the rendering over the angiogram).
  vtkSetClampMacro(RenderingWeight, double, 0.0, 1.0);
  vtkGetMacro(RenderingWeight, double);
  ///@}

  ///@{
  /// The angiogram's grey window (level, width); width 0 (default) spans its 1st to 99th
  /// percentile. InvertAngiogram shows high values dark (a radiograph's look for line integrals).
  vtkSetVector2Macro(AngiogramWindow, double);
  vtkGetVector2Macro(AngiogramWindow, double);
  vtkSetMacro(InvertAngiogram, bool);
  vtkGetMacro(InvertAngiogram, bool);
  ///@}

  ///@{
  /// The arrays of the angiogram: its image (default "Unsubtracted") and its subtracted vessels
  /// (default "Subtracted").
  vtkSetStdStringFromCharMacro(AngiogramArray);
  vtkGetCharFromStdStringMacro(AngiogramArray);
  vtkSetStdStringFromCharMacro(VesselArray);
  vtkGetCharFromStdStringMacro(VesselArray);
  ///@}

  ///@{
  /// Colour of the vessels in Vessels In Colour (default red).
  vtkSetVector3Macro(VesselColour, double);
  vtkGetVector3Macro(VesselColour, double);
  ///@}

protected:
  vtkAFAngiogramFusion();
  ~vtkAFAngiogramFusion() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int FusionMode = BLEND;
  int StereoMode = NO_STEREO;
  double RenderingWeight = 1.0;
  double AngiogramWindow[2] = { 0.0, 0.0 };
  bool InvertAngiogram = false;
  std::string AngiogramArray = "Unsubtracted";
  std::string VesselArray = "Subtracted";
  double VesselColour[3] = { 1.0, 0.15, 0.1 };

private:
  vtkAFAngiogramFusion(const vtkAFAngiogramFusion&) = delete;
  void operator=(const vtkAFAngiogramFusion&) = delete;
};

#endif
