// chart.h — small PNG charts for facepack's review summary and fidelity report: an RGBA canvas with rectangles,
// lines and stb_easy_font text (libstb-dev), and the three charts built on it — bars (review accuracy), a histogram on
// a log axis (vertex errors), lines (error against τ) — plus the heatmap legend (render/colormap.h's Turbo).
// PNG through libstb's stb_image_write / stb_image; every file through core::writeFileAtomic.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace fplay::app {

struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
};

/// width x height RGBA8, row 0 at the top. Drawing clips to the canvas.
class Canvas {
 public:
  Canvas(int width, int height, Rgba background = {255, 255, 255, 255});
  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<std::uint8_t>& pixels() const { return pixels_; }

  void fillRect(double x0, double y0, double x1, double y1, Rgba c);  ///< [x0, x1) x [y0, y1), rounded
  void line(double x0, double y0, double x1, double y1, Rgba c, int thickness = 1);
  /// Text with its top-left corner at (x, y); stb_easy_font glyphs, each font pixel scale x scale pixels.
  void text(double x, double y, const std::string& s, Rgba c, int scale = 2);
  static int textWidth(const std::string& s, int scale = 2);
  static int textHeight(int scale = 2) { return 8 * scale; }
  /// Copies `src` with its top-left corner at (x, y).
  void blit(const Canvas& src, int x, int y);

  std::vector<std::uint8_t> png() const;
  void savePng(const std::string& path) const;  ///< atomic; FileError naming the path
  /// FileError("<path>: not a PNG image: ...") / unreadable.
  static Canvas loadPng(const std::string& path);

 private:
  int width_, height_;
  std::vector<std::uint8_t> pixels_;
};

struct Bar {
  std::string label;   ///< under the bar
  double value = 0;
  std::string note;    ///< above the bar
  Rgba colour{70, 110, 180, 255};
};

struct BarChartSpec {
  std::string title, yLabel;
  std::vector<Bar> bars;
  double yMax = 1;                       ///< top of the axis (> 0)
  bool percent = false;                  ///< tick labels as percentages of 1
  std::optional<double> referenceLine;   ///< a dashed horizontal line (e.g. chance)
  std::string referenceLabel;
  int width = 800, height = 450;
};
Canvas barChart(const BarChartSpec& spec);

/// Bars between consecutive edges (> 0, increasing) on a log10 x axis; heights are counts.
struct HistogramSpec {
  std::string title, xLabel, yLabel;
  std::vector<double> edges;             ///< k + 1 edges
  std::vector<double> counts;            ///< k counts
  std::string underflowLabel;            ///< when non-empty: an extra bar left of the axis for values below edges[0]
  double underflow = 0;
  int width = 800, height = 450;
};
Canvas histogramChart(const HistogramSpec& spec);

struct Series {
  std::string name;
  std::vector<double> x, y;              ///< same length; points <= 0 are skipped on log axes
  Rgba colour{200, 60, 40, 255};
};
struct LineChartSpec {
  std::string title, xLabel, yLabel;
  std::vector<Series> series;
  bool logX = true, logY = true;
  std::optional<double> markX;           ///< a vertical line (e.g. the blob's own τ)
  std::string markLabel;
  int width = 800, height = 450;
};
Canvas lineChart(const LineChartSpec& spec);

/// A vertical colour bar, 0 at the bottom to `max` at the top, with tick labels "<value> <unit>".
Canvas heatmapLegend(int height, double max, const std::string& unit);

}  // namespace fplay::app
