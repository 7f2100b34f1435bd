#pragma once
// Checks of text that reaches outputs (internal to src/scenario): UTF-8 validity, printable
// forms for messages, and the rule for names (a scenario's name, a compared method's, a
// sweep's as merge reads it from sweep.txt). Not installed.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace safetwist::scenario::detail {

/// The length of the valid UTF-8 sequence at text[i] (shortest form, no surrogate, at
/// most U+10FFFF), or 0.
inline std::size_t utf8SequenceAt(std::string_view text, std::size_t i) {
  const auto c = static_cast<unsigned char>(text[i]);
  std::size_t length = 0;
  std::uint32_t code = 0;
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) {
    length = 2, code = c & 0x1F;
  } else if (c >= 0xE0 && c <= 0xEF) {
    length = 3, code = c & 0x0F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    length = 4, code = c & 0x07;
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  for (std::size_t k = 1; k < length; ++k) {
    const auto next = static_cast<unsigned char>(text[i + k]);
    if ((next & 0xC0) != 0x80) return 0;
    code = (code << 6) | (next & 0x3F);
  }
  const bool overlong = (length == 3 && code < 0x800) || (length == 4 && code < 0x10000);
  if (overlong || (code >= 0xD800 && code <= 0xDFFF) || code > 0x10FFFF) return 0;
  return length;
}

/// "" when `text` is valid UTF-8, else where it is not, e.g. "byte 3 (0xff) is not UTF-8".
inline std::string utf8Problem(std::string_view text) {
  static const char* const kHex = "0123456789abcdef";
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = utf8SequenceAt(text, i);
    if (length == 0) {
      const auto byte = static_cast<unsigned char>(text[i]);
      return "byte " + std::to_string(i + 1) + " (0x" + kHex[byte >> 4] + kHex[byte & 15] +
             ") is not UTF-8";
    }
    i += length;
  }
  return "";
}

/// `text` for a message: control characters and bytes that are not UTF-8 as \\xNN.
inline std::string printable(std::string_view text) {
  static const char* const kHex = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    const std::size_t length = utf8SequenceAt(text, i);
    const bool c1 = length == 2 && c == 0xC2 && static_cast<unsigned char>(text[i + 1]) <= 0x9F;
    if (length > 0 && c >= 0x20 && c != 0x7F && !c1) {
      out.append(text.substr(i, length));
      i += length;
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
      ++i;
    }
  }
  return out;
}

/// "" when `name` may name an output (a directory, a file, a JSON string, a table cell):
/// non-empty UTF-8 without control characters, not "." or "..", without '/' or '\\'.
/// Else what is wrong with it.
inline std::string nameProblem(std::string_view name) {
  if (name.empty()) return "expected a non-empty name";
  if (std::string problem = utf8Problem(name); !problem.empty()) return problem;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const auto c = static_cast<unsigned char>(name[i]);
    // C0 controls, DEL, and the C1 controls U+0080..U+009F (UTF-8 0xC2 0x80..0x9F).
    const bool c1 = c == 0xC2 && i + 1 < name.size() &&
                    static_cast<unsigned char>(name[i + 1]) >= 0x80 &&
                    static_cast<unsigned char>(name[i + 1]) <= 0x9F;
    if (c < 0x20 || c == 0x7F || c1) {
      return "byte " + std::to_string(i + 1) + " is a control character";
    }
  }
  if (name == "." || name == "..") return "'.' and '..' name directories";
  if (name.find_first_of("/\\") != std::string_view::npos) return "'/' and '\\' separate paths";
  return "";
}

}  // namespace safetwist::scenario::detail
