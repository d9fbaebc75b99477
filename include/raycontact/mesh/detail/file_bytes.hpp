#pragma once
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <system_error>

#include "../../core/error.hpp"

namespace raycontact::detail {

/// A number read from a file, for an error message: integral values as integers, anything
/// else (huge, fractional, NaN) as printed by %g, never through an out-of-range cast.
inline std::string number_text(double x) {
  if (std::isfinite(x) && std::abs(x) < 9e15 && x == std::floor(x))
    return std::to_string(static_cast<long long>(x));
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

/// Up to 40 bytes of a token for an error message, bytes outside printable ASCII as \xNN.
inline std::string quote_token(const char* first, const char* last) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (const char* p = first; p < last && p < first + 40; ++p) {
    const unsigned char c = static_cast<unsigned char>(*p);
    if (c >= 32 && c < 127)
      out += char(c);
    else
      out += std::string("\\x") + hex[c >> 4] + hex[c & 15];
  }
  return out;
}

/// Whole file as bytes; throws Error naming the file when it cannot be opened.
inline std::string read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open file (" + std::strerror(errno) + ")");
  std::string bytes;
  in.seekg(0, std::ios::end);
  const auto size = in.tellg();
  if (size < 0) throw Error(path + ": cannot determine the file size");
  bytes.resize(static_cast<std::size_t>(size));
  in.seekg(0, std::ios::beg);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!in) throw Error(path + ": read failed");
  return bytes;
}

/// Parses one whole token as a double (locale-independent); false when it is not a number.
inline bool parse_double(const char* first, const char* last, double& out) {
  if (first != last && *first == '+') ++first;
  const auto r = std::from_chars(first, last, out);
  if (r.ec ==
      std::errc::result_out_of_range) {  // over/underflow: keep the sign, let callers see inf/0
    out = std::strtod(std::string(first, last).c_str(), nullptr);
    return r.ptr == last;
  }
  return r.ec == std::errc() && r.ptr == last;
}

inline bool parse_long(const char* first, const char* last, long long& out) {
  if (first != last && *first == '+') ++first;
  const auto r = std::from_chars(first, last, out);
  return r.ec == std::errc() && r.ptr == last;
}

/// Line-oriented tokenizer over a byte buffer that tracks 1-based line numbers.
class Tokenizer {
 public:
  Tokenizer(const char* begin, const char* end) : p_(begin), end_(end) {}
  /// Next whitespace-separated token; false at end of input.
  bool next(const char*& first, const char*& last) {
    while (p_ < end_ && is_space(*p_)) {
      if (*p_ == '\n') ++line_;
      ++p_;
    }
    if (p_ >= end_) return false;
    first = p_;
    while (p_ < end_ && !is_space(*p_)) ++p_;
    last = p_;
    return true;
  }
  /// Skips the rest of the current line (e.g. the free-text name after "solid").
  void skip_line() {
    while (p_ < end_ && *p_ != '\n') ++p_;
  }
  [[nodiscard]] long line() const { return line_; }

 private:
  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
  }
  const char* p_;
  const char* end_;
  long line_ = 1;
};

}  // namespace raycontact::detail
