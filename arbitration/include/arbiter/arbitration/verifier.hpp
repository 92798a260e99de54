#pragma once
// Verification: every command of a non-trusted behavior is checked once per tick before an
// arbitrator may hand it up (rules V1-V3). A rejected command makes its option fail.

#include <functional>
#include <string_view>

#include "arbiter/arbitration/fixed_string.hpp"
#include "arbiter/arbitration/time.hpp"

namespace arbiter::arbitration {

struct Verdict {
  bool accepted = true;
  Reason reason;

  static Verdict accept(std::string_view why = {}) noexcept { return Verdict{true, Reason(why)}; }
  static Verdict reject(std::string_view why) noexcept { return Verdict{false, Reason(why)}; }
  explicit operator bool() const noexcept { return accepted; }
};

/// The graph's verifier. It sees the environment, the command and the time, and must not
/// change the environment. An exception thrown by it rejects the command (V3).
template <typename Env, typename Cmd>
using Verifier = std::function<Verdict(const Env&, const Cmd&, Time)>;

/// The verifier of a graph that is given none: accepts every command.
template <typename Env, typename Cmd>
Verifier<Env, Cmd> acceptAll() {
  return [](const Env&, const Cmd&, Time) { return Verdict::accept(); };
}

}  // namespace arbiter::arbitration
