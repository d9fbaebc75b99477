#pragma once
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "detail/file_bytes.hpp"
#include "detail/weld.hpp"
#include "read_options.hpp"
#include "triangle_mesh.hpp"

namespace raycontact {

namespace detail {

inline bool starts_with_solid(const std::string& bytes) {
  std::size_t i = 0;
  while (i < bytes.size() &&
         (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\r' || bytes[i] == '\n'))
    ++i;
  return bytes.compare(i, 5, "solid") == 0;
}

inline std::vector<std::array<double, 3>> parse_stl_binary(const std::string& bytes,
                                                           const std::string& path) {
  std::uint32_t count = 0;
  std::memcpy(&count, bytes.data() + 80, 4);
  std::vector<std::array<double, 3>> soup;
  soup.reserve(std::size_t(count) * 3);
  for (std::uint32_t f = 0; f < count; ++f) {
    const char* rec = bytes.data() + 84 + std::size_t(f) * 50;
    for (int k = 0; k < 3; ++k) {
      float xyz[3];
      std::memcpy(xyz, rec + 12 + 12 * k, 12);
      soup.push_back({double(xyz[0]), double(xyz[1]), double(xyz[2])});
    }
  }
  (void)path;
  return soup;
}

inline std::vector<std::array<double, 3>> parse_stl_ascii(const std::string& bytes,
                                                          const std::string& path) {
  Tokenizer tok(bytes.data(), bytes.data() + bytes.size());
  const char* a;
  const char* b;
  auto fail = [&](const std::string& what) -> Error {
    return Error(path + ":" + std::to_string(tok.line()) + ": ASCII STL: " + what);
  };
  auto token = [&](std::string_view want) {
    if (!tok.next(a, b)) throw fail("unexpected end of file, expected '" + std::string(want) + "'");
    if (std::string_view(a, std::size_t(b - a)) != want)
      throw fail("expected '" + std::string(want) + "', found '" + quote_token(a, b) + "'");
  };
  auto number = [&]() {
    if (!tok.next(a, b)) throw fail("unexpected end of file, expected a number");
    double v;
    if (!parse_double(a, b, v)) throw fail("malformed number '" + quote_token(a, b) + "'");
    return v;
  };
  std::vector<std::array<double, 3>> soup;
  bool in_solid = false;
  while (tok.next(a, b)) {
    const std::string_view word(a, std::size_t(b - a));
    if (word == "solid") {
      if (in_solid) throw fail("'solid' inside a solid (missing 'endsolid')");
      in_solid = true;
      tok.skip_line();
    } else if (word == "endsolid") {
      if (!in_solid) throw fail("'endsolid' without 'solid'");
      in_solid = false;
      tok.skip_line();
    } else if (word == "facet") {
      if (!in_solid) throw fail("'facet' outside a solid");
      token("normal");
      for (int k = 0; k < 3; ++k)
        (void)number();  // the stored normal is ignored: winding defines it
      token("outer");
      token("loop");
      std::vector<std::array<double, 3>> poly;
      for (;;) {
        if (!tok.next(a, b))
          throw fail("unexpected end of file inside a facet (missing 'endloop')");
        const std::string_view w(a, std::size_t(b - a));
        if (w == "endloop") break;
        if (w != "vertex")
          throw fail("expected 'vertex' or 'endloop', found '" + std::string(w.substr(0, 40)) +
                     "'");
        const double x = number(), y = number(), z = number();
        poly.push_back({x, y, z});
      }
      if (poly.size() < 3) throw fail("facet with " + std::to_string(poly.size()) + " vertices");
      token("endfacet");
      for (std::size_t k = 1; k + 1 < poly.size(); ++k) {  // fan-triangulate the rare n-gon facet
        soup.push_back(poly[0]);
        soup.push_back(poly[k]);
        soup.push_back(poly[k + 1]);
      }
    } else {
      throw fail("unexpected token '" + std::string(word.substr(0, 40)) + "'");
    }
  }
  if (in_solid) throw fail("missing 'endsolid' at end of file");
  return soup;
}

}  // namespace detail

/// Reads a binary or ASCII STL (auto-detected: a file is binary when its size is exactly
/// 84 + 50 * count, even if its 80-byte header starts with "solid"). Vertices are welded.
template <class T>
TriangleMesh<T> parse_stl(const std::string& bytes, const std::string& path,
                          const ReadOptions& opt = {}) {
  if (bytes.empty()) throw Error(path + ": empty file");
  if (bytes.size() >= 84) {
    std::uint32_t count = 0;
    std::memcpy(&count, bytes.data() + 80, 4);
    const std::uint64_t need = 84ull + 50ull * count;
    if (need == bytes.size())
      return detail::weld_soup<T>(detail::parse_stl_binary(bytes, path), opt, path);
    if (!detail::starts_with_solid(bytes))
      throw Error(path + ": binary STL declares " + std::to_string(count) + " triangles (" +
                  std::to_string(need) + " bytes) but the file has " +
                  std::to_string(bytes.size()) + " bytes: truncated or corrupt");
  } else if (!detail::starts_with_solid(bytes)) {
    throw Error(path + ": " + std::to_string(bytes.size()) +
                " bytes: too short for a binary STL (84-byte minimum) and not ASCII STL");
  }
  return detail::weld_soup<T>(detail::parse_stl_ascii(bytes, path), opt, path);
}

/// Reads the file at `path` and parses it with parse_stl (errors name the file).
template <class T>
TriangleMesh<T> read_stl(const std::string& path, const ReadOptions& opt = {}) {
  return parse_stl<T>(detail::read_file_bytes(path), path, opt);
}

/// Writes a binary STL (float precision), e.g. for generated geometry.
template <class T>
void write_stl(const std::string& path, const TriangleMesh<T>& mesh) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error(path + ": cannot open for writing");
  char header[80] = "raycontact binary STL";
  out.write(header, 80);
  const auto count = static_cast<std::uint32_t>(mesh.face_count());
  out.write(reinterpret_cast<const char*>(&count), 4);
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    float rec[12];
    const auto& n = mesh.normals()[f];
    rec[0] = float(n.x), rec[1] = float(n.y), rec[2] = float(n.z);
    for (int k = 0; k < 3; ++k) {
      const auto& v = mesh.vertices()[mesh.faces()[f][std::size_t(k)]];
      rec[3 + 3 * k] = float(v.x), rec[4 + 3 * k] = float(v.y), rec[5 + 3 * k] = float(v.z);
    }
    out.write(reinterpret_cast<const char*>(rec), sizeof rec);
    const std::uint16_t attr = 0;
    out.write(reinterpret_cast<const char*>(&attr), 2);
  }
  if (!out) throw Error(path + ": write failed");
}

}  // namespace raycontact
