#include "afText.h"

#include <fstream>
#include <iterator>
#include <sstream>

namespace af
{
std::string Fixed(double value, int digits)
{
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << value;
  return s.str();
}

bool ReadFileBytes(const std::string& path, std::vector<unsigned char>& bytes, std::string& error)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    error = "cannot open '" + path + "'";
    return false;
  }
  bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return true;
}
} // namespace af
