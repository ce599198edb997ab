// Writing output files so that a reader never sees a half-written file.
#pragma once

#include <filesystem>
#include <string_view>

namespace turnlab {

/// Writes `content` to `path` atomically: to a temporary file beside it, flushed, then renamed
/// over `path`. Creates missing parent folders. Throws std::runtime_error naming the path on
/// failure; `path` then keeps whatever it held before.
void WriteFileAtomic(const std::filesystem::path& path, std::string_view content);

}  // namespace turnlab
