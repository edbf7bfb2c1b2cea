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
#include <cstdio>
#include <filesystem>
#include <string_view>
#include <unordered_set>

#include "core/bounded_read.h"
#include "core/clip_binding.h"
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

/// s with its invisible characters shown: "\r", "\t", "<BOM>" for U+FEFF, "\xNN" for other control bytes (an
/// error message must show why "Timecode" did not match).
std::string visible(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c == 0xEF && i + 2 < s.size() && static_cast<unsigned char>(s[i + 1]) == 0xBB &&
        static_cast<unsigned char>(s[i + 2]) == 0xBF) {
      out += "<BOM>";
      i += 2;
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7F) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

/// Header names compared as the apps write them: any letter case (BlendShapeCount / BlendshapeCount).
bool sameName(std::string_view a, const char* b) { return toLower(std::string(a)) == toLower(b); }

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
  std::string_view all(text);
  if (all.size() >= 3 && all.substr(0, 3) == "\xEF\xBB\xBF") all.remove_prefix(3);  // a UTF-8 byte-order mark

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
  if (cols.size() < 3 || !sameName(cols[0], "Timecode") || !sameName(cols[1], "BlendshapeCount"))
    throw FileError(path + ": line " + std::to_string(headerLine) +
                    ": expected header columns 'Timecode,BlendshapeCount,<coefficients...>' (any letter case), got '" +
                    visible(line.substr(0, std::min<std::size_t>(line.size(), 60))) + "'");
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
      throw FileError(where(0) + ": expected a timecode HH:MM:SS:FF.mmm, got '" + visible(cols[0]) + "'");
    int count = 0;
    if (!parseUnsigned(cols[1], count))
      throw FileError(where(1) + ": expected a non-negative integer, got '" + visible(cols[1]) + "'");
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
        throw FileError(where(c) + ": expected a number, got '" + visible(s) + "'");
      if (!std::isfinite(v)) throw FileError(where(c) + ": expected a finite value, got '" + visible(s) + "'");
      if (std::abs(v) > kMaxControlMagnitude)
        throw FileError(where(c) + ": expected a value in [-" + describe(kMaxControlMagnitude) + ", " +
                        describe(kMaxControlMagnitude) + "] (coefficients are in [0, 1]), got '" + visible(s) + "'");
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

// [SECTION] writing

const std::vector<std::string>& liveLinkChannels() {
  static const std::vector<std::string> kChannels = {
      "EyeBlinkLeft",     "EyeLookDownLeft",   "EyeLookInLeft",     "EyeLookOutLeft",    "EyeLookUpLeft",
      "EyeSquintLeft",    "EyeWideLeft",       "EyeBlinkRight",     "EyeLookDownRight",  "EyeLookInRight",
      "EyeLookOutRight",  "EyeLookUpRight",    "EyeSquintRight",    "EyeWideRight",      "JawForward",
      "JawRight",         "JawLeft",           "JawOpen",           "MouthClose",        "MouthFunnel",
      "MouthPucker",      "MouthRight",        "MouthLeft",         "MouthSmileLeft",    "MouthSmileRight",
      "MouthFrownLeft",   "MouthFrownRight",   "MouthDimpleLeft",   "MouthDimpleRight",  "MouthStretchLeft",
      "MouthStretchRight", "MouthRollLower",   "MouthRollUpper",    "MouthShrugLower",   "MouthShrugUpper",
      "MouthPressLeft",   "MouthPressRight",   "MouthLowerDownLeft", "MouthLowerDownRight", "MouthUpperUpLeft",
      "MouthUpperUpRight", "BrowDownLeft",     "BrowDownRight",     "BrowInnerUp",       "BrowOuterUpLeft",
      "BrowOuterUpRight", "CheekPuff",         "CheekSquintLeft",   "CheekSquintRight",  "NoseSneerLeft",
      "NoseSneerRight",   "TongueOut",         "HeadYaw",           "HeadPitch",         "HeadRoll",
      "LeftEyeYaw",       "LeftEyePitch",      "LeftEyeRoll",       "RightEyeYaw",       "RightEyePitch",
      "RightEyeRoll"};
  return kChannels;
}

Clip toLiveLinkClip(const Clip& controlClip, const RigRules& rules, std::vector<std::string>* unexported) {
  const std::vector<int> control = controlIndices(controlClip.channels, rules, "Live Link export: clip " +
                                                                                  quoted(controlClip.name));
  std::vector<int> columnOfControl(static_cast<std::size_t>(rules.nControls()), -1);
  for (std::size_t c = 0; c < control.size(); ++c)
    if (columnOfControl[control[c]] < 0) columnOfControl[control[c]] = static_cast<int>(c);
  Clip names;
  names.channels = liveLinkChannels();
  const ClipBinding b = bindClip(names, rules);
  Clip out;
  out.name = controlClip.name;
  out.channels = names.channels;
  out.times = controlClip.times;
  out.interpolation = controlClip.interpolation;
  const Eigen::Index K = controlClip.nKeys(), C = static_cast<Eigen::Index>(out.channels.size());
  const bool cubic = controlClip.interpolation == Interpolation::CubicSpline;
  out.values = Eigen::MatrixXf::Zero(K, C);
  if (cubic) out.inTangents = out.outTangents = Eigen::MatrixXf::Zero(K, C);
  std::vector<char> read(control.size(), 0);
  for (Eigen::Index ch = 0; ch < C; ++ch)
    for (int ci : b.controlsOfChannel[static_cast<std::size_t>(ch)]) {  // the first control of the clip it binds to
      const int src = columnOfControl[static_cast<std::size_t>(ci)];
      if (src < 0) continue;
      out.values.col(ch) = controlClip.values.col(src);
      if (cubic) {
        out.inTangents.col(ch) = controlClip.inTangents.col(src);
        out.outTangents.col(ch) = controlClip.outTangents.col(src);
      }
      read[static_cast<std::size_t>(src)] = 1;
      break;
    }
  if (unexported) {
    unexported->clear();
    for (std::size_t c = 0; c < control.size(); ++c)
      if (!read[c]) unexported->push_back(controlClip.channels[c]);
  }
  return out;
}

bool isLiveLinkRate(double fps) {
  for (double r : kLiveLinkRates)
    if (fps == r) return true;
  return false;
}

std::string liveLinkRateList() {
  std::string s;
  for (double r : kLiveLinkRates) s += (s.empty() ? "" : ", ") + describe(r);
  return s;
}

std::string liveLinkCsvText(const Clip& clip, double fps, double length) {
  if (!isLiveLinkRate(fps))
    throw InvalidInput("Live Link CSV: fps: expected one of " + liveLinkRateList() + ", got " + describe(fps));
  if (!std::isfinite(length) || length < 0.0)
    throw InvalidInput("Live Link CSV: length: expected a finite number of seconds >= 0, got " + describe(length));
  if (clip.nKeys() == 0) throw InvalidInput("Live Link CSV: clip " + quoted(clip.name) + ": expected keys, got none");
  const int rate = static_cast<int>(fps);
  const long long rows = static_cast<long long>(std::floor(length * fps + 1e-6)) + 1;
  std::string text = "Timecode,BlendshapeCount";
  for (const std::string& c : clip.channels) text += "," + c;
  text += "\n";
  text.reserve(text.size() + static_cast<std::size_t>(rows) * (24 + 13 * clip.channels.size()));
  char buf[64];
  for (long long i = 0; i < rows; ++i) {
    const long long frame = i + rate - 1;  // the first row is the last frame of second 0
    const long long s = frame / rate;
    std::snprintf(buf, sizeof buf, "%02lld:%02lld:%02lld:%02lld.000,%d", s / 3600, (s / 60) % 60, s % 60, frame % rate,
                  clip.nChannels());
    text += buf;
    const Eigen::VectorXf v = clip.sample(static_cast<double>(i) / fps);
    for (Eigen::Index c = 0; c < v.size(); ++c) {
      std::snprintf(buf, sizeof buf, ",%.10f", static_cast<double>(v[c]));
      text += buf;
    }
    text += "\n";
  }
  return text;
}

void saveLiveLinkCsv(const Clip& clip, double fps, double length, const std::string& path) {
  writeFileAtomic(path, liveLinkCsvText(clip, fps, length));
}

}  // namespace fplay::core
