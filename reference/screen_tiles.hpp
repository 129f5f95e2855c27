#pragma once
// The image cut into rectangular tiles, the unit of parallel work of the CPU tracers: big enough
// to amortise task overhead and keep neighbouring rays together, small enough to balance load
// (1024x768 in 16x16 tiles is 3072 tasks).
#include <algorithm>

namespace oqbench {

struct ScreenTile {
  int x0, y0, x1, y1;  // pixels x0..x1-1, y0..y1-1
};

class ScreenTiles {
 public:
  static constexpr int kSize = 16;  // a multiple of every packet shape (2x2, 4x2, 4x4)

  ScreenTiles(int width, int height) : width_(width), height_(height) {
    cols_ = (std::max(width, 0) + kSize - 1) / kSize;
    rows_ = (std::max(height, 0) + kSize - 1) / kSize;
  }
  int count() const { return cols_ * rows_; }
  ScreenTile operator[](int i) const {
    const int x0 = (i % cols_) * kSize, y0 = (i / cols_) * kSize;
    return {x0, y0, std::min(x0 + kSize, width_), std::min(y0 + kSize, height_)};
  }

 private:
  int width_, height_, cols_, rows_;
};

}  // namespace oqbench
