#include "common/yaml_text.h"

namespace turnlab {
namespace {

// "---" or "..." at column 0, alone or followed by a space or tab
bool IsMarker(std::string_view line, std::string_view marker) {
  return line.substr(0, 3) == marker && (line.size() == 3 || line[3] == ' ' || line[3] == '\t');
}

// a line that is blank or only a comment
bool IsBlank(std::string_view line) {
  for (const char c : line) {
    if (c == '#') return true;
    if (c != ' ' && c != '\t' && c != '\r') return false;
  }
  return true;
}

}  // namespace

int SecondDocumentLine(std::string_view text) {
  bool content = false;  // the current document has content
  bool ended = false;    // a "..." closed it
  int marker = 0;        // the line of a "---" that opened a second document
  int line_no = 0;
  for (std::size_t pos = 0; pos <= text.size();) {
    const std::size_t end = text.find('\n', pos);
    const std::string_view line =
        text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
    ++line_no;
    const bool inline_content = line.size() > 4 && !IsBlank(line.substr(4));  // "--- value"
    if (IsMarker(line, "---")) {
      if (content || ended) {
        if (inline_content) return line_no;
        marker = line_no;
      }
      content = content || inline_content;
    } else if (IsMarker(line, "...")) {
      ended = content;
    } else if (!IsBlank(line) && line.front() != '%') {
      if (ended || marker > 0) return line_no;  // the second document's first content
      content = true;
    }
    if (end == std::string_view::npos) break;
    pos = end + 1;
  }
  return marker;  // "---" after content with nothing after it: an empty second document
}

}  // namespace turnlab
