#pragma once
// P0 = priority(b1 {last resort, interruptable}, SafeStop): b1 never fails, so the fallback is
// shadowed although b1 is interruptable (docs/semantics.md, I2: flags do not matter).

#include <cstdint>

#include "arbiter/arbitration/trace.hpp"

namespace arbiter::properties::testing {

inline arbitration::GraphStructure shadowedFallback() {
  arbitration::GraphStructure s(3);
  s[0].name = "P0";
  s[0].kind = arbitration::NodeKind::Priority;
  s[0].children = {1, 2};
  for (std::int32_t i = 1; i <= 2; ++i) {
    auto& n = s[static_cast<std::size_t>(i)];
    n.parent = 0;
    n.indexInParent = i - 1;
    n.depth = 1;
    n.contracts = arbitration::Contracts::lastResort();
  }
  s[1].name = "b1";
  s[1].flags = arbitration::OptionFlag::Interruptable;
  s[2].name = "SafeStop";
  return s;
}

}  // namespace arbiter::properties::testing
