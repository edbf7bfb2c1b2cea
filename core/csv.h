// csv.h — RFC 4180 comma-separated values: quoting one field and splitting a text into records. Used by the review
// results file (review_results.h); the Live Link reader keeps its own simpler, unquoted format.
//
//   field quoting: a field containing , " CR or LF, or starting or ending with a space, is written "..." with every
//                  " doubled; other fields are written as they are
//   records:       end at LF or CRLF outside quotes; a quoted field may hold commas, quotes ("") and line breaks
#pragma once
#include <string>
#include <vector>

namespace fplay::core {

/// The field as it goes into a CSV line (quoted only when it must be).
std::string csvField(const std::string& value);

/// One CSV line: the fields joined by commas, each through csvField, ending with "\n".
std::string csvLine(const std::vector<std::string>& fields);

struct CsvRecord {
  int line = 0;                     ///< 1-based line number where the record starts (for messages)
  std::vector<std::string> fields;
};

/// Splits text into records. Empty lines are skipped. A missing final line break is accepted. Throws FileError
/// naming `where` and the line for a quote that is never closed or text after a closing quote ("a"b).
std::vector<CsvRecord> parseCsv(const std::string& text, const std::string& where);

}  // namespace fplay::core
