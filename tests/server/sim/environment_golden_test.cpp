// Pins the simulation's behaviour: for fixed seeds and a fixed list of actions in each of the
// four rooms (and one variant that takes the other reward, movement and channel branches), the
// bytes of every observation and every StepInfo field hash to recorded values. One changed float
// of an observation, one changed reward or count, fails it.
// - The rooms run with spawn_clear_of_obstacles and, in one combined hash a room, with the
//   default, the authors' starts.
// - Re-record the values (from a commit known to be right) whenever behaviour changes on purpose,
//   and say why in the commit; they were last recorded when the task was made the authors' in
//   what enters learning: the partial-reward distance (their simplified path with exact end
//   points), ministeps from completed segments, the overhead map's lowest point per pixel, and a
//   collision that ends the action only after the rest of its physics step's checks.
// The values are the same run after run and under parallel ctest (each environment owns its world
// and EGL context); a different CPU, Mesa or Bullet build may round differently, in which case
// re-record them too.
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
                                                                   0x8aaed0742ca82c12ULL,
                                                                   0xe000e34e85960aeaULL,
                                                                   0x1b7abdebc025c865ULL,
                                                                   0x39568f11a9fafa85ULL,
                                                                   0x2555ea25538effd5ULL,
                                                                   0x2235b9480cec1945ULL,
                                                                   0xc9793b8989c77728ULL,
                                                                   0xcb49478d4d8860f2ULL,
                                                                   0x8950d3a22d936df7ULL,
                                                                   0xae8a87cde70c6dafULL,
                                                                   0x538ccd2a7f1ee085ULL,
                                                                   0x266f277948860b08ULL,
                                                                   0xf3197dcaa80278b0ULL,
                                                                   0x33a614516c264a41ULL,
                                                               },
                                                               {
                                                                   0x0209c5049883580bULL,
                                                                   0x5f8d235f0a3db2c5ULL,
                                                                   0x6cb7a0a52783a08eULL,
                                                                   0x104aa207f9a1548eULL,
                                                                   0x1594107bc366bda0ULL,
                                                                   0x64c7de232754c51fULL,
                                                                   0xb47f9cdae8a86323ULL,
                                                                   0x4dba57ebb23d69d3ULL,
                                                                   0x13941113fd8bd823ULL,
                                                                   0xaf6b5b086816c9eeULL,
                                                                   0x196a398b2d9f53e5ULL,
                                                                   0x517175d27d609e25ULL,
                                                               }});
}

TEST(EnvironmentGolden, SmallColumns) {
  ExpectHashes(ClearStarts(PresetConfig("SmallColumns")), Hashes{{
                                                                     0xdcd40b861b9a6848ULL,
                                                                     0xca4b7e641fb2a945ULL,
                                                                     0xd2cdac2a69585221ULL,
                                                                     0x3da579132cadeda6ULL,
                                                                     0x5b9bb0e57710dbb0ULL,
                                                                     0x6e61f69d4c9d64edULL,
                                                                     0x0320a8a2f2788128ULL,
                                                                     0xd78cea44e88ec8f1ULL,
                                                                     0xcd2d75f6f5772153ULL,
                                                                     0x73469df0fe22aed1ULL,
                                                                     0x098d77ca51ca3a37ULL,
                                                                     0xe8a0627014a7665eULL,
                                                                     0x630693998807a5f0ULL,
                                                                     0x5d66437d277e9fbeULL,
                                                                 },
                                                                 {
                                                                     0x56bb1361e1b1b35eULL,
                                                                     0xb43c831a1a14e32bULL,
                                                                     0x2b48293dfa284df3ULL,
                                                                     0x3c0eccb21c8a26c9ULL,
                                                                     0xff8106cd39601b4fULL,
                                                                     0x444167ca81c27288ULL,
                                                                     0xb56f6b8ef7798e51ULL,
                                                                     0x7d8a468bb39c6931ULL,
                                                                     0x888edc1bfd878fe6ULL,
                                                                     0x73cc3cc4f7e07282ULL,
                                                                     0x901309afa13660f0ULL,
                                                                     0x00a35526420a1fe6ULL,
                                                                 }});
}

TEST(EnvironmentGolden, LargeColumns) {
  ExpectHashes(ClearStarts(PresetConfig("LargeColumns")), Hashes{{
                                                                     0xd685cd25865b9fc1ULL,
                                                                     0x84dc6cadf50d21c0ULL,
                                                                     0x89430a511d82b7a8ULL,
                                                                     0x6f90692406224fd1ULL,
                                                                     0xf1a936b3f94b5f00ULL,
                                                                     0xaedf55574212959bULL,
                                                                     0xb2c26e485b2b6b54ULL,
                                                                     0x30172359f5fd8322ULL,
                                                                     0x390f0f2e53b49009ULL,
                                                                     0x0b8db1ed188fa09fULL,
                                                                     0xe073fc98d1537d20ULL,
                                                                     0xf638ea8c40d92671ULL,
                                                                     0x96058612c4077051ULL,
                                                                     0xd0bba30321014f55ULL,
                                                                 },
                                                                 {
                                                                     0xc8497baa958793c9ULL,
                                                                     0x5fc1de0ad38708c1ULL,
                                                                     0x870a78e6a9083a8aULL,
                                                                     0xd399276c4f69f052ULL,
                                                                     0x802b3535d42e270eULL,
                                                                     0xe8ddfa7803d19478ULL,
                                                                     0xe89ab5f12badb73aULL,
                                                                     0x4510610562b2e351ULL,
                                                                     0x8de0785ebf3282b5ULL,
                                                                     0x110ca3eb2ad90a6cULL,
                                                                     0x63209f04b4a5b237ULL,
                                                                     0x3efe48fda3d4d0a5ULL,
                                                                 }});
}

TEST(EnvironmentGolden, LargeDivider) {
  ExpectHashes(ClearStarts(PresetConfig("LargeDivider")), Hashes{{
                                                                     0x5de1e939aef68f21ULL,
                                                                     0x9406d8c3584966c8ULL,
                                                                     0xa622f8b3849b11f7ULL,
                                                                     0xe5745a4210d47b27ULL,
                                                                     0x8fd4c50d236a116eULL,
                                                                     0x23a576e11fba3ed5ULL,
                                                                     0xb08d22e4b99720b3ULL,
                                                                     0xf49e3d3f0936b5c7ULL,
                                                                     0x0196081e7f28d2c6ULL,
                                                                     0x6173c4386f019450ULL,
                                                                     0x5bc7e9ee56c97853ULL,
                                                                     0x5d6e374cad3f88afULL,
                                                                     0x1ed8adf76b375080ULL,
                                                                     0x89b286f80eb9fde9ULL,
                                                                 },
                                                                 {
                                                                     0xdc6c610c7e478a28ULL,
                                                                     0x4ca0d555e153800eULL,
                                                                     0x3534073c91e2505fULL,
                                                                     0x8fb5f4b641c5530eULL,
                                                                     0xba33cfccde558b1aULL,
                                                                     0xa680d127c9b5ebf4ULL,
                                                                     0xa18338cf331a66ccULL,
                                                                     0x15bcde0505b6c2b6ULL,
                                                                     0xbb80124f178ce1aeULL,
                                                                     0x59a208cee24a0bcaULL,
                                                                     0x697291a92484153eULL,
                                                                     0x377494e3a0e671efULL,
                                                                 }});
}

TEST(EnvironmentGolden, SteeringEuclideanVariant) {
  ExpectHashes(ClearStarts(Variant()), Hashes{{
                                                  0xc1fe661fe64f737dULL,
                                                  0x24c816ebae0f9ae4ULL,
                                                  0x2b1c1e76aa23ffcaULL,
                                                  0x69551b7a44fc330aULL,
                                                  0xf2457dae95e45ac2ULL,
                                                  0x06c3bee407dd2ccdULL,
                                                  0x2989fe1a52f70b4dULL,
                                                  0x68096a0f0cf56fe9ULL,
                                                  0x1bc6097d108c6a7cULL,
                                                  0x6768717e6fadc192ULL,
                                                  0x6ef57091f77185b6ULL,
                                                  0x74cde1baa052039aULL,
                                                  0x02e3404326d8a27bULL,
                                                  0x53d0e9f74b4c9199ULL,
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
                                                  0x3240c6f2467cedb2ULL,
                                                  0x825c61e941b633a5ULL,
                                                  0xc10ad6bbebb7c691ULL,
                                                  0x34ebb6f5205578e6ULL,
                                              }});
}

TEST(EnvironmentGolden, TheAuthorsStartsInEveryRoom) {
  const std::pair<const char*, std::uint64_t> expected[] = {
      {"SmallEmpty", 0xf9b34c67cf65befaULL},
      {"SmallColumns", 0xee322685fc9c783fULL},
      {"LargeColumns", 0x73707f45bf07e8b8ULL},
      {"LargeDivider", 0x37c9f5bb43328b49ULL},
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
