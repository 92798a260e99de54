#pragma once
// Small helpers shared by the XML loaders (private to geometry/src).

#include <pugixml.hpp>

#include <charconv>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>

#include "arbiter/geometry/types.hpp"

namespace arbiter::geometry::detail {

/// Whole-string number parsing: "12abc", "" and out-of-range values are rejected.
template <typename T>
std::optional<T> parseNumber(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\n' || text.front() == '\t' ||
                           text.front() == '\r')) {
    text.remove_prefix(1);
  }
  while (!text.empty() && (text.back() == ' ' || text.back() == '\n' || text.back() == '\t' ||
                           text.back() == '\r')) {
    text.remove_suffix(1);
  }
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  T value{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size() || text.empty()) return std::nullopt;
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(value)) return std::nullopt;
  }
  return value;
}

/// 1-based line of a byte offset in a buffer (pugixml reports offsets).
inline long lineOfOffset(const char* buffer, std::size_t size, std::ptrdiff_t offset) {
  long line = 1;
  for (std::size_t i = 0; i < size && static_cast<std::ptrdiff_t>(i) < offset; ++i) {
    if (buffer[i] == '\n') ++line;
  }
  return line;
}

}  // namespace arbiter::geometry::detail
