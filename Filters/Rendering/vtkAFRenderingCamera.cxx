#include "vtkAFRenderingCamera.h"

#include "afFieldNames.h"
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
    imageSize = vtkArrayDownCast<vtkDataArray>(table->GetColumnByName(af::field::ImageSize));
  }
  if (!imageSize)
  {
    imageSize = camera->GetFieldData()->GetArray(af::field::ImageSize);
  }
  if (imageSize && imageSize->GetNumberOfComponents() * imageSize->GetNumberOfTuples() >= 2)
  {
    const int c = imageSize->GetNumberOfComponents();
    size[0] = static_cast<int>(imageSize->GetComponent(0, 0));
    size[1] = static_cast<int>(c >= 2 ? imageSize->GetComponent(0, 1) : imageSize->GetComponent(1, 0));
  }
  return "";
}
} // namespace afvtk
