// Text for messages: how a reader shows a piece of a bad file to a person. Bytes outside
// printable ASCII are written as \xNN, so that a message stays one line of plain text whatever
// the file held (binary garbage, control characters, invalid UTF-8).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace corridor {

// The first `limit` bytes of `text` with every byte outside 0x20..0x7e escaped as \xNN, and
// "..." when `text` was longer.
std::string escaped_excerpt(std::string_view text, std::size_t limit);

// The byte offset where JSON `text` nests arrays and objects deeper than `limit`, or npos.
// Strings are skipped (with their escapes), so brackets inside them do not count. nlohmann-json
// has no depth limit of its own: readers check this before parsing.
std::size_t json_nesting_beyond(std::string_view text, int limit);

// `text` with &, <, > and " written as XML/HTML character entities: safe inside an element or a
// double-quoted attribute of KML, HTML and other XML documents.
std::string xml_escape(std::string_view text);

// The shortest text that reads back as the same double ("12", "0.1"): how a message quotes a
// value it refuses.
std::string shortest_number(double v);
// `value` with exactly `decimals` digits after the point (printf's %.*f): the one fixed-decimal
// formatter of reports, figures and messages ("12.5", "nan", "inf" as printf writes them).
std::string fixed_decimals(double value, int decimals);
// A number for a message, to a precision a person reads (0.6, not 0.5999999999999996): %.6g.
std::string readable_number(double v);

}  // namespace corridor
