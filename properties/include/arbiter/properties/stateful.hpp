#pragma once
// I6 as a stateful RapidCheck test against a reference lifecycle model (see stateful.cpp).

#include "arbiter/properties/properties.hpp"

namespace arbiter::properties {

/// Property body (RapidCheck context): random ticks and resets, kernel against the model.
void statefulLifecycle(const Scope& scope);

}  // namespace arbiter::properties
