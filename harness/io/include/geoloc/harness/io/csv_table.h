#pragma once
// The CSV of every file geoloc reads or writes. Reading: a strict reader of
// the dataset's CSV files: a header line of column names, then one record
// per line, every field placed by line and column for errors
// ("frames.csv:12:9: ..."). Fields are separated by commas and may be
// double-quoted (RFC 4180, "" inside quotes is one quote); blank lines and
// lines starting with '#' are skipped. Writing: every CSV output
// (detections.csv, targets.csv, the Monte Carlo's runs, sweep.csv,
// budget.csv, an exported dataset's frames.csv) puts its text fields
// through Field, the one quoting rule.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace geoloc::harness::csv {

struct Cell {
  std::string text;  // trimmed of surrounding spaces unless quoted
  int column = 1;    // 1-based character column where the field starts
};

struct Row {
  int line = 0;  // 1-based
  std::vector<Cell> cells;
};

struct Table {
  std::string path;
  int header_line = 0;
  std::vector<std::string> header;
  std::vector<int> header_columns;  // where each name starts
  std::vector<Row> rows;

  // The index of the column named `name`, or -1.
  int Find(const std::string& name) const;
  // "PATH:LINE:COLUMN".
  std::string Where(int line, int column) const;
  std::string Where(const Row& row, int index) const {
    return Where(row.line, row.cells[index].column);
  }
  // "time_s, north_m, ..." for messages.
  std::string HeaderList() const;
};

// Parses `text` (the whole file, already bounded by its caller). At most
// `max_rows` records; `what` names the file's role in errors ("navigation
// log"). Throws scenes::InputError naming the line and column: a file with
// no header, an empty or repeated column name, a record with another number
// of fields than the header, a NUL byte or an unterminated quote.
Table Parse(const std::string& text, const std::string& path, std::size_t max_rows,
            const std::string& what);

// The cell as a finite number; throws scenes::InputError at its place,
// naming the column.
double Number(const Table& table, const Row& row, int index);

// `text` as one CSV field: as it is, or in double quotes with each quote
// doubled when it holds a comma, a quote, a CR or an LF (RFC 4180), or when
// Parse would not read it back unquoted: it starts or ends with a space or
// a tab (trimmed) or starts with '#' (a comment line when first). Parse
// reads every field this writes back to `text`.
std::string Field(std::string_view text);

}  // namespace geoloc::harness::csv
