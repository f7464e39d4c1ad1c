#include "rig/report/time_series.hpp"

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <system_error>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace hil::report {

namespace {

void ValidateName(const std::string& name) {
  if (name.empty()) throw std::invalid_argument("TimeSeries: empty column name");
  if (name.find_first_of(",\"\r\n") != std::string::npos) {
    throw std::invalid_argument(fmt::format("TimeSeries: column name '{}' contains ',', '\"' or a line break", name));
  }
}

struct FileCloser {
  void operator()(std::FILE* f) const noexcept { std::fclose(f); }
};

[[noreturn]] void ThrowIo(const char* what, const std::filesystem::path& path, int err) {
  throw std::runtime_error(fmt::format("WriteCsv: cannot {} '{}': {}", what, path.string(), std::strerror(err)));
}

}  // namespace

TimeSeries::TimeSeries(std::vector<std::string> columns, std::size_t reserve_rows) : names_(std::move(columns)) {
  if (names_.empty()) throw std::invalid_argument("TimeSeries: no columns");
  for (std::size_t i = 0; i < names_.size(); ++i) {
    ValidateName(names_[i]);
    for (std::size_t j = 0; j < i; ++j) {
      if (names_[j] == names_[i]) {
        throw std::invalid_argument(fmt::format("TimeSeries: column name '{}' given twice", names_[i]));
      }
    }
  }
  data_.resize(names_.size());
  for (auto& column : data_) column.reserve(reserve_rows);
  capacity_ = reserve_rows;
}

void TimeSeries::Append(std::span<const double> row) {
  if (row.size() != names_.size()) {
    throw std::invalid_argument(
        fmt::format("TimeSeries::Append: row has {} values, expected {}", row.size(), names_.size()));
  }
  if (rows_ == capacity_) {
    // About to grow: reserve every column first so a bad_alloc cannot leave columns of
    // unequal length.
    const std::size_t capacity = rows_ < 8 ? 16 : 2 * rows_;
    for (auto& column : data_) column.reserve(capacity);
    capacity_ = capacity;
  }
  for (std::size_t i = 0; i < row.size(); ++i) data_[i].push_back(row[i]);
  ++rows_;
}

std::size_t TimeSeries::ColumnIndex(std::string_view name) const {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) return i;
  }
  throw std::invalid_argument(
      fmt::format("TimeSeries: no column named '{}' (columns: {})", name, fmt::join(names_, ", ")));
}

bool TimeSeries::HasColumn(std::string_view name) const noexcept {
  for (const auto& n : names_) {
    if (n == name) return true;
  }
  return false;
}

std::span<const double> TimeSeries::Column(std::string_view name) const { return data_[ColumnIndex(name)]; }

void WriteCsv(const TimeSeries& series, const std::filesystem::path& path) { WriteCsv(series, path, 1); }

void WriteCsv(const TimeSeries& series, const std::filesystem::path& path, std::size_t every_nth) {
  if (every_nth == 0) throw std::invalid_argument("WriteCsv: every_nth must be >= 1");

  errno = 0;
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "wb"));
  if (!file) ThrowIo("open", path, errno);

  std::string buffer;
  constexpr std::size_t kFlushAt = 1 << 16;
  buffer.reserve(kFlushAt + 1024);
  auto flush = [&] {
    if (!buffer.empty() && std::fwrite(buffer.data(), 1, buffer.size(), file.get()) != buffer.size()) {
      ThrowIo("write", path, errno);
    }
    buffer.clear();
  };

  const auto& names = series.Columns();
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (c > 0) buffer += ',';
    buffer += names[c];
  }
  buffer += '\n';

  char number[64];  // shortest round-trip double is at most 24 characters
  for (std::size_t r = 0; r < series.Rows(); r += every_nth) {
    for (std::size_t c = 0; c < names.size(); ++c) {
      if (c > 0) buffer += ',';
      const auto [end, ec] = std::to_chars(number, number + sizeof number, series.At(r, c));
      if (ec != std::errc{}) throw std::logic_error("WriteCsv: to_chars failed");  // unreachable
      buffer.append(number, end);
    }
    buffer += '\n';
    if (buffer.size() >= kFlushAt) flush();
  }
  flush();

  std::FILE* raw = file.release();
  if (std::fflush(raw) != 0 || std::ferror(raw)) {
    const int err = errno;
    std::fclose(raw);
    ThrowIo("write", path, err);
  }
  if (std::fclose(raw) != 0) ThrowIo("close", path, errno);
}

}  // namespace hil::report
