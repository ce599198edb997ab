// PNG files of rendered images (libpng).
#pragma once

#include <filesystem>

#include "render/image.h"

namespace turnlab::render {

/// Writes `image` as an 8-bit RGBA PNG at `path`, atomically (a temporary file beside it, then
/// a rename), creating missing parent folders. `compression_level` is zlib's 0..9 (3 is about
/// 21 ms for 1280x720 here). Throws std::invalid_argument for an empty or inconsistent image or
/// a level outside 0..9, std::runtime_error naming the path when the file cannot be written.
void WritePng(const std::filesystem::path& path, const Image& image, int compression_level = 3);

/// Reads a PNG file (any bit depth / colour type, converted to 8-bit RGBA).
/// Throws std::runtime_error naming the path when it cannot be read or decoded.
Image ReadPng(const std::filesystem::path& path);

}  // namespace turnlab::render
