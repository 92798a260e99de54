#pragma once
// The arbitration kernel in one include. Semantics: docs/semantics.md.

#include "arbiter/arbitration/abstract.hpp"
#include "arbiter/arbitration/arbitrator.hpp"
#include "arbiter/arbitration/behavior.hpp"
#include "arbiter/arbitration/contracts.hpp"
#include "arbiter/arbitration/cost_arbitrator.hpp"
#include "arbiter/arbitration/describe.hpp"
#include "arbiter/arbitration/graph.hpp"
#include "arbiter/arbitration/node.hpp"
#include "arbiter/arbitration/print.hpp"
#include "arbiter/arbitration/priority_arbitrator.hpp"
#include "arbiter/arbitration/random_arbitrator.hpp"
#include "arbiter/arbitration/sequence_arbitrator.hpp"
#include "arbiter/arbitration/state.hpp"
#include "arbiter/arbitration/time.hpp"
#include "arbiter/arbitration/trace.hpp"
#include "arbiter/arbitration/verifier.hpp"
