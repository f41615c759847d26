// Fuzz target: the evaluation's cells file (romrl/eval/cells_csv.hpp, readCellsCsv and
// parseCellsCsvRow).
// Promises checked: any file reads without a throw; goodBytes ends a complete line; every
// cell read writes back (cellsCsvRow) to a row that parses again to the same key and
// counts; the whole file rewritten (writeCellsCsv) reads back to the same cells.
#include <cstdint>
#include <string>

#include "fuzz_common.hpp"
#include "romrl/eval/cells_csv.hpp"

using namespace romrl::eval;
namespace fuzz = romrl::fuzz;

namespace {
const std::string& scratch(int i) {
  static const std::string p[2] = {fuzz::scratchPath("cells.csv"), fuzz::scratchPath("cells_back.csv")};
  static fuzz::ScratchCleanup c0{p[0]}, c1{p[1]}, c2{p[1] + ".tmp"};
  return p[i];
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = scratch(0);
  fuzz::writeBytes(path, data, size);
  const CellsFile f = readCellsCsv(path);
  fuzz::require(f.error.empty(), "an existing file is read");
  fuzz::note(std::to_string(f.cells.size()) + " cells, " + std::to_string(f.malformed) + " malformed rows" +
             (f.torn ? ", torn" : ""));
  fuzz::require(f.goodBytes <= size, "goodBytes lies inside the file");
  fuzz::require(f.goodBytes == 0 || data[f.goodBytes - 1] == '\n', "goodBytes ends a line");
  fuzz::require(f.torn == (f.goodBytes < size), "torn means bytes after the last newline");
  for (const CellResult& c : f.cells) {
    const std::string row = cellsCsvRow(c);
    fuzz::require(!row.empty() && row.back() == '\n', "a row ends in a newline");
    CellResult back;
    fuzz::require(parseCellsCsvRow(row.substr(0, row.size() - 1), back), "a written row parses");
    fuzz::require(cellKey(back) == cellKey(c), "a written row keeps its key");
    fuzz::require(back.steps == c.steps && back.windowSteps == c.windowSteps, "a written row keeps its counts");
    fuzz::require(back.check == c.check && back.outcome == c.outcome, "a written row keeps its verdict");
  }
  fuzz::require(writeCellsCsv(scratch(1), f.cells), "writeCellsCsv writes the scratch file");
  const CellsFile back = readCellsCsv(scratch(1));
  fuzz::require(back.cells.size() == f.cells.size() && back.malformed == 0 && !back.torn,
                "a rewritten file reads back whole");
  for (std::size_t i = 0; i < f.cells.size(); ++i)
    fuzz::require(cellKey(back.cells[i]) == cellKey(f.cells[i]), "a rewritten file keeps the keys");
  return 0;
}
