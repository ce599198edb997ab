// libFuzzer target: the CSV reader of run folders (logs/csv_table.h), every field read as a
// number, an integer and a flag. Any text gives values or a RunFolderError (exit 2).
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/error.h"
#include "logs/csv_table.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const turnlab::logs::CsvTable csv(std::string(reinterpret_cast<const char*>(data), size),
                                      "fuzz.csv");
    (void)csv.Column("t");
    for (std::size_t r = 0; r < csv.rows(); ++r) {
      for (const char* column : {"t", "x", "track_id"}) {
        try {
          const std::size_t c = csv.Column(column);
          (void)csv.Number(r, c);
          (void)csv.Integer(r, c);
          (void)csv.Flag(r, c);
        } catch (const turnlab::logs::RunFolderError&) {
        }
      }
    }
  } catch (const turnlab::logs::RunFolderError&) {
  }
  return 0;
}
