#include "vtkAFRenderingCamera.h"

#include "vtkAFCommon.h"

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkTable.h>

#include <cmath>

namespace afvtk
{
std::string ReadRenderingCamera(vtkDataObject* camera, af::Mat34& P, int size[2])
{
  if (!camera)
  {
    return "no camera is connected; connect the view's Angiogram Camera (or an angiogram carrying "
           "its ProjectionMatrix) to the Camera input";
  }
  const std::string problem = ReadProjectionMatrix(camera, P);
  if (!problem.empty())
  {
    return "the Camera input " + problem;
  }
  if (auto* image = vtkImageData::SafeDownCast(camera))
  {
    int dims[3];
    image->GetDimensions(dims);
    size[0] = dims[0];
    size[1] = dims[1];
    return "";
  }
  vtkDataArray* imageSize = nullptr;
  if (auto* table = vtkTable::SafeDownCast(camera))
  {
    imageSize = vtkArrayDownCast<vtkDataArray>(table->GetColumnByName("ImageSize"));
  }
  if (!imageSize)
  {
    imageSize = camera->GetFieldData()->GetArray("ImageSize");
  }
  if (imageSize && imageSize->GetNumberOfComponents() * imageSize->GetNumberOfTuples() >= 2)
  {
    const int c = imageSize->GetNumberOfComponents();
    size[0] = static_cast<int>(imageSize->GetComponent(0, 0));
    size[1] = static_cast<int>(c >= 2 ? imageSize->GetComponent(0, 1) : imageSize->GetComponent(1, 0));
  }
  return "";
}
std::string ReadPyramidGeometry(vtkImageData* pyramid, af::PyramidGeometry& geometry, int size[2])
{
  geometry = af::PyramidGeometry();
  if (!pyramid || pyramid->GetNumberOfPoints() == 0)
  {
    return "the input holds no pyramid; connect a Perspective Pyramid output";
  }
  af::Mat34 P;
  vtkDataArray* depths = pyramid->GetFieldData()->GetArray("PyramidDepths");
  if (!ReadProjectionMatrix(pyramid, P).empty() || !depths)
  {
    return "the input has no pyramid camera (field data ProjectionMatrix and PyramidDepths); "
           "connect a Perspective Pyramid output";
  }
  int extent[6];
  pyramid->GetExtent(extent);
  const vtkIdType slices = extent[5] - extent[4] + 1;
  if (depths->GetNumberOfTuples() != slices || slices < 2)
  {
    return "the input's PyramidDepths does not match its slices; connect the Perspective "
           "Pyramid output unchanged";
  }
  // A coarser pyramid (PixelStep s) is the pyramid of the camera whose pixel u' is u / s.
  vtkDataArray* step = pyramid->GetFieldData()->GetArray("PixelStep");
  const double s = step && step->GetNumberOfTuples() > 0 ? step->GetComponent(0, 0) : 1.0;
  if (!(s >= 1 && s <= 64 && s == std::floor(s)))
  {
    return "the input's PixelStep is not a whole number of pixels from 1 to 64; connect the "
           "Perspective Pyramid output unchanged";
  }
  geometry.PixelStep = static_cast<int>(s);
  geometry.P = P;
  geometry.P.topRows<2>() /= s;
  geometry.I0 = extent[0];
  geometry.I1 = extent[1];
  geometry.J0 = extent[2];
  geometry.J1 = extent[3];
  geometry.Slices = static_cast<int>(slices);
  geometry.FarDepth = depths->GetComponent(0, 0);
  geometry.NearDepth = depths->GetComponent(slices - 1, 0);
  if (!(geometry.NearDepth > 0) || !(geometry.FarDepth > geometry.NearDepth))
  {
    return "the input's PyramidDepths are not positive and decreasing; connect the Perspective "
           "Pyramid output unchanged";
  }
  size[0] = geometry.PixelStep * extent[1] + 1;
  size[1] = geometry.PixelStep * extent[3] + 1;
  vtkDataArray* imageSize = pyramid->GetFieldData()->GetArray("ImageSize");
  if (imageSize && imageSize->GetNumberOfComponents() * imageSize->GetNumberOfTuples() >= 2)
  {
    size[0] = static_cast<int>(imageSize->GetComponent(0, 0));
    size[1] = static_cast<int>(imageSize->GetNumberOfComponents() >= 2 ? imageSize->GetComponent(0, 1)
                                                                       : imageSize->GetComponent(1, 0));
  }
  return "";
}
} // namespace afvtk
