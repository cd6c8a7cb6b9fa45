#include "dsgd/denormals.hpp"

#include <ATen/Parallel.h>
#include <omp.h>

#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#define GRASPBENCH_HAVE_MXCSR 1
#endif

namespace graspbench::dsgd {

#ifdef GRASPBENCH_HAVE_MXCSR
namespace {
constexpr std::uint32_t kFlushToZero = 0x8000, kDenormalsAreZero = 0x0040;
void setFlush() { _mm_setcsr(_mm_getcsr() | kFlushToZero | kDenormalsAreZero); }
}  // namespace

FlushDenormalsScope::FlushDenormalsScope() : saved_(_mm_getcsr()) {
  // libtorch's intra-op threads are the OpenMP team this thread starts; they run only libtorch's
  // operators, so their mode is left set.
  const int threads = at::get_num_threads();
  if (threads > 1) {
#pragma omp parallel num_threads(threads)
    setFlush();
  }
  setFlush();
}

FlushDenormalsScope::~FlushDenormalsScope() { _mm_setcsr(saved_); }
#else
FlushDenormalsScope::FlushDenormalsScope() = default;
FlushDenormalsScope::~FlushDenormalsScope() = default;
#endif

}  // namespace graspbench::dsgd
