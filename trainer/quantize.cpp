#include "trainer/quantize.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace tdgr {

QuantizedRows quantize_rows_symmetric(const float* weight, int rows, int cols) {
  QuantizedRows out;
  out.q.assign(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols), 0);
  out.scale.assign(static_cast<std::size_t>(rows), 0.0f);
  for (int r = 0; r < rows; ++r) {
    const float* w = weight + static_cast<std::size_t>(r) * cols;
    float amax = 0.0f;
    for (int c = 0; c < cols; ++c) amax = std::max(amax, std::fabs(w[c]));
    if (!(amax > 0.0f)) continue;
    const float scale = amax / 127.0f;
    out.scale[static_cast<std::size_t>(r)] = scale;
    std::int8_t* q = out.q.data() + static_cast<std::size_t>(r) * cols;
    for (int c = 0; c < cols; ++c) {
      const long v = std::lround(static_cast<double>(w[c]) / static_cast<double>(scale));
      q[c] = static_cast<std::int8_t>(std::clamp(v, -127L, 127L));
    }
  }
  return out;
}

}  // namespace tdgr
