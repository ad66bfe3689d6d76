#include "afAvx2.h"

namespace af
{
bool ProcessorHasAvx2()
{
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  static const bool supported = []
  {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return supported;
#else
  return false;
#endif
}

bool VectorKernelsRead(std::size_t count)
{
  return ProcessorHasAvx2() && count > 0 && static_cast<double>(count) < 2.0e9;
}
} // namespace af
