#pragma once
// Subnormal floats flushed to zero while DSGD's networks run.
#include <cstdint>

namespace graspbench::dsgd {

/// While alive, the calling thread and libtorch's intra-op threads treat subnormal floats as zero (x86's
/// FTZ and DAZ bits); the calling thread's previous mode comes back on destruction, because the same thread
/// steps the physics afterwards. Why: trained weights and activations near zero are subnormal, and x86
/// handles each operation on one in microcode. The shipped model's 640×480 frame took 133 ms with them and
/// 61 ms without (docs/results/2026-12-14-dsgd-inference-cost.md). Values this small (< 1.2e-38) change no output that matters.
/// On CPUs other than x86 it does nothing.
class FlushDenormalsScope {
 public:
  FlushDenormalsScope();
  ~FlushDenormalsScope();
  FlushDenormalsScope(const FlushDenormalsScope&) = delete;
  FlushDenormalsScope& operator=(const FlushDenormalsScope&) = delete;

 private:
  std::uint32_t saved_ = 0;
};

}  // namespace graspbench::dsgd
