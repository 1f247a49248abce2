#pragma once
// Asks for the cache line that holds p, without waiting for it.

namespace riser {

// Through asm volatile and not __builtin_prefetch: GCC counts a function whose only
// effects are prefetches as pure, and drops the calls whose result nobody uses, that is,
// all of them.
inline void prefetch(const void* p) {
#if defined(__x86_64__)
  asm volatile("prefetcht0 %0" : : "m"(*static_cast<const char*>(p)));
#else
  __builtin_prefetch(p);
#endif
}

}  // namespace riser
