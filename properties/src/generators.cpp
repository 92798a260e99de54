#include "arbiter/properties/generators.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <ostream>
#include <sstream>
#include <utility>

namespace arbiter::properties {

namespace {

using arb::NodeKind;

// A tree before numbering: what genGraphStructure draws and shrinks.
struct Proto {
  NodeKind kind = NodeKind::Behavior;
  std::vector<Proto> children;
  bool interruptable = false;
  double weight = 1.0;
  double hysteresis = 0.0;
  double minDwell = 0.0;
  std::uint64_t seed = 0;
  arb::Contracts contracts;
};

rc::Gen<bool> rarely() { return rc::gen::weightedElement<bool>({{4, false}, {1, true}}); }

rc::Gen<NodeKind> genArbitratorKind(const ShapeConfig& config) {
  std::vector<NodeKind> kinds{NodeKind::Priority};
  if (config.allowSequence) kinds.push_back(NodeKind::Sequence);
  if (config.allowCost) kinds.push_back(NodeKind::Cost);
  if (config.allowRandom) kinds.push_back(NodeKind::Random);
  return rc::gen::elementOf(kinds);  // shrinks towards priority
}

rc::Gen<Proto> genProto(ShapeConfig config, int depth);

// Fills the scheme data and the options of an arbitrator proto.
void drawArbitrator(Proto& p, const ShapeConfig& config, int depth, int maxOptions) {
  if (p.kind == NodeKind::Cost) {
    p.hysteresis = *rc::gen::element(0.0, 1.0, 0.5, 2.5);
    p.minDwell = *rc::gen::element(0.0, 2.0, 3.0, 1.5);
  }
  if (p.kind == NodeKind::Random) p.seed = *rc::gen::arbitrary<std::uint64_t>();
  const int count = *rc::gen::inRange(config.allowEmpty ? 0 : 1, maxOptions + 1);
  p.children = *rc::gen::container<std::vector<Proto>>(static_cast<std::size_t>(count), genProto(config, depth + 1));
}

rc::Gen<Proto> genProto(ShapeConfig config, int depth) {
  return rc::gen::exec([config, depth] {
    Proto p;
    bool branch = false;
    if (depth < config.maxDepth) {
      const int perMille = depth == 0 ? 900 : config.branchPerMille / depth;
      branch = *rc::gen::inRange(0, 1000) < perMille;
    }
    // Flags and weights as an option (ignored for the root and for sequence steps).
    p.interruptable = *rarely();
    p.weight = *rc::gen::element(1.0, 2.0, 0.5, 3.0);
    if (branch) {
      p.kind = *genArbitratorKind(config);
      drawArbitrator(p, config, depth, config.maxWidth);
    } else if (config.allowContracts) {
      p.contracts.alwaysInvocable = *rarely();
      p.contracts.neverCommits = *rarely();
      p.contracts.trusted = *rarely();
      p.contracts.noThrow = *rarely();
    }
    return p;
  });
}

char kindLetter(NodeKind kind) {
  switch (kind) {
    case NodeKind::Priority: return 'P';
    case NodeKind::Sequence: return 'S';
    case NodeKind::Random: return 'R';
    case NodeKind::Cost: return 'C';
    case NodeKind::Behavior: return 'b';
  }
  return '?';
}

// Numbers the tree in pre-order, at most `budget` nodes.
void flatten(const Proto& p, std::int32_t parent, std::int32_t indexInParent, std::int32_t depth, NodeKind parentKind,
             arb::GraphStructure& out, std::size_t budget) {
  const auto index = static_cast<std::int32_t>(out.size());
  arb::NodeInfo info;
  info.kind = p.kind;
  info.name = std::string(1, kindLetter(p.kind)) + std::to_string(index);
  info.parent = parent;
  info.indexInParent = indexInParent;
  info.depth = depth;
  if (parent >= 0 && parentKind != NodeKind::Sequence && p.interruptable) info.flags = arb::OptionFlag::Interruptable;
  if (parentKind == NodeKind::Random) info.weight = p.weight;
  info.contracts = p.kind == NodeKind::Behavior ? p.contracts : arb::Contracts{};
  info.hysteresis = p.hysteresis;
  info.minDwell = p.minDwell;
  info.seed = p.seed;
  out.push_back(info);
  if (parent >= 0) out[static_cast<std::size_t>(parent)].children.push_back(index);
  std::int32_t k = 0;
  for (const auto& c : p.children) {
    if (out.size() >= budget) break;
    flatten(c, index, k++, depth + 1, p.kind, out, budget);
  }
}

}  // namespace

rc::Gen<arb::GraphStructure> genGraphStructure(ShapeConfig config) {
  if (config.maxDepth < 1) config.maxDepth = 1;
  if (config.maxWidth < 1) config.maxWidth = 1;
  if (config.maxNodes < 2) config.maxNodes = 2;
  if (!config.wellFormed) {
    return rc::gen::map(genProto(config, 0), [config](const Proto& p) {
      arb::GraphStructure s;
      flatten(p, -1, -1, 0, NodeKind::Behavior, s, static_cast<std::size_t>(config.maxNodes));
      return s;
    });
  }
  auto gen = rc::gen::exec([config] {
    Proto root;
    root.kind = NodeKind::Priority;
    const int count = *rc::gen::inRange(0, config.maxWidth);  // the fallback is the last option
    root.children = *rc::gen::container<std::vector<Proto>>(static_cast<std::size_t>(count), genProto(config, 1));
    const bool fallbackInterruptable = *rarely();
    return std::make_pair(root, fallbackInterruptable);
  });
  return rc::gen::map(gen, [config](const std::pair<Proto, bool>& drawn) {
    arb::GraphStructure s;
    flatten(drawn.first, -1, -1, 0, NodeKind::Behavior, s, static_cast<std::size_t>(config.maxNodes - 1));
    arb::NodeInfo fallback;
    fallback.name = "SafeStop";
    fallback.kind = NodeKind::Behavior;
    fallback.parent = 0;
    fallback.indexInParent = static_cast<std::int32_t>(s[0].children.size());
    fallback.depth = 1;
    fallback.contracts = arb::Contracts::lastResort();
    if (drawn.second) fallback.flags = arb::OptionFlag::Interruptable;
    s[0].children.push_back(static_cast<std::int32_t>(s.size()));
    s.push_back(std::move(fallback));
    return s;
  });
}

namespace {

rc::Gen<arb::LeafInputs> genLeaf(InputConfig config) {
  return rc::gen::exec([config] {
    arb::LeafInputs v;
    v.invocation = *rc::gen::arbitrary<bool>();
    v.commitment = *rc::gen::arbitrary<bool>();
    v.accepted = !*rarely();
    constexpr double inf = std::numeric_limits<double>::infinity();
    if (config.allowSpecialCosts) {
      v.cost = *rc::gen::weightedElement<double>({{6, 0.0}, {3, 1.0}, {3, 2.0}, {2, -1.0}, {2, 3.0}, {1, 0.5},
                                                  {1, inf}, {1, -inf}, {1, std::numeric_limits<double>::quiet_NaN()}});
    } else {
      v.cost = *rc::gen::weightedElement<double>({{6, 0.0}, {3, 1.0}, {3, 2.0}, {2, -1.0}, {2, 3.0}, {1, 0.5}});
    }
    if (config.allowFaults) {
      v.fault = *rc::gen::weightedElement<arb::Fault>({{17, arb::Fault::None},
                                                       {1, arb::Fault::InvocationThrows},
                                                       {1, arb::Fault::CommitmentThrows},
                                                       {1, arb::Fault::CommandThrows}});
      // A throwing cost estimator (K2) is a fault of the estimator, not of the behavior: no
      // contract of the behavior excludes it.
      v.costThrows = *rc::gen::weightedElement<bool>({{15, false}, {1, true}});
    }
    return v;
  });
}

}  // namespace

bool isLastResort(const arb::NodeInfo& node) noexcept {
  return node.kind == NodeKind::Behavior && node.contracts.alwaysInvocable && node.contracts.trusted &&
         node.contracts.noThrow;
}

bool isWellFormed(const arb::GraphStructure& s) noexcept {
  if (s.empty() || s[0].kind != NodeKind::Priority || s[0].children.empty()) return false;
  return isLastResort(s[static_cast<std::size_t>(s[0].children.back())]);
}

void enforceContracts(const arb::GraphStructure& s, arb::AbstractInputs& in) noexcept {
  for (std::size_t i = 0; i < s.size() && i < in.nodes.size(); ++i) {
    const auto& c = s[i].contracts;
    auto& v = in.nodes[i];
    if (c.alwaysInvocable) {
      v.invocation = true;
      if (v.fault == arb::Fault::InvocationThrows) v.fault = arb::Fault::None;
    }
    if (c.neverCommits) v.commitment = false;
    if (c.noThrow) v.fault = arb::Fault::None;
  }
}

rc::Gen<arb::AbstractInputs> genInputs(const arb::GraphStructure& structure, InputConfig config) {
  std::vector<std::size_t> leaves;
  for (std::size_t i = 0; i < structure.size(); ++i) {
    if (structure[i].kind == NodeKind::Behavior) leaves.push_back(i);
  }
  auto values = rc::gen::container<std::vector<arb::LeafInputs>>(leaves.size(), genLeaf(config));
  return rc::gen::map(values, [structure, leaves, config](const std::vector<arb::LeafInputs>& drawn) {
    arb::AbstractInputs in;
    in.nodes.resize(structure.size());
    for (std::size_t k = 0; k < leaves.size(); ++k) in.nodes[leaves[k]] = drawn[k];
    if (!config.breakContracts) enforceContracts(structure, in);
    return in;
  });
}

rc::Gen<arb::AbstractInputs> genInputs(const arb::GraphStructure& structure, const ShapeConfig& shape) {
  InputConfig config;
  config.allowFaults = shape.allowFaults;
  return genInputs(structure, config);
}

rc::Gen<std::vector<arb::AbstractInputs>> genTicks(const arb::GraphStructure& structure, int maxTicks,
                                                  InputConfig config) {
  if (maxTicks < 1) maxTicks = 1;
  return rc::gen::resize(maxTicks, rc::gen::nonEmpty(rc::gen::container<std::vector<arb::AbstractInputs>>(
                                       genInputs(structure, config))));
}

rc::Gen<arb::GraphState> genInvState(const arb::GraphStructure& structure) {
  return rc::gen::exec([structure] {
    const auto n = structure.size();
    arb::GraphState s;
    s.activeOption.assign(n, -1);
    s.activeSince.assign(n, 0.0);
    s.rng.assign(n, 0);
    // A node can be on a path iff a behavior can end it.
    std::vector<bool> reachesLeaf(n, false);
    for (std::size_t r = n; r-- > 0;) {
      if (structure[r].kind == NodeKind::Behavior) {
        reachesLeaf[r] = true;
        continue;
      }
      for (auto c : structure[r].children) reachesLeaf[r] = reachesLeaf[r] || reachesLeaf[static_cast<std::size_t>(c)];
    }
    for (std::size_t i = 0; i < n; ++i) {
      s.activeSince[i] = static_cast<double>(*rc::gen::inRange(0, static_cast<int>(kRestoredStart) + 1));
      s.rng[i] = structure[i].seed;
      if (structure[i].kind == NodeKind::Random && *rc::gen::arbitrary<bool>()) s.rng[i] = *rc::gen::arbitrary<std::uint64_t>();
    }
    s.tick = *rc::gen::inRange<std::uint64_t>(0, 50);
    s.rootInControl = n > 0 && reachesLeaf[0] && !*rarely();
    for (std::size_t i = 0; s.rootInControl && structure[i].kind != NodeKind::Behavior;) {
      std::vector<std::int32_t> options;
      for (std::size_t k = 0; k < structure[i].children.size(); ++k) {
        if (reachesLeaf[static_cast<std::size_t>(structure[i].children[k])]) options.push_back(static_cast<std::int32_t>(k));
      }
      const auto pick = options[static_cast<std::size_t>(*rc::gen::inRange<std::size_t>(0, options.size()))];
      s.activeOption[i] = pick;
      i = static_cast<std::size_t>(structure[i].children[static_cast<std::size_t>(pick)]);
    }
    // G1: only an arbitrator with an active option has a time.
    for (std::size_t i = 0; i < n; ++i) {
      if (s.activeOption[i] < 0) s.activeSince[i] = 0.0;
    }
    return s;
  });
}

// ----- text forms ----------------------------------------------------------------------

namespace {

std::string number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string contractsText(const arb::Contracts& c) {
  if (c == arb::Contracts::lastResort()) return "{last-resort}";
  std::string out;
  const auto add = [&](bool on, const char* what) {
    if (!on) return;
    out += out.empty() ? "{" : ",";
    out += what;
  };
  add(c.alwaysInvocable, "always-invocable");
  add(c.neverCommits, "never-commits");
  add(c.trusted, "trusted");
  add(c.noThrow, "no-throw");
  if (!out.empty()) out += "}";
  return out;
}

}  // namespace

std::string showStructure(const arb::GraphStructure& s) {
  std::ostringstream os;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto& n = s[i];
    os << '\n' << std::string(static_cast<std::size_t>(2 * std::max(0, n.depth + 1)), ' ') << n.name;
    if (n.kind != NodeKind::Behavior) os << ' ' << arb::toString(n.kind);
    if (n.name != std::string(1, kindLetter(n.kind)) + std::to_string(i)) os << " #" << i;
    if (n.flags.interruptable()) os << " [interruptable]";
    if (n.parent >= 0 && s[static_cast<std::size_t>(n.parent)].kind == NodeKind::Random) os << " w=" << number(n.weight);
    if (n.kind == NodeKind::Cost) os << " h=" << number(n.hysteresis) << " dwell=" << number(n.minDwell);
    if (n.kind == NodeKind::Random) os << " seed=" << n.seed;
    const auto contracts = contractsText(n.contracts);
    if (!contracts.empty()) os << ' ' << contracts;
    if (n.kind != NodeKind::Behavior && n.children.empty()) os << " (no options)";
  }
  return os.str();
}

namespace {

std::string leafText(const arb::LeafInputs& v) {
  std::string out;
  if (v.invocation) out += 'i';
  if (v.commitment) out += 'c';
  if (!v.accepted) out += 'x';
  if (v.cost != 0.0 || std::signbit(v.cost)) out += "$" + number(v.cost);
  switch (v.fault) {
    case arb::Fault::None: break;
    case arb::Fault::InvocationThrows: out += "!inv"; break;
    case arb::Fault::CommitmentThrows: out += "!com"; break;
    case arb::Fault::CommandThrows: out += "!cmd"; break;
  }
  if (v.costThrows) out += "!cost";
  return out;
}

}  // namespace

std::string showInputs(const arb::AbstractInputs& in) {
  std::string out;
  for (std::size_t i = 0; i < in.nodes.size(); ++i) {
    const auto text = leafText(in.nodes[i]);
    if (text.empty()) continue;
    if (!out.empty()) out += ' ';
    out += std::to_string(i) + '=' + text;
  }
  return out.empty() ? std::string("(nothing invocable or committed)") : out;
}

std::string showTicks(const std::vector<arb::AbstractInputs>& ticks) {
  std::string out = "  (per node index: i invocable, c committed, x rejected, $ cost, ! throws in inv/com/cmd/cost)";
  for (std::size_t k = 0; k < ticks.size(); ++k) out += "\n  tick " + std::to_string(k) + ": " + showInputs(ticks[k]);
  return out;
}

std::string showState(const arb::GraphState& s) {
  std::ostringstream os;
  os << "after tick " << s.tick << ": root " << (s.rootInControl ? "in control" : "not in control");
  bool first = true;
  for (std::size_t i = 0; i < s.activeOption.size(); ++i) {
    if (s.activeOption[i] < 0) continue;
    os << (first ? "; active (node:option@since) " : ", ") << i << ":" << s.activeOption[i] << "@" << number(s.activeSince[i]);
    first = false;
  }
  first = true;
  for (std::size_t i = 0; i < s.rng.size(); ++i) {
    if (s.rng[i] == 0) continue;
    os << (first ? "; rng " : ", ") << i << ":0x" << std::hex << s.rng[i] << std::dec;
    first = false;
  }
  return os.str();
}

}  // namespace arbiter::properties

namespace arbiter::arbitration {

void showValue(const GraphStructure& s, std::ostream& os) { os << properties::showStructure(s); }
void showValue(const AbstractInputs& in, std::ostream& os) { os << properties::showInputs(in); }
void showValue(const std::vector<AbstractInputs>& ticks, std::ostream& os) { os << properties::showTicks(ticks); }
void showValue(const GraphState& s, std::ostream& os) { os << properties::showState(s); }
void showValue(const LeafInputs& v, std::ostream& os) {
  const auto text = properties::leafText(v);
  os << (text.empty() ? std::string("-") : text);
}

std::ostream& operator<<(std::ostream& os, const GraphStructure& s) { return os << properties::showStructure(s); }
std::ostream& operator<<(std::ostream& os, const AbstractInputs& in) { return os << properties::showInputs(in); }
std::ostream& operator<<(std::ostream& os, const std::vector<AbstractInputs>& t) { return os << properties::showTicks(t); }
std::ostream& operator<<(std::ostream& os, const GraphState& s) { return os << properties::showState(s); }
std::ostream& operator<<(std::ostream& os, const LeafInputs& v) {
  showValue(v, os);
  return os;
}

}  // namespace arbiter::arbitration
