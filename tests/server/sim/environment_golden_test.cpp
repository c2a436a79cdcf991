// Pins the simulation's behaviour: for fixed seeds and a fixed list of actions in each of the
// four rooms (and one variant that takes the other reward, movement and channel branches), the
// bytes of every observation and every StepInfo field hash to recorded values. One changed float
// of an observation, one changed reward or count, fails it.
// - Recorded when the robot was given back its contact with the floor (issue 8: a robot drawn
//   into a column stays wedged there, as the authors' does, only when the floor
//   holds it up, in the column rooms).
//   Until then the hashes had not changed since before the code-health refactor (issue 11).
// - The rooms run with spawn_clear_of_obstacles (the starts of that earlier code) and, in one
//   combined hash a room, with the default, the authors' starts.
// The values are the same run after run and under parallel ctest (each environment owns its world
// and EGL context); a different CPU, Mesa or Bullet build may round differently, in which case
// re-record them from a commit known to be right.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <iomanip>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "server/sim/config.h"
#include "server/sim/environment.h"
#include "server/sim/environment_interface.h"

namespace sam::sim {
namespace {

// 64-bit FNV-1a.
class Fnv1a {
 public:
  void Add(const void* bytes, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(bytes);
    for (std::size_t i = 0; i < size; ++i) {
      hash_ ^= p[i];
      hash_ *= 0x100000001b3ULL;
    }
  }
  template <typename T>
  void AddValue(T value) {
    Add(&value, sizeof(value));
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};

std::uint64_t HashObservation(const Observation& observation) {
  Fnv1a hash;
  hash.AddValue(observation.channels);
  hash.AddValue(observation.height);
  hash.AddValue(observation.width);
  hash.Add(observation.data.data(), observation.data.size() * sizeof(float));
  return hash.value();
}

std::uint64_t HashInfo(const StepInfo& info) {
  Fnv1a hash;
  hash.AddValue(info.reward);
  hash.AddValue(info.done);
  hash.AddValue(info.truncated);
  hash.AddValue(info.ministeps);
  hash.AddValue(info.distance_m);
  hash.AddValue(info.cubes);
  hash.AddValue(info.cubes_out_of_play);
  hash.AddValue(info.cumulative_cubes);
  hash.AddValue(info.cumulative_distance_m);
  hash.AddValue(info.cumulative_reward);
  hash.AddValue(info.collision);
  hash.AddValue(info.nonmovement);
  hash.AddValue(info.inactivity);
  hash.AddValue(info.physics_steps);
  hash.AddValue(info.steps);
  return hash.value();
}

// One hash per observation (after each reset and each step) and one per step's info.
struct Hashes {
  std::vector<std::uint64_t> observations;
  std::vector<std::uint64_t> infos;
};

constexpr std::uint64_t kSeeds[] = {3, 8};
// Pixels of the 96x96 map: ahead, behind (backs up), far left and right, near, corners.
constexpr int kSpatialActions[] = {24 * 96 + 48, 60 * 96 + 20, 10 * 96 + 85, 48 * 96 + 5, 40 * 96 + 60, 90 * 96 + 90};
constexpr int kSteeringActions[] = {0, 5, 17, 9, 3, 12};

// Runs one environment call; the default runs it on the calling thread.
using CallRunner = std::function<void(const std::function<void()>&)>;

void OnThisThread(const std::function<void()>& call) { call(); }

Hashes RunEpisodes(const EnvConfig& config, const CallRunner& run_call = OnThisThread) {
  Environment environment(config);
  EnvironmentInterface& env = environment;  // through the interface every user sees
  const bool steering = config.use_steering_commands;
  Hashes hashes;
  for (std::uint64_t seed : kSeeds) {
    run_call([&] { hashes.observations.push_back(HashObservation(env.Reset(seed))); });
    const auto& actions = steering ? kSteeringActions : kSpatialActions;
    for (int action : actions) {
      bool done = false;
      run_call([&] {
        const StepResult& result = env.Step(action);
        hashes.observations.push_back(HashObservation(result.observation));
        hashes.infos.push_back(HashInfo(result.info));
        done = result.info.done;
      });
      if (done) break;
    }
  }
  return hashes;
}

std::string Listing(const std::vector<std::uint64_t>& values) {
  std::ostringstream out;
  for (std::uint64_t value : values) out << "0x" << std::hex << std::setw(16) << std::setfill('0') << value << "ULL, ";
  return out.str();
}

void ExpectHashes(const EnvConfig& config, const Hashes& expected) {
  const Hashes actual = RunEpisodes(config);
  EXPECT_EQ(actual.observations, expected.observations) << "observations: {" << Listing(actual.observations) << "}";
  EXPECT_EQ(actual.infos, expected.infos) << "infos: {" << Listing(actual.infos) << "}";
}

EnvConfig ClearStarts(EnvConfig config) {
  config.spawn_clear_of_obstacles = true;
  return config;
}

// All the hashes of a run in one, for the shorter table of the default starts.
std::uint64_t Combined(const Hashes& hashes) {
  Fnv1a hash;
  for (std::uint64_t value : hashes.observations) hash.AddValue(value);
  for (std::uint64_t value : hashes.infos) hash.AddValue(value);
  return hash.value();
}

EnvConfig Variant() {
  EnvConfig config = PresetConfig("SmallEmpty");
  config.use_steering_commands = true;
  config.steering_commands_num_turns = 18;
  config.fixed_step_size = 0.25;
  config.use_shortest_path_partial_rewards = false;
  config.use_shortest_path_movement = false;
  config.use_position_channel = true;
  config.use_distance_to_receptacle_channel = true;
  return config;
}

TEST(EnvironmentGolden, SmallEmpty) {
  ExpectHashes(ClearStarts(PresetConfig("SmallEmpty")), Hashes{{
                                                                   0xd4605abb9e1e686dULL,
                                                                   0xad7e1a276298413aULL,
                                                                   0x9c4de75281748955ULL,
                                                                   0xef9705fad8ea12e5ULL,
                                                                   0xa06d57a5fc5ac223ULL,
                                                                   0x0560d8f8e52cfae9ULL,
                                                                   0xf08ed9fc9fd13710ULL,
                                                                   0xdbf0b6e0c44760f2ULL,
                                                                   0x3020ef7a5cbfa7f7ULL,
                                                                   0x896499999647fc9fULL,
                                                                   0xb7854d17c37c13dcULL,
                                                                   0x51cb2fc4384b74c1ULL,
                                                                   0x4593baa69ecb6598ULL,
                                                                   0x30331c90893bb3daULL,
                                                               },
                                                               {
                                                                   0x4c2033b97cbe31a2ULL,
                                                                   0x6a7ae4454da85031ULL,
                                                                   0x7c27b4a1a373c998ULL,
                                                                   0x63ee96e0c0b4a4cbULL,
                                                                   0x4056985138c3c2cfULL,
                                                                   0xcb2be807657398b4ULL,
                                                                   0x0aee1fb190349596ULL,
                                                                   0x8fdcec6e0a778c4eULL,
                                                                   0x45b32af6468d84bfULL,
                                                                   0x3902c15089e1cda2ULL,
                                                                   0x40c90a37949916ffULL,
                                                                   0xc4d1679809715a59ULL,
                                                               }});
}

TEST(EnvironmentGolden, SmallColumns) {
  ExpectHashes(ClearStarts(PresetConfig("SmallColumns")), Hashes{{
                                                                     0x4b694d3bbfb7d9cbULL,
                                                                     0x4a79acbd40cab31aULL,
                                                                     0xbbe13a62e36664e6ULL,
                                                                     0x983a0cd888e726b1ULL,
                                                                     0x15d26362e50e9c7cULL,
                                                                     0x16c3f7e0e115dcfbULL,
                                                                     0x8ac5c3470077a913ULL,
                                                                     0x894d2f60e572f25aULL,
                                                                     0x4aea6340dfb7aa74ULL,
                                                                     0xd300bbd875b9e081ULL,
                                                                     0xf9d28b29ce7e7cb8ULL,
                                                                     0xe8c4dfd38e61f54eULL,
                                                                     0xe675c7a849c81c10ULL,
                                                                     0xd4ed99fa6efe5f15ULL,
                                                                 },
                                                                 {
                                                                     0x94b7c13c63e8ed29ULL,
                                                                     0x9904e1647ca7280cULL,
                                                                     0x3c99c9b17c334187ULL,
                                                                     0xb9ddcae071814129ULL,
                                                                     0x821d6b5c0b03e520ULL,
                                                                     0xe8d45b9ae4da27a1ULL,
                                                                     0x234f23aea6b04c71ULL,
                                                                     0x134f78f46197d85cULL,
                                                                     0x45c69ba901fe17bbULL,
                                                                     0xc8b835a1c53f3974ULL,
                                                                     0xdda6a816ab52099aULL,
                                                                     0x7a2bb842130349ddULL,
                                                                 }});
}

TEST(EnvironmentGolden, LargeColumns) {
  ExpectHashes(ClearStarts(PresetConfig("LargeColumns")), Hashes{{
                                                                     0x2d068de1dd8066caULL,
                                                                     0x1e0f607dc98b6103ULL,
                                                                     0x6c7606642b91d708ULL,
                                                                     0x95c5a60619184511ULL,
                                                                     0xa695a4c916c8f51fULL,
                                                                     0x0ac31c714e77b6acULL,
                                                                     0x867411b6d2812783ULL,
                                                                     0xfb220229f949929dULL,
                                                                     0x54b3b3f7da51603aULL,
                                                                     0x4d25d7d1da29b6cfULL,
                                                                     0xae8fdd142d0dccedULL,
                                                                     0x7eac03eaace2f0b0ULL,
                                                                     0xf5392f976d14f61cULL,
                                                                     0xb88550ffb517a9baULL,
                                                                 },
                                                                 {
                                                                     0xefd4f05000df7883ULL,
                                                                     0xa48db2056f19967dULL,
                                                                     0x777acbf8ef7301eaULL,
                                                                     0xb4560101fb5c3e95ULL,
                                                                     0xa4408c6dbceb4fbbULL,
                                                                     0x81ef37b3e5fc0f23ULL,
                                                                     0x0e57f05fd4621b96ULL,
                                                                     0xfab2885ccc5e4203ULL,
                                                                     0x0a845ce2be2a3c2aULL,
                                                                     0x02ce6b914406b893ULL,
                                                                     0x10fc54de15346033ULL,
                                                                     0x5a42e14f41852bbfULL,
                                                                 }});
}

TEST(EnvironmentGolden, LargeDivider) {
  ExpectHashes(ClearStarts(PresetConfig("LargeDivider")), Hashes{{
                                                                     0xcdda45da78dd4f9aULL,
                                                                     0x5f482b5851ad72bfULL,
                                                                     0x1fe82ca24ee679adULL,
                                                                     0xeaedc7e4d8660b7fULL,
                                                                     0x71fd9826fa295086ULL,
                                                                     0xb26515d5f4d7b7d5ULL,
                                                                     0x7b27411cd1477e4bULL,
                                                                     0xef09ef87e40f9ed7ULL,
                                                                     0x3f4e9b63515a3549ULL,
                                                                     0x112181d5ec660467ULL,
                                                                     0x9ee29e171bd4cb53ULL,
                                                                     0x26035736886bcd48ULL,
                                                                     0x10ab14d4170e7ff6ULL,
                                                                     0x5cf1c10a2082941fULL,
                                                                 },
                                                                 {
                                                                     0x8dc876a31e390101ULL,
                                                                     0xda0eb367bb3c86b2ULL,
                                                                     0xa8b12976e251e1faULL,
                                                                     0x5600303ce7278ab5ULL,
                                                                     0xec71d4f550219f91ULL,
                                                                     0x86a2c3baf680a6ddULL,
                                                                     0x0aa23f667e507e14ULL,
                                                                     0xe1e5c0c5b62732c0ULL,
                                                                     0xb660e771c55ca63fULL,
                                                                     0xd6d8241662ac7a68ULL,
                                                                     0x0632685afda1f790ULL,
                                                                     0xb7323a44b93a4113ULL,
                                                                 }});
}

TEST(EnvironmentGolden, SteeringEuclideanVariant) {
  ExpectHashes(ClearStarts(Variant()), Hashes{{
                                                  0x4422c8a3ea533f82ULL,
                                                  0x8b88947c20d03ee9ULL,
                                                  0x6ac5daba7dca49c7ULL,
                                                  0x4faf49710f3ef213ULL,
                                                  0x6bd95db1daad8395ULL,
                                                  0x616bbee79e647254ULL,
                                                  0x079440e167c850c4ULL,
                                                  0x7b04e896d95b6fe9ULL,
                                                  0xc2696a45097208f9ULL,
                                                  0x58b2beae5c7c5b4aULL,
                                                  0xf4f5ee66262e2a79ULL,
                                                  0x62dd1e1233dafe1eULL,
                                                  0x932d1cbe98622498ULL,
                                                  0xd44f29a622678c22ULL,
                                              },
                                              {
                                                  0x1f7866206cd206cdULL,
                                                  0x5448f97c62af7dd1ULL,
                                                  0x4e441822c42ecddaULL,
                                                  0xf19943391510cbe3ULL,
                                                  0x0eaa4128cd92820aULL,
                                                  0x8a3e7a3134418bc8ULL,
                                                  0x8dbe972bcd6173a3ULL,
                                                  0xc4b68b3906ad6590ULL,
                                                  0x19e202117a134d02ULL,
                                                  0x57b9619767bfa53eULL,
                                                  0x61c97c25cbd5be58ULL,
                                                  0x308563f6a9c7ddadULL,
                                              }});
}

TEST(EnvironmentGolden, TheAuthorsStartsInEveryRoom) {
  const std::pair<const char*, std::uint64_t> expected[] = {
      {"SmallEmpty", 0xcbf57624bee4afbaULL},
      {"SmallColumns", 0xee02e0cbe773f75bULL},
      {"LargeColumns", 0x4e2ce974801690a5ULL},
      {"LargeDivider", 0x72c3a0b9c202103aULL},
  };
  for (const auto& [room, combined] : expected) {
    const Hashes actual = RunEpisodes(PresetConfig(room));
    EXPECT_EQ(Combined(actual), combined)
        << room << ": 0x" << std::hex << std::setw(16) << std::setfill('0') << Combined(actual) << "ULL";
  }
}

// The threading rule (docs/ARCHITECTURE.md, "Threads"): an environment may be called from any
// thread, one at a time. Every call here runs on a new thread, none on the one that built it.
TEST(EnvironmentGolden, CallsFromChangingThreadsGiveTheSameBytes) {
  const EnvConfig config = PresetConfig("SmallColumns");
  const Hashes on_one_thread = RunEpisodes(config);
  const Hashes on_changing_threads =
      RunEpisodes(config, [](const std::function<void()>& call) { std::thread(call).join(); });
  EXPECT_EQ(on_changing_threads.observations, on_one_thread.observations);
  EXPECT_EQ(on_changing_threads.infos, on_one_thread.infos);
}

TEST(EnvironmentGolden, TheHashSeesOneFloat) {
  Environment env(PresetConfig("SmallEmpty"));
  Observation observation = env.Reset(3);
  const std::uint64_t before = HashObservation(observation);
  observation.data[observation.data.size() / 2] = std::nextafter(observation.data[observation.data.size() / 2], 2.0f);
  EXPECT_NE(HashObservation(observation), before);
}

}  // namespace
}  // namespace sam::sim
