#pragma once
// A bounded, trivially copyable string for reasons and exception texts in the per-tick hot path:
// filling one never allocates, so a tick with trivially copyable commands stays allocation-free.

#include <algorithm>
#include <cstddef>
#include <ostream>
#include <string>
#include <string_view>

namespace arbiter::arbitration {

/// Holds up to N characters; longer input is truncated (the last kept characters become "...").
template <std::size_t N>
class FixedString {
 public:
  static constexpr std::size_t kCapacity = N;

  constexpr FixedString() noexcept : data_{} {}
  // Only the first size() characters of a string made from text are set: making one (a verdict,
  // a reason) then costs the text's length, not the capacity's.
  constexpr FixedString(std::string_view text) noexcept { assign(text); }  // NOLINT: implicit by design
  constexpr FixedString(const char* text) noexcept : FixedString(std::string_view(text)) {}  // NOLINT

  constexpr void assign(std::string_view text) noexcept {
    size_ = std::min(text.size(), N);
    std::copy_n(text.data(), size_, data_);
    if (text.size() > N && N >= 3) std::fill_n(data_ + N - 3, 3, '.');
  }
  constexpr void clear() noexcept { size_ = 0; }
  /// Appends as much of `text` as fits (truncation marked as in assign()).
  constexpr FixedString& append(std::string_view text) noexcept {
    const std::size_t room = N - size_;
    const std::size_t n = std::min(text.size(), room);
    std::copy_n(text.data(), n, data_ + size_);
    size_ += n;
    if (text.size() > room && N >= 3) std::fill_n(data_ + N - 3, 3, '.');
    return *this;
  }

  [[nodiscard]] constexpr std::string_view view() const noexcept { return {data_, size_}; }
  [[nodiscard]] std::string str() const { return std::string(view()); }
  [[nodiscard]] constexpr bool empty() const noexcept { return size_ == 0; }
  [[nodiscard]] constexpr std::size_t size() const noexcept { return size_; }
  constexpr operator std::string_view() const noexcept { return view(); }  // NOLINT

  friend constexpr bool operator==(const FixedString& a, const FixedString& b) noexcept {
    return a.view() == b.view();
  }
  friend std::ostream& operator<<(std::ostream& out, const FixedString& s) { return out << s.view(); }

 private:
  char data_[N];  // only the first size_ characters are ever read
  std::size_t size_ = 0;
};

/// Reasons given by verifiers and the kernel.
using Reason = FixedString<95>;
/// Text of an exception caught at a behavior boundary.
using ExceptionText = FixedString<127>;

}  // namespace arbiter::arbitration
