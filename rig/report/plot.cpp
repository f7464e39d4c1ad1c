#include "rig/report/plot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

extern char** environ;

namespace hil::report {

namespace {

constexpr const char* kGnuplot = "gnuplot";
constexpr const char* kNotFound = "gnuplot not found: install the Debian package gnuplot-nox";
constexpr std::size_t kMaxStderr = 16 * 1024;  // of gnuplot's stderr kept for the message

// ---------------------------------------------------------------------------------------------
// Locating gnuplot

std::string SearchPath() {
  if (const char* p = std::getenv("PATH")) return p;
  return "/usr/local/bin:/usr/bin:/bin";  // what execvp assumes without PATH (less the cwd)
}

bool IsExecutableFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

std::optional<std::string> FindExecutable(std::string_view name) {
  const std::string path = SearchPath();
  std::size_t begin = 0;
  while (begin <= path.size()) {
    std::size_t end = path.find(':', begin);
    if (end == std::string::npos) end = path.size();
    // An empty PATH entry means the current directory.
    std::string candidate = begin == end ? std::string(".") : path.substr(begin, end - begin);
    candidate += '/';
    candidate += name;
    if (IsExecutableFile(candidate)) return candidate;
    begin = end + 1;
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Checking the figure against the CSV

void Validate(const Figure& f) {
  const std::string what = fmt::format("RenderPng: figure '{}'", f.title);
  if (f.panels.empty()) throw std::invalid_argument(what + " has no panels");
  if (f.xcolumn.empty()) throw std::invalid_argument(what + " has no x column");
  if (f.width_px <= 0 || f.height_px_per_panel <= 0) {
    throw std::invalid_argument(
        fmt::format("{} has a non-positive size {} x {} px per panel", what, f.width_px, f.height_px_per_panel));
  }
  for (std::size_t i = 0; i < f.panels.size(); ++i) {
    if (f.panels[i].curves.empty()) {
      throw std::invalid_argument(fmt::format("{}: panel {} has no curves", what, i + 1));
    }
    for (const auto& c : f.panels[i].curves) {
      if (c.column.empty()) {
        throw std::invalid_argument(fmt::format("{}: panel {} has a curve with no column", what, i + 1));
      }
      if (c.style.find_first_of("\n\r;`") != std::string::npos) {
        throw std::invalid_argument(
            fmt::format("{}: curve '{}' has a style with a line break, ';' or '`': '{}'", what, c.column, c.style));
      }
    }
  }
  for (const Mark& m : f.marks) {
    const bool hex = m.colour.size() == 7 && m.colour[0] == '#' &&
                     std::all_of(m.colour.begin() + 1, m.colour.end(), [](char c) { return std::isxdigit(c) != 0; });
    if (!hex)
      throw std::invalid_argument(
          fmt::format("{}: mark '{}' has colour '{}'; expected #rrggbb", what, m.label, m.colour));
  }
}

std::vector<std::string> ReadCsvHeader(const std::filesystem::path& csv) {
  std::ifstream in(csv, std::ios::binary);
  if (!in) {
    throw std::runtime_error(fmt::format("RenderPng: cannot open CSV '{}': {}", csv.string(), std::strerror(errno)));
  }
  std::string line;
  if (!std::getline(in, line)) {
    throw std::runtime_error(fmt::format("RenderPng: CSV '{}' is empty (no header line)", csv.string()));
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> names;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = std::min(line.find(',', begin), line.size());
    std::string name = line.substr(begin, end - begin);
    if (name.size() >= 2 && name.front() == '"' && name.back() == '"') {
      name = name.substr(1, name.size() - 2);
    }
    names.push_back(std::move(name));
    if (end == line.size()) break;
    begin = end + 1;
  }
  return names;
}

void CheckColumns(const Figure& f, const std::vector<std::string>& header, const std::filesystem::path& csv) {
  std::vector<std::string> missing;
  auto need = [&](const std::string& column) {
    if (std::find(header.begin(), header.end(), column) == header.end() &&
        std::find(missing.begin(), missing.end(), column) == missing.end()) {
      missing.push_back(column);
    }
  };
  need(f.xcolumn);
  for (const auto& p : f.panels) {
    for (const auto& c : p.curves) need(c.column);
  }
  if (!missing.empty()) {
    throw std::runtime_error(
        fmt::format("RenderPng: figure '{}' uses column(s) '{}' that are not in CSV '{}' (its columns: {})", f.title,
                    fmt::join(missing, "', '"), csv.string(), fmt::join(header, ", ")));
  }
}

// ---------------------------------------------------------------------------------------------
// The gnuplot script

// A gnuplot string expression for `s`. Single-quoted strings are taken literally by gnuplot
// (no backslash escapes, no `command` substitution); a quote is doubled, and line breaks are
// spliced in as "\n" with the string concatenation operator.
std::string Quote(std::string_view s) {
  std::string out = "'";
  for (const char c : s) {
    if (c == '\'') {
      out += "''";
    } else if (c == '\n') {
      out += "'.\"\\n\".'";
    } else if (c != '\r') {
      out += c;
    }
  }
  out += '\'';
  return out;
}

// Characters (UTF-8 code points) of the longest line of `s`.
std::size_t Width(std::string_view s) {
  std::size_t widest = 0, n = 0;
  for (const char c : s) {
    if (c == '\n') {
      widest = std::max(widest, n);
      n = 0;
    } else if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) {
      ++n;
    }
  }
  return std::max(widest, n);
}

std::size_t LineCount(std::string_view s) {
  while (!s.empty() && s.back() == '\n') s.remove_suffix(1);
  return 1 + static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

std::string BuildScript(const Figure& f, const std::filesystem::path& csv, const std::filesystem::path& png) {
  const int n = static_cast<int>(f.panels.size());
  const int width = f.width_px;
  const int height = n * f.height_px_per_panel;

  // Fixed margins in pixels, so that all panels share the same plot-area width and x axis
  // however wide their y tic labels are.
  // Extra lines of a multi-line title or label take about 14 px (sans 10/11).
  std::size_t ylabel_lines = 1;
  for (const auto& p : f.panels) ylabel_lines = std::max(ylabel_lines, LineCount(p.ylabel));
  const double left_px = 85 + 14.0 * static_cast<double>(ylabel_lines - 1);
  // The legends sit right of the plot areas: room for the longest entry (up to 7 px a
  // character at sans 10) after its line sample.
  std::size_t label_chars = 0;
  for (const auto& p : f.panels)
    for (const auto& c : p.curves)
      if (c.in_key) label_chars = std::max(label_chars, Width(c.label.empty() ? c.column : c.label));
  const double right_px = 90 + 7.0 * static_cast<double>(label_chars), gap_px = 12;
  const double bottom_px = 55 + 14.0 * static_cast<double>(LineCount(f.xlabel) - 1);
  const double top_px = f.title.empty() ? 15 : 40 + 15.0 * static_cast<double>(LineCount(f.title) - 1);
  const double l = left_px / width, r = 1.0 - right_px / width;
  const double b = bottom_px / height, t = 1.0 - top_px / height;
  const double spacing = gap_px / height;

  std::string s;
  auto line = [&s](std::string_view text) {
    s += text;
    s += '\n';
  };
  line("# Generated by hil::report::RenderPng; edit and run with: gnuplot <this file>");
  line(fmt::format("set terminal pngcairo noenhanced size {},{} font 'sans,10' linewidth 1", width, height));
  line("set output " + Quote(png.string()));
  line("set encoding utf8");
  line("set datafile separator ','");
  line("set datafile columnheaders");
  line("data = " + Quote(csv.string()));
  line("");
  line("# Okabe-Ito colours, distinguishable in colour-blind vision and in greyscale print");
  const char* colours[] = {"#0072b2", "#d55e00", "#009e73", "#cc79a7", "#e69f00", "#56b4e9", "#000000", "#f0e442"};
  for (int i = 0; i < 8; ++i) {
    line(fmt::format("set linetype {} lc rgb '{}' lw 1 dt solid pt 7 ps 0.6", i + 1, colours[i]));
  }
  line("set linetype cycle 8");
  line("set grid xtics ytics lt 1 lc rgb '#dddddd' lw 1");
  line("set border lw 1 lc rgb '#404040'");
  line("set tics nomirror out scale 0.6");
  // The legend right of the plot area, its samples a little off the border.
  line("set key at graph 1.02, graph 1 left top vertical Left reverse noopaque nobox samplen 3 spacing 1.1");
  // The marks' labels on half-transparent white: readable over the curves, which show through.
  line("set style textbox opaque fillcolor rgb '#80ffffff' noborder");
  line("set autoscale yfix");
  line("set offsets 0, 0, graph 0.05, graph 0.05");
  line("");
  line("# One x range for every panel: that of the x column");
  line(fmt::format("stats data using {} name 'X' nooutput", Quote(f.xcolumn)));
  line("if (X_max > X_min) { set xrange [X_min:X_max] }");
  line("");
  // Event marks: a dashed line on every panel, its label on the top one.
  int tag = 0;
  for (const Mark& m : f.marks) {
    if (!std::isfinite(m.x)) continue;
    ++tag;
    line(fmt::format("set arrow {} from {:.6g}, graph 0 to {:.6g}, graph 1 nohead lc rgb '{}' dt 2 lw 1 front", tag,
                     m.x, m.x, m.colour));
    line(
        fmt::format("set label {} {} at {:.6g}, graph 0.98 right rotate by 90 offset 1.3,0 boxed tc rgb '{}' "
                    "font 'sans,8' front",
                    tag, Quote(m.label), m.x, m.colour));
  }
  std::string layout = fmt::format("set multiplot layout {},1 margins {:.4f},{:.4f},{:.4f},{:.4f} spacing 0,{:.4f}", n,
                                   l, r, b, t, spacing);
  if (!f.title.empty()) layout += " title " + Quote(f.title) + " font 'sans,11'";
  line(layout);

  for (int i = 0; i < n; ++i) {
    const Panel& p = f.panels[static_cast<std::size_t>(i)];
    const bool bottom = i == n - 1;
    line("");
    line(fmt::format("# Panel {}", i + 1));
    line("set ylabel " + Quote(p.ylabel));
    if (bottom) {
      line("set format x '% h'");
      line("set xlabel " + Quote(f.xlabel));
    } else {
      line("set format x ''");
      line("unset xlabel");
    }
    std::string plot = "plot";
    for (std::size_t k = 0; k < p.curves.size(); ++k) {
      const Curve& c = p.curves[k];
      plot += k == 0 ? " data" : ", \\\n     ''";
      plot += fmt::format(" using {}:{} with {} {}", Quote(f.xcolumn), Quote(c.column),
                          c.style.empty() ? std::string("lines lw 2") : c.style,
                          c.in_key ? "title " + Quote(c.label.empty() ? c.column : c.label) : std::string("notitle"));
    }
    line(plot);
    if (i == 0 && tag > 0) line("unset label");  // the marks' labels on the top panel only
  }
  line("");
  line("unset multiplot");
  line("unset output");
  return s;
}

void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    throw std::runtime_error(
        fmt::format("RenderPng: cannot write gnuplot script '{}': {}", path.string(), std::strerror(errno)));
  }
  out << text;
  out.close();
  if (!out) {
    throw std::runtime_error(fmt::format("RenderPng: cannot write gnuplot script '{}'", path.string()));
  }
}

// ---------------------------------------------------------------------------------------------
// Running gnuplot

struct RunResult {
  int wait_status = 0;
  std::string stderr_text;
};

class FileActions {
 public:
  FileActions() { posix_spawn_file_actions_init(&fa_); }
  ~FileActions() { posix_spawn_file_actions_destroy(&fa_); }
  FileActions(const FileActions&) = delete;
  FileActions& operator=(const FileActions&) = delete;
  posix_spawn_file_actions_t* get() { return &fa_; }

 private:
  posix_spawn_file_actions_t fa_;
};

struct Fd {
  int fd = -1;
  ~Fd() { Close(); }
  void Close() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
};

// Runs `gnuplot script` with stdin and stdout on /dev/null, collecting stderr. No shell.
RunResult RunGnuplot(const std::filesystem::path& script) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    throw std::system_error(errno, std::generic_category(), "RenderPng: pipe2");
  }
  Fd read_end{fds[0]}, write_end{fds[1]};

  FileActions fa;
  if (posix_spawn_file_actions_addopen(fa.get(), 0, "/dev/null", O_RDONLY, 0) != 0 ||
      posix_spawn_file_actions_addopen(fa.get(), 1, "/dev/null", O_WRONLY, 0) != 0 ||
      posix_spawn_file_actions_adddup2(fa.get(), write_end.fd, 2) != 0) {
    throw std::runtime_error("RenderPng: posix_spawn_file_actions failed");
  }

  std::string arg0 = kGnuplot, arg1 = script.string();
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  pid_t pid = -1;
  const int rc = ::posix_spawnp(&pid, kGnuplot, fa.get(), nullptr, argv, environ);
  write_end.Close();
  if (rc == ENOENT) throw std::runtime_error(kNotFound);
  if (rc != 0) {
    throw std::runtime_error(fmt::format("RenderPng: cannot run gnuplot: {}", std::strerror(rc)));
  }

  RunResult result;
  char buf[4096];
  while (true) {
    const ssize_t got = ::read(read_end.fd, buf, sizeof buf);
    if (got > 0) {
      const std::size_t room = kMaxStderr - std::min(kMaxStderr, result.stderr_text.size());
      result.stderr_text.append(buf, std::min(room, static_cast<std::size_t>(got)));
    } else if (got == 0 || errno != EINTR) {
      break;  // EOF (gnuplot exited) or a read error; either way, wait for the child
    }
  }
  while (::waitpid(pid, &result.wait_status, 0) < 0) {
    if (errno != EINTR) {
      throw std::system_error(errno, std::generic_category(), "RenderPng: waitpid");
    }
  }
  return result;
}

std::string Trim(std::string s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

}  // namespace

bool GnuplotAvailable() { return FindExecutable(kGnuplot).has_value(); }

void RenderPng(const Figure& figure, const std::filesystem::path& csv, const std::filesystem::path& png) {
  Validate(figure);
  CheckColumns(figure, ReadCsvHeader(csv), csv);
  if (!GnuplotAvailable()) throw std::runtime_error(kNotFound);

  const std::filesystem::path png_abs = std::filesystem::absolute(png);
  std::filesystem::path script = png_abs;
  script.replace_extension(".gp");
  if (script == png_abs) script += ".gp";  // png named "x.gp": do not overwrite it
  WriteText(script, BuildScript(figure, std::filesystem::absolute(csv), png_abs));

  std::error_code ignored;
  std::filesystem::remove(png_abs, ignored);  // so a stale figure cannot pass for a new one
  const RunResult run = RunGnuplot(script);

  const int status = run.wait_status;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::filesystem::remove(png_abs, ignored);
    const std::string how = WIFEXITED(status) ? fmt::format("exited with status {}", WEXITSTATUS(status))
                                              : fmt::format("was killed by signal {}", WTERMSIG(status));
    throw std::runtime_error(fmt::format("RenderPng: gnuplot {} on script '{}' for '{}':\n{}", how, script.string(),
                                         png_abs.string(), Trim(run.stderr_text)));
  }
  std::error_code ec;
  const auto size = std::filesystem::file_size(png_abs, ec);
  if (ec || size == 0) {
    const std::string err = Trim(run.stderr_text);
    throw std::runtime_error(fmt::format("RenderPng: gnuplot wrote no image to '{}' (script '{}'){}", png_abs.string(),
                                         script.string(), err.empty() ? "" : ":\n" + err));
  }
}

}  // namespace hil::report
