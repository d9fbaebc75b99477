#pragma once
#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include "detail/file_bytes.hpp"
#include "detail/weld.hpp"
#include "read_options.hpp"
#include "triangle_mesh.hpp"

namespace raycontact {

/// Reads the geometry of a Wavefront OBJ: `v` lines and `f` lines (v, v/vt, v//vn, v/vt/vn;
/// negative indices are relative to the last vertex). Polygons are fan-triangulated; other
/// records (vt, vn, g, o, s, usemtl, mtllib, l, comments) are ignored.
template <class T>
TriangleMesh<T> parse_obj(const std::string& bytes, const std::string& path,
                          const ReadOptions& opt = {}) {
  std::vector<std::array<double, 3>> points;
  std::vector<typename TriangleMesh<T>::Face> faces;
  std::size_t pos = 0;
  long line_no = 0;
  std::vector<long long> poly;
  while (pos < bytes.size()) {
    std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) eol = bytes.size();
    ++line_no;
    const char* first = bytes.data() + pos;
    const char* last = bytes.data() + eol;
    pos = eol + 1;
    auto fail = [&](const std::string& what) {
      return Error(path + ":" + std::to_string(line_no) + ": OBJ: " + what);
    };
    detail::Tokenizer tok(first, last);
    const char* a;
    const char* b;
    if (!tok.next(a, b)) continue;
    const std::string_view key(a, std::size_t(b - a));
    if (key == "v") {
      std::array<double, 3> p{};
      for (int k = 0; k < 3; ++k) {
        if (!tok.next(a, b)) throw fail("vertex with fewer than 3 coordinates");
        if (!detail::parse_double(a, b, p[std::size_t(k)]))
          throw fail("malformed number '" + detail::quote_token(a, b) + "'");
      }
      points.push_back(p);
    } else if (key == "f") {
      poly.clear();
      while (tok.next(a, b)) {
        const char* slash = std::find(a, b, '/');
        long long idx;
        if (!detail::parse_long(a, slash, idx) || idx == 0)
          throw fail("malformed face index '" + detail::quote_token(a, b) + "'");
        const long long n = static_cast<long long>(points.size());
        const long long zero_based = idx > 0 ? idx - 1 : n + idx;
        if (zero_based < 0 || zero_based >= n)
          throw fail("face index " + std::to_string(idx) + " out of range (" + std::to_string(n) +
                     " vertices defined so far)");
        poly.push_back(zero_based);
      }
      if (poly.size() < 3) throw fail("face with " + std::to_string(poly.size()) + " vertices");
      for (std::size_t k = 1; k + 1 < poly.size(); ++k)
        faces.push_back(
            {std::uint32_t(poly[0]), std::uint32_t(poly[k]), std::uint32_t(poly[k + 1])});
    }
  }
  return detail::indexed_mesh<T>(points, std::move(faces), opt, path);
}

/// Reads the file at `path` and parses it with parse_obj (errors name the file).
template <class T>
TriangleMesh<T> read_obj(const std::string& path, const ReadOptions& opt = {}) {
  return parse_obj<T>(detail::read_file_bytes(path), path, opt);
}

}  // namespace raycontact
