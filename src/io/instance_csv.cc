// CSV instances (docs/FORMAT.md): `# key: value` metadata lines, a header row, one row per signal.
#include "io/instance_checks.h"
#include "io/text.h"

#include <tdoa/instance_io.h>

#include <cmath>
#include <limits>

namespace tdoa {
namespace {

struct Cell {
  std::string text;
  int column = 1;  // 1-based, in code points
};

struct Line {
  std::string_view text;
  int number = 0;
};

class CsvLocator final : public io::InstanceLocator {
 public:
  CsvLocator(std::string file, const io::MetadataReader& metadata)
      : file_(std::move(file)), metadata_(metadata) {}

  InputLocation file() const override { return {file_}; }
  InputLocation metadata(const std::string& key) const override {
    const InputLocation* where = metadata_.location(key);
    return where ? *where : file();
  }
  InputLocation receiver(int i) const override {
    return {file_, header_line, header_columns[static_cast<std::size_t>(i) + 1]};
  }
  InputLocation signal(int j) const override {
    const auto& row = rows[static_cast<std::size_t>(j)];
    return {file_, row.line, row.columns[0]};
  }
  InputLocation entry(int i, int j) const override {
    const auto& row = rows[static_cast<std::size_t>(j)];
    return {file_, row.line, row.columns[static_cast<std::size_t>(i) + 1]};
  }

  struct Row {
    int line = 0;
    std::vector<int> columns;
  };
  int header_line = 0;
  std::vector<int> header_columns;
  std::vector<Row> rows;

 private:
  std::string file_;
  const io::MetadataReader& metadata_;
};

// Splits one line at `delimiter`; a cell may be quoted with "..." ("" inside is a quote).
std::vector<Cell> split_cells(std::string_view line, char delimiter, const std::string& file, int line_number) {
  std::vector<Cell> cells;
  std::size_t pos = 0;
  while (true) {
    Cell cell;
    std::size_t start = pos;
    while (start < line.size() && (line[start] == ' ' || line[start] == '\t') && line[start] != delimiter) ++start;
    cell.column = io::column_of(line, pos);
    if (start < line.size() && line[start] == '"') {
      std::size_t k = start + 1;
      bool closed = false;
      while (k < line.size()) {
        if (line[k] == '"') {
          if (k + 1 < line.size() && line[k + 1] == '"') {
            cell.text += '"';
            k += 2;
            continue;
          }
          closed = true;
          ++k;
          break;
        }
        cell.text += line[k++];
      }
      if (!closed) {
        throw InputError({file, line_number, io::column_of(line, start)}, "quote is not closed on this line");
      }
      while (k < line.size() && line[k] != delimiter) {
        if (line[k] != ' ' && line[k] != '\t') {
          throw InputError({file, line_number, io::column_of(line, k)}, "text after a closing quote");
        }
        ++k;
      }
      pos = k;
    } else {
      std::size_t k = pos;
      while (k < line.size() && line[k] != delimiter) ++k;
      cell.text = std::string(io::trim(line.substr(pos, k - pos)));
      pos = k;
    }
    cells.push_back(std::move(cell));
    if (pos >= line.size()) break;
    ++pos;  // the delimiter
  }
  return cells;
}

// The delimiter a header uses: the most frequent of , ; and tab outside quotes.
char detect_delimiter(std::string_view header) {
  int counts[3] = {0, 0, 0};
  const char candidates[3] = {',', ';', '\t'};
  bool quoted = false;
  for (const char c : header) {
    if (c == '"') quoted = !quoted;
    if (quoted) continue;
    for (int k = 0; k < 3; ++k) counts[k] += c == candidates[k] ? 1 : 0;
  }
  int best = 0;
  for (int k = 1; k < 3; ++k) {
    if (counts[k] > counts[best]) best = k;
  }
  return candidates[best];
}

// "# key: value" -> (key, value, column of key); nullopt for a comment.
struct MetadataLine {
  std::string_view key;
  std::string_view value;
  std::size_t key_offset = 0;
};
std::optional<MetadataLine> parse_metadata_line(std::string_view line) {
  const std::size_t hash = line.find('#');
  std::size_t k = hash + 1;
  if (k < line.size() && line[k] == '#') return std::nullopt;  // "##" always starts a comment
  while (k < line.size() && (line[k] == ' ' || line[k] == '\t')) ++k;
  const std::size_t key_start = k;
  while (k < line.size() && (std::isalnum(static_cast<unsigned char>(line[k])) || line[k] == '_')) ++k;
  const std::size_t key_end = k;
  while (k < line.size() && (line[k] == ' ' || line[k] == '\t')) ++k;
  if (key_end == key_start || k >= line.size() || line[k] != ':') return std::nullopt;
  return MetadataLine{line.substr(key_start, key_end - key_start), line.substr(k + 1), key_start};
}

bool is_comment(std::string_view line) { return !io::trim(line).empty() && io::trim(line).front() == '#'; }

bool needs_quotes(const std::string& text, char delimiter) {
  if (text.empty()) return false;
  return text.find(delimiter) != std::string::npos || text.find('"') != std::string::npos ||
         text.front() == '#' || text.front() == ' ' || text.back() == ' ' || text.front() == '\t';
}

std::string csv_cell(const std::string& text, char delimiter) {
  if (!needs_quotes(text, delimiter)) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

Instance parse_instance_csv(std::string_view text, const std::string& file, const InstanceRequirements& requirements) {
  if (text.find('\0') != std::string_view::npos) {
    const auto [line, column] = io::line_and_column(text, text.find('\0'));
    throw InputError({file, line, column}, "not a text file (contains a NUL byte)");
  }
  if (const auto bad = io::find_invalid_utf8(text)) {
    const auto [line, column] = io::line_and_column(text, *bad);
    throw InputError({file, line, column}, "invalid UTF-8 (save the file as UTF-8)");
  }
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // spreadsheet byte-order mark

  std::vector<Line> lines;
  for (std::size_t start = 0, number = 1; start <= text.size(); ++number) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back({line, static_cast<int>(number)});
    start = end + 1;
  }

  Instance instance;
  io::MetadataReader metadata(&instance);
  CsvLocator where(file, metadata);

  std::size_t k = 0;
  for (; k < lines.size(); ++k) {
    const Line& line = lines[k];
    if (io::trim(line.text).empty()) continue;
    if (!is_comment(line.text)) break;
    if (const auto entry = parse_metadata_line(line.text)) {
      metadata.apply(entry->key, entry->value,
                     {file, line.number, io::column_of(line.text, entry->key_offset)});
    }
  }
  if (k == lines.size()) {
    throw InputError({file}, "no header row (expected: a signal-label cell, then one cell per receiver)");
  }

  const Line& header = lines[k++];
  const char delimiter = detect_delimiter(header.text);
  const std::vector<Cell> header_cells = split_cells(header.text, delimiter, file, header.number);
  where.header_line = header.number;
  instance.signal_column = header_cells[0].text;
  for (const Cell& cell : header_cells) where.header_columns.push_back(cell.column);
  for (std::size_t c = 1; c < header_cells.size(); ++c) instance.receivers.push_back(header_cells[c].text);
  for (std::size_t c = 1; c < header_cells.size(); ++c) {
    if (header_cells[c].text.empty()) {
      throw InputError(where.receiver(static_cast<int>(c) - 1),
                       "receiver name is empty (the header names every receiver column)");
    }
  }

  std::vector<std::vector<double>> rows;
  const std::size_t width = header_cells.size();
  for (; k < lines.size(); ++k) {
    const Line& line = lines[k];
    if (io::trim(line.text).empty()) continue;
    if (is_comment(line.text)) {
      const auto entry = parse_metadata_line(line.text);
      const auto& keys = io::metadata_keys();
      if (entry && std::find(keys.begin(), keys.end(), io::lowercase(entry->key)) != keys.end()) {
        throw InputError({file, line.number, io::column_of(line.text, entry->key_offset)},
                         "metadata '" + std::string(entry->key) + "' must come before the header row");
      }
      continue;
    }
    const std::vector<Cell> cells = split_cells(line.text, delimiter, file, line.number);
    if (cells.size() != width) {
      const int column = cells.size() > width ? cells[width].column
                                              : io::column_of(line.text, line.text.size()) ;
      throw InputError({file, line.number, column},
                       "row has " + std::to_string(cells.size()) + " cells but the header has " +
                           std::to_string(width) + " (a signal label and " + std::to_string(width - 1) +
                           " receivers)");
    }
    CsvLocator::Row located{line.number, {}};
    std::vector<double> values;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      located.columns.push_back(cells[c].column);
      if (c == 0) continue;
      const std::string& cell = cells[c].text;
      if (cell.empty() || io::lowercase(cell) == "nan") {
        values.push_back(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      std::string reason;
      const std::optional<double> value = io::parse_finite_number(cell, &reason);
      if (!value) {
        throw InputError({file, line.number, cells[c].column},
                         "time of '" + instance.receivers[c - 1] + "': " + reason);
      }
      values.push_back(*value);
    }
    if (cells[0].text.empty()) throw InputError({file, line.number, cells[0].column}, "signal label is empty");
    instance.signals.push_back(cells[0].text);
    where.rows.push_back(std::move(located));
    rows.push_back(std::move(values));
  }

  const int n = instance.num_receivers();
  const int m = instance.num_signals();
  instance.times.resize(n, m);
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i < n; ++i) instance.times(i, j) = rows[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)];
  }
  io::check_instance(instance, where, requirements);
  return instance;
}

std::string format_instance_csv(const Instance& instance) {
  constexpr char d = ',';
  std::string out;
  auto meta = [&](const char* key, const std::string& value) { out += std::string("# ") + key + ": " + value + "\n"; };
  if (!instance.name.empty()) meta("name", instance.name);
  meta("speed", io::format_number(instance.speed));
  meta("length_unit", instance.length_unit);
  meta("unit", to_string(instance.time_unit));
  if (instance.time_unit == TimeUnit::kSamples) meta("sample_rate", io::format_number(instance.sample_rate));
  if (instance.eps) meta("eps", io::format_number(*instance.eps));
  meta("dim", std::to_string(instance.dim));
  if (instance.extent) meta("extent", io::format_number(*instance.extent));
  if (instance.diameter) meta("diameter", io::format_number(*instance.diameter));
  if (instance.aperture) meta("aperture", io::format_number(*instance.aperture));
  if (instance.mode != Mode::kTdoa) meta("mode", to_string(instance.mode));
  if (instance.receiver_dim) meta("receiver_dim", std::to_string(*instance.receiver_dim));
  if (instance.sender_dim) meta("sender_dim", std::to_string(*instance.sender_dim));

  out += csv_cell(instance.signal_column, d);
  for (const auto& name : instance.receivers) out += d + csv_cell(name, d);
  out += "\n";
  for (int j = 0; j < instance.num_signals(); ++j) {
    out += csv_cell(instance.signals[static_cast<std::size_t>(j)], d);
    for (int i = 0; i < instance.num_receivers(); ++i) {
      out += d;
      if (instance.heard(i, j)) out += io::format_number(instance.times(i, j));
    }
    out += "\n";
  }
  return out;
}

}  // namespace tdoa
