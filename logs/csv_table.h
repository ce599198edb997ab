// Reading the CSV files of a run folder (docs/outputs.md) by column name, with errors that name
// the file and line, for the one reader of a run folder (logs/run_folder.h), which `turnlab
// score` and `turnlab render` share.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "common/error.h"

namespace turnlab::logs {

/// A run folder that cannot be read back. what() is "FILE:LINE: what was expected" (":LINE"
/// left out when the problem is not on one line, e.g. a missing file).
class RunFolderError : public InputError {
 public:
  using InputError::InputError;
};

/// The whole text of a run-folder file; throws RunFolderError naming it when it cannot be read.
std::string ReadRunFile(const std::filesystem::path& p);

/// A CSV file with a header row, fields addressed by column name (so columns can be added
/// without breaking readers). Every problem throws RunFolderError "FILE:LINE: what".
class CsvTable {
 public:
  /// Reads and splits `path`; throws for an unreadable or empty file or a row whose number of
  /// fields differs from the header's.
  explicit CsvTable(const std::filesystem::path& path);
  /// As CsvTable(path) for the text of a file; `source_name` stands for the file in messages.
  CsvTable(std::string text, std::string source_name);

  std::size_t rows() const { return rows_.size(); }
  /// Index of column `name`; throws naming the header line when it is missing.
  std::size_t Column(std::string_view name) const;
  /// The field as a finite number / an integer / 0 or 1; throws naming file, line and column.
  double Number(std::size_t row, std::size_t col) const;
  int Integer(std::size_t row, std::size_t col) const;
  bool Flag(std::size_t row, std::size_t col) const;
  std::string Text(std::size_t row, std::size_t col) const { return std::string(rows_[row][col]); }
  /// 1-based line of a row in the file.
  int Line(std::size_t row) const { return lines_[row]; }
  /// Throws unless the rows' values in `col` never decrease (times).
  void RequireSorted(std::size_t col) const;
  [[noreturn]] void Fail(int line, const std::string& what) const;

 private:
  std::string path_;
  std::string text_;
  std::vector<std::string_view> header_;
  std::vector<std::vector<std::string_view>> rows_;
  std::vector<int> lines_;
};

}  // namespace turnlab::logs
