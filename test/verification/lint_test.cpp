// Static lint: stable ids on the example graphs and small structures.

#include <gtest/gtest.h>

#include <algorithm>

#include "arbiter/verification/lint.hpp"
#include "example_graphs.hpp"
#include "graph_text.hpp"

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

namespace {

namespace ver2 = arbiter::verification;
using arbiter::test::graph;

std::vector<std::string> lintIds(const char* text) { return ids(ver2::lint(graph(text))); }

// Bug: L002 looked only for a last resort directly under the root; I2 names "an arbitrator
// that ends in one" too. Lint now uses the SMT engine's definition (shadow.hpp).
TEST(Lint, NestedShadowingIsL002) {
  for (const char* g : {"P(A, P(s1, LR!), F!)", "P(A, R(X, LR!), F!)", "P(A, S(LR!, B), F!)", "P(A, C[finite](c1, LR!), F!)",
                        "P(A, S(Enter, P(X, LR!)), F!)", "P(A, C(P(X, LR!), Y), F!)"}) {
    SCOPED_TRACE(g);
    EXPECT_TRUE(contains(lintIds(g), "L002"));
  }
}

TEST(Lint, NearMissesAreNotL002) {
  for (const char* g : {"P(A, S(B, LR!), F!)", "P(A, C(c1, LR!), F!)", "P(A, P(X, LR{inv,trusted}), F!)",
                        "P(A, C[d=2](c1, LR!), F!)", "P(A, R(X, LR{inv,nothrow}), F!)"}) {
    SCOPED_TRACE(g);
    EXPECT_FALSE(contains(lintIds(g), "L002"));
  }
}

TEST(Lint, TheMessageSaysFromWhichState) {
  const auto s = graph("P:Root(A, S:Seq(Enter, P:Trap(X, LR!)), SafeStop!)");
  const auto f = ver2::lint(s);
  const auto l002 = std::find_if(f.begin(), f.end(), [](const ver2::Finding& x) { return x.id == "L002"; });
  ASSERT_NE(l002, f.end());
  EXPECT_NE(l002->message.find("'Seq' is sure to decide"), std::string::npos) << l002->message;
  EXPECT_NE(l002->message.find("'Root' > 'Seq' > 'Trap'"), std::string::npos) << l002->message;
}

TEST(Lint, AFallbackReachableOnlyThroughANanCostIsAWarning) {
  const auto found = lintIds("P(A, C(c1, LR!), F!)");
  EXPECT_TRUE(contains(found, "L008"));
  EXPECT_FALSE(contains(found, "L002"));
  EXPECT_FALSE(contains(lintIds("P(A, C(c1, c2), F!)"), "L008"));
}

/// A chain: level k is priority(b_k, level k+1), the last level a last resort.
arbiter::arbitration::GraphStructure chain(std::size_t depth, arbiter::arbitration::NodeKind kind) {
  namespace a = arbiter::arbitration;
  a::GraphStructure s;
  const auto add = [&](a::NodeKind k, std::int32_t parent, std::string name) {
    a::NodeInfo n;
    n.kind = k;
    n.name = std::move(name);
    n.parent = parent;
    if (parent >= 0) {
      auto& p = s[static_cast<std::size_t>(parent)];
      n.indexInParent = static_cast<std::int32_t>(p.children.size());
      n.depth = p.depth + 1;
      p.children.push_back(static_cast<std::int32_t>(s.size()));
    }
    s.push_back(n);
    return static_cast<std::int32_t>(s.size() - 1);
  };
  const auto root = add(a::NodeKind::Priority, -1, "Root");
  auto parent = root;
  for (std::size_t k = 0; k < depth; ++k) {
    parent = add(kind, parent, "L" + std::to_string(k));
    add(a::NodeKind::Behavior, parent, "b" + std::to_string(k));
  }
  s[static_cast<std::size_t>(add(a::NodeKind::Behavior, parent, "LR"))].contracts = a::Contracts::lastResort();
  s[static_cast<std::size_t>(add(a::NodeKind::Behavior, root, "SafeStop"))].contracts = a::Contracts::lastResort();
  // pre-order: the chain was built depth first, but SafeStop comes after the whole chain
  a::validateStructure(s);
  return s;
}

TEST(Lint, DeepChainsOfShadowingArbitrators) {
  for (const auto kind : {arbiter::arbitration::NodeKind::Priority, arbiter::arbitration::NodeKind::Random}) {
    for (const std::size_t depth : {2u, 500u, 10000u}) {
      SCOPED_TRACE(std::to_string(depth));
      EXPECT_TRUE(contains(ids(ver2::lint(chain(depth, kind))), "L002"));
    }
  }
}

}  // namespace
