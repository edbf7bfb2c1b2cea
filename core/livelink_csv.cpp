// livelink_csv.cpp — Live Link Face CSV → Clip (livelink_csv.h).
//
// Timecode: "HH:MM:SS:FF.mmm" is SMPTE-style, FF.mmm being the frame number with a sub-frame fraction at the
// capture rate (the CSVs in ../shared run at 60 fps: FF goes 00..59 and .mmm drifts by ~0.0016 frame per row).
//   time = 3600·HH + 60·MM + SS + (FF + 0.mmm) / rate,   relative to the first row.
// Reading .mmm as milliseconds of wall-clock time instead is NOT monotonic on real captures (it wraps within a
// second), so it is not what the app writes. rate = the smallest standard rate in {24, 25, 30, 48, 50, 60, 120, 240}
// above the largest FF in the file when a second boundary occurs in it; 60 (the app's default) otherwise.
// Parsing is one pass over the bytes with std::from_chars (~1,850 rows x 63 columns in about a millisecond).
#include "core/livelink_csv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <string_view>
#include <unordered_set>

#include "core/bounded_read.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/text.h"

namespace fplay::core {

namespace {

std::string_view trimCr(std::string_view s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  return s;
}

/// Splits one CSV line on commas (Live Link writes no quoting).
void splitLine(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      out.push_back(trimCr(line.substr(start)));
      return;
    }
    out.push_back(trimCr(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

bool parseUnsigned(std::string_view s, int& v) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && v >= 0;
}

struct Timecode {
  int hh = 0, mm = 0, ss = 0, ff = 0;
  double frac = 0.0;  ///< the .mmm sub-frame fraction in [0,1)
};

bool parseTimecode(std::string_view s, Timecode& tc) {
  // HH:MM:SS:FF[.mmm]
  std::string_view parts[4];
  std::size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t colon = s.find(':', start);
    if (colon == std::string_view::npos) return false;
    parts[i] = s.substr(start, colon - start);
    start = colon + 1;
  }
  std::string_view last = s.substr(start);
  std::string_view fracPart;
  const std::size_t dot = last.find('.');
  if (dot != std::string_view::npos) {
    fracPart = last.substr(dot + 1);
    last = last.substr(0, dot);
    if (fracPart.empty()) return false;
  }
  parts[3] = last;
  if (!parseUnsigned(parts[0], tc.hh) || !parseUnsigned(parts[1], tc.mm) || !parseUnsigned(parts[2], tc.ss) ||
      !parseUnsigned(parts[3], tc.ff))
    return false;
  if (tc.mm >= 60 || tc.ss >= 60) return false;
  tc.frac = 0.0;
  double scale = 0.1;
  for (char c : fracPart) {
    if (c < '0' || c > '9') return false;
    tc.frac += scale * (c - '0');
    scale *= 0.1;
  }
  return true;
}

}  // namespace

Clip loadLiveLinkCsv(const std::string& path) {
  return parseLiveLinkCsv(readFileText(path), path, std::filesystem::path(path).stem().string());
}

Clip parseLiveLinkCsv(const std::string& text, const std::string& path, const std::string& clipName) {
  const std::string_view all(text);

  std::vector<std::string_view> cols;
  std::size_t pos = 0;
  int lineNo = 0;
  auto nextLine = [&](std::string_view& line) -> bool {
    while (pos < all.size()) {
      std::size_t nl = all.find('\n', pos);
      if (nl == std::string_view::npos) nl = all.size();
      line = all.substr(pos, nl - pos);
      pos = nl + 1;
      ++lineNo;
      if (!trimCr(line).empty()) return true;
    }
    return false;
  };

  std::string_view line;
  if (!nextLine(line)) throw FileError(path + ": expected a Live Link Face CSV header line, got an empty file");
  splitLine(line, cols);
  const int headerLine = lineNo;
  if (cols.size() < 3 || cols[0] != "Timecode" || cols[1] != "BlendshapeCount")
    throw FileError(path + ": line " + std::to_string(headerLine) +
                    ": expected header columns 'Timecode,BlendshapeCount,<coefficients...>', got '" +
                    std::string(line.substr(0, std::min<std::size_t>(line.size(), 60))) + "'");
  const std::size_t nCols = cols.size();
  Clip clip;
  clip.name = clipName;
  clip.interpolation = Interpolation::Linear;
  {
    std::unordered_set<std::string> seen;
    for (std::size_t c = 2; c < nCols; ++c) {
      const std::string name(cols[c]);
      if (name.empty())
        throw FileError(path + ": line " + std::to_string(headerLine) + ", column " + std::to_string(c + 1) +
                        ": expected a coefficient name, got an empty header cell");
      if (!seen.insert(name).second)
        throw FileError(path + ": line " + std::to_string(headerLine) + ", column " + std::to_string(c + 1) +
                        ": expected unique coefficient names, got duplicate '" + name + "'");
      clip.channels.push_back(name);
    }
  }
  const int C = static_cast<int>(nCols - 2);

  std::vector<float> values;
  std::vector<Timecode> tcs;
  std::vector<int> rowLine;
  // reserve for the rows the rest of the file can hold (a value takes >= 2 bytes), never more than 2048 rows
  const std::size_t rest = all.size() - std::min(pos, all.size());
  const std::size_t rows = std::min<std::size_t>(2048, rest / (2 * nCols) + 1);
  rowLine.reserve(rows);
  values.reserve(static_cast<std::size_t>(C) * rows);
  tcs.reserve(rows);
  auto where = [&](std::size_t c) {
    std::string w = path + ": line " + std::to_string(lineNo) + ", column " + std::to_string(c + 1);
    if (c == 0) w += " (Timecode)";
    else if (c == 1) w += " (BlendshapeCount)";
    else w += " (" + clip.channels[c - 2] + ")";
    return w;
  };
  while (nextLine(line)) {
    splitLine(line, cols);
    if (cols.size() != nCols)
      throw FileError(path + ": line " + std::to_string(lineNo) + ": expected " + std::to_string(nCols) +
                      " columns (as in the header), got " + std::to_string(cols.size()));
    Timecode tc;
    if (!parseTimecode(cols[0], tc))
      throw FileError(where(0) + ": expected a timecode HH:MM:SS:FF.mmm, got '" + std::string(cols[0]) + "'");
    int count = 0;
    if (!parseUnsigned(cols[1], count))
      throw FileError(where(1) + ": expected a non-negative integer, got '" + std::string(cols[1]) + "'");
    if (count != C)
      throw FileError(where(1) + ": expected " + std::to_string(C) + " (the number of coefficient columns), got " +
                      std::to_string(count));
    tcs.push_back(tc);
    rowLine.push_back(lineNo);
    for (std::size_t c = 2; c < nCols; ++c) {
      const std::string_view s = cols[c];
      float v = 0.0f;
      const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
      if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size())
        throw FileError(where(c) + ": expected a number, got '" + std::string(s) + "'");
      if (!std::isfinite(v)) throw FileError(where(c) + ": expected a finite value, got '" + std::string(s) + "'");
      if (std::abs(v) > kMaxControlMagnitude)
        throw FileError(where(c) + ": expected a value in [-" + describe(kMaxControlMagnitude) + ", " +
                        describe(kMaxControlMagnitude) + "] (coefficients are in [0, 1]), got '" + std::string(s) + "'");
      values.push_back(v);
    }
  }
  const int K = static_cast<int>(tcs.size());
  if (K == 0) throw FileError(path + ": expected at least one data row after the header, got none");

  // Capture rate from the frame numbers (see the file comment).
  int maxFf = 0;
  bool rollover = false;
  for (int k = 0; k < K; ++k) {
    maxFf = std::max(maxFf, tcs[k].ff);
    if (k > 0 && tcs[k].ss != tcs[k - 1].ss) rollover = true;
  }
  double rate = 60.0;
  if (rollover || maxFf >= 60) {
    rate = 0.0;
    for (double r : {24.0, 25.0, 30.0, 48.0, 50.0, 60.0, 120.0, 240.0})
      if (r > maxFf) {
        rate = r;
        break;
      }
    if (rate == 0.0)
      throw FileError(path + ": expected frame numbers FF below 240, got " + std::to_string(maxFf));
  }

  clip.times.resize(K);
  const auto seconds = [&](const Timecode& t) {
    return 3600.0 * t.hh + 60.0 * t.mm + t.ss + (t.ff + t.frac) / rate;
  };
  const double t0 = seconds(tcs[0]);
  for (int k = 0; k < K; ++k) {
    clip.times[k] = seconds(tcs[k]) - t0;
    if (k > 0 && !(clip.times[k] > clip.times[k - 1]))
      throw FileError(path + ": line " + std::to_string(rowLine[k]) + ", column 1 (Timecode): expected times strictly increasing, got " + std::to_string(clip.times[k]) +
                      " s after " + std::to_string(clip.times[k - 1]) + " s");
  }
  clip.values = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(values.data(), K, C);
  return clip;
}

}  // namespace fplay::core
