/**
 * @class vtkAFOverCompositeRepresentation
 * @brief "Over Composite": a Perspective Pyramid shown in the render view as its over-operator
 * composite, laid in the angiogram's pixel plane so that it registers with the angiogram.
 *
 * A volume representation (ParaView's UniformGridVolumeRepresentation properties: colour array,
 * colour map, opacity map, unit distance, lighting) whose rendering is Over Projection's: the
 * pyramid composited along its depth axis with premultiplied "over", in one of the modes
 * Additive, Opacity Only, Colour Opacity, Gradient or Shaded. The image is drawn as a textured
 * rectangle over the pyramid's pixels in the plane z = ImageOffset (pixel units; the angiogram, a
 * 2D image of the same pixels, lies at z = 0), with straight alpha, so the angiogram shows
 * through where the rendering is transparent.
 *
 * The composite is recomputed at render time when the data, the transfer functions, the lighting
 * or the mode change; the pyramid upstream is never warped again for that.
 *
 * Any other volume (frame or physical mm) is composited in the view's own camera: at render time
 * the camera and the viewport give a projection matrix (K from the view angle, the window centre
 * and the viewport's size; R, t from the view transform), the volume is warped into that camera's
 * pyramid (Perspective Pyramid, linear) and composited, and the image is drawn on a rectangle at
 * the pyramid's near depth that projects exactly onto the viewport's pixels. The warp is redone
 * only when the camera, the viewport or the data change. Where nothing needs a materialised pyramid
 * (the linear kernel, no antialiasing acting, Colour Opacity, Opacity Only or Additive without
 * pre-integration) the camera's pyramid rays are marched through the volume instead (the fused
 * path, vtkAFMarchedView.h): the same image, with empty bricks, the air around the volume and the
 * rays behind opaque material skipped. Interactive renders (ParaView's, while the camera is being
 * dragged) take the finest pixel step that, with slices up to twice as far apart, meets
 * InteractiveFrameBudget; still renders are full quality.
 *
 * The camera may stand beside or inside the volume: the part in front of the view's near
 * clipping plane is composited (afNearClip.h), and a volume behind the camera or out of the view
 * draws nothing. The colour array is the array composited; with none (Solid Color) or one that is
 * not a point array, the active point scalars are, with grey and opacity ramps over their range
 * and a warning that says so once.
 *
 * @warning The view must use a perspective camera for ordinary volumes (parallel projection gets a
 * message). Compositing runs on the render process on the delivered data.
 * @sa vtkAFOverProjection, vtkAFPerspectivePyramid
 */
#ifndef vtkAFOverCompositeRepresentation_h
#define vtkAFOverCompositeRepresentation_h

#include "AngioFusionOverCompositeModule.h"

#include <vtkImageVolumeRepresentation.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>
#include <vtkWeakPointer.h>

#include <vtkColorTransferFunction.h>
#include <vtkPiecewiseFunction.h>

#include <array>
#include <functional>
#include <memory>
#include <string>

class vtkActor;
class vtkAFOverProjection;
class vtkCamera;
class vtkDataArray;
class vtkDataObject;
class vtkAFPerspectivePyramid;
class vtkPVRenderView;
class vtkTable;
class vtkImageData;
class vtkPlaneSource;
class vtkPolyDataMapper;
class vtkTexture;
namespace af
{
struct CompositeParams;
struct FrameBudget;
struct FrameSampling;
}
namespace afvtk
{
class MarchedView;
class SharedMarch;
}

class ANGIOFUSIONOVERCOMPOSITE_EXPORT vtkAFOverCompositeRepresentation
  : public vtkImageVolumeRepresentation
{
public:
  static vtkAFOverCompositeRepresentation* New();
  vtkTypeMacro(vtkAFOverCompositeRepresentation, vtkImageVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  int ProcessViewRequest(vtkInformationRequestKey* request, vtkInformation* inInfo,
                         vtkInformation* outInfo) override;
  void SetVisibility(bool visible) override;

  ///@{
  /// Compositing mode, as Over Projection's (default 2, Colour Opacity).
  void SetCompositeMode(int mode);
  int GetCompositeMode() const { return this->CompositeMode; }
  ///@}

  ///@{
  /// z of the drawn rendering in pixel units (default 0.5: just in front of an angiogram at z = 0
  /// seen from +z).
  void SetImageOffset(double z);
  double GetImageOffset() const { return this->ImageOffset; }
  ///@}

  ///@{
  /// Pre-integrated classification, as Over Projection's (default off).
  void SetPreintegrated(bool on);
  bool GetPreintegrated() const { return this->Preintegrated; }
  ///@}

  ///@{
  /// For a volume composited in the view's own camera: view pixels per ray of its pyramid, as
  /// Perspective Pyramid's PixelStep (default 1; 0 automatic). 2 or 3 keeps interaction fluid on a
  /// large view; a Perspective Pyramid input keeps its own step.
  void SetPixelStep(int step);
  int GetPixelStep() const { return this->PixelStep; }
  ///@}

  ///@{
  /// For a volume composited in the view's own camera: its pyramid's antialiasing, as Perspective
  /// Pyramid's (0 off, the default, 1 Gaussian, 2 supersampled); a Perspective Pyramid input
  /// keeps its own. Off because a render view frames a volume at about a view pixel per voxel or
  /// finer, where antialiasing changes the picture little at several times the time (and only Off
  /// takes the fused path). Additive never antialiases: for a line integral the low-pass only
  /// blurs (Benchmarks.md).
  void SetAntialiasing(int mode);
  int GetAntialiasing() const { return this->Antialiasing; }
  ///@}

  ///@{
  /// For a volume composited in the view's own camera: where it ends, as Perspective Pyramid's
  /// VolumeEdges (0 at its voxels' outer faces, 1 at its outermost sample centres). 1 by default:
  /// ParaView's own volume mappers and the data's bounds end there, so a volume cut through its
  /// subject shows its cut where ParaView draws it; a Perspective Pyramid input keeps its own.
  void SetVolumeEdges(int edges);
  int GetVolumeEdges() const { return this->VolumeEdges; }
  ///@}

  ///@{
  /// For a volume composited in the view's own camera: the time an interactive render may take,
  /// in ms, ParaView's drawing of the frame included (default 50). An interactive render (the
  /// view's window asking for one frame a second or more, as ParaView's interaction does) then
  /// uses the pixel step the last fused frame's cost and the last drawing's time say fits, at
  /// least CompositePixelStep; 0 renders interactive frames at full quality. Still renders are
  /// always full quality.
  void SetInteractiveFrameBudget(double ms);
  double GetInteractiveFrameBudget() const { return this->InteractiveFrameBudget; }
  ///@}

  /// The composite last drawn (premultiplied RGBA over the pyramid's pixels), for tests.
  vtkImageData* GetComposite();

  /// How the last free-camera view was made: 1 by ray marching (the fused path), 0 by warping
  /// the pyramid, -1 none yet; the pixel step it used, and its slice spacing over the volume's
  /// smallest spacing (1 for a still render; for tests and benchmarks).
  int GetLastRenderPath() const { return this->LastPath; }
  int GetLastPixelStep() const { return this->LastPixelStep; }
  double GetLastSliceFactor() const { return this->LastSliceFactor; }

  /// The last fused march of a parallel run (N MPI ranks, each marching a depth segment of every
  /// ray, vtkAFSharedMarch.h): how many ranks shared it (0 when none was shared), the samples
  /// they interpolated in all, and this rank's own (for tests and benchmarks).
  int GetLastMarchRanks() const;
  double GetLastMarchSamples() const;
  double GetLastLocalMarchSamples() const;

protected:
  vtkAFOverCompositeRepresentation();
  ~vtkAFOverCompositeRepresentation() override;

  bool AddToView(vtkView* view) override;
  bool RemoveFromView(vtkView* view) override;

private:
  /// The antialiasing the pyramid gets: Antialiasing, but off for Additive.
  int PyramidAntialiasing() const;
  /// Additive integrates the scalar above the colour map's lowest value (0 when the map's range
  /// is not finite): a CT's radiograph integrates HU + 1000 where its map starts at -1000, where
  /// the plain sum of mostly negative HU would show black.
  double AdditiveOffset();
  vtkAFOverCompositeRepresentation(const vtkAFOverCompositeRepresentation&) = delete;
  void operator=(const vtkAFOverCompositeRepresentation&) = delete;

  /// Composite the delivered pyramid when it or a rendering parameter changed.
  void UpdateComposite(vtkImageData* pyramid);
  /// Place the drawn composite over the pixels' plane z = 0, ImageOffset in front of it as
  /// `camera` looks at it (from -z in the Angiogram View, where the first stored row is at the
  /// top; from +z in a plain render view).
  void PlaceComposite(vtkCamera* camera);
  /// Warp an ordinary volume into the view camera's pyramid when the camera, the viewport or the
  /// data changed, composite it and place the rectangle at its near depth.
  void UpdateFreeCamera(vtkImageData* volume, vtkPVRenderView* view, bool interactive);
  /// The pixel step and slice factor of this frame: the still settings, or for an interactive
  /// frame (`coarse`) what the frame budget affords, the budget's pressure corrected by the last
  /// interactive frame's time.
  af::FrameSampling ChooseSampling(vtkPVRenderView* view, bool coarse);
  /// Warp the whole volume (Input) into the view camera P's pyramid (row-major, W x H pixels,
  /// PixelStep `step`), composite it and place the rectangle at its near depth.
  void WarpAndComposite(const double P[12], int W, int H, int step);
  /// Place the composite's pixel rectangle at depth nearDepth (mm) of the view camera P.
  void PlaceCompositeInView(const double P[12], double nearDepth);
  /// At the start of each render of the view's renderer, when its camera is the one being drawn
  /// (a pvserver or an MPI rank receives the client's camera only then): the free-camera view of
  /// the volume that the last render request delivered.
  void RenderStarted(vtkObject*, unsigned long, void*);
  /// The fused path for the view camera P (row-major) and the part of the volume beyond
  /// nearDepth (mm), sampled as `sampling` says; false when its settings need the pyramid.
  bool MarchFreeCamera(vtkImageData* volume, const double P[12], int width, int height,
                       const af::FrameSampling& sampling, double nearDepth, bool interactive);
  /// The depth (mm) from which the view's camera sees the volume: just beyond its near clipping
  /// plane.
  static double NearDepthOf(vtkCamera* camera, vtkImageData* volume);
  /// The fused path's compositing: the mode, the volume property's lighting and the maps' table;
  /// "" or what to fix.
  std::string ViewCompositing(af::CompositeParams& p);
  /// Draw the marched view: its rays one texel each (`asRays`, an interactive frame at a pixel
  /// step, interpolated by the texture) or every pixel's value, at the pyramid's near depth of the
  /// view camera P.
  void DrawMarchedView(const double P[12], int components, bool asRays);
  /// The delivered data with the array to composite as its active scalars: the colour array, or
  /// with none (Solid Color) or one that is not a point array, the active point scalars with grey
  /// and opacity ramps over their range (a warning says so, once). Null, with an error once, when
  /// the data has no point array.
  vtkImageData* ChooseScalars(vtkImageData* data);
  /// The grey and opacity ramps over the finite range of `scalars` (the default maps).
  void SetDefaultRamps(vtkDataArray* scalars);
  /// Run one compositing step with no exception let through to ParaView (whose session it would
  /// end): an allocation that failed, or any other exception, becomes an error and nothing is
  /// drawn.
  void Guarded(const std::function<void()>& step);
  /// Print a warning (or error) once: nothing while the notice stays the same.
  void Notify(const std::string& notice, bool error);
  /// The colour and opacity maps the composite uses: the view's, or the ramps ChooseScalars made.
  vtkColorTransferFunction* Colours();
  vtkPiecewiseFunction* Opacity();
  /// When the maps last changed beyond the volume property's own time (a new default ramp, a
  /// switch between the view's maps and the ramps).
  vtkMTimeType MapsTime() const;
  /// Composite a pyramid with this representation's maps, lighting and mode into the texels;
  /// volume (its source, when at hand) gives the Shaded mode its gradients.
  bool Composite(vtkImageData* pyramid, vtkImageData* volume = nullptr);
  /// The composite as straight-alpha texels; false when there is none.
  bool UpdateTexels();
  /// Straight-alpha texels of a w x h image of premultiplied RGBA (or grey) floats.
  void WriteTexels(const float* rendering, int components, int w, int h);
  /// The drawn rectangle at depth z of the view camera P (row-major) between the pixel edges
  /// (u left, right, v top, bottom).
  void PlaceInView(const double P[12], double z, const double edges[4]);
  /// The edges of a pixel extent (first and last column, first and last row): half a pixel
  /// beyond the outer pixels' centres.
  static std::array<double, 4> PixelEdges(const int extent[4]);

  int CompositeMode = 2;
  double ImageOffset = 0.5;
  bool Preintegrated = false;
  int PixelStep = 1;
  int Antialiasing = 0;
  int VolumeEdges = 1; // vtkAFPerspectivePyramid::OUTER_SAMPLE_CENTRES
  double InteractiveFrameBudget = 50.0;
  bool Visible = true;
  int LastPath = -1;
  int LastPixelStep = 0;
  double LastSliceFactor = 1.0;
  /// A still render takes CompositePixelStep and the volume's spacing, an interactive one (within
  /// the frame budget) what this model says (afFrameBudget.h).
  std::unique_ptr<af::FrameBudget> Budget;
  /// A parallel run's ranks share the fused march (none of this with one process).
  std::unique_ptr<afvtk::SharedMarch> Shared;
  bool LastFrameInteractive = false;
  /// When the last interactive frame began (steady clock, seconds): back to back, the time
  /// between two interactive frames is the whole frame as the user waits for it.
  double LastInteractiveStart = -1.0;
  vtkNew<vtkAFOverProjection> Compositor;
  vtkNew<vtkImageData> Input;  // the delivered pyramid, shallow-copied
  vtkNew<vtkImageData> Texels; // straight-alpha RGBA bytes of the composite
  vtkNew<vtkPlaneSource> Plane;
  vtkNew<vtkPolyDataMapper> PlaneMapper;
  vtkNew<vtkTexture> Texture;
  vtkNew<vtkActor> ImageActor;
  vtkMTimeType CompositeTime = 0;
  bool CompositeDrawn = false; ///< a pyramid's composite is held, to place at each render
  vtkNew<vtkAFPerspectivePyramid> Warp;
  vtkNew<vtkTable> ViewCamera;
  double WarpedCamera[16] = { 0 }; // P (12), the volume's MTime, the pixel step, interactive, near
  vtkNew<vtkImageData> CutPyramid;  // a pyramid cut by the near plane, when its settings need it
  // The delivered data as composited (ChooseScalars), and what it was made from.
  vtkNew<vtkImageData> Shown;
  vtkDataObject* ShownFrom = nullptr;
  vtkMTimeType ShownTime = 0;
  vtkDataArray* ShownScalars = nullptr;
  bool DefaultMaps = false;
  vtkTimeStamp ChoiceTime;
  vtkNew<vtkColorTransferFunction> DefaultColours;
  vtkNew<vtkPiecewiseFunction> DefaultOpacity;
  vtkTimeStamp DefaultRampsTime; // when the ramps were last set (from the data's range)
  std::string Notice; // the last warning or error ChooseScalars gave
  std::unique_ptr<afvtk::MarchedView> Marched;
  vtkSmartPointer<vtkImageData> FreeCameraPiece;  // this rank's volume to draw; null: none
  vtkSmartPointer<vtkImageData> FreeCameraVolume; // what RenderStarted draws (the piece, or the
                                                  // pieces gathered); null: nothing
  vtkWeakPointer<vtkPVRenderView> FreeCameraView;
  bool FreeCameraInteractive = false;
  unsigned long RenderObserver = 0;
  vtkNew<vtkImageData> MarchedComposite; // the fused path's image, for GetComposite
};

#endif
