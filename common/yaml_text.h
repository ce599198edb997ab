// What the loaders need to know about YAML text before a parser sees it.
#pragma once

#include <string_view>

namespace turnlab {

/// The 1-based line where a second YAML document starts in `text` (a "---" marker line after
/// content, or content after a "..." end marker), 0 when the text holds at most one document.
/// The loaders parse one document with YAML::Load and reject a second one with this: yaml-cpp
/// 0.7's LoadAll never returns on some invalid input (a file holding only ",").
int SecondDocumentLine(std::string_view text);

}  // namespace turnlab
