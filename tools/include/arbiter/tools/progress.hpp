#pragma once
// Progress of long runs on a terminal: one line on standard error, rewritten in place, and
// erased when the run ends. Nothing at all when standard error is not a terminal (pipes, files,
// tests), so that output stays the same there.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <string>

namespace arbiter::tools {

class Progress {
 public:
  explicit Progress(std::string label) : label_(std::move(label)), on_(::isatty(STDERR_FILENO) == 1) {}
  ~Progress() { done(); }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Shows `what` after the label and the elapsed time, at most ten times a second.
  void show(const std::string& what) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    if (shown_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    shown_ = true;
    const double seconds = std::chrono::duration<double>(now - start_).count();
    std::fprintf(stderr, "\r%s %.0f s: %s\x1b[K", label_.c_str(), seconds, what.c_str());
    std::fflush(stderr);
  }
  /// A callback for the libraries' progress hooks.
  std::function<void(const std::string&)> callback() {
    if (!on_) return {};
    return [this](const std::string& what) { show(what); };
  }
  void done() {
    if (!on_ || !shown_) return;
    std::fprintf(stderr, "\r\x1b[K");
    std::fflush(stderr);
    shown_ = false;
  }

 private:
  std::string label_;
  bool on_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace arbiter::tools
