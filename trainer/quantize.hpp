#pragma once
// int8 weights for export (`tdgr export --int8`): per-output-row symmetric quantisation,
// W[r][c] ~ q[r][c] * scale[r] with scale[r] = max_c |W[r][c]| / 127 and q rounded to nearest (half away
// from zero) in -127 .. 127. The runtime (tdgr/mlp.hpp) multiplies q by its int8-quantised input in exact
// int32 sums. A quarter of float32's bytes, plus one float a row.
#include <cstdint>
#include <vector>

namespace tdgr {

struct QuantizedRows {
  std::vector<std::int8_t> q;  // rows x cols, row-major
  std::vector<float> scale;    // rows; 0 for a row of zeros (its q are 0)
};

QuantizedRows quantize_rows_symmetric(const float* weight, int rows, int cols);

}  // namespace tdgr
