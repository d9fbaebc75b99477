#pragma once
#include <stdexcept>
#include <string>

namespace raycontact {

/// Bad user input at a host boundary (file, mesh, parameter); the message says where and what to
/// do.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace raycontact
