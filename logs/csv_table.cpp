#include "logs/csv_table.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>

namespace turnlab::logs {

std::string ReadRunFile(const std::filesystem::path& p) {
  std::error_code ec;
  if (std::filesystem::exists(p, ec) && !std::filesystem::is_regular_file(p, ec)) {
    throw RunFolderError(p.string() + ": not a regular file");  // a FIFO would never end
  }
  std::ifstream f(p, std::ios::binary);
  if (!f) {
    throw RunFolderError(p.string() + ": cannot be read (missing: not a finished run folder?)");
  }
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

CsvTable::CsvTable(const std::filesystem::path& path)
    : CsvTable(ReadRunFile(path), path.string()) {}

CsvTable::CsvTable(std::string text, std::string source_name)
    : path_(std::move(source_name)), text_(std::move(text)) {
  std::size_t pos = 0;
  int line = 0;
  while (pos < text_.size()) {
    std::size_t end = text_.find('\n', pos);
    if (end == std::string::npos) end = text_.size();
    std::string_view l(text_.data() + pos, end - pos);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    ++line;
    pos = end + 1;
    if (l.empty()) continue;
    std::vector<std::string_view> fields;
    for (std::size_t a = 0;;) {
      const std::size_t b = l.find(',', a);
      fields.push_back(l.substr(a, b == std::string_view::npos ? l.size() - a : b - a));
      if (b == std::string_view::npos) break;
      a = b + 1;
    }
    if (header_.empty()) {
      header_ = fields;
      continue;
    }
    if (fields.size() != header_.size()) {
      Fail(line, "expected " + std::to_string(header_.size()) + " fields, got " +
                     std::to_string(fields.size()));
    }
    rows_.push_back(std::move(fields));
    lines_.push_back(line);
  }
  if (header_.empty()) Fail(1, "empty file, expected a header row");
}

std::size_t CsvTable::Column(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i] == name) return i;
  }
  Fail(1, "missing column " + std::string(name));
}

double CsvTable::Number(std::size_t row, std::size_t col) const {
  const std::string_view s = rows_[row][col];
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) {
    Fail(lines_[row], "column " + std::string(header_[col]) + ": \"" + std::string(s) +
                          "\" is not a finite number");
  }
  return v;
}

int CsvTable::Integer(std::size_t row, std::size_t col) const {
  const std::string_view s = rows_[row][col];
  int v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) {
    Fail(lines_[row],
         "column " + std::string(header_[col]) + ": \"" + std::string(s) + "\" is not an integer");
  }
  return v;
}

bool CsvTable::Flag(std::size_t row, std::size_t col) const {
  const int v = Integer(row, col);
  if (v != 0 && v != 1) {
    Fail(lines_[row], "column " + std::string(header_[col]) + ": expected 0 or 1");
  }
  return v == 1;
}

void CsvTable::RequireSorted(std::size_t col) const {
  for (std::size_t r = 1; r < rows_.size(); ++r) {
    if (Number(r, col) < Number(r - 1, col)) {
      Fail(lines_[r], "column " + std::string(header_[col]) + " goes back in time");
    }
  }
}

void CsvTable::Fail(int line, const std::string& what) const {
  throw RunFolderError(path_ + ":" + std::to_string(line) + ": " + what);
}

}  // namespace turnlab::logs
