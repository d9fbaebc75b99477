#pragma once
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "detail/base64.hpp"
#include "detail/file_bytes.hpp"
#include "detail/weld.hpp"
#include "read_options.hpp"
#include "triangle_mesh.hpp"

namespace raycontact {

namespace detail {

struct XmlTag {
  std::string name;  // "/Piece" for a closing tag
  std::map<std::string, std::string> attr;
  std::size_t content_begin = 0;  // first byte after '>'
  bool self_closing = false;
};

/// Minimal scanner for the subset of XML that VTK writes. A general XML library cannot be used:
/// VTK's raw appended data puts arbitrary bytes after '_', which is not well-formed XML.
class VtkXmlScanner {
 public:
  VtkXmlScanner(const std::string& text, const std::string& path) : s_(text), path_(path) {}
  /// Next tag, skipping comments and <?...?>; false at end of text.
  bool next(XmlTag& tag) {
    for (;;) {
      const std::size_t lt = s_.find('<', pos_);
      if (lt == std::string::npos) return false;
      if (s_.compare(lt, 4, "<!--") == 0) {
        const std::size_t e = s_.find("-->", lt);
        if (e == std::string::npos) throw Error(path_ + ": VTP: unterminated comment");
        pos_ = e + 3;
        continue;
      }
      if (s_.compare(lt, 2, "<?") == 0) {
        const std::size_t e = s_.find("?>", lt);
        if (e == std::string::npos) throw Error(path_ + ": VTP: unterminated <?");
        pos_ = e + 2;
        continue;
      }
      std::size_t p = lt + 1;
      tag = XmlTag{};
      while (p < s_.size() && !is_space(s_[p]) && s_[p] != '>' && s_[p] != '/') tag.name += s_[p++];
      if (p < s_.size() && s_[p] == '/' && tag.name.empty()) {
        ++p;
        tag.name = "/";
        while (p < s_.size() && !is_space(s_[p]) && s_[p] != '>') tag.name += s_[p++];
      }
      for (;;) {
        while (p < s_.size() && is_space(s_[p])) ++p;
        if (p >= s_.size()) throw Error(path_ + ": VTP: unterminated tag <" + tag.name);
        if (s_[p] == '>') {
          ++p;
          break;
        }
        if (s_[p] == '/') {
          tag.self_closing = true;
          ++p;
          continue;
        }
        std::string key;
        while (p < s_.size() && s_[p] != '=' && !is_space(s_[p]) && s_[p] != '>') key += s_[p++];
        while (p < s_.size() && is_space(s_[p])) ++p;
        if (p >= s_.size() || s_[p] != '=')
          throw Error(path_ + ": VTP: malformed attribute '" + key + "'");
        ++p;
        while (p < s_.size() && is_space(s_[p])) ++p;
        if (p >= s_.size() || (s_[p] != '"' && s_[p] != '\''))
          throw Error(path_ + ": VTP: unquoted attribute '" + key + "'");
        const char q = s_[p++];
        const std::size_t e = s_.find(q, p);
        if (e == std::string::npos)
          throw Error(path_ + ": VTP: unterminated attribute '" + key + "'");
        tag.attr[key] = s_.substr(p, e - p);
        p = e + 1;
      }
      tag.content_begin = p;
      pos_ = p;
      return true;
    }
  }
  [[nodiscard]] std::size_t pos() const { return pos_; }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
  const std::string& s_;
  const std::string& path_;
  std::size_t pos_ = 0;
};

struct VtkArrayRef {
  std::string type, format, name;
  std::size_t components = 1;
  std::size_t content_begin = 0, content_end = 0;  // inline data
  std::size_t offset = 0;                          // appended data
};

inline std::size_t vtk_type_size(const std::string& type, const std::string& path) {
  if (type == "Int8" || type == "UInt8") return 1;
  if (type == "Int16" || type == "UInt16") return 2;
  if (type == "Int32" || type == "UInt32" || type == "Float32") return 4;
  if (type == "Int64" || type == "UInt64" || type == "Float64") return 8;
  throw Error(path + ": VTP: unsupported DataArray type '" + type + "'");
}

inline double vtk_value(const char* p, const std::string& type, bool swap) {
  char b[8];
  const std::size_t size = vtk_type_size(type, std::string());
  std::memcpy(b, p, size);
  if (swap) std::reverse(b, b + size);
  if (type == "Float32") {
    float v;
    std::memcpy(&v, b, 4);
    return double(v);
  }
  if (type == "Float64") {
    double v;
    std::memcpy(&v, b, 8);
    return v;
  }
  if (type == "Int8") {
    std::int8_t v;
    std::memcpy(&v, b, 1);
    return double(v);
  }
  if (type == "UInt8") {
    std::uint8_t v;
    std::memcpy(&v, b, 1);
    return double(v);
  }
  if (type == "Int16") {
    std::int16_t v;
    std::memcpy(&v, b, 2);
    return double(v);
  }
  if (type == "UInt16") {
    std::uint16_t v;
    std::memcpy(&v, b, 2);
    return double(v);
  }
  if (type == "Int32") {
    std::int32_t v;
    std::memcpy(&v, b, 4);
    return double(v);
  }
  if (type == "UInt32") {
    std::uint32_t v;
    std::memcpy(&v, b, 4);
    return double(v);
  }
  if (type == "Int64") {
    std::int64_t v;
    std::memcpy(&v, b, 8);
    return double(v);
  }
  std::uint64_t v;
  std::memcpy(&v, b, 8);
  return double(v);
}

}  // namespace detail

/// Reads VTK XML PolyData (.vtp) polygons: ascii, inline binary (base64) and appended
/// (raw or base64) data, UInt32 or UInt64 headers, either byte order, several pieces.
/// Polygons are fan-triangulated; triangle strips are unpacked; verts and lines are ignored.
/// zlib/lz4-compressed files are rejected with an error saying how to re-save them.
template <class T>
TriangleMesh<T> parse_vtp(const std::string& text, const std::string& path,
                          const ReadOptions& opt = {}) {
  using detail::VtkArrayRef;
  if (text.empty()) throw Error(path + ": empty file");
  detail::VtkXmlScanner scan(text, path);
  detail::XmlTag tag;
  bool swap = false, header64 = false, saw_file = false;
  struct Piece {
    std::size_t n_points = 0, n_polys = 0, n_strips = 0;
    VtkArrayRef points, poly_conn, poly_off, strip_conn, strip_off;
    bool has_points = false;
  };
  std::vector<Piece> pieces;
  std::string section;  // Points, Polys, Strips, ... (the container of the current DataArray)
  std::size_t appended_begin = std::string::npos;
  std::string appended_encoding;
  while (scan.next(tag)) {
    if (tag.name == "VTKFile") {
      saw_file = true;
      if (tag.attr["type"] != "PolyData")
        throw Error(path + ": VTP: VTKFile type is '" + tag.attr["type"] + "', expected PolyData");
      swap = tag.attr["byte_order"] == "BigEndian";
      header64 = tag.attr["header_type"] == "UInt64";
      if (!tag.attr["compressor"].empty())
        throw Error(
            path + ": VTP: compressed data (" + tag.attr["compressor"] +
            ") is not supported; re-save it uncompressed (ParaView: Save Data, Data Mode Binary, "
            "Compressor Type None) or as STL");
    } else if (tag.name == "Piece") {
      Piece p;
      auto count = [&](const char* key) -> std::size_t {
        const std::string& v = tag.attr[key];
        if (v.empty()) return 0;
        long long n;
        if (!detail::parse_long(v.data(), v.data() + v.size(), n) || n < 0)
          throw Error(path + ": VTP: Piece " + key + "='" + v + "' is not a count");
        return std::size_t(n);
      };
      p.n_points = count("NumberOfPoints");
      p.n_polys = count("NumberOfPolys");
      p.n_strips = count("NumberOfStrips");
      pieces.push_back(p);
    } else if (tag.name == "Points" || tag.name == "Polys" || tag.name == "Strips" ||
               tag.name == "Verts" || tag.name == "Lines" || tag.name == "PointData" ||
               tag.name == "CellData" || tag.name == "FieldData") {
      section = tag.self_closing ? "" : tag.name;
    } else if (!tag.name.empty() && tag.name[0] == '/' && tag.name != "/DataArray") {
      section.clear();
    } else if (tag.name == "DataArray") {
      if (pieces.empty()) continue;  // FieldData outside a piece
      VtkArrayRef a;
      a.type = tag.attr["type"];
      a.format = tag.attr["format"];
      a.name = tag.attr["Name"];
      if (!tag.attr["NumberOfComponents"].empty()) {
        long long c;
        const std::string& v = tag.attr["NumberOfComponents"];
        if (!detail::parse_long(v.data(), v.data() + v.size(), c) || c < 1)
          throw Error(path + ": VTP: bad NumberOfComponents '" + v + "'");
        a.components = std::size_t(c);
      }
      if (a.format == "appended") {
        long long off;
        const std::string& v = tag.attr["offset"];
        if (!detail::parse_long(v.data(), v.data() + v.size(), off) || off < 0)
          throw Error(path + ": VTP: DataArray '" + a.name + "' has a bad offset '" + v + "'");
        a.offset = std::size_t(off);
      } else if (a.format == "ascii" || a.format == "binary") {
        if (!tag.self_closing) {
          a.content_begin = tag.content_begin;
          const std::size_t e = text.find("</DataArray>", tag.content_begin);
          if (e == std::string::npos)
            throw Error(path + ": VTP: DataArray '" + a.name + "' is not closed");
          a.content_end = e;
        } else {
          a.content_begin = a.content_end = tag.content_begin;
        }
      } else {
        throw Error(path + ": VTP: DataArray '" + a.name + "' has unknown format '" + a.format +
                    "'");
      }
      Piece& p = pieces.back();
      if (section == "Points")
        p.points = a, p.has_points = true;
      else if (section == "Polys" && a.name == "connectivity")
        p.poly_conn = a;
      else if (section == "Polys" && a.name == "offsets")
        p.poly_off = a;
      else if (section == "Strips" && a.name == "connectivity")
        p.strip_conn = a;
      else if (section == "Strips" && a.name == "offsets")
        p.strip_off = a;
    } else if (tag.name == "AppendedData") {
      appended_encoding = tag.attr["encoding"];
      const std::size_t us = text.find('_', tag.content_begin);
      if (us == std::string::npos) throw Error(path + ": VTP: AppendedData without '_' marker");
      appended_begin = us + 1;
      break;  // raw bytes follow: stop scanning
    }
  }
  if (!saw_file) throw Error(path + ": not a VTK XML file (no <VTKFile> element)");
  if (pieces.empty()) throw Error(path + ": VTP: no <Piece> element");

  const std::size_t hsize = header64 ? 8 : 4;
  auto decode = [&](const VtkArrayRef& a, std::size_t expect) -> std::vector<double> {
    std::vector<double> values;
    const std::string where =
        path + ": VTP: DataArray '" + (a.name.empty() ? a.type : a.name) + "'";
    if (a.format == "ascii") {
      detail::Tokenizer tok(text.data() + a.content_begin, text.data() + a.content_end);
      const char* f;
      const char* l;
      while (tok.next(f, l)) {
        double v;
        if (!detail::parse_double(f, l, v))
          throw Error(where + ": malformed number '" + detail::quote_token(f, l) + "'");
        values.push_back(v);
      }
    } else {
      const std::size_t tsize = detail::vtk_type_size(a.type, path);
      std::string bytes;
      std::size_t data_begin = 0, nbytes = 0;
      auto read_header = [&](const char* p) {
        std::uint64_t n = 0;
        if (header64) {
          char b[8];
          std::memcpy(b, p, 8);
          if (swap) std::reverse(b, b + 8);
          std::memcpy(&n, b, 8);
        } else {
          char b[4];
          std::memcpy(b, p, 4);
          if (swap) std::reverse(b, b + 4);
          std::uint32_t m;
          std::memcpy(&m, b, 4);
          n = m;
        }
        return n;
      };
      auto check_size = [&](std::uint64_t n) {
        if (n != std::uint64_t(expect) * tsize)
          throw Error(where + ": header says " + std::to_string(n) + " bytes, expected " +
                      std::to_string(std::uint64_t(expect) * tsize) +
                      " (wrong offset or corrupt data)");
        return std::size_t(n);
      };
      if (a.format == "appended" && appended_encoding == "raw") {
        if (appended_begin == std::string::npos)
          throw Error(where + ": appended format but no <AppendedData>");
        const std::size_t at = appended_begin + a.offset;
        if (at + hsize > text.size())
          throw Error(where + ": offset " + std::to_string(a.offset) +
                      " is past the end of the file");
        nbytes = check_size(read_header(text.data() + at));
        if (at + hsize + nbytes > text.size())
          throw Error(where + ": data runs past the end of the file (truncated)");
        bytes.assign(text.data() + at + hsize, nbytes);
        data_begin = 0;
      } else {
        std::size_t pos, end;
        if (a.format == "appended") {
          if (appended_begin == std::string::npos)
            throw Error(where + ": appended format but no <AppendedData>");
          if (appended_encoding != "base64")
            throw Error(where + ": unknown AppendedData encoding '" + appended_encoding + "'");
          pos = appended_begin + a.offset;
          end = text.size();
          if (pos > end)
            throw Error(where + ": offset " + std::to_string(a.offset) +
                        " is past the end of the file");
        } else {
          pos = a.content_begin;
          end = a.content_end;
        }
        if (!detail::base64_decode(text.data(), end, pos, hsize, bytes))
          throw Error(where + ": invalid or truncated base64 header");
        nbytes = check_size(read_header(bytes.data()));
        if (!detail::base64_decode(text.data(), end, pos, hsize + nbytes, bytes))
          throw Error(where + ": invalid or truncated base64 data");
        data_begin = hsize;
      }
      values.resize(nbytes / tsize);
      for (std::size_t i = 0; i < values.size(); ++i)
        values[i] = detail::vtk_value(bytes.data() + data_begin + i * tsize, a.type, swap);
    }
    if (values.size() != expect)
      throw Error(where + ": has " + std::to_string(values.size()) + " values, expected " +
                  std::to_string(expect));
    return values;
  };

  std::vector<std::array<double, 3>> points;
  std::vector<typename TriangleMesh<T>::Face> faces;
  for (std::size_t piece = 0; piece < pieces.size(); ++piece) {
    const Piece& p = pieces[piece];
    const std::size_t base = points.size();
    if (p.n_points > 0) {
      if (!p.has_points)
        throw Error(path + ": VTP: piece " + std::to_string(piece) + " has no <Points> array");
      if (p.points.components != 3) throw Error(path + ": VTP: Points must have 3 components");
      const std::vector<double> xyz = decode(p.points, 3 * p.n_points);
      for (std::size_t i = 0; i < p.n_points; ++i)
        points.push_back({xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]});
    }
    auto cells = [&](const VtkArrayRef& conn_ref, const VtkArrayRef& off_ref, std::size_t n,
                     bool strips) {
      if (n == 0) return;
      if (off_ref.type.empty() || conn_ref.type.empty())
        throw Error(path + ": VTP: piece " + std::to_string(piece) +
                    " lacks connectivity/offsets arrays");
      std::vector<double> off;
      // VTK writes n offsets (ends of cells); accept a leading 0 (n + 1 values) too.
      try {
        off = decode(off_ref, n);
      } catch (const Error&) {
        off = decode(off_ref, n + 1);
        off.erase(off.begin());
      }
      const double total = off.empty() ? 0.0 : off.back();
      if (!(total >= 0 && total < 4e9))
        throw Error(path + ": VTP: implausible offsets (last = " + std::to_string(total) + ")");
      const std::vector<double> conn = decode(conn_ref, std::size_t(total));
      std::size_t begin = 0;
      for (std::size_t c = 0; c < n; ++c) {
        const double e = off[c];
        if (!(e >= double(begin) && e <= total))
          throw Error(path + ": VTP: offsets are not increasing at cell " + std::to_string(c));
        const std::size_t end = std::size_t(e);
        std::vector<std::uint32_t> v;
        for (std::size_t k = begin; k < end; ++k) {
          const double id = conn[k];
          if (!(id >= 0 && id < double(p.n_points)))
            throw Error(path + ": VTP: cell " + std::to_string(c) + " references point " +
                        detail::number_text(id) + " but the piece has " +
                        std::to_string(p.n_points) + " points");
          v.push_back(std::uint32_t(base + std::size_t(id)));
        }
        if (strips) {
          for (std::size_t k = 0; k + 2 < v.size(); ++k)
            faces.push_back(k % 2 == 0 ? typename TriangleMesh<T>::Face{v[k], v[k + 1], v[k + 2]}
                                       : typename TriangleMesh<T>::Face{v[k + 1], v[k], v[k + 2]});
        } else {
          for (std::size_t k = 1; k + 1 < v.size(); ++k) faces.push_back({v[0], v[k], v[k + 1]});
        }
        begin = end;
      }
    };
    cells(p.poly_conn, p.poly_off, p.n_polys, false);
    cells(p.strip_conn, p.strip_off, p.n_strips, true);
  }
  return detail::indexed_mesh<T>(points, std::move(faces), opt, path);
}

/// Reads the file at `path` and parses it with parse_vtp (errors name the file).
template <class T>
TriangleMesh<T> read_vtp(const std::string& path, const ReadOptions& opt = {}) {
  return parse_vtp<T>(detail::read_file_bytes(path), path, opt);
}

/// One per-face array for write_vtp (components values per face, face-major).
struct VtpCellArray {
  std::string name;
  std::vector<double> values;
  int components = 1;
};

namespace detail {
/// The XML of VTK PolyData with `cells` cells of one kind ("Polys" or "Lines"): points, the
/// cells' connectivity and offsets, per-cell arrays and per-point arrays.
inline void write_polydata(const std::string& path, const std::vector<Vec3<double>>& points,
                           const char* kind, const std::vector<std::size_t>& connectivity,
                           const std::vector<std::size_t>& offsets,
                           const std::vector<VtpCellArray>& cell_arrays,
                           const std::vector<VtpCellArray>& point_arrays = {}) {
  for (const auto& a : cell_arrays)
    if (a.values.size() != offsets.size() * std::size_t(a.components))
      throw Error(path + ": cell array '" + a.name + "' has " + std::to_string(a.values.size()) +
                  " values for " + std::to_string(offsets.size()) + " cells");
  for (const auto& a : point_arrays)
    if (a.values.size() != points.size() * std::size_t(a.components))
      throw Error(path + ": point array '" + a.name + "' has " + std::to_string(a.values.size()) +
                  " values for " + std::to_string(points.size()) + " points");
  std::ofstream out(path);
  if (!out) throw Error(path + ": cannot open for writing");
  out << std::setprecision(std::numeric_limits<double>::max_digits10);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" "
         "byte_order=\"LittleEndian\">\n"
      << "<PolyData>\n<Piece NumberOfPoints=\"" << points.size() << "\" NumberOf" << kind << "=\""
      << offsets.size()
      << "\">\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& v : points) out << v.x << ' ' << v.y << ' ' << v.z << '\n';
  out << "</DataArray>\n</Points>\n<" << kind
      << ">\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  std::size_t c = 0;
  for (std::size_t off : offsets) {
    for (; c < off; ++c) out << connectivity[c] << (c + 1 < off ? ' ' : '\n');
  }
  out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t off : offsets) out << off << '\n';
  out << "</DataArray>\n</" << kind << ">\n<CellData>\n";
  const auto arrays = [&](const std::vector<VtpCellArray>& list) {
    for (const auto& a : list) {
      out << "<DataArray type=\"Float64\" Name=\"" << a.name << "\" NumberOfComponents=\""
          << a.components << "\" format=\"ascii\">\n";
      for (std::size_t i = 0; i < a.values.size(); ++i)
        out << a.values[i] << ((i + 1) % std::size_t(a.components) ? ' ' : '\n');
      out << "</DataArray>\n";
    }
  };
  arrays(cell_arrays);
  out << "</CellData>\n";
  if (!point_arrays.empty()) {
    out << "<PointData>\n";
    arrays(point_arrays);
    out << "</PointData>\n";
  }
  out << "</Piece>\n</PolyData>\n</VTKFile>\n";
  if (!out) throw Error(path + ": write failed");
}
}  // namespace detail

/// Writes the mesh as ASCII VTK XML PolyData with per-face (CellData) arrays, e.g. pressure in Pa,
/// depth in m, hit face index, region label: open it in ParaView and colour by the array.
template <class T>
void write_vtp(const std::string& path, const TriangleMesh<T>& mesh,
               const std::vector<VtpCellArray>& cell_arrays = {}) {
  std::vector<Vec3<double>> points;
  points.reserve(mesh.vertex_count());
  for (const auto& v : mesh.vertices()) points.push_back({double(v.x), double(v.y), double(v.z)});
  std::vector<std::size_t> connectivity, offsets;
  connectivity.reserve(3 * mesh.face_count());
  for (const auto& f : mesh.faces()) {
    connectivity.insert(connectivity.end(), {f[0], f[1], f[2]});
    offsets.push_back(connectivity.size());
  }
  detail::write_polydata(path, points, "Polys", connectivity, offsets, cell_arrays);
}

/// Writes polylines (e.g. ligament and muscle paths, in m) as ASCII VTK XML PolyData Lines with
/// per-line (CellData) arrays, e.g. force in N and strain, and per-point (PointData) arrays
/// (values for the lines' points in order).
inline void write_vtp_lines(const std::string& path,
                            const std::vector<std::vector<Vec3<double>>>& lines,
                            const std::vector<VtpCellArray>& cell_arrays = {},
                            const std::vector<VtpCellArray>& point_arrays = {}) {
  std::vector<Vec3<double>> points;
  std::vector<std::size_t> connectivity, offsets;
  for (const auto& line : lines) {
    for (const auto& p : line) {
      connectivity.push_back(points.size());
      points.push_back(p);
    }
    offsets.push_back(connectivity.size());
  }
  detail::write_polydata(path, points, "Lines", connectivity, offsets, cell_arrays, point_arrays);
}

/// One file of a ParaView time series: its time, its part (several files per time step), its
/// path relative to the .pvd.
struct PvdDataSet {
  double timestep;
  int part;
  std::string file;
};

/// Writes a ParaView collection (.pvd) of VTP files: open it in ParaView to play the series.
inline void write_pvd(const std::string& path, const std::vector<PvdDataSet>& sets) {
  std::ofstream out(path);
  if (!out) throw Error(path + ": cannot open for writing");
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const PvdDataSet& s : sets)
    out << "<DataSet timestep=\"" << s.timestep << "\" part=\"" << s.part << "\" file=\"" << s.file
        << "\"/>\n";
  out << "</Collection>\n</VTKFile>\n";
  if (!out) throw Error(path + ": write failed");
}

}  // namespace raycontact
