// The kernel's property suite (docs/properties.md): one RapidCheck property per rule family of
// docs/semantics.md, on random graphs and tick tables. Case counts and the seed come from
// RC_PARAMS (set by ctest, see CMakeLists.txt); a failure prints the shrunk graph and table.

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "arbiter/properties/properties.hpp"

namespace props = arbiter::properties;

namespace {

void checkProperty(const char* name) {
  const auto* property = props::findProperty(name);
  RC_ASSERT(property != nullptr);
  property->check(props::Scope{});
}

}  // namespace

#define ARBITER_KERNEL_PROPERTY(NAME) \
  RC_GTEST_PROP(KernelProperties, NAME, ()) { checkProperty(#NAME); }

ARBITER_KERNEL_PROPERTY(G_StateUpdate)
ARBITER_KERNEL_PROPERTY(S1_Snapshot)
ARBITER_KERNEL_PROPERTY(S3_NoExceptionEscapes)
ARBITER_KERNEL_PROPERTY(D_Decisions)
ARBITER_KERNEL_PROPERTY(I1_NeverNoDecision)
ARBITER_KERNEL_PROPERTY(I2_FallbackSelected)
ARBITER_KERNEL_PROPERTY(I2_FallbackNotShadowed)
ARBITER_KERNEL_PROPERTY(I3_CommitmentRespected)
ARBITER_KERNEL_PROPERTY(I4_OnlyApplicableSelected)
ARBITER_KERNEL_PROPERTY(I5_PriorityOrder)
ARBITER_KERNEL_PROPERTY(I5_SequenceProgress)
ARBITER_KERNEL_PROPERTY(I5_CostOrder)
ARBITER_KERNEL_PROPERTY(I5_RandomDraws)
ARBITER_KERNEL_PROPERTY(I6_Lifecycle)
ARBITER_KERNEL_PROPERTY(I6_LifecycleStateful)
ARBITER_KERNEL_PROPERTY(C_ContractMonitors)
ARBITER_KERNEL_PROPERTY(Determinism)
ARBITER_KERNEL_PROPERTY(Replay)
ARBITER_KERNEL_PROPERTY(Conformance)

// Every registered property has a test above.
TEST(KernelProperties, EveryPropertyIsTested) {
  EXPECT_EQ(props::allProperties().size(), 19u);
}
