#pragma once
// What a behavior promises about itself (contracts) and how an arbitrator treats one of its
// options (flags). Both are small typed sets shared by every scheme.

#include <cstdint>
#include <string>

namespace arbiter::arbitration {

/// Promises a behavior declares. The static checks (lint, SMT, SPIN) may assume them; the
/// kernel monitors them at run time and records every breach in the decision trace
/// (docs/semantics.md, rules C1-C4).
struct Contracts {
  /// C1: invocation() always returns true.
  bool alwaysInvocable = false;
  /// C2: commitment() always returns false (the behavior holds on to nothing).
  bool neverCommits = false;
  /// C3: its commands are exempt from verification (a last resort such as SafeStop).
  bool trusted = false;
  /// C4: none of its calls throws.
  bool noThrow = false;

  friend bool operator==(const Contracts&, const Contracts&) = default;

  /// The contracts of a last-resort fallback: always invocable, trusted and no-throw.
  static constexpr Contracts lastResort() noexcept {
    return Contracts{.alwaysInvocable = true, .neverCommits = false, .trusted = true, .noThrow = true};
  }
};

/// A breach of a declared contract seen at run time (bit set).
enum class ContractViolation : std::uint8_t {
  None = 0,
  NotInvocable = 1u << 0,  ///< declared alwaysInvocable, invocation() returned false or threw
  Committed = 1u << 1,     ///< declared neverCommits, commitment() returned true
  Threw = 1u << 2,         ///< declared noThrow, a call threw
  CostNotFinite = 1u << 3, ///< a cost arbitrator declared finiteCost (C5), an estimate was NaN or threw
};

constexpr ContractViolation operator|(ContractViolation a, ContractViolation b) noexcept {
  return static_cast<ContractViolation>(static_cast<std::uint8_t>(a) | static_cast<std::uint8_t>(b));
}
constexpr bool has(ContractViolation set, ContractViolation v) noexcept {
  return (static_cast<std::uint8_t>(set) & static_cast<std::uint8_t>(v)) != 0;
}

/// One flag an arbitrator holds per option.
enum class OptionFlag : std::uint8_t {
  /// An active option may be pre-empted by a better applicable one although its commitment
  /// holds (docs/semantics.md, rule A4).
  Interruptable = 1u << 0,
};

/// The set of flags of one option. One type for every scheme, so the compiler checks them.
class OptionFlags {
 public:
  constexpr OptionFlags() noexcept = default;
  constexpr OptionFlags(OptionFlag flag) noexcept : bits_(static_cast<std::uint8_t>(flag)) {}  // NOLINT

  [[nodiscard]] constexpr bool has(OptionFlag flag) const noexcept {
    return (bits_ & static_cast<std::uint8_t>(flag)) != 0;
  }
  [[nodiscard]] constexpr bool interruptable() const noexcept { return has(OptionFlag::Interruptable); }
  [[nodiscard]] constexpr std::uint8_t bits() const noexcept { return bits_; }

  friend constexpr OptionFlags operator|(OptionFlags a, OptionFlags b) noexcept {
    OptionFlags r;
    r.bits_ = static_cast<std::uint8_t>(a.bits_ | b.bits_);
    return r;
  }
  friend constexpr bool operator==(OptionFlags, OptionFlags) noexcept = default;

 private:
  std::uint8_t bits_ = 0;
};

constexpr OptionFlags operator|(OptionFlag a, OptionFlag b) noexcept { return OptionFlags(a) | OptionFlags(b); }

}  // namespace arbiter::arbitration
