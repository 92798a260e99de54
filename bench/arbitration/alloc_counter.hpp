#pragma once
// Counts every global operator new of the program that links alloc_counter.cpp.
#include <cstdint>

namespace arbiter::bench {
std::uint64_t allocationCount() noexcept;
}
