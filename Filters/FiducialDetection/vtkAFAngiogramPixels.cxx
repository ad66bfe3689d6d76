#include "vtkAFAngiogramPixels.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>

#include <sstream>

namespace afvtk
{
std::string ReadAngiogramPixels(vtkImageData* image, vtkDataArray* chosen, const char* fallback,
                                std::vector<float>& pixels, int& width, int& height)
{
  if (!image || image->GetNumberOfPoints() == 0)
  {
    return "the input has no image; connect an angiogram (vtkImageData, 2D)";
  }
  int dims[3];
  image->GetDimensions(dims);
  if (dims[2] != 1 || dims[0] < 2 || dims[1] < 2)
  {
    std::ostringstream msg;
    msg << "the input is " << dims[0] << " x " << dims[1] << " x " << dims[2]
        << " samples; connect a 2D angiogram (one slice)";
    return msg.str();
  }
  vtkDataArray* scalars = chosen;
  if (!scalars)
  {
    scalars = image->GetPointData()->GetArray(fallback);
  }
  if (!scalars)
  {
    scalars = image->GetPointData()->GetScalars();
  }
  if (!scalars)
  {
    return "the image has no point array to search; choose the angiogram's intensity array";
  }
  if (scalars->GetNumberOfComponents() != 1 ||
      scalars->GetNumberOfTuples() != image->GetNumberOfPoints())
  {
    std::ostringstream msg;
    msg << "array \"" << (scalars->GetName() ? scalars->GetName() : "") << "\" has "
        << scalars->GetNumberOfComponents()
        << " components; choose a one-component point array of the image";
    return msg.str();
  }
  width = dims[0];
  height = dims[1];
  pixels.resize(static_cast<std::size_t>(width) * height);
  for (vtkIdType i = 0; i < static_cast<vtkIdType>(pixels.size()); ++i)
  {
    pixels[i] = static_cast<float>(scalars->GetComponent(i, 0));
  }
  return "";
}
} // namespace afvtk
