#include "rig/report/table.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

namespace hil::report {

namespace {

void CheckPrecision(int precision) {
  if (precision < 0 || precision > 30) {
    throw std::invalid_argument(fmt::format("precision {} is outside 0..30", precision));
  }
}

void Pad(std::string& line, std::size_t n) { line.append(n, ' '); }

}  // namespace

std::string Format(double v, int precision) {
  CheckPrecision(precision);
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::string s = fmt::format("{:.{}f}", v, precision);
  // "-0.0000" -> "0.0000": a value that rounds to zero has no sign worth printing.
  if (s.front() == '-' && s.find_first_not_of("0.", 1) == std::string::npos) s.erase(0, 1);
  return s;
}

std::size_t DisplayWidth(std::string_view text) {
  std::size_t n = 0;
  for (const char c : text) {
    // Count every byte that is not a UTF-8 continuation byte (10xxxxxx).
    if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) ++n;
  }
  return n;
}

ComparisonTable::ComparisonTable(std::string title, std::vector<std::string> headers)
    : title_(std::move(title)), headers_(std::move(headers)) {
  if (headers_.empty()) throw std::invalid_argument("ComparisonTable: no columns");
  precision_.assign(headers_.size(), kDefaultPrecision);
}

void ComparisonTable::AddRow(std::vector<Cell> cells) {
  if (cells.size() != headers_.size()) {
    throw std::invalid_argument(
        fmt::format("ComparisonTable '{}': row has {} cells, expected {}", title_, cells.size(), headers_.size()));
  }
  rows_.push_back(std::move(cells));
}

void ComparisonTable::SetPrecision(std::size_t column, int precision) {
  if (column >= headers_.size()) {
    throw std::out_of_range(
        fmt::format("ComparisonTable '{}': no column {} (has {})", title_, column, headers_.size()));
  }
  CheckPrecision(precision);
  precision_[column] = precision;
}

void ComparisonTable::SetPrecision(std::string_view header, int precision) {
  const auto it = std::find(headers_.begin(), headers_.end(), header);
  if (it == headers_.end()) {
    throw std::invalid_argument(fmt::format("ComparisonTable '{}': no column headed '{}'", title_, header));
  }
  SetPrecision(static_cast<std::size_t>(it - headers_.begin()), precision);
}

std::string ComparisonTable::ToString() const {
  const std::size_t ncols = headers_.size();

  // Render every cell to text once, then size and align the columns.
  std::vector<std::vector<std::string>> text(rows_.size(), std::vector<std::string>(ncols));
  std::vector<bool> numeric(ncols, false);
  std::vector<std::size_t> width(ncols);
  for (std::size_t c = 0; c < ncols; ++c) width[c] = DisplayWidth(headers_[c]);
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    for (std::size_t c = 0; c < ncols; ++c) {
      if (const double* v = std::get_if<double>(&rows_[r][c])) {
        text[r][c] = Format(*v, precision_[c]);
        numeric[c] = true;
      } else {
        text[r][c] = std::get<std::string>(rows_[r][c]);
      }
      width[c] = std::max(width[c], DisplayWidth(text[r][c]));
    }
  }

  constexpr std::size_t kGap = 2;
  std::size_t total = 0;
  for (std::size_t c = 0; c < ncols; ++c) total += width[c] + (c > 0 ? kGap : 0);

  std::string out;
  auto emit_line = [&](auto cell_text) {
    for (std::size_t c = 0; c < ncols; ++c) {
      if (c > 0) Pad(out, kGap);
      const std::string& s = cell_text(c);
      const std::size_t fill = width[c] - DisplayWidth(s);
      if (numeric[c]) Pad(out, fill);
      out += s;
      if (!numeric[c]) Pad(out, fill);
    }
    out += '\n';
  };

  if (!title_.empty()) {
    out += title_;
    out += '\n';
  }
  emit_line([&](std::size_t c) -> const std::string& { return headers_[c]; });
  out.append(total, '-');
  out += '\n';
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    emit_line([&](std::size_t c) -> const std::string& { return text[r][c]; });
  }
  return out;
}

void ComparisonTable::Print(std::ostream& out) const { out << ToString(); }

}  // namespace hil::report
