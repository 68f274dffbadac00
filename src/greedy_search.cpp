// Query-time greedy walk to the attractor (docs/ctmp.md).
#include <pavise/ctmp/greedy_search.hpp>

namespace pavise {

Status greedy_walk(const LatticeSpec& spec, const Heuristic& h, const GoalPredicate& goal, const LatticeState& start,
                   const LatticeState& attractor, std::size_t max_steps, GreedyChain* chain,
                   LatticeWork* work) noexcept {
  if (chain == nullptr || goal.contains == nullptr) return Status::kInvalidInput;
  chain->clear();
  if (!state_in_spec(spec, start) || !state_in_spec(spec, attractor)) return Status::kInvalidInput;
  HeuristicTarget target;
  const Status prepared = prepare_target(spec, h, attractor, &target, work);
  if (prepared != Status::kOk) return prepared;
  if (work != nullptr) ++work->goal_tests;
  if (!goal.contains(goal.context, start)) return Status::kNotCovered;
  const std::size_t bound = max_steps < kMaxGreedySteps ? max_steps : kMaxGreedySteps;
  chain->push_back(start);
  LatticeState s = start;
  for (std::size_t step = 0; step < kMaxGreedySteps; ++step) {
    if (s == attractor) return Status::kOk;
    if (step >= bound) return Status::kBudgetExhausted;
    GreedyStep next;
    const Status st = greedy_next(spec, h, goal, target, s, &next, work);
    if (st != Status::kOk) return st;
    if (!next.found()) return Status::kNotCovered;
    s = next.next;
    chain->push_back(s);  // capacity kMaxGreedySteps + 1 >= step + 2
  }
  return s == attractor ? Status::kOk : Status::kBudgetExhausted;
}

}  // namespace pavise
