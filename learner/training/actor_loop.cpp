#include "learner/training/actor_loop.h"

#include <algorithm>
#include <chrono>
#include <thread>

namespace sam::learner {

ActorLoop::ActorLoop(VectorEnv& env, QFunction* policy) : env_(env), policy_(policy) {}

std::vector<SlotOutcome> ActorLoop::Act(std::vector<SlotCommand>& commands, double epsilon, std::mt19937_64& rng,
                                        const GreedyObserver& on_greedy) {
  const int num_actions = env_.spec().num_actions;
  std::vector<std::size_t> greedy;  // indices into commands
  for (std::size_t k = 0; k < commands.size(); ++k) {
    SlotCommand& command = commands[k];
    if (command.kind != SlotCommand::Kind::kStep) continue;
    if (policy_ == nullptr || std::uniform_real_distribution<double>(0.0, 1.0)(rng) < epsilon) {
      command.action = std::uniform_int_distribution<int>(0, num_actions - 1)(rng);
    } else {
      greedy.push_back(k);
    }
  }
  if (!greedy.empty()) {
    const float* states = nullptr;
    if (greedy.size() == 1) {
      states = env_.observation(commands[greedy[0]].slot).data.data();  // no batch to gather
    } else {
      const std::size_t floats = env_.observation(commands[greedy[0]].slot).data.size();
      states_.resize(greedy.size() * floats);
      for (std::size_t g = 0; g < greedy.size(); ++g) {
        const std::vector<float>& data = env_.observation(commands[greedy[g]].slot).data;
        std::copy(data.begin(), data.end(), states_.begin() + static_cast<std::ptrdiff_t>(g * floats));
      }
      states = states_.data();
    }
    const std::vector<float> q = policy_->QValues(states, static_cast<int>(greedy.size()));
    for (std::size_t g = 0; g < greedy.size(); ++g) {
      SlotCommand& command = commands[greedy[g]];
      const float* q_values = q.data() + g * num_actions;
      command.action = Argmax(q_values, num_actions);
      if (on_greedy) on_greedy(command, env_.observation(command.slot), q_values);
    }
  }
  std::vector<SlotOutcome> outcomes = env_.Run(commands);
  if (std::none_of(outcomes.begin(), outcomes.end(), [](const SlotOutcome& o) { return o.ok; })) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return outcomes;
}

}  // namespace sam::learner
