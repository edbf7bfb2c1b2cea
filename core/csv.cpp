// csv.cpp — RFC 4180 quoting and record splitting (csv.h).
#include "core/csv.h"

#include "core/error.h"

namespace fplay::core {

std::string csvField(const std::string& v) {
  const bool quote = v.find_first_of(",\"\r\n") != std::string::npos ||
                     (!v.empty() && (v.front() == ' ' || v.back() == ' '));
  if (!quote) return v;
  std::string s = "\"";
  for (char c : v) {
    if (c == '"') s += '"';
    s += c;
  }
  return s + "\"";
}

std::string csvLine(const std::vector<std::string>& fields) {
  std::string s;
  for (std::size_t i = 0; i < fields.size(); ++i) s += (i ? "," : "") + csvField(fields[i]);
  return s + "\n";
}

std::vector<CsvRecord> parseCsv(const std::string& text, const std::string& where) {
  std::vector<CsvRecord> out;
  CsvRecord rec;
  std::string field;
  int line = 1;
  rec.line = 1;
  bool inQuotes = false, afterQuote = false, any = false;  // any: the current record has content
  auto endField = [&] {
    rec.fields.push_back(field);
    field.clear();
    afterQuote = false;
  };
  auto endRecord = [&] {
    if (any) {
      endField();
      out.push_back(std::move(rec));
    }
    rec = CsvRecord();
    rec.line = line;
    field.clear();
    afterQuote = false;
    any = false;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (inQuotes) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          inQuotes = false;
          afterQuote = true;
        }
      } else {
        if (c == '\n') ++line;
        field += c;
      }
      continue;
    }
    if (c == ',') {
      endField();
      any = true;
    } else if (c == '\n' || (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n')) {
      if (c == '\r') ++i;
      ++line;
      endRecord();
    } else if (afterQuote) {
      throw FileError(where + ": line " + std::to_string(line) + ": expected a comma or the end of the line after a "
                      "closing quote, got '" + std::string(1, c) + "'");
    } else if (c == '"' && field.empty()) {
      inQuotes = true;
      any = true;
    } else {
      field += c;
      any = true;
    }
  }
  if (inQuotes)
    throw FileError(where + ": line " + std::to_string(rec.line) + ": a quoted field is never closed (truncated file?)");
  endRecord();
  return out;
}

}  // namespace fplay::core
