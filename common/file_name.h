// Names that become file or folder names (a scenario's or a study's name under the out folder).
#pragma once

#include <string_view>

namespace turnlab {

/// Whether `name` can stand as one path component under a folder the user named: 1 to 120
/// bytes of valid UTF-8, no '/', '\', control characters, and not "." or "..". So a name can
/// never write outside that folder.
bool IsPlainFileName(std::string_view name);

/// What IsPlainFileName accepts, for messages.
inline constexpr std::string_view kPlainFileNameRule =
    "1 to 120 bytes of UTF-8 without '/', '\\', control characters, and not '.' or '..'";

}  // namespace turnlab
