#pragma once
// Reading option values of the `arbiter` subcommands: a usage error names the option and the
// text that was given.

#include <charconv>
#include <stdexcept>
#include <string>
#include <string_view>

namespace arbiter::tools {

/// Bad usage (exit 2 with the usage text).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A whole non-negative number, all of the text.
template <class T>
T integerOption(std::string_view text, std::string_view option) {
  T v{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || end != text.data() + text.size()) {
    throw UsageError(std::string(option) + " needs a non-negative integer, not '" + std::string(text) + "'");
  }
  return v;
}

}  // namespace arbiter::tools
