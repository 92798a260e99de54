// The SMT encoding of one tick (docs/verification.md, "The encoding"). The only file that
// includes z3++.h.
//
// Linear by construction: every node and every decision of an arbitrator gets one fresh
// constant, tied to its definition by one equation; no term is copied into another. Choices
// among options (active option, selection, random pick) are one-hot Booleans (all false =
// none): integer indices were 2-5x slower to solve.

#include "arbiter/verification/smt.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

#include <z3++.h>

#include "arbiter/verification/lint.hpp"
#include "arbiter/verification/replay.hpp"
#include "arbiter/verification/shadow.hpp"

namespace arbiter::verification {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// ----- exact rationals of doubles -----------------------------------------------------------

std::string timesTwo(std::string digits) {
  int carry = 0;
  for (auto it = digits.rbegin(); it != digits.rend(); ++it) {
    const int d = (*it - '0') * 2 + carry;
    *it = static_cast<char>('0' + d % 10);
    carry = d / 10;
  }
  if (carry) digits.insert(digits.begin(), static_cast<char>('0' + carry));
  return digits;
}

/// The exact value of a finite double as an SMT real.
z3::expr realOf(z3::context& ctx, double x) {
  if (!std::isfinite(x)) throw std::invalid_argument("smt: non-finite real value");
  if (x == std::floor(x) && std::fabs(x) < 1e15) return ctx.real_val(std::to_string(static_cast<long long>(x)).c_str());
  int exponent = 0;
  const double mantissa = std::frexp(x, &exponent);  // x = mantissa * 2^exponent, 0.5 <= |m| < 1
  auto m = static_cast<long long>(std::ldexp(mantissa, 53));
  exponent -= 53;
  std::string num = std::to_string(m < 0 ? -m : m);
  std::string den = "1";
  for (; exponent > 0; --exponent) num = timesTwo(num);
  for (; exponent < 0; ++exponent) den = timesTwo(den);
  const std::string text = (m < 0 ? "-" : "") + num + "/" + den;
  return ctx.real_val(text.c_str());
}

double doubleOf(const z3::expr& value) {
  if (value.is_numeral()) {
    const std::string text = value.get_decimal_string(20);
    return std::strtod(text.c_str(), nullptr);
  }
  return 0.0;
}

// ----- the encoding ---------------------------------------------------------------------------

struct Named {
  z3::expr expr;
  std::string description;
  std::int32_t node = -1;  ///< the arbitrator the violation concerns (export splits by it), -1 none
};

class Encoding {
 public:
  Encoding(z3::context& ctx, const arb::GraphStructure& s, Mutation mutation)
      : ctx_(ctx), s_(s), mutation_(mutation), now(ctx.real_const("t")), rootInControl(ctx.bool_const("rootInControl")),
        rootInControlNext(ctx.bool_const("next.rootInControl")) {
    declared_.push_back(now.decl());
    declared_.push_back(rootInControl.decl());
    declared_.push_back(rootInControlNext.decl());
    const auto n = s.size();
    for (std::size_t i = 0; i < n; ++i) {
      Node node;
      const auto id = std::to_string(i);
      node.w = boolVar("wasActive." + id);
      node.inv = boolVar("INV." + id);
      node.com = boolVar("COM." + id);
      node.cmt = boolVar("CMT." + id);
      node.app = boolVar("APP." + id);
      node.acc = boolVar("ACC." + id);
      node.onNew = boolVar("onNewPath." + id);
      node.wNext = boolVar("next.inControl." + id);
      if (isLeaf(i)) {
        node.in.inv = boolVar("in.inv." + id);
        node.in.com = boolVar("in.com." + id);
        node.in.acc = boolVar("in.acc." + id);
        node.in.ok = boolVar("in.ok." + id);
      } else {
        for (std::size_t k = 0; k < s[i].children.size(); ++k) {
          node.act.push_back(boolVar("state.active." + id + "." + std::to_string(k)));
          node.sel.push_back(boolVar("sel." + id + "." + std::to_string(k)));
        }
        node.since = realVar("state.since." + id);
        node.sinceNext = realVar("next.since." + id);
        node.hasActive = boolVar("hasActive." + id);
        node.selAny = boolVar("selAny." + id);
      }
      if (s[i].parent >= 0 && s[static_cast<std::size_t>(s[i].parent)].kind == arb::NodeKind::Cost) {
        node.in.cost = realVar("in.cost." + id);
        node.in.costOk = boolVar("in.costOk." + id);
      }
      if (s[i].kind == arb::NodeKind::Random) {
        for (std::size_t k = 0; k < s[i].children.size(); ++k) {
          node.in.pick.push_back(boolVar("in.pick." + id + "." + std::to_string(k)));
        }
      }
      nodes_.push_back(std::move(node));
    }
    for (std::size_t i = 0; i < n; ++i) define(i);
    defineNext();
  }

  // --- inputs and state, as plain z3 constants ---
  struct Inputs {
    std::optional<z3::expr> inv, com, acc, ok, cost, costOk;
    std::vector<z3::expr> pick;  // random arbitrators: one-hot pick
  };
  struct Node {
    std::optional<z3::expr> w, inv, com, cmt, app, acc, onNew, wNext;
    std::optional<z3::expr> since, sinceNext, hasActive, selAny;
    std::vector<z3::expr> act, sel, actNext;  // one-hot over the options (all false: none)
    Inputs in;
    // per option of this arbitrator (filled by define): held_k, cand_k, costed_k, eff_k (spec)
    std::vector<z3::expr> held, cand, costed, effSpec, earlierCand;
    std::optional<z3::expr> heldOk, committedSeq;
  };

  z3::context& ctx_;
  const arb::GraphStructure& s_;
  Mutation mutation_;
  z3::expr now;
  z3::expr rootInControl;
  z3::expr rootInControlNext;
  std::vector<Node> nodes_;
  std::vector<z3::expr> step;        // definitions and admissibility of random picks
  std::vector<z3::expr> contracts;   // C1, C2, C4 as input assumptions
  std::vector<z3::expr> invariant;   // Inv of the state before the tick
  std::vector<z3::expr> invariantNext;
  std::vector<std::int32_t> invariantNextNode;  // the arbitrator of each invariantNext entry
  std::vector<z3::func_decl> declared_;
  // Who each assertion belongs to, for local (sliced) queries: the node it defines, and
  // whether it is a link (G1 wasActive, A3 committed/applicable, G2 new path and next
  // state: it reads the parent) or part of the node's body (what it computes from its
  // options' summaries).
  struct Tag {
    std::int32_t owner = -1;
    bool link = false;
  };
  std::vector<Tag> stepTag, invariantTag, contractTag;
  std::int32_t owner_ = -1;
  bool link_ = false;

  [[nodiscard]] bool isLeaf(std::size_t i) const { return s_[i].kind == arb::NodeKind::Behavior; }
  [[nodiscard]] const Node& node(std::int32_t i) const { return nodes_[static_cast<std::size_t>(i)]; }
  [[nodiscard]] std::int32_t child(std::size_t i, std::size_t k) const { return s_[i].children[k]; }
  [[nodiscard]] z3::expr decided() const { return *nodes_[0].onNew; }

  [[nodiscard]] bool isArbitrator(std::size_t i) const { return !isLeaf(i); }

 private:
  z3::expr boolVar(const std::string& name) {
    auto e = ctx_.bool_const(name.c_str());
    declared_.push_back(e.decl());
    return e;
  }
  z3::expr intVar(const std::string& name) {
    auto e = ctx_.int_const(name.c_str());
    declared_.push_back(e.decl());
    return e;
  }
  z3::expr realVar(const std::string& name) {
    auto e = ctx_.real_const(name.c_str());
    declared_.push_back(e.decl());
    return e;
  }
  // A fresh constant equal to `value` (one equation per definition keeps the encoding linear).
  z3::expr fresh(const std::string& name, const z3::expr& value) {
    z3::expr c = value.is_bool() ? boolVar(name) : value.is_int() ? intVar(name) : realVar(name);
    addStep(c == value);
    return c;
  }
  z3::expr anyOf(const std::vector<z3::expr>& items) {
    z3::expr_vector v(ctx_);
    for (const auto& e : items) v.push_back(e);
    return items.empty() ? ctx_.bool_val(false) : items.size() == 1 ? items[0] : z3::mk_or(v);
  }
  z3::expr allOf(const std::vector<z3::expr>& items) {
    z3::expr_vector v(ctx_);
    for (const auto& e : items) v.push_back(e);
    return items.empty() ? ctx_.bool_val(true) : items.size() == 1 ? items[0] : z3::mk_and(v);
  }

  void addStep(const z3::expr& e) {
    step.push_back(e);
    stepTag.push_back({owner_, link_});
  }
  void addInv(const z3::expr& e) {
    invariant.push_back(e);
    invariantTag.push_back({owner_, false});
  }
  void addContract(const z3::expr& e) {
    contracts.push_back(e);
    contractTag.push_back({owner_, false});
  }

  /// Constraints: at most one of `b` is true, over a balanced tree: each inner node gets a
  /// fresh "some below" and the constraint that not both halves have one. Linear in size and
  /// logarithmic in depth: with a ladder (a linear chain of prefixes) z3's refutations walked
  /// the chain and wide arbitrators (hundreds of options) took quadratic time. Returns "some
  /// b is true".
  z3::expr atMostOne(const std::vector<z3::expr>& b, const std::string& name, std::vector<z3::expr>& into) {
    if (b.empty()) return ctx_.bool_val(false);
    const std::function<z3::expr(std::size_t, std::size_t)> some = [&](std::size_t lo, std::size_t hi) -> z3::expr {
      if (hi - lo == 1) return b[lo];
      const std::size_t mid = lo + (hi - lo) / 2;
      const z3::expr left = some(lo, mid);
      const z3::expr right = some(mid, hi);
      into.push_back(!(left && right));
      return fresh(name + "." + std::to_string(lo) + "-" + std::to_string(hi - 1), left || right);
    };
    return some(0, b.size());
  }

  /// For each k, "some of b[0..k) is true", over a balanced tree of fresh "some in this range"
  /// constants: the prefix before k is the disjunction of the at most log2(n) ranges left of
  /// k on its path to the root (a linear chain would make z3 walk it, see atMostOne).
  std::vector<z3::expr> somewhereBefore(const std::vector<z3::expr>& b, const std::string& name) {
    std::vector<z3::expr> before(b.size(), ctx_.bool_val(false));
    std::vector<std::vector<z3::expr>> parts(b.size());
    const std::function<z3::expr(std::size_t, std::size_t)> some = [&](std::size_t lo, std::size_t hi) -> z3::expr {
      if (hi - lo == 1) return b[lo];
      const std::size_t mid = lo + (hi - lo) / 2;
      const z3::expr left = some(lo, mid);
      const z3::expr right = some(mid, hi);
      for (std::size_t k = mid; k < hi; ++k) parts[k].push_back(left);  // the left half precedes the right half
      return fresh(name + "." + std::to_string(lo) + "-" + std::to_string(hi - 1), left || right);
    };
    if (!b.empty()) (void)some(0, b.size());
    for (std::size_t k = 0; k < b.size(); ++k) before[k] = anyOf(parts[k]);
    return before;
  }

  void define(std::size_t i) {
    const auto& info = s_[i];
    Node& n = nodes_[i];
    const auto id = std::to_string(i);
    const std::size_t count = info.children.size();

    owner_ = static_cast<std::int32_t>(i);
    link_ = true;
    // G1: in control before the tick.
    if (info.parent < 0) {
      addStep(*n.w == rootInControl);
    } else {
      const Node& p = nodes_[static_cast<std::size_t>(info.parent)];
      addStep(*n.w == (*p.w && p.act[static_cast<std::size_t>(info.indexInParent)]));
    }
    link_ = false;

    if (isLeaf(i)) {
      addStep(*n.inv == *n.in.inv);
      addStep(*n.com == *n.in.com);
      addStep(*n.acc == (info.contracts.trusted ? *n.in.ok : (*n.in.ok && *n.in.acc)));  // V1, V2
      if (info.contracts.alwaysInvocable) addContract(*n.in.inv);   // C1
      if (info.contracts.neverCommits) addContract(!*n.in.com);     // C2
      if (info.contracts.noThrow) addContract(*n.in.ok);            // C4
    } else {
      // G1 / Inv: an arbitrator in control has a valid active option, every other has none.
      std::vector<z3::expr> amo;
      const z3::expr some = atMostOne(n.act, "activeLadder." + id, amo);
      for (const auto& e : amo) addInv(e);
      addStep(*n.hasActive == some);
      addInv(*n.w == *n.hasActive);

      std::vector<z3::expr> childInv;
      std::vector<z3::expr> childApp;
      for (std::size_t k = 0; k < count; ++k) {
        childInv.push_back(*node(child(i, k)).inv);
        childApp.push_back(*node(child(i, k)).app);
      }
      // A1
      if (info.kind == arb::NodeKind::Sequence) {
        addStep(*n.inv == (count > 0 ? childInv[0] : ctx_.bool_val(false)));
      } else {
        addStep(*n.inv == anyOf(childInv));
      }
      // A2 / Q1
      if (info.kind == arb::NodeKind::Sequence) {
        std::vector<z3::expr> cases;
        for (std::size_t k = 0; k < count; ++k) {
          const auto& step_k = node(child(i, k));
          z3::expr go = *step_k.cmt;
          if (mutation_ != Mutation::SequenceNoAdvance && k + 1 < count) go = go || childInv[k + 1];
          cases.push_back(n.act[k] && go);
        }
        addStep(*n.com == anyOf(cases));
      } else {
        addStep(*n.com == (*n.hasActive && anyOf(childApp)));
      }
      defineSelection(i);
      owner_ = static_cast<std::int32_t>(i);
      link_ = false;
      addStep(*n.selAny == anyOf(n.sel));
      addStep(*n.acc == *n.selAny);  // A6
    }
    // A3
    link_ = true;
    if (mutation_ == Mutation::IgnoreCommitment) {
      addStep(*n.cmt == ctx_.bool_val(false));
    } else {
      addStep(*n.cmt == (*n.w && *n.com));
    }
    addStep(*n.app == (*n.cmt || *n.inv));
    link_ = false;
    (void)id;
  }

  void defineSelection(std::size_t i) {
    const auto& info = s_[i];
    Node& n = nodes_[i];
    const auto id = std::to_string(i);
    const std::size_t count = info.children.size();
    const auto name = [&](const char* what, std::size_t k) { return std::string(what) + "." + id + "." + std::to_string(k); };
    if (count == 0) {
      n.heldOk = ctx_.bool_val(false);
      n.committedSeq = ctx_.bool_val(false);
      return;
    }
    if (info.kind == arb::NodeKind::Sequence) {
      // Q2-Q4: committed, the step stays (its commitment holds) or the next one follows.
      n.committedSeq = fresh("seqCommitted." + id, *n.hasActive && *n.com);
      const auto& first = node(child(i, 0));
      for (std::size_t k = 0; k < count; ++k) {
        const auto& cur = node(child(i, k));
        z3::expr committedSel = n.act[k] && *cur.cmt && *cur.acc;
        if (k > 0 && mutation_ != Mutation::SequenceNoAdvance) {
          committedSel = committedSel || (n.act[k - 1] && !*node(child(i, k - 1)).cmt && *cur.acc);
        }
        const z3::expr entry = k == 0 ? (*first.inv && *first.acc) : ctx_.bool_val(false);
        addStep(n.sel[k] == z3::ite(*n.committedSeq, committedSel, entry));
      }
      n.heldOk = ctx_.bool_val(false);
      return;
    }

    // A4: the held option; K4: dwell.
    std::optional<z3::expr> dwell;
    if (info.kind == arb::NodeKind::Cost && info.minDwell > 0.0) {  // K4: no dwell when d = 0
      dwell = fresh("dwell." + id, now - *n.since < realOf(ctx_, info.minDwell));
    }
    std::vector<z3::expr> heldAccepted;
    for (std::size_t k = 0; k < count; ++k) {
      const auto& o = node(child(i, k));
      const auto& oi = s_[static_cast<std::size_t>(child(i, k))];
      z3::expr held = oi.flags.interruptable() ? ctx_.bool_val(false) : (n.act[k] && *o.cmt);
      if (dwell) held = held || (n.act[k] && *dwell && *o.app);
      if (mutation_ == Mutation::NoHold) held = ctx_.bool_val(false);
      n.held.push_back(fresh(name("held", k), held));
      heldAccepted.push_back(n.held.back() && *o.acc);
      n.cand.push_back(fresh(name("cand", k), mutation_ == Mutation::SelectUnverified ? *o.app : *o.app && *o.acc));
    }
    n.heldOk = fresh("heldOk." + id, anyOf(heldAccepted));

    std::vector<z3::expr> rest;  // the selection when nothing is held, one-hot
    switch (info.kind) {
      case arb::NodeKind::Priority: {  // P1: the first candidate
        const auto before = somewhereBefore(n.cand, "candBefore." + id);
        for (std::size_t k = 0; k < count; ++k) {
          rest.push_back(mutation_ == Mutation::PriorityEveryCandidate ? n.cand[k] : n.cand[k] && !before[k]);
        }
        // For I5 (not the selection): "an earlier option is a candidate", built anew so that
        // the property does not reuse the selection's terms.
        n.earlierCand = somewhereBefore(n.cand, "spec.earlierCand." + id);
        break;
      }
      case arb::NodeKind::Cost: {  // K1-K3: the kernel's scan, the last option taken wins
        z3::expr anyTaken = ctx_.bool_val(false);
        z3::expr bestCost = ctx_.real_val(0);
        const z3::expr h = realOf(ctx_, info.hysteresis);
        std::vector<z3::expr> take;
        for (std::size_t k = 0; k < count; ++k) {
          const auto& o = node(child(i, k));
          if (info.finiteCost) addContract(*o.in.costOk);  // C5: every estimate is a number
          n.costed.push_back(fresh(name("costed", k), n.cand[k] && *o.in.costOk));
          n.effSpec.push_back(fresh(name("eff", k), *o.in.cost - z3::ite(n.act[k], h, ctx_.real_val(0))));
          const z3::expr eff = mutation_ == Mutation::IgnoreHysteresis ? *o.in.cost : n.effSpec.back();
          take.push_back(fresh(name("take", k), n.costed[k] && (!anyTaken || eff < bestCost || (eff == bestCost && n.act[k]))));
          anyTaken = fresh(name("anyTaken", k), anyTaken || take[k]);
          bestCost = fresh(name("bestCost", k), z3::ite(take[k], eff, bestCost));
        }
        z3::expr later = ctx_.bool_val(false);
        rest.assign(count, ctx_.bool_val(false));
        for (std::size_t k = count; k-- > 0;) {
          rest[k] = take[k] && !later;
          if (k > 0) later = fresh(name("takenLater", k), later || take[k]);
        }
        break;
      }
      case arb::NodeKind::Random: {  // R2-R3: the draws end on some admissible candidate
        const z3::expr any = fresh("anyCand." + id, anyOf(n.cand));
        std::vector<z3::expr> amo;
        (void)atMostOne(n.in.pick, "pickLadder." + id, amo);
        for (const auto& e : amo) addStep(e);
        std::vector<z3::expr> picks;
        for (std::size_t k = 0; k < count; ++k) picks.push_back(n.in.pick[k] && n.cand[k]);
        addStep(z3::implies(any, anyOf(picks)));
        for (std::size_t k = 0; k < count; ++k) rest.push_back(any && n.in.pick[k] && n.cand[k]);
        break;
      }
      default: rest.assign(count, ctx_.bool_val(false)); break;
    }
    for (std::size_t k = 0; k < count; ++k) addStep(n.sel[k] == z3::ite(*n.heldOk, n.act[k], rest[k]));
  }

  void defineNext() {
    link_ = true;
    for (std::size_t i = 0; i < s_.size(); ++i) {
      Node& n = nodes_[i];
      owner_ = static_cast<std::int32_t>(i);
      for (std::size_t k = 0; k < n.sel.size(); ++k) {
        n.actNext.push_back(fresh("next.active." + std::to_string(i) + "." + std::to_string(k), *n.onNew && n.sel[k]));
      }
    }
    // D1, G2
    owner_ = 0;
    addStep(*nodes_[0].onNew == (*nodes_[0].app && *nodes_[0].acc));
    addStep(rootInControlNext == *nodes_[0].onNew);
    for (std::size_t i = 0; i < s_.size(); ++i) {
      const auto& info = s_[i];
      Node& n = nodes_[i];
      owner_ = static_cast<std::int32_t>(i);
      if (info.parent >= 0) {
        const Node& p = nodes_[static_cast<std::size_t>(info.parent)];
        const auto k = static_cast<std::size_t>(info.indexInParent);
        addStep(*n.onNew == (*p.onNew && p.sel[k]));
        addStep(*n.wNext == (*p.wNext && p.actNext[k]));
      } else {
        addStep(*n.wNext == rootInControlNext);
      }
      if (isLeaf(i)) continue;
      std::vector<z3::expr> stays;
      for (std::size_t k = 0; k < n.sel.size(); ++k) stays.push_back(n.act[k] && n.sel[k]);
      // G2: since moves on a change, stays while the option stays, is 0 off the path.
      addStep(*n.sinceNext == z3::ite(*n.onNew, z3::ite(*n.w && anyOf(stays), *n.since, now), realOf(ctx_, 0.0)));
      // Inv after the tick: in control iff exactly one active option.
      std::vector<z3::expr> pairwiseFree;
      const z3::expr some = atMostOne(n.actNext, "nextLadder." + std::to_string(i), pairwiseFree);
      invariantNext.push_back(allOf(pairwiseFree) && *n.wNext == some);
      invariantNextNode.push_back(static_cast<std::int32_t>(i));
    }
  }

 public:
  // ----- properties: each a list of violations (one per node/rule), any of them true = violated

  std::vector<Named> violationsInv() {
    std::vector<Named> v;
    for (std::size_t k = 0; k < invariantNext.size(); ++k) {
      const auto i = invariantNextNode[k];
      v.push_back({!invariantNext[k], "after the tick, '" + s_[static_cast<std::size_t>(i)].name +
                                          "' breaks Inv (G1): in control without a valid active option, or not in "
                                          "control with one", i});
    }
    return v;
  }

  std::vector<Named> violationsI1() {
    std::vector<Named> v;
    v.push_back({!decided(), "the tick has no decision (D1)", 0});
    for (std::size_t i = 0; i < s_.size(); ++i) {
      if (isLeaf(i)) {
        v.push_back({*nodes_[i].onNew && !*nodes_[i].acc, "the command of '" + s_[i].name + "' is handed out but not accepted",
                     s_[i].parent < 0 ? 0 : s_[i].parent});
      }
    }
    return v;
  }

  std::vector<Named> violationsI2Reach(std::int32_t fallback) {
    const auto& root = s_[0];
    std::vector<z3::expr> othersFail;
    for (std::size_t k = 0; k + 1 < root.children.size(); ++k) {
      const auto& o = node(root.children[k]);
      othersFail.push_back(!(*o.app && *o.acc));
    }
    return {{allOf(othersFail) && !*node(fallback).onNew,
             "every option of the root before '" + s_[static_cast<std::size_t>(root.children.back())].name +
                 "' is not applicable or fails, yet the fallback '" + s_[static_cast<std::size_t>(fallback)].name +
                 "' is not selected", 0}};
  }

  /// The inputs most favourable to the fallback, for one behavior (lint.hpp): a first guess
  /// for the witness (every other behavior as inactive as its contracts allow).
  [[nodiscard]] arb::LeafInputs favourableInput(std::size_t leaf, std::int32_t fallback) const {
    return verification::favourableInput(s_, leaf, fallback);
  }

  /// A concrete candidate for the witness: nothing active (the state every run starts in),
  /// time 0, every cost 0, the favourable inputs.
  [[nodiscard]] Counterexample idleTick(std::int32_t fallback) const {
    Counterexample ce;
    const auto n = s_.size();
    ce.state.activeOption.assign(n, -1);
    ce.state.activeSince.assign(n, 0.0);
    ce.inputs.nodes.resize(n);
    ce.randomPicks.assign(n, -1);
    for (std::size_t i = 0; i < n; ++i) {
      ce.state.rng.push_back(s_[i].seed);
      if (isLeaf(i)) ce.inputs.nodes[i] = favourableInput(i, fallback);
    }
    return ce;
  }

  /// Equalities fixing the state before the tick (the inputs and the time stay free): whether
  /// the root is in control, the active options on the path, and the `since` of every cost
  /// arbitrator with a dwell time on it (no other `since` enters the tick's selection). Inv
  /// (asserted with the step) makes every arbitrator off the path inactive. `compact`: only the
  /// deepest active option, from which Inv implies the whole path (one equality per state
  /// class, for exports with a query per class); this needs Inv of every node on the path.
  z3::expr fixState(const arb::GraphState& state, bool compact = false) {
    std::vector<z3::expr> f{rootInControl == ctx_.bool_val(state.rootInControl)};
    std::int32_t deepest = -1;
    for (std::size_t i = 0; i < s_.size(); ++i) {
      const auto k = state.activeOption[i];
      if (k < 0 || !nodes_[i].since) continue;
      if (!compact) f.push_back(nodes_[i].act[static_cast<std::size_t>(k)]);
      if (deepest < 0 || s_[i].depth > s_[static_cast<std::size_t>(deepest)].depth) deepest = static_cast<std::int32_t>(i);
      if (s_[i].kind == arb::NodeKind::Cost && s_[i].minDwell > 0.0) {
        f.push_back(*nodes_[i].since == realOf(ctx_, state.activeSince[i]));
      }
    }
    if (compact && deepest >= 0) {
      const auto d = static_cast<std::size_t>(deepest);
      f.push_back(nodes_[d].act[static_cast<std::size_t>(state.activeOption[d])]);
    }
    return allOf(f);
  }

  /// F is selected whatever the random arbitrators on the way to it draw (section 11): there
  /// each must hold F's branch, or have it as its only candidate. Elsewhere the draws cannot
  /// change whether F is selected (a random arbitrator's acceptance does not depend on them).
  z3::expr selectedForEveryDraw(std::int32_t fallback) {
    std::vector<z3::expr> path{*nodes_[0].onNew};
    for (std::int32_t c = fallback; s_[static_cast<std::size_t>(c)].parent >= 0; c = s_[static_cast<std::size_t>(c)].parent) {
      const auto a = static_cast<std::size_t>(s_[static_cast<std::size_t>(c)].parent);
      const auto k = static_cast<std::size_t>(s_[static_cast<std::size_t>(c)].indexInParent);
      const auto& n = nodes_[a];
      if (s_[a].kind != arb::NodeKind::Random) {
        path.push_back(n.sel[k]);
        continue;
      }
      std::vector<z3::expr> others;
      for (std::size_t j = 0; j < n.cand.size(); ++j) {
        if (j != k) others.push_back(n.cand[j]);
      }
      path.push_back(z3::ite(*n.heldOk, n.act[k], n.cand[k] && !anyOf(others)));
    }
    return allOf(path);
  }

  /// Every assertion (step, Inv, and contracts if asked) owned by a node of the subtree of `top`.
  std::vector<z3::expr> subtreeOf(std::int32_t top, bool withContracts) const {
    if (byOwner_.empty()) indexByOwner();
    std::vector<z3::expr> out;
    const auto last = lastInSubtree(top);
    for (auto o = static_cast<std::size_t>(top); o <= last; ++o) {
      const auto& mine = byOwner_[o];
      for (const auto k : mine.step) out.push_back(step[k]);
      for (const auto k : mine.invariant) out.push_back(invariant[k]);
      if (withContracts) {
        for (const auto k : mine.contracts) out.push_back(contracts[k]);
      }
    }
    return out;
  }

  /// The last node (pre-order) of the subtree of `top`.
  [[nodiscard]] std::size_t lastInSubtree(std::int32_t top) const {
    auto i = static_cast<std::size_t>(top);
    while (!s_[i].children.empty()) i = static_cast<std::size_t>(s_[i].children.back());
    return i;
  }

  /// "Applicable and accepted": what an option must be to be selected (I4).
  [[nodiscard]] z3::expr offers(std::int32_t i) const { return *node(i).app && *node(i).acc; }

  std::vector<Named> violationsI3() {
    std::vector<Named> v;
    for (std::size_t i = 0; i < s_.size(); ++i) {
      if (isLeaf(i)) continue;
      const auto& n = nodes_[i];
      for (std::size_t k = 0; k < s_[i].children.size(); ++k) {
        const auto c = child(i, k);
        const auto& o = node(c);
        if (s_[static_cast<std::size_t>(c)].flags.interruptable()) continue;
        z3::expr premise = n.act[k] && *o.cmt && *o.acc;
        if (s_[i].kind == arb::NodeKind::Sequence) premise = premise && *n.committedSeq;
        v.push_back({premise && !n.sel[k], "'" + s_[i].name + "' does not keep its committed, accepted, non-interruptable option '" +
                                                  s_[static_cast<std::size_t>(c)].name + "'", static_cast<std::int32_t>(i)});
      }
    }
    return v;
  }

  std::vector<Named> violationsI4() {
    std::vector<Named> v;
    v.push_back({decided() && !*nodes_[0].app, "the root decides without being applicable", 0});
    for (std::size_t i = 0; i < s_.size(); ++i) {
      if (isLeaf(i)) continue;
      const auto& n = nodes_[i];
      for (std::size_t k = 0; k < s_[i].children.size(); ++k) {
        const auto c = child(i, k);
        v.push_back({n.sel[k] && !*node(c).app,
                     "'" + s_[i].name + "' selects '" + s_[static_cast<std::size_t>(c)].name + "', which is not applicable", static_cast<std::int32_t>(i)});
        v.push_back({n.sel[k] && !*node(c).acc,
                     "'" + s_[i].name + "' selects '" + s_[static_cast<std::size_t>(c)].name + "', which is not accepted", static_cast<std::int32_t>(i)});
      }
      if (s_[i].kind == arb::NodeKind::Sequence && !s_[i].children.empty()) {
        v.push_back({!*n.committedSeq && *n.selAny && !(n.sel[0] && *node(child(i, 0)).inv),
                     "the sequence '" + s_[i].name + "' is entered other than through an invocable first step (Q2)", static_cast<std::int32_t>(i)});
      }
    }
    return v;
  }

  std::vector<Named> violationsI5() {
    std::vector<Named> v;
    for (std::size_t i = 0; i < s_.size(); ++i) {
      if (isLeaf(i) || s_[i].children.empty()) continue;
      const auto& n = nodes_[i];
      const auto count = s_[i].children.size();
      const std::string name = "'" + s_[i].name + "'";
      switch (s_[i].kind) {
        case arb::NodeKind::Priority:
          for (std::size_t k = 0; k < count; ++k) {
            v.push_back({n.sel[k] && !n.held[k] && n.earlierCand[k],
                         name + " selects option " + std::to_string(k) + " although an earlier option is applicable and accepted (P1)", static_cast<std::int32_t>(i)});
          }
          v.push_back({!*n.selAny && anyOf(n.cand), name + " fails although an option is applicable and accepted (P1)", static_cast<std::int32_t>(i)});
          break;
        case arb::NodeKind::Cost:
          for (std::size_t k = 0; k < count; ++k) {
            std::vector<z3::expr> better;
            for (std::size_t j = 0; j < count; ++j) {
              if (j == k) continue;
              const z3::expr beats = n.effSpec[j] < n.effSpec[k] ||
                                     (n.effSpec[j] == n.effSpec[k] && (n.act[j] || (!n.act[k] && ctx_.bool_val(j < k))));
              better.push_back(n.costed[j] && beats);
            }
            v.push_back({n.sel[k] && !n.held[k] && (!n.costed[k] || anyOf(better)),
                         name + " selects option " + std::to_string(k) +
                             " although it is not the cheapest costed option by K3 (hysteresis, tie rule)", static_cast<std::int32_t>(i)});
          }
          v.push_back({!*n.selAny && anyOf(n.costed), name + " fails although an option is applicable, accepted and costed (K1)", static_cast<std::int32_t>(i)});
          break;
        case arb::NodeKind::Random:
          for (std::size_t k = 0; k < count; ++k) {
            v.push_back({n.sel[k] && !n.held[k] && !n.cand[k],
                         name + " draws option " + std::to_string(k) + ", which is no applicable accepted candidate (R2)", static_cast<std::int32_t>(i)});
          }
          v.push_back({!*n.selAny && anyOf(n.cand), name + " fails although a candidate is applicable and accepted (R3)", static_cast<std::int32_t>(i)});
          break;
        case arb::NodeKind::Sequence: {
          std::vector<z3::expr> ok;
          for (std::size_t k = 0; k < count; ++k) {
            ok.push_back(n.act[k] && (n.sel[k] || (k + 1 < count ? n.sel[k + 1] : ctx_.bool_val(false))));
          }
          v.push_back({*n.w && *n.committedSeq && *n.onNew && !anyOf(ok),
                       name + " stays in control, committed, but its position neither stays nor grows by one (Q3)", static_cast<std::int32_t>(i)});
          break;
        }
        default: break;
      }
    }
    return v;
  }

  // ----- concrete values ------------------------------------------------------------------

  /// The initial state: nothing in control, no active option, every `since` 0.
  z3::expr idleState() {
    std::vector<z3::expr> f{!rootInControl};
    for (const auto& n : nodes_) {
      for (const auto& a : n.act) f.push_back(!a);
      if (n.since) f.push_back(*n.since == ctx_.real_val(0));
    }
    return allOf(f);
  }

  /// Equalities fixing the state, inputs, time and (where >= 0) random picks.
  z3::expr fix(const Counterexample& ce) {
    std::vector<z3::expr> f;
    f.push_back(rootInControl == ctx_.bool_val(ce.state.rootInControl));
    f.push_back(now == realOf(ctx_, ce.time));
    for (std::size_t i = 0; i < s_.size(); ++i) {
      const auto& n = nodes_[i];
      if (n.since) {
        for (std::size_t k = 0; k < n.act.size(); ++k) {
          f.push_back(n.act[k] == ctx_.bool_val(ce.state.activeOption[i] == static_cast<std::int32_t>(k)));
        }
        f.push_back(*n.since == realOf(ctx_, ce.state.activeSince[i]));
      }
      const auto& v = ce.inputs.nodes[i];
      if (n.in.inv) f.push_back(fixConditions(i, v));
      if (n.in.cost) {
        f.push_back(*n.in.costOk == ctx_.bool_val(!std::isnan(v.cost)));
        // +-inf compare like very large finite costs; the encoding's reals are finite.
        const double c = std::isnan(v.cost) ? 0.0 : std::isinf(v.cost) ? std::copysign(1e300, v.cost) : v.cost;
        f.push_back(*n.in.cost == realOf(ctx_, c));
      }
      if (!n.in.pick.empty() && i < ce.randomPicks.size() && ce.randomPicks[i] >= 0) {
        for (std::size_t k = 0; k < n.in.pick.size(); ++k) {
          f.push_back(n.in.pick[k] == ctx_.bool_val(ce.randomPicks[i] == static_cast<std::int32_t>(k)));
        }
      }
    }
    return allOf(f);
  }

  /// Equalities fixing a behavior's conditions, verdict and fault (a throwing condition
  /// counts as false).
  z3::expr fixConditions(std::size_t leaf, const arb::LeafInputs& v) {
    const auto& in = nodes_[leaf].in;
    return *in.inv == ctx_.bool_val(v.invocation && v.fault != arb::Fault::InvocationThrows) &&
           *in.com == ctx_.bool_val(v.commitment && v.fault != arb::Fault::CommitmentThrows) &&
           *in.acc == ctx_.bool_val(v.accepted) && *in.ok == ctx_.bool_val(v.fault != arb::Fault::CommandThrows);
  }

  /// Per node: the option a random arbitrator selects in `m`, -1 none or not random.
  std::vector<std::int32_t> randomSelections(const z3::model& m) const {
    std::vector<std::int32_t> out(s_.size(), -1);
    for (std::size_t i = 0; i < s_.size(); ++i) {
      if (s_[i].kind == arb::NodeKind::Random) out[i] = oneHot(m, nodes_[i].sel);
    }
    return out;
  }

  /// The index of the true one of `b` in the model, -1 if none.
  static std::int32_t oneHot(const z3::model& m, const std::vector<z3::expr>& b) {
    for (std::size_t k = 0; k < b.size(); ++k) {
      if (m.eval(b[k], true).is_true()) return static_cast<std::int32_t>(k);
    }
    return -1;
  }

  Counterexample extract(const z3::model& m) {
    Counterexample ce;
    const auto n = s_.size();
    ce.state.activeOption.assign(n, -1);
    ce.state.activeSince.assign(n, 0.0);
    for (const auto& info : s_) ce.state.rng.push_back(info.seed);
    ce.inputs.nodes.resize(n);
    ce.randomPicks.assign(n, -1);
    ce.state.rootInControl = m.eval(rootInControl, true).is_true();
    ce.time = doubleOf(m.eval(now, true));
    for (std::size_t i = 0; i < n; ++i) {
      const auto& nd = nodes_[i];
      if (nd.since) {
        ce.state.activeOption[i] = oneHot(m, nd.act);
        ce.state.activeSince[i] = doubleOf(m.eval(*nd.since, true));
      }
      auto& v = ce.inputs.nodes[i];
      if (nd.in.inv) {
        v.invocation = m.eval(*nd.in.inv, true).is_true();
        v.commitment = m.eval(*nd.in.com, true).is_true();
        v.accepted = m.eval(*nd.in.acc, true).is_true();
        v.fault = m.eval(*nd.in.ok, true).is_true() ? arb::Fault::None : arb::Fault::CommandThrows;
      }
      if (nd.in.cost) {
        v.cost = m.eval(*nd.in.costOk, true).is_true() ? doubleOf(m.eval(*nd.in.cost, true))
                                                      : std::numeric_limits<double>::quiet_NaN();
      }
      if (!nd.in.pick.empty()) ce.randomPicks[i] = oneHot(m, nd.in.pick);
    }
    return ce;
  }

  /// The assertions of a local query around arbitrator `node` (its slice): the node's body
  /// (what it computes from its options' summaries), the links of the node and of its
  /// options, the bodies and contracts of behavior options, the part of Inv the node owns,
  /// and two lemmas: `next.inControl = onNewPath` (true of the full encoding by induction
  /// from the root, where both are D1's "decided") and, below the root, `onNewPath -> APP
  /// and ACC`: the parent's I4 for this option, used only where the caller has proven it
  /// (`parentI4Proven`); otherwise the parent's body and links join the slice. Every other
  /// variable is free, so the slice over-approximates the full encoding: unsat on the slice
  /// implies unsat on the full encoding.
  std::vector<z3::expr> sliceOf(std::int32_t node, bool withContracts, bool parentI4Proven) const {
    const auto parent = s_[static_cast<std::size_t>(node)].parent;
    const bool summarizeParent = parent < 0 || parentI4Proven;
    std::vector<std::int32_t> bodies{node};
    if (!summarizeParent) bodies.push_back(parent);
    std::vector<char> body(s_.size(), 0);
    std::vector<char> link(s_.size(), 0);
    std::vector<std::int32_t> owners;
    const auto addOwner = [&](std::int32_t o) {
      if (!body[static_cast<std::size_t>(o)] && !link[static_cast<std::size_t>(o)]) owners.push_back(o);
    };
    for (const auto b : bodies) {
      addOwner(b);
      body[static_cast<std::size_t>(b)] = 1;
      link[static_cast<std::size_t>(b)] = 1;
      for (const auto c : s_[static_cast<std::size_t>(b)].children) {
        addOwner(c);
        link[static_cast<std::size_t>(c)] = 1;
        if (isLeaf(static_cast<std::size_t>(c))) body[static_cast<std::size_t>(c)] = 1;
      }
    }
    if (byOwner_.empty()) indexByOwner();
    std::vector<z3::expr> out;
    for (const auto o : owners) {
      const auto& mine = byOwner_[static_cast<std::size_t>(o)];
      const bool ownBody = body[static_cast<std::size_t>(o)] != 0;
      for (const auto k : mine.step) {
        if (stepTag[k].link || ownBody) out.push_back(step[k]);
      }
      if (!ownBody) continue;
      for (const auto k : mine.invariant) out.push_back(invariant[k]);
      if (withContracts) {
        for (const auto k : mine.contracts) out.push_back(contracts[k]);
      }
    }
    const auto& top = nodes_[static_cast<std::size_t>(bodies.back())];
    out.push_back(*top.wNext == *top.onNew);
    if (summarizeParent && parent >= 0) {
      const auto& n = nodes_[static_cast<std::size_t>(node)];
      out.push_back(z3::implies(*n.onNew, *n.app && *n.acc));
    }
    return out;
  }

  struct Owned {
    std::vector<std::size_t> step, invariant, contracts;
  };
  mutable std::vector<Owned> byOwner_;
  void indexByOwner() const {
    byOwner_.assign(s_.size(), Owned{});
    const auto put = [&](std::int32_t owner, std::vector<std::size_t> Owned::*list, std::size_t k) {
      if (owner >= 0) (byOwner_[static_cast<std::size_t>(owner)].*list).push_back(k);
    };
    for (std::size_t k = 0; k < stepTag.size(); ++k) put(stepTag[k].owner, &Owned::step, k);
    for (std::size_t k = 0; k < invariantTag.size(); ++k) put(invariantTag[k].owner, &Owned::invariant, k);
    for (std::size_t k = 0; k < contractTag.size(); ++k) put(contractTag[k].owner, &Owned::contracts, k);
  }

  std::string declarations() const {
    std::ostringstream out;
    for (const auto& d : declared_) out << d << '\n';
    return out.str();
  }
  [[nodiscard]] std::size_t variableCount() const noexcept { return declared_.size(); }
};

// ----- checking ------------------------------------------------------------------------------

z3::expr disjunction(z3::context& ctx, const std::vector<Named>& v) {
  z3::expr_vector items(ctx);
  for (const auto& n : v) items.push_back(n.expr);
  return v.empty() ? ctx.bool_val(false) : z3::mk_or(items);
}

std::string describeViolation(const z3::model& m, const std::vector<Named>& v, std::vector<std::int32_t>& nodes) {
  std::string text;
  for (const auto& n : v) {
    if (m.eval(n.expr, true).is_true()) {
      if (n.node >= 0 && std::find(nodes.begin(), nodes.end(), n.node) == nodes.end()) nodes.push_back(n.node);
      if (text.size() > 400) continue;
      if (!text.empty()) text += "; ";
      text += n.description;
    }
  }
  return text;
}

struct Checker {
  z3::context& ctx;
  Encoding& enc;
  const std::vector<z3::expr>& base;  // step, Inv and (if assumed) the contracts
  const EncodingOptions& options;
  std::optional<z3::solver> incremental;  // concrete checks while shrinking, made on first use
  std::optional<arb::AbstractGraph> kernel;  // the real kernel, for shrinking, made on first use
  std::optional<Counterexample> unshrunk;    // the last model before shrinking

  z3::solver& solver() {
    if (!incremental) {
      incremental.emplace(ctx);
      for (const auto& e : base) incremental->add(e);
    }
    return *incremental;
  }

  z3::solver preprocessingSolver() {
    return (z3::tactic(ctx, "simplify") & z3::tactic(ctx, "propagate-values") & z3::tactic(ctx, "solve-eqs") &
            z3::tactic(ctx, "smt"))
        .mk_solver();
  }

  static bool isIdle(const arb::GraphState& state) {
    if (state.rootInControl) return false;
    for (const auto a : state.activeOption) {
      if (a >= 0) return false;
    }
    for (const auto t : state.activeSince) {
      if (t != 0.0) return false;
    }
    return true;
  }

  /// Does `violation` hold for the concrete tick `ce` (inputs fixed, picks as given)?
  bool holdsFor(const z3::expr& violation, const Counterexample& ce) {
    auto& solver = this->solver();
    solver.push();
    solver.add(enc.fix(ce));
    solver.add(violation);
    const bool sat = solver.check() == z3::sat;
    solver.pop();
    return sat;
  }

  /// Shrinking towards "nothing happens", kept while the violation remains: first the state,
  /// then the inputs. Input changes are tried in groups, halved where a group loses the
  /// violation (divide and conquer): O(k log n) solver checks for k inputs that matter among n,
  /// instead of one check per input (that took half a minute at 400 behaviors).
  ///
  /// When the kernel already shows the violation (checkTick on the tick, generators at their
  /// seeds), the kernel is the oracle: a tick costs microseconds, a solver check of a large
  /// encoding a tenth of a second. The shrunk tick is then checked once on the encoding, with
  /// the draws free; if the encoding does not show it, the unshrunk model is kept.
  Counterexample shrink(const std::string& id, const z3::expr& violation, Counterexample ce) {
    unshrunk = ce;
    const bool byKernel = kernelShows(id, ce);
    if (!byKernel && !holdsFor(violation, ce)) return ce;  // not concrete in doubles: keep the model as is
    const auto shows = [&](const Counterexample& c) { return byKernel ? kernelShows(id, c) : holdsFor(violation, c); };
    const auto tryChange = [&](const std::function<void(Counterexample&)>& change) {
      Counterexample candidate = ce;
      change(candidate);
      if (shows(candidate)) ce = std::move(candidate);
    };
    const auto& s = enc.s_;
    tryChange([&](Counterexample& c) {
      c.state.rootInControl = false;
      c.state.activeOption.assign(s.size(), -1);
    });
    tryChange([&](Counterexample& c) { c.state.activeSince.assign(s.size(), 0.0); });
    tryChange([&](Counterexample& c) { c.time = 0.0; });
    using Change = std::function<void(Counterexample&)>;
    std::vector<Change> changes;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const auto& v = ce.inputs.nodes[i];
      if (s[i].kind == arb::NodeKind::Behavior) {
        if (v.invocation) changes.emplace_back([i](Counterexample& c) { c.inputs.nodes[i].invocation = false; });
        if (v.commitment) changes.emplace_back([i](Counterexample& c) { c.inputs.nodes[i].commitment = false; });
        if (!v.accepted) changes.emplace_back([i](Counterexample& c) { c.inputs.nodes[i].accepted = true; });
        if (v.fault != arb::Fault::None) changes.emplace_back([i](Counterexample& c) { c.inputs.nodes[i].fault = arb::Fault::None; });
      }
      if (!std::isfinite(v.cost) || v.cost != 0.0) changes.emplace_back([i](Counterexample& c) { c.inputs.nodes[i].cost = 0.0; });
    }
    const std::function<void(std::size_t, std::size_t)> reduce = [&](std::size_t lo, std::size_t hi) {
      if (lo >= hi) return;
      Counterexample candidate = ce;
      for (std::size_t k = lo; k < hi; ++k) changes[k](candidate);
      if (shows(candidate)) {
        ce = std::move(candidate);
        return;
      }
      if (hi - lo == 1) return;
      const auto mid = lo + (hi - lo) / 2;
      reduce(lo, mid);
      reduce(mid, hi);
    };
    reduce(0, changes.size());
    if (byKernel) ce.randomPicks.assign(s.size(), -1);  // the kernel drew from the seeds: picks free
    return ce;
  }

  /// Does the real kernel show a violation of invariant `id` in the tick `ce`?
  bool kernelShows(const std::string& id, const Counterexample& ce) {
    if (!kernel) kernel.emplace(buildReplayGraph(enc.s_), arb::abstractVerifier());
    try {
      kernel->restore(ce.state);
      auto inputs = ce.inputs;
      inputs.nodes.resize(enc.s_.size());
      (void)kernel->tick(inputs, arb::Time{ce.time});
    } catch (const std::exception&) {
      return false;
    }
    for (const auto& v : checkTick(enc.s_, ce.state, kernel->trace())) {
      if (v.invariant == id) return true;
    }
    return false;
  }

  void run(CheckResult& result, const std::vector<Named>& violations, bool expectSat = false) {
    const auto t0 = Clock::now();
    if (options.progress) options.progress(result.id + " on the whole encoding");
    const z3::expr violation = disjunction(ctx, violations);
    // A fresh solver per query that preprocesses the problem first (solve-eqs eliminates the
    // definitional equations): 10-100x faster on large graphs than the incremental solver,
    // and about twice as fast as z3's default solver here.
    z3::solver query = preprocessingSolver();
    for (const auto& e : base) query.add(e);
    query.add(violation);
    const auto answer = query.check();
    if (answer == z3::unknown) {
      result.verdict = CheckResult::Verdict::NotChecked;
      result.detail = "the solver answered unknown: " + query.reason_unknown();
      result.seconds += since(t0);
      return;
    }
    const bool sat = answer == z3::sat;
    if (expectSat) {
      result.counterexample.reset();
      result.verdict = sat ? CheckResult::Verdict::Holds : CheckResult::Verdict::Violated;
      result.seconds += since(t0);
      return;
    }
    if (!sat) {
      if (result.verdict != CheckResult::Verdict::Violated) result.verdict = CheckResult::Verdict::Holds;
      result.seconds += since(t0);
      return;
    }
    Counterexample ce = enc.extract(query.get_model());
    if (options.shrink) ce = shrink(result.id, violation, ce);
    if (!isIdle(ce.state)) {
      // Prefer a counterexample from the initial state (nothing active): it is reachable, and
      // shrinking, which resets the state first, cannot always get there from another model.
      z3::solver fromStart = preprocessingSolver();
      for (const auto& e : base) fromStart.add(e);
      fromStart.add(violation);
      fromStart.add(enc.idleState());
      if (fromStart.check() == z3::sat) {
        ce = enc.extract(fromStart.get_model());
        if (options.shrink) ce = shrink(result.id, violation, ce);
      }
    }
    // Describe the (shrunk) violation from a model of the concrete tick; this also confirms a
    // tick shrunk with the kernel as the oracle on the encoding (else the model is kept).
    const auto describe = [&](Counterexample& c) {
      auto& solver = this->solver();
      solver.push();
      solver.add(enc.fix(c));
      solver.add(violation);
      const bool shown = solver.check() == z3::sat;
      if (shown) {
        const auto model = solver.get_model();
        c.detail = describeViolation(model, violations, result.nodes);
        c.randomSelections = enc.randomSelections(model);
      }
      solver.pop();
      return shown;
    };
    if (!describe(ce) && unshrunk) {
      ce = *unshrunk;
      describe(ce);
    }
    result.verdict = CheckResult::Verdict::Violated;
    result.detail = ce.detail;
    result.counterexample = std::move(ce);
    result.seconds += since(t0);
  }
};

/// Local screening: the violations of each arbitrator are first checked on its slice
/// (Encoding::sliceOf, an over-approximation: unsat there is unsat in the full encoding),
/// all of its parts at once and, only if that is satisfiable, each invariant's part on its
/// own. Nodes go in pre-order, so a parent's I4 (invariant `lemmaIndex`), which the slices of
/// its options use as a lemma, is settled before them. The slices are translated into one
/// small z3 context (a solver in the encoding's large context pays for all of it at every
/// check). Larger slices (several arbitrators in one query) were slower: z3's search on one
/// big disjunction grows faster than linearly.
struct Screened {
  std::vector<std::vector<Named>> remaining;  ///< per invariant: the parts the full encoding must decide
  std::vector<double> seconds;                ///< per invariant (a slice's shared check split evenly)
  std::vector<char> i4Proven;                 ///< per node: its part of I4 is unsat on its slice
};

class LocalScreen {
 public:
  LocalScreen(z3::context& ctx, const Encoding& enc, bool withContracts)
      : ctx_(ctx), enc_(enc), withContracts_(withContracts) {}

  Screened screen(const std::vector<std::vector<Named>>& invariants, std::size_t lemmaIndex,
                  const std::function<void(const std::string&)>& progress = {}) {
    Screened out;
    out.remaining.resize(invariants.size());
    out.seconds.assign(invariants.size(), 0.0);
    out.i4Proven.assign(enc_.s_.size(), 0);
    std::map<std::int32_t, std::vector<std::pair<std::size_t, std::vector<Named>>>> byNode;  // pre-order
    for (std::size_t idx = 0; idx < invariants.size(); ++idx) {
      std::map<std::int32_t, std::vector<Named>> parts;
      for (const auto& v : invariants[idx]) parts[v.node].push_back(v);
      for (auto& [node, part] : parts) {
        if (node < 0) {
          out.remaining[idx].insert(out.remaining[idx].end(), part.begin(), part.end());
        } else {
          byNode[node].emplace_back(idx, std::move(part));
        }
      }
    }
    std::size_t done = 0;
    for (const auto& [node, items] : byNode) {
      if (progress && done++ % 64 == 0) {
        progress("slices " + std::to_string(done) + "/" + std::to_string(byNode.size()) + " (Inv, I1-I5 per arbitrator)");
      }
      const auto t0 = Clock::now();
      const auto slice = sliceOf(node, out.i4Proven);
      std::vector<Named> all;
      for (const auto& item : items) all.insert(all.end(), item.second.begin(), item.second.end());
      const bool allUnsat = unsat(slice, disjunction(ctx_, all));
      const double shared = since(t0) / static_cast<double>(items.size());
      for (const auto& [idx, part] : items) {
        const auto t1 = Clock::now();
        const bool partUnsat = allUnsat || unsat(slice, disjunction(ctx_, part));
        if (!partUnsat) out.remaining[idx].insert(out.remaining[idx].end(), part.begin(), part.end());
        if (partUnsat && idx == lemmaIndex) out.i4Proven[static_cast<std::size_t>(node)] = 1;
        out.seconds[idx] += shared + since(t1);
      }
    }
    return out;
  }

  /// The slice of `node` (Encoding::sliceOf), in the small context.
  std::vector<z3::expr> sliceOf(std::int32_t node, const std::vector<char>& i4Proven) {
    const auto parent = enc_.s_[static_cast<std::size_t>(node)].parent;
    std::vector<z3::expr> slice;
    for (const auto& e : enc_.sliceOf(node, withContracts_, parent >= 0 && i4Proven[static_cast<std::size_t>(parent)])) {
      slice.push_back(move(e));
    }
    return slice;
  }

  /// Expressions of the large context, in the small one.
  std::vector<z3::expr> moveAll(const std::vector<z3::expr>& items) {
    std::vector<z3::expr> out;
    for (const auto& e : items) out.push_back(move(e));
    return out;
  }

  /// Is `query` (of the large context) unsatisfiable together with `slice`?
  bool unsat(const std::vector<z3::expr>& slice, const z3::expr& query) {
    z3::solver local(small_, z3::solver::simple());
    for (const auto& e : slice) local.add(e);
    local.add(move(query));
    return local.check() == z3::unsat;
  }

 private:
  z3::expr move(const z3::expr& e) { return z3::expr(small_, Z3_translate(ctx_, e, small_)); }

  z3::context& ctx_;
  const Encoding& enc_;
  bool withContracts_;
  z3::context small_;
};


/// A row screened locally: holds if nothing remains, else the full encoding decides the rest.
void finish(Checker& checker, CheckResult& result, const Screened& screened, std::size_t idx) {
  result.seconds += screened.seconds[idx];
  if (screened.remaining[idx].empty()) {
    result.verdict = CheckResult::Verdict::Holds;
    return;
  }
  checker.run(result, screened.remaining[idx]);
}

/// I2's "not shadowed" (docs/semantics.md, section 11), exact: the analysis of shadow.hpp
/// decides every class of states. A shadowed class is confirmed on the encoding: from its state
/// no inputs, at no time, select F (unsat; on the root's slice with the subtree of the option
/// that is sure to decide, else on the whole encoding). Otherwise every class's witness inputs
/// are run through the kernel (within a budget on large graphs).
CheckResult checkNotShadowed(const ShadowAnalysis& a, Encoding& enc, LocalScreen& local, Checker& checker,
                             const EncodingOptions& options, ShadowCheck& out) {
  const auto& s = enc.s_;
  const auto& v = a.verdict();
  CheckResult r;
  r.id = "I2";
  out.classes = v.classes;
  const auto fallback = v.fallback;
  const auto name = "'" + s[static_cast<std::size_t>(fallback)].name + "'";
  if (v.shadowed) {
    const auto state = a.stateOf(v.at);
    const z3::expr selected = enc.fixState(state) && enc.selectedForEveryDraw(fallback);
    bool confirmed = false;
    bool refuted = false;
    std::string unknown;
    if (options.localScreening && v.decidedBy >= 0 && s[0].kind == arb::NodeKind::Priority) {
      auto slice = enc.sliceOf(0, options.assumeContracts, false);
      const auto add = [&](std::int32_t top) {
        const auto more = enc.subtreeOf(top, options.assumeContracts);
        slice.insert(slice.end(), more.begin(), more.end());
      };
      add(v.decidedBy);
      std::int32_t branch = fallback;
      while (s[static_cast<std::size_t>(branch)].parent > 0) branch = s[static_cast<std::size_t>(branch)].parent;
      if (branch != fallback) add(branch);
      confirmed = local.unsat(local.moveAll(slice), selected);
    }
    if (!confirmed) {
      z3::solver query = checker.preprocessingSolver();
      for (const auto& e : checker.base) query.add(e);
      query.add(selected);
      const auto answer = query.check();
      confirmed = answer == z3::unsat;
      refuted = answer == z3::sat;
      if (answer == z3::unknown) unknown = query.reason_unknown();
    }
    if (confirmed) {
      r.verdict = CheckResult::Verdict::Violated;
      r.detail = "the fallback is shadowed: " + v.why;
      const auto tick = a.hostile(v.at);
      Counterexample ce;
      ce.state = state;
      ce.inputs = tick.inputs;
      ce.time = tick.time;
      ce.randomPicks.assign(s.size(), -1);
      ce.detail = r.detail;
      r.counterexample = std::move(ce);
      r.nodes.push_back(0);
      if (v.decidedBy >= 0 && s[static_cast<std::size_t>(v.decidedBy)].kind != arb::NodeKind::Behavior) r.nodes.push_back(v.decidedBy);
    } else {
      r.verdict = CheckResult::Verdict::NotChecked;
      r.detail = refuted ? "internal disagreement: the structural analysis finds no inputs that select " + name + " from " +
                               a.describe(v.at) + ", the encoding finds some; please report this graph"
                         : "the solver answered unknown: " + unknown;
    }
    out.verdict = r.verdict;
    out.detail = r.detail;
    return r;
  }
  // Not shadowed: a witness per class, run through the kernel. On large graphs (classes times
  // nodes over the budget) the first classes in pre-order only; the verdict rests on the analysis.
  constexpr std::size_t kBudget = 40'000'000;
  const auto classes = stateClasses(s);
  const std::size_t checkable = std::max<std::size_t>(1, std::min(classes.size(), kBudget / std::max<std::size_t>(1, s.size())));
  arb::AbstractGraph kernel(buildReplayGraph(s), arb::abstractVerifier());
  for (std::size_t k = 0; k < checkable; ++k) {
    const auto w = a.witness(classes[k]);
    bool selected = false;
    if (w) {
      kernel.restore(a.stateOf(classes[k]));
      selected = kernel.tick(w->inputs, arb::Time{w->time}).leaf == fallback;
    }
    if (!selected) {
      r.verdict = CheckResult::Verdict::NotChecked;
      r.detail = "internal disagreement: the kernel does not select " + name + " with the witness inputs of " +
                 a.describe(classes[k]) + "; please report this graph";
      out.verdict = r.verdict;
      out.detail = r.detail;
      return r;
    }
    ++out.witnessesChecked;
  }
  r.verdict = CheckResult::Verdict::Holds;
  r.detail = "not shadowed: some inputs select " + name + " from each of the " + std::to_string(classes.size()) +
             " classes of states (nothing in control, or the path to one behavior in control); their inputs were run "
             "through the kernel for " +
             (out.witnessesChecked == classes.size() ? std::string("all of them") : std::to_string(out.witnessesChecked));
  out.verdict = r.verdict;
  out.detail = r.detail;
  return r;
}

void addAll(z3::solver& solver, const std::vector<z3::expr>& items) {
  for (const auto& e : items) solver.add(e);
}


}  // namespace

std::string_view toString(CheckResult::Verdict v) noexcept {
  switch (v) {
    case CheckResult::Verdict::Holds: return "holds";
    case CheckResult::Verdict::Violated: return "VIOLATED";
    case CheckResult::Verdict::NotChecked: return "not checked";
  }
  return "?";
}

VerifyReport verifySmt(const arb::GraphStructure& structure, const EncodingOptions& options) {
  arb::validateStructure(structure);
  VerifyReport report;
  const auto t0 = Clock::now();
  // The older arithmetic solver is faster on these queries (equalities over small integers).
  z3::set_param("smt.arith.solver", 2);
  z3::context ctx;
  if (options.progress) options.progress("encoding " + std::to_string(structure.size()) + " nodes");
  Encoding enc(ctx, structure, options.mutation);
  std::vector<z3::expr> base = enc.step;
  base.insert(base.end(), enc.invariant.begin(), enc.invariant.end());
  if (options.assumeContracts) base.insert(base.end(), enc.contracts.begin(), enc.contracts.end());
  report.encodeSeconds = since(t0);
  report.variables = enc.variableCount();
  report.assertions = enc.step.size() + enc.invariant.size() + enc.contracts.size();
  Checker checker{ctx, enc, base, options, {}, {}, {}};

  const auto row = [&](const char* id, const char* title) -> CheckResult& {
    report.results.push_back(CheckResult{id, title, CheckResult::Verdict::NotChecked, "smt", 0.0, {}, {}, {}});
    return report.results.back();
  };

  const auto fallback = fallbackOf(structure);
  enum : std::size_t { kInv, kI1, kI2, kI3, kI4, kI5 };
  std::vector<std::vector<Named>> invariants{
      enc.violationsInv(), enc.violationsI1(), fallback >= 0 ? enc.violationsI2Reach(fallback) : std::vector<Named>{},
      enc.violationsI3(),  enc.violationsI4(), enc.violationsI5()};
  LocalScreen local(ctx, enc, options.assumeContracts);
  Screened screened{invariants, std::vector<double>(invariants.size(), 0.0), std::vector<char>(structure.size(), 0)};
  if (options.localScreening) screened = local.screen(invariants, kI4, options.progress);
  {
    auto& r = row("Inv", "structural invariant G1 is inductive");
    finish(checker, r, screened, kInv);
  }
  { auto& r = row("I1", "never no decision");
    finish(checker, r, screened, kI1); }
  std::optional<ShadowAnalysis> shadow;
  {
    auto& r = row("I2", "fallback reachable and not shadowed");
    if (fallback < 0) {
      r.verdict = CheckResult::Verdict::Violated;
      r.detail = "the root has no fallback: it has no options";
      report.i2Reach = CheckResult::Verdict::Violated;
      report.shadow.verdict = CheckResult::Verdict::Violated;
      report.shadow.detail = r.detail;
    } else {
      finish(checker, r, screened, kI2);  // reach: when all else fails, F is selected
      report.i2Reach = r.verdict;
      const auto t1 = Clock::now();
      if (options.progress) options.progress("I2: not shadowed, per class of states");
      shadow.emplace(structure, fallback);
      CheckResult notShadowed = checkNotShadowed(*shadow, enc, local, checker, options, report.shadow);
      report.shadow.seconds = since(t1);
      r.seconds += report.shadow.seconds;
      if (r.verdict == CheckResult::Verdict::Holds && notShadowed.verdict != CheckResult::Verdict::Holds) {
        r.verdict = notShadowed.verdict;
        r.detail = notShadowed.detail;
        r.counterexample = std::move(notShadowed.counterexample);
        r.nodes = std::move(notShadowed.nodes);
      } else if (r.verdict == CheckResult::Verdict::Holds) {
        r.detail = "reach: when every other option of the root fails, '" + structure[static_cast<std::size_t>(fallback)].name +
                   "' is selected; " + report.shadow.detail;
      }
    }
  }
  { auto& r = row("I3", "commitment respected");
    finish(checker, r, screened, kI3); }
  { auto& r = row("I4", "only applicable (and accepted) options are selected");
    finish(checker, r, screened, kI4); }
  { auto& r = row("I5", "scheme order (priority, sequence, cost; random candidates)");
    finish(checker, r, screened, kI5); }
  {
    auto& r = row("I2-witness", "the fallback can be selected (satisfiable)");
    if (fallback < 0) {
      r.verdict = CheckResult::Verdict::Violated;
      r.detail = "the root has no fallback";
    } else {
      // First the idle tick with the inputs most favourable to the fallback: all of it fixed,
      // so z3 answers by propagation. Only if that fails, any state and inputs.
      const std::string name = structure[static_cast<std::size_t>(fallback)].name;
      checker.run(r, {{enc.fix(enc.idleTick(fallback)) && *enc.node(fallback).onNew, "fallback selected"}}, true);
      if (r.verdict == CheckResult::Verdict::Holds) {
        r.detail = "'" + name + "' can be selected in the first tick, every other behavior as inactive as its contracts "
                   "allow (with some draws of the random arbitrators, if any)";
      } else {
        // A state class from which F can be selected gives the tick, checked in the encoding;
        // only if there is none, any state and inputs.
        std::optional<Counterexample> tick;
        for (const auto& c : stateClasses(structure)) {
          if (const auto w = shadow->witness(c)) {
            tick = Counterexample{};
            tick->state = shadow->stateOf(c);
            tick->inputs = w->inputs;
            tick->time = w->time;
            tick->randomPicks.assign(structure.size(), -1);
            r.detail = "'" + name + "' can be selected from " + shadow->describe(c);
            break;
          }
        }
        if (tick) checker.run(r, {{enc.fix(*tick) && *enc.node(fallback).onNew, "fallback selected"}}, true);
        if (r.verdict != CheckResult::Verdict::Holds) {
          checker.run(r, {{*enc.node(fallback).onNew, "fallback selected"}}, true);
          if (r.verdict == CheckResult::Verdict::Holds) r.detail = "'" + name + "' is selected in some tick";
        }
      }
      if (r.verdict == CheckResult::Verdict::Violated) {
        r.detail = "no state satisfying Inv and no inputs allowed by the contracts select '" +
                   structure[static_cast<std::size_t>(fallback)].name + "'";
      }
    }
  }
  {
    auto& r = row("I6", "lifecycle (runtime property)");
    r.engine = "tests";
    r.detail = "not an SMT property: backed by the kernel's unit tests and the RapidCheck lifecycle properties";
  }
  return report;
}

std::string exportSmtlib(const arb::GraphStructure& structure, const EncodingOptions& options) {
  arb::validateStructure(structure);
  z3::context ctx;
  Encoding enc(ctx, structure, options.mutation);
  std::ostringstream out;
  out << "; arbiter: SMT encoding of one tick of the graph '" << structure[0].name << "' (" << structure.size()
      << " nodes)\n"
         "; docs/verification.md explains the encoding. Every (check-sat) below is announced by an\n"
         "; (echo \"<id>\"): unsat means the invariant holds, except for I2-witness, where sat does.\n"
         "(set-logic ALL)\n";
  out << enc.declarations();
  out << "; the tick (definitions) and the admissible random picks\n";
  for (const auto& e : enc.step) out << "(assert " << e << ")\n";
  out << "; Inv: the state before the tick satisfies the structural invariant (G1)\n";
  for (const auto& e : enc.invariant) out << "(assert " << e << ")\n";
  if (options.assumeContracts) {
    out << "; declared contracts (C1, C2, C4)\n";
    for (const auto& e : enc.contracts) out << "(assert " << e << ")\n";
  }
  const auto query = [&](const std::string& id, const z3::expr& e) {
    out << "(echo \"" << id << "\")\n(push 1)\n(assert " << e << ")\n(check-sat)\n(pop 1)\n";
  };
  query("Inv", disjunction(ctx, enc.violationsInv()));
  query("I1", disjunction(ctx, enc.violationsI1()));
  const auto fallback = fallbackOf(structure);
  if (fallback >= 0) {
    query("I2", disjunction(ctx, enc.violationsI2Reach(fallback)));
    // Not shadowed, per class of states (shadow.hpp): sat iff some inputs, at some time, select
    // F from the class's state (every `since` 0), whatever the draws. Holds iff all are sat.
    const ShadowAnalysis classes(structure, fallback);
    for (const auto& c : stateClasses(structure)) {
      query("I2-shadow:" + (c.leaf < 0 ? std::string("initial") : std::to_string(c.leaf)),
            enc.fixState(classes.stateOf(c), true) && enc.selectedForEveryDraw(fallback));
    }
  }
  // I3-I5 are split per arbitrator (sound: the disjunction is satisfiable iff one part is);
  // the parts are named "<id>:<node index>" and the invariant holds iff every part is unsat.
  const auto split = [&](const std::string& id, const std::vector<Named>& violations) {
    std::map<std::int32_t, std::vector<Named>> parts;
    for (const auto& v : violations) parts[v.node].push_back(v);
    for (const auto& [node, part] : parts) {
      query(node < 0 ? id : id + ":" + std::to_string(node), disjunction(ctx, part));
    }
  };
  split("I3", enc.violationsI3());
  split("I4", enc.violationsI4());
  split("I5", enc.violationsI5());
  if (fallback >= 0) query("I2-witness", *enc.node(fallback).onNew);
  return out.str();
}

EncodedStep evaluateEncoding(const arb::GraphStructure& structure, const arb::GraphState& state,
                             const arb::AbstractInputs& inputs, double time, const std::vector<std::int32_t>& randomPicks,
                             Mutation mutation) {
  z3::context ctx;
  Encoding enc(ctx, structure, mutation);
  z3::solver solver(ctx);
  addAll(solver, enc.step);
  Counterexample ce;
  ce.state = state;
  ce.inputs = inputs;
  ce.inputs.nodes.resize(structure.size());
  ce.time = time;
  ce.randomPicks = randomPicks;
  solver.add(enc.fix(ce));
  EncodedStep out;
  if (solver.check() != z3::sat) return out;
  const z3::model m = solver.get_model();
  out.satisfiable = true;
  out.decided = m.eval(enc.decided(), true).is_true();
  out.selected.assign(structure.size(), -1);
  out.next.rootInControl = m.eval(enc.rootInControlNext, true).is_true();
  out.next.activeOption.assign(structure.size(), -1);
  out.next.activeSince = state.activeSince;
  out.next.rng = state.rng;
  out.next.tick = state.tick + 1;
  for (std::size_t i = 0; i < structure.size(); ++i) {
    const auto& n = enc.nodes_[i];
    if (n.since) {
      out.selected[i] = Encoding::oneHot(m, n.sel);
      out.next.activeOption[i] = Encoding::oneHot(m, n.actNext);
      out.next.activeSince[i] = doubleOf(m.eval(*n.sinceNext, true));
    } else if (m.eval(*n.onNew, true).is_true()) {
      out.leaf = static_cast<std::int32_t>(i);
    }
  }
  return out;
}

ReplayFile replayOf(const arb::GraphStructure& structure, const CheckResult& result, const std::string& graphFile) {
  if (!result.counterexample) throw std::invalid_argument("replayOf: the check has no counterexample");
  const auto& ce = *result.counterexample;
  ReplayFile r;
  r.structure = structure;
  r.graphFile = graphFile;
  r.state = ce.state;
  r.ticks.push_back({ce.time, ce.inputs});
  r.invariant = result.id;
  r.description = result.id + " (" + result.title + ") violated: " + ce.detail;
  if (!matchRandomDraws(r, {ce.randomSelections})) {
    r.description += " (no generator state found under which the random arbitrators draw as in the counterexample)";
  }
  return r;
}

}  // namespace arbiter::verification
