// The link map check's negative control (scripts/embedded-example.sh): firmware built with
// TDGR_EXAMPLE_DELIBERATE_MALLOC calls malloc once, with the sbrk newlib's malloc needs, so the same
// check must refuse the image.
#include <cstddef>
#include <cstdlib>

extern "C" void* _sbrk(std::ptrdiff_t increment) {
  alignas(8) static unsigned char pool[4096];
  static std::size_t used = 0;
  void* p = pool + used;
  used += static_cast<std::size_t>(increment);
  return p;
}

void* deliberate_allocation() { return std::malloc(16); }
