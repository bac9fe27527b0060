#include "geoloc/harness/io/csv_table.h"

#include <charconv>
#include <cmath>

#include "geoloc/scenes/input_file.h"

namespace geoloc::harness::csv {
namespace {

using scenes::InputError;

bool IsBlank(const std::string& line) { return line.find_first_not_of(" \t") == std::string::npos; }

// Splits one line into fields; `line_no` and the table place errors.
std::vector<Cell> SplitLine(const Table& t, const std::string& line, int line_no) {
  std::vector<Cell> cells;
  size_t i = 0;
  while (true) {
    Cell cell;
    size_t start = i;
    while (start < line.size() && (line[start] == ' ' || line[start] == '\t')) ++start;
    cell.column = static_cast<int>(start) + 1;
    if (start < line.size() && line[start] == '"') {
      size_t j = start + 1;
      while (true) {
        if (j >= line.size()) {
          throw InputError(t.Where(line_no, cell.column) +
                           ": a quoted field has no closing quote (a field cannot span lines)");
        }
        if (line[j] == '"') {
          if (j + 1 < line.size() && line[j + 1] == '"') {
            cell.text += '"';
            j += 2;
            continue;
          }
          ++j;
          break;
        }
        cell.text += line[j++];
      }
      while (j < line.size() && (line[j] == ' ' || line[j] == '\t')) ++j;
      if (j < line.size() && line[j] != ',') {
        throw InputError(t.Where(line_no, static_cast<int>(j) + 1) +
                         ": text after a quoted field; put a comma between fields");
      }
      i = j;
    } else {
      size_t j = start;
      while (j < line.size() && line[j] != ',') ++j;
      size_t end = j;
      while (end > start && (line[end - 1] == ' ' || line[end - 1] == '\t')) --end;
      cell.text = line.substr(start, end - start);
      i = j;
    }
    cells.push_back(std::move(cell));
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  return cells;
}

}  // namespace

int Table::Find(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

std::string Table::Where(int line, int column) const {
  return path + ":" + std::to_string(line) + ":" + std::to_string(column);
}

std::string Table::HeaderList() const {
  std::string out;
  for (const std::string& h : header) out += (out.empty() ? "" : ", ") + h;
  return out;
}

Table Parse(const std::string& text, const std::string& path, std::size_t max_rows,
            const std::string& what) {
  Table t;
  t.path = path;
  size_t pos = 0;
  int line_no = 0;
  // A UTF-8 byte order mark before the header is not part of its first name.
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) pos = 3;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (const size_t nul = line.find('\0'); nul != std::string::npos) {
      throw InputError(t.Where(line_no, static_cast<int>(nul) + 1) + ": a NUL byte: the " + what +
                       " must be CSV text");
    }
    if (IsBlank(line) || line[line.find_first_not_of(" \t")] == '#') continue;
    std::vector<Cell> cells = SplitLine(t, line, line_no);
    if (t.header_line == 0) {
      t.header_line = line_no;
      for (const Cell& c : cells) {
        if (c.text.empty()) {
          throw InputError(t.Where(line_no, c.column) +
                           ": an empty column name in the header; name every column");
        }
        if (t.Find(c.text) >= 0) {
          throw InputError(t.Where(line_no, c.column) + ": column '" + c.text +
                           "' appears twice in the header");
        }
        t.header.push_back(c.text);
        t.header_columns.push_back(c.column);
      }
      continue;
    }
    if (cells.size() != t.header.size()) {
      const size_t shown = std::min(cells.size(), t.header.size());
      const int column =
          shown < cells.size() ? cells[shown].column : static_cast<int>(line.size()) + 1;
      throw InputError(t.Where(line_no, column) + ": " + std::to_string(cells.size()) +
                       " fields, but the header (line " + std::to_string(t.header_line) +
                       ") names " + std::to_string(t.header.size()) +
                       " columns: " + t.HeaderList());
    }
    if (t.rows.size() >= max_rows) {
      throw InputError(t.Where(line_no, 1) + ": the " + what + " has more than " +
                       std::to_string(max_rows) + " records, over the limit; split the flight");
    }
    t.rows.push_back(Row{line_no, std::move(cells)});
  }
  if (t.header_line == 0) {
    throw InputError(path + ":1:1: the " + what +
                     " is empty; it needs a header line of column names and one line per record");
  }
  return t;
}

double Number(const Table& t, const Row& row, int index) {
  const Cell& c = row.cells[index];
  std::string s = c.text;
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  double v = 0.0;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, v);
  if (s.empty() || ec != std::errc() || ptr != end || !std::isfinite(v)) {
    throw InputError(t.Where(row, index) + ": " + t.header[index] +
                     ": expected a finite number, got '" + c.text + "'");
  }
  return v;
}

std::string Field(std::string_view text) {
  const bool plain =
      text.find_first_of(",\"\r\n") == std::string_view::npos &&
      (text.empty() || (text.front() != ' ' && text.front() != '\t' && text.back() != ' ' &&
                        text.back() != '\t' && text.front() != '#'));
  if (plain) return std::string(text);
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

}  // namespace geoloc::harness::csv
