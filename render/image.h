// An RGBA8 image in memory, row 0 at the top.
#pragma once

#include <cstdint>
#include <vector>

namespace turnlab::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4 bytes, row-major, row 0 at the top

  /// Pointer to the 4 bytes of pixel (x, y); x to the right, y down. Precondition: in range.
  const std::uint8_t* At(int x, int y) const {
    return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4;
  }
  bool operator==(const Image&) const = default;
};

}  // namespace turnlab::render
