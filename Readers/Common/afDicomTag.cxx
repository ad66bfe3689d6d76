#include "afDicomTag.h"

#include "afDicomScan.h"

#include <itkMetaDataObject.h>

#include <sstream>

namespace af
{
std::string DicomTag(const itk::MetaDataDictionary& dictionary, const char* key)
{
  std::string value;
  itk::ExposeMetaData<std::string>(dictionary, key, value);
  return TrimDicomText(value);
}

double DicomTagNumber(const itk::MetaDataDictionary& dictionary, const char* key, double fallback)
{
  std::istringstream in(DicomTag(dictionary, key));
  double value = fallback;
  in >> value;
  return in.fail() ? fallback : value;
}
} // namespace af
