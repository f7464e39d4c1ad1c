// PNG figures of CSV time series, drawn by gnuplot (Debian package gnuplot-nox, pngcairo
// terminal). Used by `hil-rig dive` and `hil-rig reproduce` to redraw the paper's figures.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace hil::report {

/// One line in a panel: the CSV column drawn against the figure's x column.
struct Curve {
  std::string column;  ///< CSV column name
  std::string label;   ///< legend entry; empty -> the column name
  std::string style;   ///< gnuplot "with" clause, e.g. "lines lw 2", "lines dt 2";
                       ///< empty -> "lines lw 2"
  bool in_key = true;  ///< false: no legend entry (e.g. the second line of a +- limit)
};

/// One plot area with its own y axis.
struct Panel {
  std::string ylabel;
  std::vector<Curve> curves;
};

/// A vertical line across every panel at `x` (an event: an operator command, a fault's begin
/// or end), labelled in the top panel: the label runs up along the line's right side, on a
/// half-transparent white box.
struct Mark {
  double x = 0.0;
  std::string label;
  std::string colour = "#c00000";  ///< the line's and the label's colour, "#rrggbb"
};

/// Panels stacked vertically (first on top) sharing one x axis; x tic labels and the x label
/// are drawn under the bottom panel only. Each panel's legend is outside its plot area, on the
/// right (the right margin is as wide as the longest legend entry needs). Labels and titles
/// are drawn literally (gnuplot's "enhanced" markup is off, so '_' and '^' are not
/// sub/superscripts); UTF-8 is fine and a '\n' starts a new line.
struct Figure {
  std::string title;
  std::string xcolumn;  ///< CSV column for the x axis, e.g. "t"
  std::string xlabel;
  std::vector<Panel> panels;
  std::vector<Mark> marks;  ///< drawn as dashed lines; a mark whose x is not finite is left out
  int width_px = 1000;
  int height_px_per_panel = 260;
};

/// True if a `gnuplot` executable is on PATH.
bool GnuplotAvailable();

/// Draws `figure` from the CSV file `csv` (first line: column names, as WriteCsv writes it)
/// into `png`. Writes the gnuplot script next to the png (same name, extension ".gp"; kept so
/// the figure can be tweaked by hand) and runs gnuplot on it.
///
/// The image is width_px x (panels * height_px_per_panel) pixels.
///
/// Throws std::invalid_argument if the figure has no panels, a panel has no curves, xcolumn or
/// a curve's column is empty, a style holds a line break, ';' or '`', a mark's colour is not
/// "#rrggbb", or a size is not positive. Throws std::runtime_error if the CSV cannot be read
/// or its header lacks a column the figure names (checked before gnuplot runs; the message
/// lists the missing and the available columns), if gnuplot is not found ("gnuplot not found:
/// install the Debian package gnuplot-nox"), if gnuplot exits non-zero (the message includes
/// its stderr; any old or partial png is removed), or if no png was written. gnuplot is run
/// without a shell.
void RenderPng(const Figure& figure, const std::filesystem::path& csv, const std::filesystem::path& png);

}  // namespace hil::report
