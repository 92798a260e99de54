// Static lint: stable ids on the example graphs and small structures.

#include <gtest/gtest.h>

#include <algorithm>

#include "arbiter/verification/lint.hpp"
#include "example_graphs.hpp"

namespace {

namespace arb = arbiter::arbitration;
namespace ex = arbiter::examples;
namespace ver = arbiter::verification;

std::vector<std::string> ids(const std::vector<ver::Finding>& findings) {
  std::vector<std::string> out;
  for (const auto& f : findings) out.push_back(f.id);
  return out;
}

bool contains(const std::vector<std::string>& v, const std::string& x) { return std::find(v.begin(), v.end(), x) != v.end(); }

TEST(Lint, ExampleGraphsRaiseTheirFindings) {
  for (const auto& g : arbiter::test::exampleGraphs()) {
    SCOPED_TRACE(g.file);
    const auto found = ids(ver::lint(g.structure));
    for (const auto& id : g.lint) EXPECT_TRUE(contains(found, id)) << id;
    if (g.lint.empty()) {
      EXPECT_TRUE(found.empty()) << (found.empty() ? std::string() : found.front());
    }
  }
}

TEST(Lint, NestedSafeStopIsNamed) {
  for (const auto& g : arbiter::test::exampleGraphs()) {
    if (g.file != "broken-safestop-nested.json") continue;
    const auto f = ver::lint(g.structure);
    ASSERT_FALSE(f.empty());
    EXPECT_NE(f[0].message.find("'SafeStop' is nested under it"), std::string::npos) << f[0].message;
  }
}

TEST(Lint, EmptyArbitratorDuplicateNamesAndUnreachableOptions) {
  using P = arb::PriorityArbitrator<ex::ScriptedWorld, ex::ManeuverCommand>;
  auto empty = std::make_shared<P>("Empty");
  auto inner = std::make_shared<P>("Inner");
  inner->addOption(std::make_shared<ex::ScriptedBehavior>("Stop", false, arb::Contracts::lastResort()))
      .addOption(ex::scripted("Never"));
  auto root = std::make_shared<P>("Root");
  root->addOption(empty).addOption(inner).addOption(ex::scripted("Twice")).addOption(ex::scripted("Twice")).addOption(ex::safeStop());
  const auto found = ids(ver::lint(arb::describe(*root)));
  EXPECT_TRUE(contains(found, "L007"));
  EXPECT_TRUE(contains(found, "L006"));
  EXPECT_TRUE(contains(found, "L004"));  // Never, behind Stop
  EXPECT_FALSE(contains(found, "L001"));
}

TEST(Lint, AlwaysInvocableNonInterruptableBeforeTheFallback) {
  using P = arb::PriorityArbitrator<ex::ScriptedWorld, ex::ManeuverCommand>;
  auto root = std::make_shared<P>("Root");
  root->addOption(std::make_shared<ex::ScriptedBehavior>("Cruise", false, arb::Contracts{.alwaysInvocable = true}))
      .addOption(ex::safeStop());
  EXPECT_TRUE(contains(ids(ver::lint(arb::describe(*root))), "L003"));
}

TEST(Lint, SharedInstanceInALiveGraph) {
  using P = arb::PriorityArbitrator<ex::ScriptedWorld, ex::ManeuverCommand>;
  auto shared = ex::scripted("Shared");
  auto a = std::make_shared<P>("A");
  a->addOption(shared);
  auto root = std::make_shared<P>("Root");
  root->addOption(a).addOption(shared).addOption(ex::safeStop());
  const auto found = ver::lintGraph(*root);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].id, "L005");
}

}  // namespace
