// One round of acting on a VectorEnv, the part training and evaluation share: the owner says
// which slots reset (with which seed) and which step; each stepping slot's action is
// epsilon-greedy, and a round's greedy actions come from one batched forward pass over the
// observations the slots hold (never decoded back out of the replay buffer).
#pragma once

#include <functional>
#include <random>
#include <vector>

#include "learner/q_networks/q_function.h"
#include "learner/vector_env/vector_env.h"

namespace sam::learner {

class ActorLoop {
 public:
  // `policy` null: every action uniformly random, with no epsilon draw.
  ActorLoop(VectorEnv& env, QFunction* policy);

  // Called for each greedy choice before its step runs, with the observation it was chosen on
  // and its num_actions Q values.
  using GreedyObserver =
      std::function<void(const SlotCommand& command, const sim::Observation& state, const float* q_values)>;

  // Fills in the action of every kStep command, in command order: one uniform draw from `rng`
  // against `epsilon` (none without a policy), then, when exploring, one draw of a uniform
  // action; the others get the argmax of the policy's Q values. Then runs the commands and
  // returns their outcomes in command order. A round in which no instance answered (all are
  // reconnecting) waits 100 ms before returning, so that the owner's next round does not spin.
  std::vector<SlotOutcome> Act(std::vector<SlotCommand>& commands, double epsilon, std::mt19937_64& rng,
                               const GreedyObserver& on_greedy = nullptr);

 private:
  VectorEnv& env_;
  QFunction* policy_;
  std::vector<float> states_;  // the greedy slots' observations, N-C-H-W; reused
};

}  // namespace sam::learner
