#pragma once
/// Mathematical constants, per scalar type (C++17 has no std::numbers).

namespace raycontact {

/// pi, rounded to T.
template <class T>
inline constexpr T pi = T(3.14159265358979323846);

}  // namespace raycontact
