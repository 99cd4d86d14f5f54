#include "scalar.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace tandem::model::detail {

namespace {

bool is_digit(char c) noexcept {
  return c >= '0' && c <= '9';
}

bool all_of(std::string_view s, bool (*pred)(char)) noexcept {
  if (s.empty()) return false;
  for (char c : s) {
    if (!pred(c)) return false;
  }
  return true;
}

bool is_octal(char c) noexcept {
  return c >= '0' && c <= '7';
}
bool is_hex(char c) noexcept {
  return is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
}

/// [-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?
bool is_float(std::string_view s) noexcept {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '-' || s[i] == '+')) ++i;
  std::size_t int_digits = 0;
  while (i < s.size() && is_digit(s[i])) ++i, ++int_digits;
  std::size_t frac_digits = 0;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && is_digit(s[i])) ++i, ++frac_digits;
  }
  if (int_digits == 0 && frac_digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '-' || s[i] == '+')) ++i;
    std::size_t exp_digits = 0;
    while (i < s.size() && is_digit(s[i])) ++i, ++exp_digits;
    if (exp_digits == 0) return false;
  }
  return i == s.size();
}

Value parse_float(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double d = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), d);
  if (ec == std::errc::result_out_of_range) {
    // from_chars leaves d untouched on overflow: decide by the exponent's sign.
    const bool tiny = s.find("e-") != std::string_view::npos || s.find("E-") != std::string_view::npos;
    const double mag = tiny ? 0.0 : std::numeric_limits<double>::infinity();
    return Value(!s.empty() && s.front() == '-' ? -mag : mag);
  }
  (void)ptr;
  return Value(d);
}

Value parse_integer(std::string_view s) {
  bool negative = false;
  std::string_view digits = s;
  if (!digits.empty() && (digits.front() == '-' || digits.front() == '+')) {
    negative = digits.front() == '-';
    digits.remove_prefix(1);
  }
  std::uint64_t magnitude = 0;
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), magnitude);
  (void)ptr;
  if (ec == std::errc::result_out_of_range) return parse_float(s);
  if (!negative) {
    if (magnitude <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
      return Value(static_cast<std::int64_t>(magnitude));
    }
    return Value(magnitude);
  }
  if (magnitude <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()) + 1) {
    return Value(static_cast<std::int64_t>(0 - magnitude));
  }
  return parse_float(s);
}

Value parse_radix(std::string_view digits, int base, std::string_view original) {
  std::uint64_t v = 0;
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v, base);
  (void)ptr;
  if (ec != std::errc{}) return Value(std::string(original));  // too large: keep it as text
  if (v <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
    return Value(static_cast<std::int64_t>(v));
  }
  return Value(v);
}

}  // namespace

bool is_plain_null(std::string_view s) noexcept {
  return s.empty() || s == "~" || s == "null" || s == "Null" || s == "NULL";
}

Value resolve_plain(std::string_view s) {
  if (is_plain_null(s)) return Value(nullptr);
  const char c = s.front();
  if (c == 't' || c == 'T' || c == 'f' || c == 'F') {
    if (s == "true" || s == "True" || s == "TRUE") return Value(true);
    if (s == "false" || s == "False" || s == "FALSE") return Value(false);
    return Value(std::string(s));
  }
  if (!(is_digit(c) || c == '-' || c == '+' || c == '.')) return Value(std::string(s));
  {
    std::string_view body = s;
    if (body.front() == '-' || body.front() == '+') body.remove_prefix(1);
    if (all_of(body, is_digit)) return parse_integer(s);
  }
  if (s.size() > 2 && s[0] == '0' && s[1] == 'o' && all_of(s.substr(2), is_octal))
    return parse_radix(s.substr(2), 8, s);
  if (s.size() > 2 && s[0] == '0' && s[1] == 'x' && all_of(s.substr(2), is_hex)) return parse_radix(s.substr(2), 16, s);
  if (is_float(s)) return parse_float(s);
  std::string_view inf = s;
  bool negative = false;
  if (!inf.empty() && (inf.front() == '-' || inf.front() == '+')) {
    negative = inf.front() == '-';
    inf.remove_prefix(1);
  }
  if (inf == ".inf" || inf == ".Inf" || inf == ".INF") {
    return Value(negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity());
  }
  if (s == ".nan" || s == ".NaN" || s == ".NAN") return Value(std::numeric_limits<double>::quiet_NaN());
  return Value(std::string(s));
}

namespace {

/// Decodes one UTF-8 code point at s[i]; returns its length (0 when invalid).
std::size_t decode(std::string_view s, std::size_t i, std::uint32_t& cp) noexcept {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
  const unsigned char c = b(0);
  if (c < 0x80) {
    cp = c;
    return 1;
  }
  std::size_t n = 0;
  std::uint32_t min = 0;
  if ((c & 0xE0) == 0xC0) {
    n = 2, cp = c & 0x1F, min = 0x80;
  } else if ((c & 0xF0) == 0xE0) {
    n = 3, cp = c & 0x0F, min = 0x800;
  } else if ((c & 0xF8) == 0xF0) {
    n = 4, cp = c & 0x07, min = 0x10000;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(k) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (b(k) & 0x3F);
  }
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  return n;
}

/// Printable in the YAML sense (what may appear unescaped in a quoted scalar), tab excluded.
bool printable(std::uint32_t cp) noexcept {
  if (cp < 0x20) return false;
  if (cp == 0x7F) return false;
  if (cp >= 0x80 && cp <= 0x9F) return false;
  if (cp == 0x2028 || cp == 0x2029) return false;  // line breaks for some YAML readers
  if (cp == 0xFEFF) return false;
  if (cp >= 0xD800 && cp <= 0xDFFF) return false;
  if (cp == 0xFFFE || cp == 0xFFFF) return false;
  return true;
}

bool all_printable(std::string_view s, bool allow_newline) noexcept {
  for (std::size_t i = 0; i < s.size();) {
    std::uint32_t cp = 0;
    const std::size_t n = decode(s, i, cp);
    if (n == 0) return false;
    if (!(printable(cp) || (allow_newline && cp == '\n'))) return false;
    i += n;
  }
  return true;
}

bool plain_safe(std::string_view s) {
  if (s.empty()) return false;
  if (!resolve_plain(s).is_string()) return false;
  const char first = s.front();
  if (std::strchr("-?:,[]{}#&*!|>'\"%@`. ", first) != nullptr) {
    // '.' only matters for "..." (a document end marker) and things like ".inf"; quote them all.
    return false;
  }
  if (s.back() == ' ' || s.back() == ':') return false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == ',' || c == '[' || c == ']' || c == '{' || c == '}') return false;
    if (c == ':' && i + 1 < s.size() && s[i + 1] == ' ') return false;
    if (c == '#' && i > 0 && s[i - 1] == ' ') return false;
  }
  return all_printable(s, false);
}

void append_quoted(std::string& out, std::string_view s) {
  out += '"';
  static constexpr char hex[] = "0123456789ABCDEF";
  for (std::size_t i = 0; i < s.size();) {
    std::uint32_t cp = 0;
    std::size_t n = decode(s, i, cp);
    if (n == 0) {  // not UTF-8 (never from the reader): keep the byte visible
      cp = static_cast<unsigned char>(s[i]);
      n = 1;
      out += "\\x";
      out += hex[cp >> 4];
      out += hex[cp & 0xF];
      i += n;
      continue;
    }
    switch (cp) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      case 0: out += "\\0"; break;
      default:
        if (printable(cp)) {
          out.append(s.substr(i, n));
        } else if (cp <= 0xFF) {
          out += "\\x";
          out += hex[cp >> 4];
          out += hex[cp & 0xF];
        } else {
          out += "\\u";
          for (int shift = 12; shift >= 0; shift -= 4) out += hex[(cp >> shift) & 0xF];
        }
    }
    i += n;
  }
  out += '"';
}

/// A literal block reads back exactly when: several lines, no line starts with a space or tab,
/// at least one line has text, and everything is printable.
bool block_safe(std::string_view s) {
  if (s.find('\n') == std::string_view::npos) return false;
  if (s.find_first_not_of('\n') == std::string_view::npos) return false;
  if (s.front() == '\n') return false;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t end = std::min(s.find('\n', start), s.size());
    const std::string_view line = s.substr(start, end - start);
    if (!line.empty() && (line.front() == ' ' || line.front() == '\t')) return false;
    for (char c : line) {
      if (c == '\t') return false;
    }
    start = end + 1;
  }
  return all_printable(s, true);
}

}  // namespace

void append_string(std::string& out, std::string_view text, int block_indent) {
  if (plain_safe(text)) {
    out.append(text);
    return;
  }
  if (block_indent >= 0 && block_safe(text)) {
    std::size_t trailing = 0;
    while (trailing < text.size() && text[text.size() - 1 - trailing] == '\n') ++trailing;
    out += trailing == 0 ? "|-" : trailing == 1 ? "|" : "|+";
    const std::string_view body = text.substr(0, text.size() - trailing);
    std::size_t start = 0;
    while (start <= body.size()) {
      const std::size_t end = std::min(body.find('\n', start), body.size());
      out += '\n';
      if (end > start) {
        out.append(static_cast<std::size_t>(block_indent), ' ');
        out.append(body.substr(start, end - start));
      }
      start = end + 1;
    }
    for (std::size_t k = 1; k < trailing; ++k) out += '\n';
    return;
  }
  append_quoted(out, text);
}

void append_double(std::string& out, double value, bool keep_float) {
  if (std::isnan(value)) {
    out += ".nan";
    return;
  }
  if (std::isinf(value)) {
    out += value < 0 ? "-.inf" : ".inf";
    return;
  }
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, value);
  (void)ec;
  std::string_view text(buf, static_cast<std::size_t>(ptr - buf));
  out.append(text);
  if (keep_float && text.find_first_of(".e") == std::string_view::npos) out += ".0";
}

std::size_t invalid_utf8(std::string_view text) noexcept {
  std::size_t i = 0;
  while (i < text.size()) {
    // ASCII fast path, 8 bytes at a time.
    if (i + 8 <= text.size()) {
      std::uint64_t chunk = 0;
      std::memcpy(&chunk, text.data() + i, 8);
      if ((chunk & 0x8080808080808080ull) == 0) {
        i += 8;
        continue;
      }
    }
    std::uint32_t cp = 0;
    const std::size_t n = decode(text, i, cp);
    if (n == 0) return i;
    i += n;
  }
  return std::string_view::npos;
}

}  // namespace tandem::model::detail
