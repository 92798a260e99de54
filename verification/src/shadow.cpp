// The exact analysis of I2's "not shadowed" clause (shadow.hpp, docs/semantics.md section 11).
//
// A node's outcomes are computed from its options' outcomes by its scheme's rule. For priority,
// random and cost arbitrators the rule is a scan over the options, folded with a small monoid
// ("element": what the options so far contribute); prefix and suffix element sets per option
// let one option's outcomes be replaced (the option on the active path) in constant time.

#include "arbiter/verification/shadow.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace arbiter::verification {

namespace {

using Tuple = std::uint8_t;

constexpr bool inv(Tuple t) { return (t & kInvocable) != 0; }
constexpr bool cmt(Tuple t) { return (t & kCommitted) != 0; }
constexpr bool acc(Tuple t) { return (t & kAccepted) != 0; }
constexpr bool yieldsF(Tuple t) { return (t & kYieldsF) != 0; }
constexpr bool applicable(Tuple t) { return inv(t) || cmt(t); }
constexpr bool offers(Tuple t) { return applicable(t) && acc(t); }  // a candidate (A3, A6)
constexpr Outcomes one(unsigned t) { return static_cast<Outcomes>(1u << t); }

Tuple tuple(bool i, bool c, bool a, bool y) {
  return static_cast<Tuple>((i ? kInvocable : 0) | (c ? kCommitted : 0) | (a ? kAccepted : 0) | (a && y ? kYieldsF : 0));
}

template <typename Fn>
void forEach(Outcomes set, Fn&& fn) {
  for (unsigned t = 0; t < 16; ++t) {
    if ((set >> t) & 1u) fn(static_cast<Tuple>(t));
  }
}

// ----- the scan of priority, random and cost arbitrators --------------------------------------
// element = invocable-so-far | applicable-so-far << 1 | x << 2, with x
//   priority: the first candidate: 0 none, 1 one not yielding F, 2 one yielding F (P1);
//   random:   the candidates: 0 none, 1 exactly one and it yields F, 2 anything else (R2, R3);
//   cost:     bit 0 a costed candidate not yielding F, bit 1 a costed candidate yielding F (K1, K2).
using Elem = std::uint8_t;
using Elems = std::uint16_t;
constexpr Elem kIdentity = 0;

struct Scheme {
  arb::NodeKind kind = arb::NodeKind::Priority;
  bool finiteCost = false;
};

Elem element(bool i, bool a, unsigned x) { return static_cast<Elem>((i ? 1 : 0) | (a ? 2 : 0) | (x << 2)); }

Elems elementsOf(const Scheme& s, Tuple t) {
  const bool cand = offers(t);
  switch (s.kind) {
    case arb::NodeKind::Priority: return one(element(inv(t), applicable(t), cand ? (yieldsF(t) ? 2u : 1u) : 0u));
    case arb::NodeKind::Random: return one(element(inv(t), applicable(t), cand ? (yieldsF(t) ? 1u : 2u) : 0u));
    case arb::NodeKind::Cost: {
      if (!cand) return one(element(inv(t), applicable(t), 0));
      const Elems costed = one(element(inv(t), applicable(t), yieldsF(t) ? 2u : 1u));
      // K2: a candidate whose estimate is NaN (or whose estimator throws) is not costed, unless C5.
      return s.finiteCost ? costed : static_cast<Elems>(costed | one(element(inv(t), applicable(t), 0)));
    }
    default: return 0;
  }
}

Elem combine(arb::NodeKind kind, Elem a, Elem b) {
  const Elem flags = static_cast<Elem>((a | b) & 3);
  const unsigned xa = a >> 2;
  const unsigned xb = b >> 2;
  unsigned x = 0;
  switch (kind) {
    case arb::NodeKind::Priority: x = xa != 0 ? xa : xb; break;        // the first candidate stays first
    case arb::NodeKind::Random: x = xa == 0 ? xb : xb == 0 ? xa : 2; break;  // two candidates: not F for every draw
    case arb::NodeKind::Cost: x = xa | xb; break;
    default: break;
  }
  return static_cast<Elem>(flags | (x << 2));
}

Elems combineSets(arb::NodeKind kind, Elems a, Elems b) {
  Elems out = 0;
  for (unsigned x = 0; x < 16; ++x) {
    if (!((a >> x) & 1u)) continue;
    for (unsigned y = 0; y < 16; ++y) {
      if ((b >> y) & 1u) out = static_cast<Elems>(out | one(combine(kind, static_cast<Elem>(x), static_cast<Elem>(y))));
    }
  }
  return out;
}

/// held: 0 nothing held and accepted; 1 the held option is accepted and does not yield F; 2 it does.
int heldOf(bool interruptable, Tuple t) {
  if (interruptable || !cmt(t) || !acc(t)) return 0;  // A4 (a held option that fails falls through, A5)
  return yieldsF(t) ? 2 : 1;
}

Outcomes resultOf(const Scheme& s, Elem e, int held, bool active) {
  const bool i = (e & 1) != 0;
  const bool c = active && (e & 2) != 0;  // A2: some option applicable
  const unsigned x = e >> 2;
  if (held != 0) return one(tuple(i, c, true, held == 2));
  switch (s.kind) {
    case arb::NodeKind::Priority: return one(tuple(i, c, x != 0, x == 2));
    case arb::NodeKind::Random: return one(tuple(i, c, x != 0, x == 1));
    case arb::NodeKind::Cost: {
      Outcomes out = 0;
      if (x == 0) out = one(tuple(i, c, false, false));
      if (x & 1u) out = static_cast<Outcomes>(out | one(tuple(i, c, true, false)));  // K3: free costs, any costed one can win
      if (x & 2u) out = static_cast<Outcomes>(out | one(tuple(i, c, true, true)));
      return out;
    }
    default: return 0;
  }
}

// ----- sequences (Q2-Q4) -------------------------------------------------------------------------

Outcomes idleSequence(Outcomes first) {
  Outcomes out = 0;
  forEach(first, [&](Tuple t0) { out = static_cast<Outcomes>(out | one(tuple(inv(t0), false, inv(t0) && acc(t0), yieldsF(t0)))); });
  return out;
}

/// A sequence in control at step k: `current` the outcomes of step k (in control), `first` of
/// step 1 (unused when k = 0: then the first step is the current one), `next` of step k+1.
Outcomes activeSequence(bool atFirst, bool hasNext, Outcomes first, Outcomes next, Outcomes current) {
  Outcomes out = 0;
  const Outcomes nexts = hasNext ? next : one(0);
  forEach(current, [&](Tuple tk) {
    const Outcomes firsts = atFirst ? one(tk) : first;
    forEach(firsts, [&](Tuple t0) {
      forEach(nexts, [&](Tuple tn) {
        const bool committed = cmt(tk) || (hasNext && inv(tn));  // A2
        bool a = false;
        bool y = false;
        if (committed && cmt(tk)) {
          a = acc(tk);  // Q3: stay; Q4: abort if it fails
          y = yieldsF(tk);
        } else if (committed) {
          a = acc(tn);  // Q3: advance; Q4: abort if it fails
          y = yieldsF(tn);
        } else {
          a = inv(t0) && acc(t0);  // Q2: re-enter
          y = yieldsF(t0);
        }
        out = static_cast<Outcomes>(out | one(tuple(inv(t0), committed, a, y)));
      });
    });
  });
  return out;
}

}  // namespace

// ----- construction ------------------------------------------------------------------------------

std::vector<StateClass> stateClasses(const arb::GraphStructure& structure) {
  std::vector<StateClass> out{{}};
  for (std::size_t i = 0; i < structure.size(); ++i) {
    if (structure[i].kind == arb::NodeKind::Behavior) out.push_back({static_cast<std::int32_t>(i)});
  }
  return out;
}

namespace {

Outcomes behaviorOutcomes(const arb::NodeInfo& b, bool active, bool isFallback) {
  Outcomes out = 0;
  const auto& c = b.contracts;
  for (const bool i : {false, true}) {
    if (!i && c.alwaysInvocable) continue;  // C1
    for (const bool m : {false, true}) {
      if (m && (!active || c.neverCommits)) continue;  // A2: only asked of nodes in control; C2
      for (const bool a : {false, true}) {
        if (!a && c.trusted && c.noThrow) continue;  // V2 and C4: nothing can make it fail
        out = static_cast<Outcomes>(out | one(tuple(i, m, a, isFallback)));
      }
    }
  }
  return out;
}

Scheme schemeOf(const arb::NodeInfo& n) { return Scheme{n.kind, n.finiteCost}; }

}  // namespace

ShadowAnalysis::ShadowAnalysis(const arb::GraphStructure& structure, std::int32_t fallback)
    : s_(structure), fallback_(fallback) {
  arb::validateStructure(s_);
  const auto n = s_.size();
  idle_.assign(n, 0);
  prefix_.resize(n);
  suffix_.resize(n);
  active_.resize(n);
  for (std::size_t r = n; r-- > 0;) {  // reverse pre-order: options before their arbitrator
    const auto& info = s_[r];
    const auto index = static_cast<std::int32_t>(r);
    if (info.kind == arb::NodeKind::Behavior) {
      idle_[r] = behaviorOutcomes(info, false, index == fallback_);
      active_[r].push_back({behaviorOutcomes(info, true, index == fallback_), -1, -1});
      continue;
    }
    const auto k = info.children.size();
    if (info.kind == arb::NodeKind::Sequence) {
      idle_[r] = k == 0 ? one(0) : idleSequence(idle_[static_cast<std::size_t>(info.children[0])]);
    } else {
      const auto scheme = schemeOf(info);
      auto& pre = prefix_[r];
      auto& suf = suffix_[r];
      pre.assign(k + 1, one(kIdentity));
      suf.assign(k + 1, one(kIdentity));
      for (std::size_t j = 0; j < k; ++j) {
        Elems options = 0;
        forEach(idle_[static_cast<std::size_t>(info.children[j])], [&](Tuple t) { options = static_cast<Elems>(options | elementsOf(scheme, t)); });
        pre[j + 1] = combineSets(info.kind, pre[j], options);
      }
      for (std::size_t j = k; j-- > 0;) {
        Elems options = 0;
        forEach(idle_[static_cast<std::size_t>(info.children[j])], [&](Tuple t) { options = static_cast<Elems>(options | elementsOf(scheme, t)); });
        suf[j] = combineSets(info.kind, options, suf[j + 1]);
      }
      Outcomes out = 0;
      for (unsigned x = 0; x < 16; ++x) {
        if ((pre[k] >> x) & 1u) out = static_cast<Outcomes>(out | resultOf(scheme, static_cast<Elem>(x), 0, false));
      }
      idle_[r] = out;
    }
    // The distinct outcome sets of the states in which this arbitrator is in control.
    auto& mine = active_[r];
    for (std::size_t j = 0; j < k; ++j) {
      const auto& below = active_[static_cast<std::size_t>(info.children[j])];
      for (std::size_t e = 0; e < below.size(); ++e) {
        const auto mask = activeMask(index, static_cast<std::int32_t>(j), below[e].mask);
        const bool known = std::any_of(mine.begin(), mine.end(), [&](const Entry& x) { return x.mask == mask; });
        if (!known) mine.push_back({mask, static_cast<std::int32_t>(j), static_cast<std::int32_t>(e)});
      }
    }
  }
  decide();
}

Outcomes ShadowAnalysis::activeMask(std::int32_t node, std::int32_t option, Outcomes child) const {
  // Memoized on everything the result depends on: wide arbitrators repeat the same cases.
  static thread_local std::unordered_map<std::uint64_t, Outcomes> cache;
  if (cache.size() > (1u << 20)) cache.clear();
  const auto& info = s_[static_cast<std::size_t>(node)];
  const auto j = static_cast<std::size_t>(option);
  const auto k = info.children.size();
  std::uint64_t key = static_cast<std::uint64_t>(info.kind) | (static_cast<std::uint64_t>(child) << 5);
  if (info.kind == arb::NodeKind::Sequence) {
    const bool atFirst = j == 0;
    const bool hasNext = j + 1 < k;
    const Outcomes first = idle_[static_cast<std::size_t>(info.children[0])];
    const Outcomes next = hasNext ? idle_[static_cast<std::size_t>(info.children[j + 1])] : 0;
    key |= (atFirst ? 1ull : 0ull) << 3 | (hasNext ? 1ull : 0ull) << 4 | static_cast<std::uint64_t>(atFirst ? 0 : first) << 21 |
           static_cast<std::uint64_t>(next) << 37;
    if (const auto it = cache.find(key); it != cache.end()) return it->second;
    const auto out = activeSequence(atFirst, hasNext, first, next, child);
    cache.emplace(key, out);
    return out;
  }
  const auto scheme = schemeOf(info);
  const bool interruptable = s_[static_cast<std::size_t>(info.children[j])].flags.interruptable();
  const Elems before = prefix_[static_cast<std::size_t>(node)][j];
  const Elems after = suffix_[static_cast<std::size_t>(node)][j + 1];
  key |= (scheme.finiteCost ? 1ull : 0ull) << 3 | (interruptable ? 1ull : 0ull) << 4 | static_cast<std::uint64_t>(before) << 21 |
         static_cast<std::uint64_t>(after) << 37;
  if (const auto it = cache.find(key); it != cache.end()) return it->second;
  Outcomes out = 0;
  forEach(child, [&](Tuple t) {
    const int held = heldOf(interruptable, t);
    const Elems mid = combineSets(info.kind, combineSets(info.kind, before, elementsOf(scheme, t)), after);
    for (unsigned x = 0; x < 16; ++x) {
      if ((mid >> x) & 1u) out = static_cast<Outcomes>(out | resultOf(scheme, static_cast<Elem>(x), held, true));
    }
  });
  cache.emplace(key, out);
  return out;
}

// ----- queries -----------------------------------------------------------------------------------

namespace {

bool selectable(Outcomes root) {
  bool any = false;
  forEach(root, [&](Tuple t) { any = any || (offers(t) && yieldsF(t)); });  // D1: the root applicable and accepted
  return any;
}

bool sure(Outcomes set) {
  bool all = set != 0;
  forEach(set, [&](Tuple t) { all = all && offers(t); });
  return all;
}

}  // namespace

std::vector<std::int32_t> ShadowAnalysis::pathOf(StateClass state) const {
  std::vector<std::int32_t> path;
  for (std::int32_t i = state.leaf; i >= 0; i = s_[static_cast<std::size_t>(i)].parent) path.push_back(i);
  std::reverse(path.begin(), path.end());
  return path;
}

bool ShadowAnalysis::onPathOf(std::int32_t node, StateClass state) const {
  for (std::int32_t i = state.leaf; i >= 0; i = s_[static_cast<std::size_t>(i)].parent) {
    if (i == node) return true;
  }
  return false;
}

std::vector<Outcomes> ShadowAnalysis::pathMasks(StateClass state) const {
  std::vector<Outcomes> masks(s_.size(), 0);
  if (state.leaf < 0) return masks;
  const auto leaf = static_cast<std::size_t>(state.leaf);
  if (s_.at(leaf).kind != arb::NodeKind::Behavior) throw std::invalid_argument("shadow: a state class ends at a behavior");
  masks[leaf] = behaviorOutcomes(s_[leaf], true, state.leaf == fallback_);
  for (std::int32_t c = state.leaf; s_[static_cast<std::size_t>(c)].parent >= 0;) {
    const auto p = s_[static_cast<std::size_t>(c)].parent;
    masks[static_cast<std::size_t>(p)] = activeMask(p, s_[static_cast<std::size_t>(c)].indexInParent, masks[static_cast<std::size_t>(c)]);
    c = p;
  }
  return masks;
}

Outcomes ShadowAnalysis::outcomes(std::int32_t node, StateClass state) const {
  if (!onPathOf(node, state)) return idle_.at(static_cast<std::size_t>(node));
  return pathMasks(state)[static_cast<std::size_t>(node)];
}

bool ShadowAnalysis::sureToDecide(std::int32_t node, StateClass state) const { return sure(outcomes(node, state)); }

bool ShadowAnalysis::sureInEveryState(std::int32_t node) const {
  const auto i = static_cast<std::size_t>(node);
  if (!sure(idle_.at(i))) return false;
  return std::all_of(active_[i].begin(), active_[i].end(), [](const Entry& e) { return sure(e.mask); });
}

bool ShadowAnalysis::canSelectFallback(StateClass state) const {
  if (fallback_ < 0) return false;
  return selectable(state.leaf < 0 ? idle_[0] : pathMasks(state)[0]);
}

arb::GraphState ShadowAnalysis::stateOf(StateClass state) const {
  arb::GraphState g;
  const auto n = s_.size();
  g.activeOption.assign(n, -1);
  g.activeSince.assign(n, 0.0);
  for (const auto& info : s_) g.rng.push_back(info.seed);
  g.rootInControl = state.leaf >= 0;
  for (std::int32_t c = state.leaf; c >= 0 && s_[static_cast<std::size_t>(c)].parent >= 0; c = s_[static_cast<std::size_t>(c)].parent) {
    g.activeOption[static_cast<std::size_t>(s_[static_cast<std::size_t>(c)].parent)] = s_[static_cast<std::size_t>(c)].indexInParent;
  }
  return g;
}

StateClass ShadowAnalysis::classOf(const arb::GraphState& state) const {
  if (!state.rootInControl) return {};
  std::int32_t i = 0;
  while (s_[static_cast<std::size_t>(i)].kind != arb::NodeKind::Behavior) {
    const auto k = state.activeOption.at(static_cast<std::size_t>(i));
    if (k < 0 || static_cast<std::size_t>(k) >= s_[static_cast<std::size_t>(i)].children.size()) {
      throw std::invalid_argument("shadow: the state breaks Inv at '" + s_[static_cast<std::size_t>(i)].name + "'");
    }
    i = s_[static_cast<std::size_t>(i)].children[static_cast<std::size_t>(k)];
  }
  return {i};
}

std::string ShadowAnalysis::describe(StateClass state) const {
  if (state.leaf < 0) return "the initial state (nothing in control)";
  std::string text;
  for (const auto i : pathOf(state)) text += (text.empty() ? "'" : " > '") + s_[static_cast<std::size_t>(i)].name + "'";
  return "the state in which " + text + " is in control";
}

void ShadowAnalysis::decide() {
  verdict_ = ShadowVerdict{};
  verdict_.fallback = fallback_;
  verdict_.classes = 1;
  for (const auto& info : s_) verdict_.classes += info.kind == arb::NodeKind::Behavior ? 1 : 0;
  const auto& root = s_[0];
  if (fallback_ < 0) {
    verdict_.shadowed = true;
    verdict_.why = "the graph has no fallback (the root has no options, or its last options end in an empty arbitrator)";
    return;
  }
  std::optional<StateClass> found;
  if (!selectable(idle_[0])) {
    found = StateClass{};
  } else {
    const auto& entries = active_[0];
    for (std::size_t e = 0; e < entries.size() && !found; ++e) {
      if (selectable(entries[e].mask)) continue;
      // Follow the entry down to the behavior at the end of its path.
      std::int32_t node = 0;
      std::int32_t entry = static_cast<std::int32_t>(e);
      while (s_[static_cast<std::size_t>(node)].kind != arb::NodeKind::Behavior) {
        const auto& x = active_[static_cast<std::size_t>(node)][static_cast<std::size_t>(entry)];
        node = s_[static_cast<std::size_t>(node)].children[static_cast<std::size_t>(x.option)];
        entry = x.childEntry;
      }
      found = StateClass{node};
    }
  }
  if (!found) return;
  verdict_.shadowed = true;
  verdict_.at = *found;
  const auto where = describe(*found);
  const auto name = [&](std::int32_t i) { return "'" + s_[static_cast<std::size_t>(i)].name + "'"; };
  // F's branch: the root's option on the way to F.
  std::int32_t branch = fallback_;
  while (branch >= 0 && s_[static_cast<std::size_t>(branch)].parent > 0) branch = s_[static_cast<std::size_t>(branch)].parent;
  const auto path = pathMasks(*found);
  const auto maskOf = [&](std::int32_t c) { return onPathOf(c, *found) ? path[static_cast<std::size_t>(c)] : idle_[static_cast<std::size_t>(c)]; };
  for (const auto c : root.children) {
    if (c == branch) break;
    if (sure(maskOf(c))) {
      verdict_.decidedBy = c;
      verdict_.why = name(c) + " is sure to decide from " + where + " (applicable and accepted whatever the inputs), so " +
                     name(fallback_) + " is never selected from there";
      return;
    }
  }
  if (branch >= 0 && branch != fallback_) {
    bool yields = false;
    forEach(maskOf(branch), [&](Tuple t) { yields = yields || (offers(t) && yieldsF(t)); });
    if (!yields) {
      verdict_.why = name(branch) + ", the root's option on the way to " + name(fallback_) + ", never selects it from " + where +
                     (s_[static_cast<std::size_t>(branch)].kind == arb::NodeKind::Random || root.kind == arb::NodeKind::Random
                          ? " whatever its draws"
                          : "");
      return;
    }
  }
  verdict_.why = "no input selects " + name(fallback_) + " from " + where;
}

// ----- witnesses ---------------------------------------------------------------------------------

namespace {

/// The lowest tuple of a set (fewest bits: not invocable, not committed, failing first).
Tuple lowest(Outcomes set) {
  for (unsigned t = 0; t < 16; ++t) {
    if ((set >> t) & 1u) return static_cast<Tuple>(t);
  }
  throw std::logic_error("shadow: an empty outcome set");
}

double dwellEnd(const arb::GraphStructure& s) {
  double d = 0.0;
  for (const auto& info : s) {
    if (info.kind == arb::NodeKind::Cost) d = std::max(d, info.minDwell);
  }
  return d > 0.0 ? d + 1.0 : 0.0;  // every `since` of stateOf is 0: every dwell has ended
}

}  // namespace

void ShadowAnalysis::realize(std::int32_t top, std::uint8_t topTarget, const std::vector<Outcomes>& path,
                             const std::vector<char>& onPath, TickInputs& out) const {
  const auto maskOf = [&](std::int32_t c) {
    const auto i = static_cast<std::size_t>(c);
    return onPath[i] ? path[i] : idle_[i];
  };
  std::vector<std::pair<std::int32_t, Tuple>> stack{{top, topTarget}};
  while (!stack.empty()) {
    const auto [node, target] = stack.back();
    stack.pop_back();
    const auto i = static_cast<std::size_t>(node);
    const auto& info = s_[i];
    if (!((maskOf(node) >> target) & 1u)) throw std::logic_error("shadow: target outcome not possible at '" + info.name + "'");
    if (info.kind == arb::NodeKind::Behavior) {
      auto& v = out.inputs.nodes[i];
      v.invocation = inv(target);
      v.commitment = cmt(target);
      v.accepted = true;
      v.fault = arb::Fault::None;
      if (!acc(target)) {
        if (info.contracts.trusted) {
          v.fault = arb::Fault::CommandThrows;  // V2: only a throwing command fails a trusted behavior
        } else {
          v.accepted = false;
        }
      }
      continue;
    }
    const auto k = info.children.size();
    const auto child = [&](std::size_t j) { return info.children[j]; };
    std::vector<Tuple> targets(k, 0);
    std::vector<char> decided(k, 0);
    if (info.kind == arb::NodeKind::Sequence) {
      bool found = false;
      if (k > 0 && onPath[i]) {
        std::size_t a = 0;
        while (!onPath[static_cast<std::size_t>(child(a))]) ++a;
        const bool hasNext = a + 1 < k;
        forEach(maskOf(child(a)), [&](Tuple tk) {
          if (found) return;
          const Outcomes firsts = a == 0 ? one(tk) : maskOf(child(0));
          forEach(firsts, [&](Tuple t0) {
            if (found) return;
            forEach(hasNext ? maskOf(child(a + 1)) : one(0), [&](Tuple tn) {
              if (found) return;
              if ((activeSequence(a == 0, hasNext, one(t0), one(tn), one(tk)) >> target) & 1u) {
                found = true;
                targets[a] = tk;
                decided[a] = 1;
                if (a != 0) {
                  targets[0] = t0;
                  decided[0] = 1;
                }
                if (hasNext) {
                  targets[a + 1] = tn;
                  decided[a + 1] = 1;
                }
              }
            });
          });
        });
      } else if (k > 0) {
        forEach(maskOf(child(0)), [&](Tuple t0) {
          if (!found && ((idleSequence(one(t0)) >> target) & 1u)) {
            found = true;
            targets[0] = t0;
            decided[0] = 1;
          }
        });
      } else {
        found = target == 0;
      }
      if (!found) throw std::logic_error("shadow: no step outcomes give the target at '" + info.name + "'");
      for (std::size_t j = 0; j < k; ++j) stack.emplace_back(child(j), decided[j] ? targets[j] : lowest(maskOf(child(j))));
      continue;
    }

    // Priority, random, cost: choose the options' elements, then decompose the prefix and suffix.
    const auto scheme = schemeOf(info);
    const auto& pre = prefix_[i];
    const auto& suf = suffix_[i];
    std::vector<Elem> elems(k, kIdentity);
    std::size_t a = k;  // the option in control, if any
    for (std::size_t j = 0; j < k && onPath[i]; ++j) {
      if (onPath[static_cast<std::size_t>(child(j))]) a = j;
    }
    Elem before = kIdentity;  // element of options [0, a) (or of all options, when none is in control)
    Elem after = kIdentity;   // element of options (a, k)
    int held = 0;
    bool found = false;
    if (a < k) {
      const bool interruptable = s_[static_cast<std::size_t>(child(a))].flags.interruptable();
      forEach(maskOf(child(a)), [&](Tuple ta) {
        if (found) return;
        const int h = heldOf(interruptable, ta);
        const Elems mine = elementsOf(scheme, ta);
        for (unsigned e = 0; e < 16 && !found; ++e) {
          if (!((mine >> e) & 1u)) continue;
          for (unsigned p = 0; p < 16 && !found; ++p) {
            if (!((pre[a] >> p) & 1u)) continue;
            for (unsigned q = 0; q < 16 && !found; ++q) {
              if (!((suf[a + 1] >> q) & 1u)) continue;
              const Elem x = combine(info.kind, combine(info.kind, static_cast<Elem>(p), static_cast<Elem>(e)), static_cast<Elem>(q));
              if ((resultOf(scheme, x, h, true) >> target) & 1u) {
                found = true;
                targets[a] = ta;
                elems[a] = static_cast<Elem>(e);
                before = static_cast<Elem>(p);
                after = static_cast<Elem>(q);
                held = h;
              }
            }
          }
        }
      });
    } else {
      for (unsigned x = 0; x < 16 && !found; ++x) {
        if (((pre[k] >> x) & 1u) && ((resultOf(scheme, static_cast<Elem>(x), 0, onPath[i] != 0) >> target) & 1u)) {
          found = true;
          before = static_cast<Elem>(x);
        }
      }
    }
    if (!found) throw std::logic_error("shadow: no option outcomes give the target at '" + info.name + "'");
    // Peel option j off `rest`: find its outcome and element and the neighbouring element set's
    // member that combine to `rest` (on the left of it for the prefix, on the right for the suffix).
    const auto peel = [&](std::size_t j, Elems neighbours, bool optionOnTheRight, Elem& rest) {
      bool step = false;
      forEach(maskOf(child(j)), [&](Tuple t) {
        const Elems mine = elementsOf(scheme, t);
        for (unsigned e = 0; e < 16 && !step; ++e) {
          if (!((mine >> e) & 1u)) continue;
          for (unsigned p = 0; p < 16 && !step; ++p) {
            if (!((neighbours >> p) & 1u)) continue;
            const auto option = static_cast<Elem>(e);
            const auto other = static_cast<Elem>(p);
            if ((optionOnTheRight ? combine(info.kind, other, option) : combine(info.kind, option, other)) == rest) {
              step = true;
              targets[j] = t;
              elems[j] = option;
              rest = other;
            }
          }
        }
      });
      if (!step) throw std::logic_error("shadow: no decomposition of the options' scan at '" + info.name + "'");
    };
    for (std::size_t j = a; j-- > 0;) peel(j, pre[j], true, before);       // back to the identity
    for (std::size_t j = a + 1; j < k; ++j) peel(j, suf[j + 1], false, after);
    if (info.kind == arb::NodeKind::Cost) {
      // K3: the chosen winner costs 0, every other costed option more than twice the hysteresis
      // above it, and an option chosen not to be costed is NaN (K2).
      const double high = 2.0 * info.hysteresis + 2.0;
      bool winnerSet = held != 0 || !acc(target);
      for (std::size_t j = 0; j < k; ++j) {
        auto& cost = out.inputs.nodes[static_cast<std::size_t>(child(j))].cost;
        const bool costed = (elems[j] >> 2) != 0;
        if (!offers(targets[j])) {
          cost = 0.0;
        } else if (!costed) {
          cost = std::numeric_limits<double>::quiet_NaN();
        } else if (!winnerSet && yieldsF(targets[j]) == yieldsF(target)) {
          cost = 0.0;
          winnerSet = true;
        } else {
          cost = held != 0 ? 0.0 : high;
        }
      }
    }
    for (std::size_t j = 0; j < k; ++j) stack.emplace_back(child(j), targets[j]);
  }
}

std::vector<char> ShadowAnalysis::onPathFlags(StateClass state) const {
  std::vector<char> onPath(s_.size(), 0);
  for (const auto i : pathOf(state)) onPath[static_cast<std::size_t>(i)] = 1;
  return onPath;
}

std::optional<TickInputs> ShadowAnalysis::witness(StateClass state) const {
  if (!canSelectFallback(state)) return std::nullopt;
  const auto path = pathMasks(state);
  const auto onPath = onPathFlags(state);
  const Outcomes root = onPath[0] ? path[0] : idle_[0];
  Tuple target = 0;
  bool found = false;
  forEach(root, [&](Tuple t) {
    if (!found && offers(t) && yieldsF(t)) {
      target = t;
      found = true;
    }
  });
  TickInputs out;
  out.inputs.nodes.assign(s_.size(), arb::LeafInputs{});
  out.time = dwellEnd(s_);
  realize(0, target, path, onPath, out);
  return out;
}

TickInputs ShadowAnalysis::hostile(StateClass state) const {
  const auto path = pathMasks(state);
  const auto onPath = onPathFlags(state);
  const auto maskOf = [&](std::int32_t c) { return onPath[static_cast<std::size_t>(c)] ? path[static_cast<std::size_t>(c)] : idle_[static_cast<std::size_t>(c)]; };
  TickInputs out;
  out.inputs.nodes.assign(s_.size(), arb::LeafInputs{});
  out.time = dwellEnd(s_);
  const auto& root = s_[0];
  if (root.kind == arb::NodeKind::Behavior) {
    realize(0, lowest(maskOf(0)), path, onPath, out);
    return out;
  }
  std::int32_t branch = fallback_;
  while (branch >= 0 && s_[static_cast<std::size_t>(branch)].parent > 0) branch = s_[static_cast<std::size_t>(branch)].parent;
  for (const auto c : root.children) {
    // Options fail where they can; F's branch selects F where it can (each subtree on its own:
    // their inputs are independent).
    Tuple target = lowest(maskOf(c));
    bool good = false;
    forEach(maskOf(c), [&](Tuple t) {
      const bool wanted = c == branch ? offers(t) && yieldsF(t) : !offers(t);
      if (!good && wanted) {
        target = t;
        good = true;
      }
    });
    realize(c, target, path, onPath, out);
    if (root.kind == arb::NodeKind::Cost) {
      out.inputs.nodes[static_cast<std::size_t>(c)].cost = c == branch ? 0.0 : 2.0 * root.hysteresis + 2.0;
    }
  }
  return out;
}

}  // namespace arbiter::verification
