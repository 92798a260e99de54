#pragma once
// A per-behavior time budget as a decorator (docs/reliability.md, "Time budget"): the calls a
// behavior makes in one tick (invocation, commitment, command) may together take at most its
// budget. A call that ends past the budget throws BudgetOverrun, which the kernel treats like
// any other exception of a behavior (docs/semantics.md S3, V1): an invocation or commitment that
// overran counts as false, a command that overran fails the option, and the arbitrator tries the
// next one. The tick itself never fails for it, and the kernel does not know about budgets.
//
// Lifecycle notifications (gainControl, loseControl) are not budgeted: they are bookkeeping and
// the kernel guards them already. Last resorts declared noThrow (C4) cannot carry a budget: an
// overrun would break their contract, so the constructor refuses them; a last resort has to be
// bounded in time by construction (SafeStop: a stop profile, no optimization).
//
// The clock is injectable so that tests and the fault campaign (`arbiter campaign`) can make a
// call "take" any time deterministically.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "arbiter/arbitration/behavior.hpp"

namespace arbiter::behaviors {

/// Thrown by TimeBudget when a behavior's calls of one tick exceed its budget.
class BudgetOverrun : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Monotonic time in nanoseconds.
using BudgetClock = std::function<std::chrono::nanoseconds()>;

inline BudgetClock steadyBudgetClock() {
  return [] {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch());
  };
}

template <typename Env, typename Cmd>
class TimeBudget final : public arbitration::Behavior<Env, Cmd> {
 public:
  using Inner = arbitration::Behavior<Env, Cmd>;

  /// Wraps `inner` (same name and contracts). Throws std::invalid_argument for a null inner, a
  /// budget that is not positive, or an inner behavior declared noThrow.
  TimeBudget(std::shared_ptr<Inner> inner, std::chrono::nanoseconds budget, BudgetClock clock = steadyBudgetClock())
      : Inner(checked(inner, budget).name(), checked(inner, budget).contracts()),
        inner_(std::move(inner)),
        budget_(budget),
        clock_(std::move(clock)) {
    if (!clock_) throw std::invalid_argument("arbiter: TimeBudget of '" + this->name() + "' needs a clock");
  }

  bool invocation(const Env& env, arbitration::Time now) override {
    return timed(now, "invocation", [&] { return inner_->invocation(env, now); });
  }
  bool commitment(const Env& env, arbitration::Time now) override {
    return timed(now, "commitment", [&] { return inner_->commitment(env, now); });
  }
  Cmd command(const Env& env, arbitration::Time now) override {
    return timed(now, "command", [&] { return inner_->command(env, now); });
  }
  void gainControl(const Env& env, arbitration::Time now) override { inner_->gainControl(env, now); }
  void loseControl(const Env& env, arbitration::Time now) override { inner_->loseControl(env, now); }

  [[nodiscard]] std::chrono::nanoseconds budget() const noexcept { return budget_; }
  /// Calls that ended past the budget so far.
  [[nodiscard]] std::uint64_t overruns() const noexcept { return overruns_; }
  [[nodiscard]] const Inner& inner() const noexcept { return *inner_; }

 private:
  static const Inner& checked(const std::shared_ptr<Inner>& inner, std::chrono::nanoseconds budget) {
    if (!inner) throw std::invalid_argument("arbiter: TimeBudget needs a behavior");
    if (budget <= std::chrono::nanoseconds::zero()) {
      throw std::invalid_argument("arbiter: the time budget of '" + inner->name() + "' must be positive");
    }
    if (inner->contracts().noThrow) {
      throw std::invalid_argument("arbiter: '" + inner->name() +
                                  "' is declared noThrow (C4); a time budget would make it throw");
    }
    return *inner;
  }

  template <typename F>
  auto timed(arbitration::Time now, const char* call, F&& f) {
    if (now != tickTime_) {  // a new tick: the budget starts afresh
      tickTime_ = now;
      used_ = std::chrono::nanoseconds::zero();
    }
    const auto start = clock_();
    auto result = f();
    used_ += clock_() - start;
    if (used_ > budget_) {
      ++overruns_;
      throw BudgetOverrun("'" + this->name() + "' overran its time budget of " +
                          std::to_string(std::chrono::duration<double, std::milli>(budget_).count()) + " ms in " +
                          call + " (" + std::to_string(std::chrono::duration<double, std::milli>(used_).count()) +
                          " ms used this tick)");
    }
    return result;
  }

  std::shared_ptr<Inner> inner_;
  std::chrono::nanoseconds budget_;
  BudgetClock clock_;
  arbitration::Time tickTime_{-1.0e300};
  std::chrono::nanoseconds used_{0};
  std::uint64_t overruns_ = 0;
};

/// Wraps a behavior in a TimeBudget.
template <typename Env, typename Cmd>
std::shared_ptr<TimeBudget<Env, Cmd>> withTimeBudget(std::shared_ptr<arbitration::Behavior<Env, Cmd>> behavior,
                                                      std::chrono::nanoseconds budget,
                                                      BudgetClock clock = steadyBudgetClock()) {
  return std::make_shared<TimeBudget<Env, Cmd>>(std::move(behavior), budget, std::move(clock));
}

}  // namespace arbiter::behaviors
