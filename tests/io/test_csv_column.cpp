// readCsvColumn (io/toml_section.hpp), the reader of the vehicle's and the aero table's CSV
// columns: its line and cell rules (n commas make n + 1 cells, cells trimmed of blanks and CR,
// '#' and empty lines skipped, the last header cell of a name wins) and its one-line errors with
// the file, the column and the line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "lvsim/io/errors.hpp"
#include "lvsim/io/toml_section.hpp"

namespace lvsim {
namespace {

namespace fs = std::filesystem;

class CsvFile {
 public:
  explicit CsvFile(const std::string& text) : path_(fs::temp_directory_path() / "lvsim_test_csv_column.csv") {
    std::ofstream(path_, std::ios::binary) << text;
  }
  ~CsvFile() { fs::remove(path_); }
  std::string path() const { return path_.string(); }

 private:
  fs::path path_;
};

std::string errorOf(const std::string& text, const std::string& column) {
  const CsvFile f(text);
  try {
    readCsvColumn(f.path(), column);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CsvColumn, ReadsTheNamedColumn) {
  const CsvFile f("# comment\n\nt, v ,w\r\n0,1.5,2\r\n# inside\n1 ,\t-2, 3\n\n2,4e1,5");  // no final newline
  EXPECT_EQ(readCsvColumn(f.path(), "t"), (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(readCsvColumn(f.path(), "v"), (std::vector<double>{1.5, -2, 40}));
  EXPECT_EQ(readCsvColumn(f.path(), "w"), (std::vector<double>{2, 3, 5}));
}

TEST(CsvColumn, TrailingCommaIsAnEmptyCell) {
  // "a,b," has three cells: the header's third is empty, and so is a data row's.
  const CsvFile f("a,b,\n1,2,\n");
  EXPECT_EQ(readCsvColumn(f.path(), "b"), (std::vector<double>{2}));
  EXPECT_NE(errorOf("a,b\n1,2,\n", "a").find(":2: a: expected 2 fields (as the header), found 3"), std::string::npos);
  EXPECT_NE(errorOf("a,b,\n1,,\n", "b").find(":2: b:"), std::string::npos);  // the empty cell is no number
}

TEST(CsvColumn, LastHeaderCellOfANameWins) {
  const CsvFile f("x,x\n1,2\n");
  EXPECT_EQ(readCsvColumn(f.path(), "x"), (std::vector<double>{2}));
}

TEST(CsvColumn, ErrorsNameTheFileColumnAndLine) {
  EXPECT_NE(errorOf("t,v\n0,1\n1\n", "v").find(":3: v: expected 2 fields (as the header), found 1"),
            std::string::npos);
  EXPECT_NE(errorOf("t,v\n0,1\n", "u").find(":1: u: no such column in the header"), std::string::npos);
  EXPECT_NE(errorOf("# only a comment\n", "t").find("t: no header line"), std::string::npos);
  EXPECT_NE(errorOf("", "t").find("t: no header line"), std::string::npos);
  EXPECT_NE(errorOf("t\n0\n1x\n", "t").find(":3: t:"), std::string::npos);
  EXPECT_NE(errorOf("t\n1e400\n", "t").find(":2: t:"), std::string::npos);
  EXPECT_EQ(errorOf("t\n0\n", "t"), "");
}

}  // namespace
}  // namespace lvsim
