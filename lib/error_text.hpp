// The text of the readers' error messages in lib/: parts joined, and input quoted as a short
// printable excerpt (no 50 MB field, no terminal control byte reaches a message). Not RT.
#pragma once

#include <charconv>
#include <cstddef>
#include <string>
#include <system_error>
#include <string_view>

namespace concerto::io {

// Messages are built by appending: GCC 12 warns (-Wrestrict, a false positive) on
// `"literal" + std::string` at -O3.
template <class... Parts>
std::string concat(const Parts&... parts) {
  std::string s;
  (s.append(std::string_view(parts)), ...);
  return s;
}

// The most bytes of a field an error message quotes: a number or a name is far shorter,
// and a longer field is shown by its start and its length.
inline constexpr std::size_t kExcerptBytes = 32;

// 'text' in single quotes when it holds at most kExcerptBytes bytes; otherwise its first
// kExcerptBytes bytes, "...", and its length: 'xxxx...' (4000 bytes). A byte outside
// printable ASCII (0x20 to 0x7e) is written \xNN (lower-case hex), so at most
// 4 * kExcerptBytes + 40 characters come out whatever the field.
inline std::string quoted_excerpt(std::string_view text) {
  constexpr char kHex[] = "0123456789abcdef";
  const std::size_t shown = text.size() <= kExcerptBytes ? text.size() : kExcerptBytes;
  std::string out = "'";
  for (std::size_t i = 0; i < shown; ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if (byte >= 0x20 && byte <= 0x7e) {
      out += static_cast<char>(byte);
    } else {
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xf];
    }
  }
  if (shown < text.size()) {
    out += "...' (";
    out += std::to_string(text.size());
    out += " bytes)";
  } else {
    out += '\'';
  }
  return out;
}

// The shortest text that reads back as `v` (1e-12, not 9.9999999999999998e-13; inf, -inf, nan).
inline std::string shortest_text(double v) {
  char buffer[32];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  return ec == std::errc{} ? std::string(buffer, ptr) : std::string("?");
}

}  // namespace concerto::io
