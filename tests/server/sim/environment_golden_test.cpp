// Pins the simulation's behaviour: for fixed seeds and a fixed list of actions in each of the
// four rooms (and one variant that takes the other reward, movement and channel branches), the
// bytes of every observation and every StepInfo field hash to recorded values. One changed float
// of an observation, one changed reward or count, fails it.
// - With spawn_clear_of_obstacles (the only starts before the authors' start rule became the
//   default), the values are the ones recorded before the code-health refactor (issue 11).
// - With the default, the authors' starts, they were recorded when that rule was added; the
//   physics and everything after the start is the same code. The values are the same run after run and under parallel
//   ctest
// (each environment owns its world and EGL context); a different CPU, Mesa or Bullet build may
// round differently, in which case re-record them from a commit known to be right.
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
                                                                   0x5e2462713eea3174ULL,
                                                                   0xf9956bcfbcd54f6aULL,
                                                                   0xb9ca9ed8b1dd37d8ULL,
                                                                   0x6ecf9b8f40cb4765ULL,
                                                                   0xd4a2ea87c7befd31ULL,
                                                                   0x12f5d797943c63b8ULL,
                                                                   0x865f0be24096f1b6ULL,
                                                                   0xb6d3dd865e927632ULL,
                                                                   0xfaedee6e519278e1ULL,
                                                                   0x106b91ad00108abcULL,
                                                                   0x91dee0609cea088fULL,
                                                                   0x48e822b87ff312a8ULL,
                                                                   0x046d4c314bce8cf3ULL,
                                                                   0x8ec4442292ca42f0ULL,
                                                               },
                                                               {
                                                                   0x6d5b165180d3a739ULL,
                                                                   0x68dddaaaec47c602ULL,
                                                                   0x089e58ba3c322e0eULL,
                                                                   0x0d3cd58af9fecbbdULL,
                                                                   0x63d07ad752dd85f4ULL,
                                                                   0x81a658445b716785ULL,
                                                                   0x589e56a6dca4e3d5ULL,
                                                                   0x755dc61d16a1ab32ULL,
                                                                   0x0c798903689bc8d1ULL,
                                                                   0x1746ac8fd04c416cULL,
                                                                   0xf59c0e6875e560a7ULL,
                                                                   0x6c931e1d81cf0778ULL,
                                                               }});
}

TEST(EnvironmentGolden, SmallColumns) {
  ExpectHashes(ClearStarts(PresetConfig("SmallColumns")), Hashes{{
                                                                     0x4b694d3bbfb7d9cbULL,
                                                                     0x1096b7ff04ddb749ULL,
                                                                     0x24f9a44c9059d64aULL,
                                                                     0xb2d94a5e2b5d04fcULL,
                                                                     0x494f800d0bd01a36ULL,
                                                                     0x33de1cc876fafaacULL,
                                                                     0x3047c3f205cd6a49ULL,
                                                                     0x894d2f60e572f25aULL,
                                                                     0x53197782bf9bc289ULL,
                                                                     0x5e05c246fcb05fa9ULL,
                                                                     0x087d0d341c42dda1ULL,
                                                                     0xd0d0deb157b55cd2ULL,
                                                                     0xf28b650d8839dd6eULL,
                                                                     0x2e122853a2fc13f8ULL,
                                                                 },
                                                                 {
                                                                     0xf334b3656a979e6cULL,
                                                                     0xc50abfbbc84b44a2ULL,
                                                                     0x796cf51d25ed3d98ULL,
                                                                     0x7f42906ab0dc759fULL,
                                                                     0xb3572d1ad4c2e9e2ULL,
                                                                     0xc93719fde3cdd2f6ULL,
                                                                     0x6394f623a2ae1661ULL,
                                                                     0xdc7479ff1c38ff38ULL,
                                                                     0xe328d39444e0b71fULL,
                                                                     0x6f1bd8567ca10fbcULL,
                                                                     0xc43bdee1c36f8b8eULL,
                                                                     0xfe82dd304dd75c55ULL,
                                                                 }});
}

TEST(EnvironmentGolden, LargeColumns) {
  ExpectHashes(ClearStarts(PresetConfig("LargeColumns")), Hashes{{
                                                                     0xbe18445556866360ULL,
                                                                     0x49f017dbb1206cf7ULL,
                                                                     0x5ec052c740bf52a1ULL,
                                                                     0xe643b845c2cf0acdULL,
                                                                     0x0c152bf6b8dd9360ULL,
                                                                     0xcbbb89a1ae8e6117ULL,
                                                                     0xed4b70e800a72e32ULL,
                                                                     0xfb220229f949929dULL,
                                                                     0x2ef6d8fd3c1f70b0ULL,
                                                                     0x96ae089cb1fbdf89ULL,
                                                                     0xcdf86c8b61535cecULL,
                                                                     0x8c683ed216fd6409ULL,
                                                                     0xa71fcffca7700cc1ULL,
                                                                     0xa497139707086f3cULL,
                                                                 },
                                                                 {
                                                                     0x5733ff6856acd26cULL,
                                                                     0x199b3d85fe4a0808ULL,
                                                                     0x692932ded264cdf7ULL,
                                                                     0x840041deb92cb146ULL,
                                                                     0xf8a2ea718cdffeabULL,
                                                                     0xaad30d391295d9eeULL,
                                                                     0x4f8789af9e565710ULL,
                                                                     0x24332cc389faaa66ULL,
                                                                     0x7d9a69cedd5980d8ULL,
                                                                     0x47521ccf619a780bULL,
                                                                     0x77003c4a64bb69c7ULL,
                                                                     0xdeb0bc818e6544cbULL,
                                                                 }});
}

TEST(EnvironmentGolden, LargeDivider) {
  ExpectHashes(ClearStarts(PresetConfig("LargeDivider")), Hashes{{
                                                                     0x1305455a376ff308ULL,
                                                                     0x2f49556543d98091ULL,
                                                                     0xc961655d8ac62c64ULL,
                                                                     0x2789c01e3433d70fULL,
                                                                     0x4dbe15e68cd8d79cULL,
                                                                     0x83015f3219107b77ULL,
                                                                     0xd4f63cde8cb15204ULL,
                                                                     0xc3b9a8e5bdbdccd2ULL,
                                                                     0x3f4e9b63515a3549ULL,
                                                                     0x78801d180ee1397dULL,
                                                                     0x6d49a0cff2176e79ULL,
                                                                     0x521b4bf6f99c11b3ULL,
                                                                     0xe42c006b2e1f4b07ULL,
                                                                     0x01d50127a17cbea6ULL,
                                                                 },
                                                                 {
                                                                     0xa58c19e0038048e3ULL,
                                                                     0x659a351e9defc1daULL,
                                                                     0x9362eb124d84f137ULL,
                                                                     0x2a3605217edc4574ULL,
                                                                     0xb98b4d2ca32c3499ULL,
                                                                     0xd294efb8514e5cb4ULL,
                                                                     0x919bc9aa4eba77a0ULL,
                                                                     0x7106679e52ad69c1ULL,
                                                                     0x45d12e7e124abd38ULL,
                                                                     0x9555529fe8cceed6ULL,
                                                                     0x6f2624384f7702ccULL,
                                                                     0xfc39b8c7d7e3254eULL,
                                                                 }});
}

TEST(EnvironmentGolden, SteeringEuclideanVariant) {
  ExpectHashes(ClearStarts(Variant()), Hashes{{
                                                  0xe2df12825d4d1837ULL,
                                                  0x7548b05041db4f47ULL,
                                                  0x6b17dbbfab8bca0dULL,
                                                  0x655ee453b3d80277ULL,
                                                  0x2c7f806e40919fc4ULL,
                                                  0xa6087a40cd1735a1ULL,
                                                  0x2bc97d46e3111435ULL,
                                                  0xff395481dc4c0dd8ULL,
                                                  0x72727a4e272a8741ULL,
                                                  0x98493c7259f4fe5eULL,
                                                  0xf67e753466d9cf1dULL,
                                                  0x1603e00d3991942eULL,
                                                  0xf3e96860c4fa36f2ULL,
                                                  0xe2d44d355358b291ULL,
                                              },
                                              {
                                                  0x84c53afcd379093eULL,
                                                  0x513e78d41fe84f0eULL,
                                                  0x7bab3ea741baf1a1ULL,
                                                  0xa6c76a37cc2d6118ULL,
                                                  0x7fc6e249f769fff7ULL,
                                                  0x843942c050b2c5acULL,
                                                  0xfb0950fcb6ae519aULL,
                                                  0x4d7626e95054af40ULL,
                                                  0x9a746868f568f339ULL,
                                                  0x80f0e1384dfc4a75ULL,
                                                  0xe57036fb683d1328ULL,
                                                  0x6da640376f240de7ULL,
                                              }});
}

TEST(EnvironmentGolden, TheAuthorsStartsInEveryRoom) {
  const std::pair<const char*, std::uint64_t> expected[] = {
      {"SmallEmpty", 0x42dfec45c90b54daULL},
      {"SmallColumns", 0xdfd2a3f1f70afc0cULL},
      {"LargeColumns", 0x216bebb668507b4eULL},
      {"LargeDivider", 0x4312714a6f9f60a5ULL},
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
