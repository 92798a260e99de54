// The per-behavior time budget (behaviors/time_budget.hpp, docs/reliability.md): an overrun
// fails the option through the kernel's exception rules (docs/semantics.md S3, V1), never the
// tick. A fake clock makes each call "take" a scripted time.

#include <gtest/gtest.h>

#include <chrono>
#include <initializer_list>
#include <memory>
#include <string>

#include "arbiter/arbitration/arbitration.hpp"
#include "arbiter/behaviors/time_budget.hpp"

namespace {

namespace arb = arbiter::arbitration;
using arbiter::behaviors::BudgetOverrun;
using arbiter::behaviors::TimeBudget;
using arbiter::behaviors::withTimeBudget;
using namespace std::chrono_literals;

struct Env {};
using Cmd = int;

// A clock that each scripted call advances by the time the call is meant to take.
struct FakeClock {
  std::chrono::nanoseconds now{0};
  arbiter::behaviors::BudgetClock clock() {
    return [this] { return now; };
  }
};

std::shared_ptr<arb::Behavior<Env, Cmd>> scripted(const std::string& name, Cmd value, FakeClock& clock,
                                                  std::chrono::nanoseconds commandTakes,
                                                  std::chrono::nanoseconds invocationTakes = 0ns) {
  return arb::makeBehavior<Env, Cmd>(
      name,
      [&clock, invocationTakes](const Env&, arb::Time) {
        clock.now += invocationTakes;
        return true;
      },
      [](const Env&, arb::Time) { return false; },
      [&clock, commandTakes, value](const Env&, arb::Time) {
        clock.now += commandTakes;
        return value;
      });
}

std::shared_ptr<arb::Behavior<Env, Cmd>> safeStop() {
  return arb::makeBehavior<Env, Cmd>(
      "SafeStop", [](const Env&, arb::Time) { return true; }, [](const Env&, arb::Time) { return false; },
      [](const Env&, arb::Time) { return 0; }, arb::Contracts::lastResort());
}

// priority(options..., SafeStop)
std::unique_ptr<arb::Graph<Env, Cmd>> graphOf(std::initializer_list<std::shared_ptr<arb::Behavior<Env, Cmd>>> options) {
  auto root = std::make_shared<arb::PriorityArbitrator<Env, Cmd>>("Root");
  for (const auto& option : options) root->addOption(option);
  root->addOption(safeStop());
  return std::make_unique<arb::Graph<Env, Cmd>>(root);
}

const arb::NodeRecord& recordOf(const arb::Graph<Env, Cmd>& graph, const char* name) {
  return graph.trace().nodes[static_cast<std::size_t>(graph.indexOf(name))];
}

TEST(TimeBudget, CommandOverrunFailsTheOptionAndTheNextOneIsTaken_S3_V1) {
  FakeClock clock;
  auto slow = withTimeBudget<Env, Cmd>(scripted("Slow", 1, clock, 60ms), 50ms, clock.clock());
  auto fast = withTimeBudget<Env, Cmd>(scripted("Fast", 2, clock, 10ms), 50ms, clock.clock());
  const auto graph = graphOf({slow, fast});
  const auto decision = graph->tick(Env{}, arb::Time{0.0});
  ASSERT_TRUE(decision.decided());
  EXPECT_EQ(*decision.command, 2);
  const auto& slowRecord = recordOf(*graph, "Slow");
  EXPECT_EQ(slowRecord.outcome, arb::Outcome::CommandThrew);
  EXPECT_NE(slowRecord.exception.str().find("overran its time budget of 50"), std::string::npos)
      << slowRecord.exception.str();
  EXPECT_EQ(slow->overruns(), 1u);
  EXPECT_EQ(fast->overruns(), 0u);
}

TEST(TimeBudget, TheBudgetCoversAllCallsOfOneTickAndRestartsEachTick) {
  FakeClock clock;
  // 30 ms invocation + 30 ms command = 60 ms > 50 ms; each call alone is within the budget.
  auto slow = withTimeBudget<Env, Cmd>(scripted("Slow", 1, clock, 30ms, 30ms), 50ms, clock.clock());
  const auto graph = graphOf({slow});
  for (int k = 0; k < 3; ++k) {
    const auto decision = graph->tick(Env{}, arb::Time{static_cast<double>(k)});
    ASSERT_TRUE(decision.decided()) << "tick " << k;
    EXPECT_EQ(*decision.command, 0) << "tick " << k;  // SafeStop, every tick
  }
  EXPECT_EQ(slow->overruns(), 3u);
}

TEST(TimeBudget, AnInvocationOverrunCountsAsFalse_S3) {
  FakeClock clock;
  auto slow = withTimeBudget<Env, Cmd>(scripted("Slow", 1, clock, 0ms, 80ms), 50ms, clock.clock());
  const auto graph = graphOf({slow});
  const auto decision = graph->tick(Env{}, arb::Time{0.0});
  ASSERT_TRUE(decision.decided());
  EXPECT_EQ(*decision.command, 0);
  EXPECT_EQ(recordOf(*graph, "Slow").invocation, arb::Truth::False);
}

TEST(TimeBudget, WithinTheBudgetTheDecoratorIsTransparent) {
  FakeClock clock;
  auto ok = withTimeBudget<Env, Cmd>(scripted("Ok", 7, clock, 49ms), 50ms, clock.clock());
  EXPECT_EQ(ok->name(), "Ok");
  const auto graph = graphOf({ok});
  const auto decision = graph->tick(Env{}, arb::Time{0.0});
  ASSERT_TRUE(decision.decided());
  EXPECT_EQ(*decision.command, 7);
  EXPECT_EQ(ok->overruns(), 0u);
}

TEST(TimeBudget, RefusesNoThrowBehaviorsAndNonPositiveBudgets) {
  EXPECT_THROW((TimeBudget<Env, Cmd>(safeStop(), 50ms)), std::invalid_argument);
  FakeClock clock;
  EXPECT_THROW((TimeBudget<Env, Cmd>(scripted("X", 1, clock, 0ms), 0ms)), std::invalid_argument);
  EXPECT_THROW((TimeBudget<Env, Cmd>(nullptr, 50ms)), std::invalid_argument);
}

}  // namespace
