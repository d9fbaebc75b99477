#pragma once
#include <algorithm>
#include <cctype>
#include <string>

#include "obj.hpp"
#include "stl.hpp"
#include "vtp.hpp"

namespace raycontact {

/// Reads .stl, .obj or .vtp by file extension (case-insensitive).
template <class T>
TriangleMesh<T> read_mesh(const std::string& path, const ReadOptions& opt = {}) {
  const std::size_t dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == "stl") return read_stl<T>(path, opt);
  if (ext == "obj") return read_obj<T>(path, opt);
  if (ext == "vtp") return read_vtp<T>(path, opt);
  throw Error(path + ": unknown mesh format '." + ext + "' (supported: .stl, .obj, .vtp)");
}

}  // namespace raycontact
