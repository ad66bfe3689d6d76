#include "afText.h"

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
} // namespace af
