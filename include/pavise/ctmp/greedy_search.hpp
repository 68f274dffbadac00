#pragma once
//! @file greedy_search.hpp
//! The query half of CTMP (paper Algorithm 1, GetGreedyPath; docs/ctmp.md): from a covered goal state walk the
//! shared greedy successor (lattice.hpp greedy_next) to the attractor of the goal's subregion.

#include <pavise/ctmp/lattice.hpp>
#include <pavise/fixed_vector.hpp>
#include <pavise/status.hpp>

#include <cstddef>
#include <cstdint>

namespace pavise {

//! Compile-time cap on greedy steps per walk. Every table proves (at generation) that its longest chain fits.
inline constexpr std::size_t kMaxGreedySteps = 64;

//! The walk: goal first, attractor last (steps + 1 states). Footprint: (kMaxGreedySteps + 1) * 14 + 8 bytes.
using GreedyChain = FixedVector<LatticeState, kMaxGreedySteps + 1>;

//! Walks next() from `goal` to `attractor`, at most min(max_steps, kMaxGreedySteps) steps (max_steps is the
//! table's bound for the region). Statuses:
//!  kOk: chain = goal ... attractor;
//!  kBudgetExhausted: the attractor was not reached within the bound (the table broke its own proof);
//!  kNotCovered: goal outside G_S, or a state on the way has no successor;
//!  kInvalidInput: goal or attractor outside the spec, null callbacks, null chain;
//!  the JointMap's status when the attractor has no joints (kJoint metric).
//! Never re-checks validity: that is inherited from preprocessing (same next(), same deterministic IK).
Status greedy_walk(const LatticeSpec& spec, const Heuristic& h, const GoalPredicate& goal, const LatticeState& start,
                   const LatticeState& attractor, std::size_t max_steps, GreedyChain* chain,
                   LatticeWork* work = nullptr) noexcept;

}  // namespace pavise
