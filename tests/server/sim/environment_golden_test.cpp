// Pins the simulation's behaviour: for fixed seeds and a fixed list of actions in each of the
// four rooms (and one variant that takes the other reward, movement and channel branches), the
// bytes of every observation and every StepInfo field hash to recorded values. One changed float
// of an observation, one changed reward or count, fails it.
// - Recorded when the solver's iterations became MultiBodyRowSolver (issue 8, the small rooms'
//   step time): its friction cone rounds differently from Bullet's atan2, sin and cos. Before it,
//   with the same rounding as Bullet, the recorded hashes of the robot on the floor still held.
// - Those were recorded when the robot was given back its contact with the floor (issue 8: a
//   robot drawn into a column stays wedged there, as the authors' does, only when the floor
//   holds it up, in the column rooms). Until then the hashes had not changed since before the
//   code-health refactor (issue 11).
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
                                                                   0x6f69c6113b7d2325ULL,
                                                                   0x200dd00a2d7350f6ULL,
                                                                   0x21be9f1ac9ceeab8ULL,
                                                                   0xdbf0b6e0c44760f2ULL,
                                                                   0x3020ef7a5cbfa7f7ULL,
                                                                   0x896499999647fc9fULL,
                                                                   0x4d409b0cb1056782ULL,
                                                                   0xa56415ba332d0edbULL,
                                                                   0x97c7dc85976c0a80ULL,
                                                                   0x8e15311812de2b82ULL,
                                                               },
                                                               {
                                                                   0xaf10a547ddb08b0fULL,
                                                                   0x817e85e7888c9127ULL,
                                                                   0xc090a4059440d688ULL,
                                                                   0xc8c3e9e56066fcdbULL,
                                                                   0x452f017868bf7cedULL,
                                                                   0x3bb97e333d730151ULL,
                                                                   0x0aee1fb190349596ULL,
                                                                   0xc05658a775e3fb8cULL,
                                                                   0x16f7b5a5e4912d5dULL,
                                                                   0x550a03e57354db35ULL,
                                                                   0x3922c52d974e8677ULL,
                                                                   0x7b8f06220afd8cadULL,
                                                               }});
}

TEST(EnvironmentGolden, SmallColumns) {
  ExpectHashes(ClearStarts(PresetConfig("SmallColumns")), Hashes{{
                                                                     0x4b694d3bbfb7d9cbULL,
                                                                     0x4a79acbd40cab31aULL,
                                                                     0xbbe13a62e36664e6ULL,
                                                                     0x4a85875fd8340275ULL,
                                                                     0xbad8609d0c4cb0cfULL,
                                                                     0x153c53391b225e2eULL,
                                                                     0x294eb2c6b490b4e8ULL,
                                                                     0x894d2f60e572f25aULL,
                                                                     0x4aea6340dfb7aa74ULL,
                                                                     0xd300bbd875b9e081ULL,
                                                                     0xf9d28b29ce7e7cb8ULL,
                                                                     0xe8c4dfd38e61f54eULL,
                                                                     0xe675c7a849c81c10ULL,
                                                                     0xd4ed99fa6efe5f15ULL,
                                                                 },
                                                                 {
                                                                     0x5d2a33c7140b0b14ULL,
                                                                     0x76304a0e112ee9ddULL,
                                                                     0xf2327e45029bb728ULL,
                                                                     0xb9b39170ea55ebb6ULL,
                                                                     0x03852dd209728247ULL,
                                                                     0xbe63991d8a35c801ULL,
                                                                     0x234f23aea6b04c71ULL,
                                                                     0x18b5fbe6289cb9eeULL,
                                                                     0x52a6d0fd7e9966c5ULL,
                                                                     0x1b5b8d9a6b542ebbULL,
                                                                     0x884e5bb7b5c4a273ULL,
                                                                     0x4a7777bd4e8a9127ULL,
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
                                                                     0xe09274f7c149b654ULL,
                                                                     0xfb220229f949929dULL,
                                                                     0x54b3b3f7da51603aULL,
                                                                     0x4d25d7d1da29b6cfULL,
                                                                     0x87bc3ab7c947af10ULL,
                                                                     0x8612d5fbd3df3501ULL,
                                                                     0xe28dbb92f3a083a6ULL,
                                                                     0xcf557982931b2685ULL,
                                                                 },
                                                                 {
                                                                     0xefd4f05000df7883ULL,
                                                                     0x8fe6b52f22270137ULL,
                                                                     0x4fbfaf3f8fdc2240ULL,
                                                                     0x8f7942113785531aULL,
                                                                     0xbfe98da0a3d8fa65ULL,
                                                                     0x1271c8012d3df230ULL,
                                                                     0x0e57f05fd4621b96ULL,
                                                                     0x2c43cc62e5913209ULL,
                                                                     0xc6ee37951e099a33ULL,
                                                                     0xa1402d05765f60c3ULL,
                                                                     0x4f202f5272637ef8ULL,
                                                                     0xcb9ff2d68ba7373fULL,
                                                                 }});
}

TEST(EnvironmentGolden, LargeDivider) {
  ExpectHashes(ClearStarts(PresetConfig("LargeDivider")), Hashes{{
                                                                     0xcdda45da78dd4f9aULL,
                                                                     0x5f482b5851ad72bfULL,
                                                                     0x35058fdf39bb095cULL,
                                                                     0x584ca2becae0f267ULL,
                                                                     0xab86cdba5216f80eULL,
                                                                     0x3c4b736be208e835ULL,
                                                                     0x9ce2048da0c63c28ULL,
                                                                     0xef09ef87e40f9ed7ULL,
                                                                     0x3f4e9b63515a3549ULL,
                                                                     0x112181d5ec660467ULL,
                                                                     0x9ee29e171bd4cb53ULL,
                                                                     0x7e2e0708f1925228ULL,
                                                                     0x6aad437ff3bccc70ULL,
                                                                     0x205803d71488948aULL,
                                                                 },
                                                                 {
                                                                     0x719a17b95f389f00ULL,
                                                                     0x5a8c98cda74da0c7ULL,
                                                                     0x5225bb92c8f9a9ebULL,
                                                                     0xcfaaed1dc16c769bULL,
                                                                     0x321827f72cd5028cULL,
                                                                     0x34a061d6c7fdd776ULL,
                                                                     0xbba4a2ea43888073ULL,
                                                                     0x41cb4c6258d1c83dULL,
                                                                     0x48ef04023952a660ULL,
                                                                     0xe6b6ed7164588c44ULL,
                                                                     0xb655c69b78bc5022ULL,
                                                                     0x130c631ffd8de8e0ULL,
                                                                 }});
}

TEST(EnvironmentGolden, SteeringEuclideanVariant) {
  ExpectHashes(ClearStarts(Variant()), Hashes{{
                                                  0x4422c8a3ea533f82ULL,
                                                  0xa13aa5a887a0b853ULL,
                                                  0xa1a95e21c5d72305ULL,
                                                  0x55f94e34babcbd2aULL,
                                                  0x5723a66abd763885ULL,
                                                  0x9ca4c6e5923d617dULL,
                                                  0x9c71c895b3b3359dULL,
                                                  0x7b04e896d95b6fe9ULL,
                                                  0x529ae10833350f9cULL,
                                                  0xbc539c947fc14cd2ULL,
                                                  0x95186be496cc549dULL,
                                                  0x00ca0447b163b8edULL,
                                                  0x4ecd605e3e41ea0cULL,
                                                  0xcd26afb48ce8d929ULL,
                                              },
                                              {
                                                  0x3cbc9a6fd372acc8ULL,
                                                  0xbe92e76a341b8495ULL,
                                                  0x7baf2797ca59166aULL,
                                                  0xe915c7535c874873ULL,
                                                  0x54b59c83946f7dffULL,
                                                  0x9adc282f600f5e5dULL,
                                                  0xab37a06d7a0e5326ULL,
                                                  0x2536618f24d42538ULL,
                                                  0x4d743082b1807282ULL,
                                                  0x825c61e941b633a5ULL,
                                                  0xc10ad6bbebb7c691ULL,
                                                  0x34ebb6f5205578e6ULL,
                                              }});
}

TEST(EnvironmentGolden, TheAuthorsStartsInEveryRoom) {
  const std::pair<const char*, std::uint64_t> expected[] = {
      {"SmallEmpty", 0xeb8f4819d92eece2ULL},
      {"SmallColumns", 0xe0138471d99d9962ULL},
      {"LargeColumns", 0xcafaaf2049d60c54ULL},
      {"LargeDivider", 0x360eb76c336db029ULL},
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
