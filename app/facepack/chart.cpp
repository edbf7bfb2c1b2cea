// chart.cpp — canvas drawing, PNG I/O and the charts of chart.h.
#include "app/facepack/chart.h"

#include <stb_easy_font.h>  // header-only (static functions)
#include <stb_image.h>       // implementations in Debian's libstb (linked by app/CMakeLists.txt)
#include <stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/file_io.h"
#include "render/colormap.h"

namespace fplay::app {

// [SECTION] canvas

Canvas::Canvas(int width, int height, Rgba bg) : width_(width), height_(height) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    throw InvalidInput("canvas: expected 1..16384 x 1..16384 pixels, got " + std::to_string(width) + " x " +
                       std::to_string(height));
  pixels_.resize(static_cast<std::size_t>(width) * height * 4);
  for (std::size_t i = 0; i < pixels_.size(); i += 4) {
    pixels_[i] = bg.r;
    pixels_[i + 1] = bg.g;
    pixels_[i + 2] = bg.b;
    pixels_[i + 3] = bg.a;
  }
}

void Canvas::fillRect(double x0, double y0, double x1, double y1, Rgba c) {
  const int ax = std::max(0, static_cast<int>(std::lround(std::min(x0, x1))));
  const int bx = std::min(width_, static_cast<int>(std::lround(std::max(x0, x1))));
  const int ay = std::max(0, static_cast<int>(std::lround(std::min(y0, y1))));
  const int by = std::min(height_, static_cast<int>(std::lround(std::max(y0, y1))));
  for (int y = ay; y < by; ++y)
    for (int x = ax; x < bx; ++x) {
      std::uint8_t* p = &pixels_[(static_cast<std::size_t>(y) * width_ + x) * 4];
      p[0] = c.r, p[1] = c.g, p[2] = c.b, p[3] = c.a;
    }
}

void Canvas::line(double x0, double y0, double x1, double y1, Rgba c, int thickness) {
  const double steps = std::max({std::abs(x1 - x0), std::abs(y1 - y0), 1.0});
  const int h = thickness / 2;
  for (int i = 0; i <= static_cast<int>(std::ceil(steps)); ++i) {  // one rounded pixel per step: no gaps
    const double t = std::min(1.0, i / steps);
    const long x = std::lround(x0 + t * (x1 - x0)) - h, y = std::lround(y0 + t * (y1 - y0)) - h;
    fillRect(x, y, x + thickness, y + thickness, c);
  }
}

void Canvas::text(double x, double y, const std::string& s, Rgba c, int scale) {
  std::vector<char> buf(s.begin(), s.end());
  buf.push_back('\0');
  std::vector<float> quads(static_cast<std::size_t>(s.size() + 1) * 300);  // ~270 bytes per character
  const int n = stb_easy_font_print(0, 0, buf.data(), nullptr, quads.data(),
                                    static_cast<int>(quads.size() * sizeof(float)));
  for (int q = 0; q < n; ++q) {
    const float* v = &quads[static_cast<std::size_t>(q) * 16];  // 4 vertices of x, y, z, rgba
    fillRect(x + v[0] * scale, y + v[1] * scale, x + v[8] * scale, y + v[9] * scale, c);
  }
}

int Canvas::textWidth(const std::string& s, int scale) {
  std::vector<char> buf(s.begin(), s.end());
  buf.push_back('\0');
  return stb_easy_font_width(buf.data()) * scale;
}

void Canvas::blit(const Canvas& src, int x, int y) {
  for (int r = 0; r < src.height_; ++r)
    for (int col = 0; col < src.width_; ++col) {
      const int tx = x + col, ty = y + r;
      if (tx < 0 || ty < 0 || tx >= width_ || ty >= height_) continue;
      std::copy_n(&src.pixels_[(static_cast<std::size_t>(r) * src.width_ + col) * 4], 4,
                  &pixels_[(static_cast<std::size_t>(ty) * width_ + tx) * 4]);
    }
}

namespace {
void appendBytes(void* ctx, void* data, int size) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(ctx);
  out->insert(out->end(), static_cast<std::uint8_t*>(data), static_cast<std::uint8_t*>(data) + size);
}
}  // namespace

std::vector<std::uint8_t> Canvas::png() const {
  std::vector<std::uint8_t> out;
  if (!stbi_write_png_to_func(appendBytes, &out, width_, height_, 4, pixels_.data(), width_ * 4))
    throw InvalidInput("png: stb_image_write failed for a " + std::to_string(width_) + "x" + std::to_string(height_) +
                       " canvas");
  return out;
}

void Canvas::savePng(const std::string& path) const { core::writeFileAtomic(path, png()); }

Canvas Canvas::loadPng(const std::string& path) {
  const std::vector<std::uint8_t> bytes = core::readFileBytes(path);
  int w = 0, h = 0, n = 0;
  stbi_uc* data = stbi_load_from_memory(bytes.data(), static_cast<int>(bytes.size()), &w, &h, &n, 4);
  if (!data) throw FileError(path + ": not a PNG image: " + stbi_failure_reason());
  Canvas c(w, h);
  std::copy_n(data, c.pixels_.size(), c.pixels_.begin());
  stbi_image_free(data);
  return c;
}

// [SECTION] axes

namespace {

const Rgba kInk{30, 30, 30, 255}, kGrid{225, 225, 225, 255}, kMuted{110, 110, 110, 255};

struct Plot {
  double left = 90, right, top = 56, bottom;
};

Plot plotArea(const Canvas& c) {
  Plot p;
  p.right = c.width() - 24.0;
  p.bottom = c.height() - 72.0;
  return p;
}

std::string tickText(double v, bool percent) {
  char buf[32];
  if (percent)
    std::snprintf(buf, sizeof buf, "%g%%", std::round(v * 1000.0) / 10.0);
  else
    std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// About five round ticks from 0 to max.
std::vector<double> linearTicks(double max) {
  const double raw = max / 5.0, mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> t;
  for (double v = 0; v <= max * (1 + 1e-9); v += step) t.push_back(v);
  return t;
}

void frame(Canvas& c, const Plot& p, const std::string& title, const std::string& yLabel, const std::string& xLabel) {
  c.text(p.left, 14, title, kInk, 2);
  c.text(p.left, 36, yLabel, kMuted, 1);
  c.text((p.left + p.right) / 2 - Canvas::textWidth(xLabel, 1) / 2.0, p.bottom + 46, xLabel, kMuted, 1);
  c.line(p.left, p.top, p.left, p.bottom, kInk);
  c.line(p.left, p.bottom, p.right, p.bottom, kInk);
}

void yTicks(Canvas& c, const Plot& p, const std::vector<double>& ticks, double lo, double hi, bool log,
            bool percent) {
  for (double v : ticks) {
    const double f = log ? (std::log10(v) - lo) / (hi - lo) : (v - lo) / (hi - lo);
    const double y = p.bottom - f * (p.bottom - p.top);
    c.line(p.left + 1, y, p.right, y, kGrid);
    c.line(p.left - 5, y, p.left, y, kInk);
    const std::string s = tickText(v, percent);
    c.text(p.left - 8 - Canvas::textWidth(s, 1), y - 3, s, kInk, 1);
  }
}

void dashedH(Canvas& c, double x0, double x1, double y, Rgba col) {
  for (double x = x0; x < x1; x += 12) c.line(x, y, std::min(x + 6, x1), y, col, 2);
}

/// Decade ticks 10^a .. 10^b covering [lo, hi] (log10 values).
std::vector<double> decades(double lo, double hi) {
  std::vector<double> t;
  for (int e = static_cast<int>(std::ceil(lo - 1e-9)); e <= static_cast<int>(std::floor(hi + 1e-9)); ++e)
    t.push_back(std::pow(10.0, e));
  return t;
}

}  // namespace

// [SECTION] charts

Canvas barChart(const BarChartSpec& s) {
  if (!(s.yMax > 0)) throw InvalidInput("barChart: yMax: expected > 0");
  Canvas c(s.width, s.height);
  const Plot p = plotArea(c);
  yTicks(c, p, linearTicks(s.yMax), 0, s.yMax, false, s.percent);
  const int n = static_cast<int>(s.bars.size());
  const double slot = (p.right - p.left) / std::max(n, 1);
  for (int i = 0; i < n; ++i) {
    const Bar& b = s.bars[i];
    const double x0 = p.left + i * slot + slot * 0.2, x1 = p.left + (i + 1) * slot - slot * 0.2;
    const double v = std::isfinite(b.value) ? std::clamp(b.value, 0.0, s.yMax) : 0.0;
    const double y = p.bottom - v / s.yMax * (p.bottom - p.top);
    c.fillRect(x0, y, x1, p.bottom, b.colour);
    const double mid = 0.5 * (x0 + x1);
    c.text(mid - Canvas::textWidth(b.label, 1) / 2.0, p.bottom + 10, b.label, kInk, 1);
    c.text(mid - Canvas::textWidth(b.note, 1) / 2.0, y - 14, b.note, kInk, 1);
  }
  if (s.referenceLine) {
    const double y = p.bottom - *s.referenceLine / s.yMax * (p.bottom - p.top);
    dashedH(c, p.left, p.right, y, Rgba{200, 60, 40, 255});
    c.text(p.right - Canvas::textWidth(s.referenceLabel, 1), y - 14, s.referenceLabel, Rgba{200, 60, 40, 255}, 1);
  }
  frame(c, p, s.title, s.yLabel, "");
  return c;
}

Canvas histogramChart(const HistogramSpec& s) {
  const std::size_t k = s.counts.size();
  if (k == 0 || s.edges.size() != k + 1 || !(s.edges[0] > 0))
    throw InvalidInput("histogramChart: expected k >= 1 counts and k + 1 increasing positive edges, got " +
                       std::to_string(k) + " counts and " + std::to_string(s.edges.size()) + " edges");
  for (std::size_t i = 0; i < k; ++i)
    if (!(s.edges[i + 1] > s.edges[i])) throw InvalidInput("histogramChart: edges: expected increasing values");
  Canvas c(s.width, s.height);
  const Plot p = plotArea(c);
  const bool under = !s.underflowLabel.empty();
  const double underWidth = under ? 60 : 0;
  double yMax = 0;  // the axis follows the binned counts; an underflow bar taller than that is drawn clipped
  for (double v : s.counts) yMax = std::max(yMax, v);
  if (yMax <= 0) yMax = std::max(1.0, s.underflow);
  const std::vector<double> yt = linearTicks(yMax * 1.05);
  const double top = yt.back();
  yTicks(c, p, yt, 0, top, false, false);
  auto yOf = [&](double v) { return p.bottom - std::min(v, top) / top * (p.bottom - p.top); };
  const Rgba bar{70, 110, 180, 255};
  if (under) {
    c.fillRect(p.left + 8, yOf(s.underflow), p.left + underWidth - 8, p.bottom, Rgba{160, 160, 160, 255});
    c.text(p.left + underWidth / 2 - Canvas::textWidth(s.underflowLabel, 1) / 2.0, p.bottom + 24, s.underflowLabel,
           kInk, 1);
    char n[32];
    std::snprintf(n, sizeof n, "%.0f", s.underflow);
    c.text(p.left + underWidth / 2 - Canvas::textWidth(n, 1) / 2.0, yOf(s.underflow) - 12, n, kInk, 1);
  }
  const double lo = std::log10(s.edges.front()), hi = std::log10(s.edges.back());
  const double x0 = p.left + underWidth;
  auto xOf = [&](double v) { return x0 + (std::log10(v) - lo) / (hi - lo) * (p.right - x0); };
  for (std::size_t i = 0; i < k; ++i) c.fillRect(xOf(s.edges[i]) + 1, yOf(s.counts[i]), xOf(s.edges[i + 1]), p.bottom, bar);
  for (double t : decades(lo, hi)) {
    const double x = xOf(t);
    c.line(x, p.bottom, x, p.bottom + 5, kInk);
    const std::string txt = tickText(t, false);
    c.text(x - Canvas::textWidth(txt, 1) / 2.0, p.bottom + 10, txt, kInk, 1);
  }
  frame(c, p, s.title, s.yLabel, s.xLabel);
  return c;
}

Canvas lineChart(const LineChartSpec& s) {
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  auto tx = [&](double v) { return s.logX ? std::log10(v) : v; };
  auto ty = [&](double v) { return s.logY ? std::log10(v) : v; };
  for (const Series& se : s.series) {
    if (se.x.size() != se.y.size()) throw InvalidInput("lineChart: series " + se.name + ": x and y differ in length");
    for (std::size_t i = 0; i < se.x.size(); ++i) {
      if ((s.logX && !(se.x[i] > 0)) || (s.logY && !(se.y[i] > 0)) || !std::isfinite(se.x[i]) || !std::isfinite(se.y[i]))
        continue;
      xlo = std::min(xlo, tx(se.x[i])), xhi = std::max(xhi, tx(se.x[i]));
      ylo = std::min(ylo, ty(se.y[i])), yhi = std::max(yhi, ty(se.y[i]));
    }
  }
  if (!(xhi >= xlo)) xlo = 0, xhi = 1;
  if (!(yhi >= ylo)) ylo = 0, yhi = 1;
  if (s.logX) xlo = std::floor(xlo), xhi = std::ceil(xhi);
  if (s.logY) ylo = std::floor(ylo), yhi = std::ceil(yhi);
  if (xhi - xlo < 1e-12) xlo -= 0.5, xhi += 0.5;
  if (yhi - ylo < 1e-12) ylo -= 0.5, yhi += 0.5;
  if (!s.logY) ylo = std::min(ylo, 0.0);
  Canvas c(s.width, s.height);
  const Plot p = plotArea(c);
  auto X = [&](double v) { return p.left + (tx(v) - xlo) / (xhi - xlo) * (p.right - p.left); };
  auto Y = [&](double v) { return p.bottom - (ty(v) - ylo) / (yhi - ylo) * (p.bottom - p.top); };
  yTicks(c, p, s.logY ? decades(ylo, yhi) : linearTicks(yhi), ylo, yhi, s.logY, false);
  const std::vector<double> xt = s.logX ? decades(xlo, xhi) : linearTicks(xhi);
  for (double t : xt) {
    const double x = X(t);
    c.line(x, p.bottom, x, p.bottom + 5, kInk);
    const std::string txt = tickText(t, false);
    c.text(x - Canvas::textWidth(txt, 1) / 2.0, p.bottom + 10, txt, kInk, 1);
  }
  if (s.markX && (!s.logX || *s.markX > 0)) {
    const double x = X(*s.markX);
    for (double y = p.top; y < p.bottom; y += 12) c.line(x, y, x, std::min(y + 6, p.bottom), kMuted, 2);
    c.text(x + 4, p.top + 2, s.markLabel, kMuted, 1);
  }
  double legendY = p.top + 4;
  for (const Series& se : s.series) {
    bool have = false;
    double px = 0, py = 0;
    for (std::size_t i = 0; i < se.x.size(); ++i) {
      if ((s.logX && !(se.x[i] > 0)) || (s.logY && !(se.y[i] > 0)) || !std::isfinite(se.x[i]) || !std::isfinite(se.y[i]))
        continue;
      const double x = X(se.x[i]), y = Y(se.y[i]);
      if (have) c.line(px, py, x, y, se.colour, 2);
      c.fillRect(x - 3, y - 3, x + 4, y + 4, se.colour);
      px = x, py = y, have = true;
    }
    c.fillRect(p.right - 150, legendY + 2, p.right - 138, legendY + 10, se.colour);
    c.text(p.right - 132, legendY, se.name, kInk, 1);
    legendY += 14;
  }
  frame(c, p, s.title, s.yLabel, s.xLabel);
  return c;
}

Canvas heatmapLegend(int height, double max, const std::string& unit) {
  const int width = 150, barX = 12, barW = 22, top = 12, bottom = height - 12;
  Canvas c(width, height);
  for (int y = top; y < bottom; ++y) {
    const float t = static_cast<float>(bottom - 1 - y) / static_cast<float>(std::max(1, bottom - top - 1));
    const auto rgb = render::colormap(t);
    c.fillRect(barX, y, barX + barW, y + 1,
               Rgba{static_cast<std::uint8_t>(std::lround(rgb[0] * 255)), static_cast<std::uint8_t>(std::lround(rgb[1] * 255)),
                    static_cast<std::uint8_t>(std::lround(rgb[2] * 255)), 255});
  }
  for (int i = 0; i <= 4; ++i) {
    const double f = i / 4.0, y = bottom - f * (bottom - top);
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.3g %s", f * max, unit.c_str());
    c.line(barX + barW, y, barX + barW + 5, y, kInk);
    c.text(barX + barW + 9, y - 3, buf, kInk, 1);
  }
  return c;
}

}  // namespace fplay::app
