#pragma once
// Time in the kernel is always passed in explicitly; nothing here reads a clock, so a tick is a
// pure function of (graph state, environment, time) and replays exactly.

#include <chrono>

namespace arbiter::arbitration {

/// An instant, as seconds since an arbitrary epoch chosen by the caller (start of a run, a
/// scenario's t = 0, ...). Differences of two instants are durations of the same type.
using Time = std::chrono::duration<double>;

}  // namespace arbiter::arbitration
