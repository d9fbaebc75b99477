#pragma once
#include <cstdint>
#include <string>

namespace raycontact::detail {

/// Decodes base64 from text[pos...] group by group until `want` bytes are produced or the text
/// ends. Padding may occur mid-stream (VTK sometimes encodes a header and its data separately);
/// whitespace is skipped. Returns false on an invalid character or when the text ends early.
inline bool base64_decode(const char* text, std::size_t size, std::size_t& pos, std::size_t want,
                          std::string& out) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    if (c == '=') return -2;
    if (c == ' ' || c == '\n' || c == '\r' || c == '\t') return -3;
    return -1;
  };
  while (out.size() < want) {
    int v[4];
    int n = 0;
    while (n < 4) {
      if (pos >= size) return false;
      const int x = value(text[pos++]);
      if (x == -3) continue;
      if (x == -1) return false;
      v[n++] = x;
    }
    if (v[0] < 0 || v[1] < 0) return false;
    out.push_back(char((v[0] << 2) | (v[1] >> 4)));
    if (v[2] >= 0) {
      out.push_back(char(((v[1] & 15) << 4) | (v[2] >> 2)));
      if (v[3] >= 0) out.push_back(char(((v[2] & 3) << 6) | v[3]));
    } else if (v[3] >= 0) {
      return false;
    }
  }
  return true;
}

}  // namespace raycontact::detail
