// Files compiled into the binary by turnlab_embed_files (top-level CMakeLists.txt): each module
// includes its generated list of {stem, text} entries into an array of EmbeddedFile.
#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace turnlab {

struct EmbeddedFile {
  std::string_view name;  // the asset file's stem ("default", "leading", "study_figures")
  std::string_view text;  // its whole content
};

/// The text of the entry `name` of `files`, or nullopt when there is none.
inline std::optional<std::string_view> FindEmbedded(std::span<const EmbeddedFile> files,
                                                    std::string_view name) {
  for (const EmbeddedFile& f : files) {
    if (f.name == name) return f.text;
  }
  return std::nullopt;
}

}  // namespace turnlab
