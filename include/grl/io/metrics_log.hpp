#pragma once
// Per-episode metric logs: one row per episode as CSV and as JSON Lines, each row flushed as
// it is written so that a crash or a kill loses nothing already logged.
//
//   grl::io::MetricsLog log(dir, "train", {"episode", "reward", "loss"});
//   log.write({grl::io::MetricValue(1), 3.5, std::nan("")});   // loss: empty / null
//
// Numbers are written in their shortest round-trip form (std::to_chars), so a value read back
// equals the value written and two runs that compute the same values write the same bytes.
// A non-finite real is an empty CSV cell and a JSON null (JSON has no NaN): the reference
// logs leave loss and average_q empty before the first update, and so do we.

#include <grl/io/files.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace grl::io {

/// One cell: an integer (counts, episode numbers) or a real.
class MetricValue {
 public:
  MetricValue() : MetricValue(std::int64_t{0}) {}  // so that rows can be std::arrays filled in place
  MetricValue(std::int64_t v) : is_integer_(true), i_(v) {}  // NOLINT: implicit on purpose
  MetricValue(int v) : MetricValue(static_cast<std::int64_t>(v)) {}
  MetricValue(std::uint64_t v) : MetricValue(static_cast<std::int64_t>(v)) {}
  MetricValue(double v) : is_integer_(false), d_(v) {}  // NOLINT

  bool is_integer() const noexcept { return is_integer_; }
  std::int64_t integer() const noexcept { return i_; }
  double real() const noexcept { return d_; }

  /// Appends the value's text; returns false (and appends nothing) for a non-finite real.
  bool append_to(std::string& out) const {
    char buf[32];
    std::to_chars_result r{};
    if (is_integer_) {
      r = std::to_chars(buf, buf + sizeof buf, i_);
    } else {
      if (!std::isfinite(d_)) return false;
      r = std::to_chars(buf, buf + sizeof buf, d_);
    }
    out.append(buf, r.ptr);
    return true;
  }

 private:
  bool is_integer_;
  std::int64_t i_ = 0;
  double d_ = 0.0;
};

namespace detail {

inline void check_column_name(std::string_view name) {
  if (name.empty()) throw std::invalid_argument("metrics log: a column name is empty");
  for (char ch : name)
    if (ch == ',' || ch == '"' || ch == '\\' || ch == '\n' || ch == '\r')
      throw std::invalid_argument("metrics log: column name '" + std::string(name) +
                                  "' holds a character CSV/JSON would have to escape; "
                                  "expected a plain identifier");
}

/// Keeps the first `keep` lines of `path` (rewritten atomically: temporary file + rename)
/// and returns them; throws when the file holds fewer.
inline std::vector<std::string> keep_lines(const std::filesystem::path& path, std::size_t keep) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("metrics log: cannot reopen '" + path.string() + "' to resume");
  std::vector<std::string> lines;
  std::string line;
  while (lines.size() < keep && std::getline(in, line)) lines.push_back(line);
  if (lines.size() < keep)
    throw std::runtime_error("metrics log: '" + path.string() + "' holds " +
                             std::to_string(lines.size()) + " lines; resuming needs at least " +
                             std::to_string(keep));
  in.close();
  std::string text;
  for (const auto& l : lines) (text += l) += '\n';
  write_file_atomic(path, std::string_view(text));
  return lines;
}

/// An append-only text file whose every line reaches the OS as soon as it is written.
class LineFile {
 public:
  LineFile(std::filesystem::path path, bool append) : path_(std::move(path)) {
    out_.open(path_, append ? std::ios::app : std::ios::trunc);
    if (!out_) throw std::runtime_error("metrics log: cannot open '" + path_.string() + "' for writing");
  }
  void write_line(const std::string& line) {
    out_ << line << '\n';
    out_.flush();
    if (!out_) throw std::runtime_error("metrics log: writing '" + path_.string() + "' failed");
  }
  const std::filesystem::path& path() const noexcept { return path_; }

 private:
  std::filesystem::path path_;
  std::ofstream out_;
};

}  // namespace detail

/// How a log treats an existing file.
struct Resume {
  /// Data rows to keep from an existing file (the rows of the episodes a checkpoint holds);
  /// the rest is dropped, so a run killed between a row and its checkpoint does not log an
  /// episode twice.
  std::size_t keep_rows = 0;
};

/// CSV with a header line.
class CsvLog {
 public:
  /// A new file (an existing one is replaced).
  CsvLog(std::filesystem::path path, std::vector<std::string> columns)
      : columns_(checked(std::move(columns))), file_(std::move(path), false) {
    line_.clear();
    for (std::size_t c = 0; c < columns_.size(); ++c) line_ += (c ? "," : "") + columns_[c];
    file_.write_line(line_);
  }

  /// Continues an existing file after its first `resume.keep_rows` rows; its header must
  /// name the same columns.
  CsvLog(std::filesystem::path path, std::vector<std::string> columns, Resume resume)
      : columns_(checked(std::move(columns))),
        file_((check_resume(path, columns_, resume.keep_rows), path), true),
        rows_(resume.keep_rows) {}

  void write(std::span<const MetricValue> row) {
    check_width(row.size(), columns_.size(), file_.path());
    line_.clear();
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) line_ += ',';
      row[c].append_to(line_);  // non-finite: empty cell
    }
    file_.write_line(line_);
    ++rows_;
  }
  void write(std::initializer_list<MetricValue> row) { write(std::span(row.begin(), row.size())); }

  const std::vector<std::string>& columns() const noexcept { return columns_; }
  std::size_t rows() const noexcept { return rows_; }

 private:
  static std::vector<std::string> checked(std::vector<std::string> columns) {
    if (columns.empty()) throw std::invalid_argument("metrics log: no columns");
    for (const auto& c : columns) detail::check_column_name(c);
    return columns;
  }
  static void check_resume(const std::filesystem::path& path, const std::vector<std::string>& columns,
                           std::size_t keep_rows) {
    const auto lines = detail::keep_lines(path, keep_rows + 1);
    std::string header;
    for (std::size_t c = 0; c < columns.size(); ++c) header += (c ? "," : "") + columns[c];
    if (lines.front() != header)
      throw std::runtime_error("metrics log: '" + path.string() + "' has header '" + lines.front() +
                               "'; expected '" + header + "'");
  }
  static void check_width(std::size_t got, std::size_t want, const std::filesystem::path& p) {
    if (got != want)
      throw std::invalid_argument("metrics log '" + p.string() + "': a row of " +
                                  std::to_string(got) + " values; expected " + std::to_string(want));
  }
  friend class JsonlLog;

  std::vector<std::string> columns_;
  detail::LineFile file_;
  std::size_t rows_ = 0;
  std::string line_;
};

/// JSON Lines: one object per row, keys in column order.
class JsonlLog {
 public:
  JsonlLog(std::filesystem::path path, std::vector<std::string> columns)
      : columns_(CsvLog::checked(std::move(columns))), file_(std::move(path), false) {}

  JsonlLog(std::filesystem::path path, std::vector<std::string> columns, Resume resume)
      : columns_(CsvLog::checked(std::move(columns))),
        file_((detail::keep_lines(path, resume.keep_rows), path), true),
        rows_(resume.keep_rows) {}

  void write(std::span<const MetricValue> row) {
    CsvLog::check_width(row.size(), columns_.size(), file_.path());
    line_.assign(1, '{');
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) line_ += ',';
      line_ += '"';
      line_ += columns_[c];
      line_ += "\":";
      if (!row[c].append_to(line_)) line_ += "null";
    }
    line_ += '}';
    file_.write_line(line_);
    ++rows_;
  }
  void write(std::initializer_list<MetricValue> row) { write(std::span(row.begin(), row.size())); }

  std::size_t rows() const noexcept { return rows_; }

 private:
  std::vector<std::string> columns_;
  detail::LineFile file_;
  std::size_t rows_ = 0;
  std::string line_;
};

/// `<dir>/<stem>.csv` and `<dir>/<stem>.jsonl` written together.
class MetricsLog {
 public:
  MetricsLog(const std::filesystem::path& dir, const std::string& stem, std::vector<std::string> columns)
      : csv_(dir / (stem + ".csv"), columns), jsonl_(dir / (stem + ".jsonl"), std::move(columns)) {}

  MetricsLog(const std::filesystem::path& dir, const std::string& stem, std::vector<std::string> columns,
             Resume resume)
      : csv_(dir / (stem + ".csv"), columns, resume),
        jsonl_(dir / (stem + ".jsonl"), std::move(columns), resume) {}

  void write(std::span<const MetricValue> row) {
    csv_.write(row);
    jsonl_.write(row);
  }
  void write(std::initializer_list<MetricValue> row) { write(std::span(row.begin(), row.size())); }

  std::size_t rows() const noexcept { return csv_.rows(); }
  const std::vector<std::string>& columns() const noexcept { return csv_.columns(); }

 private:
  CsvLog csv_;
  JsonlLog jsonl_;
};

}  // namespace grl::io
