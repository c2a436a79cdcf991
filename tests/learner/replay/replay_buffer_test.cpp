// Replay buffer: compact exact storage, wrap-around, uniform sampling, save/load.
#include "learner/replay/replay_buffer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <sstream>

namespace sam::learner {
namespace {

constexpr ObservationShape kShape{3, 4, 5};  // overhead (k/8), robot (constant), distance (float)

sim::Observation MakeObservation(int tag) {
  sim::Observation o;
  o.channels = kShape.channels;
  o.height = kShape.height;
  o.width = kShape.width;
  o.data.resize(kShape.floats());
  const int plane = kShape.height * kShape.width;
  for (int i = 0; i < plane; ++i) {
    o.data[i] = static_cast<float>((i + tag) % 6) / 8.0f;                  // six classes
    o.data[plane + i] = (i % 3 == 0) ? 1.0f : 0.0f;                        // the same every time
    o.data[2 * plane + i] = 0.013f * i + 0.37f * static_cast<float>(tag);  // arbitrary floats
  }
  return o;
}

TEST(ReplayBuffer, StoresObservationsExactlyAndCompactly) {
  ReplayBuffer replay(10, kShape, 1);
  const FrameId a = replay.AddFrame(MakeObservation(1));
  const FrameId b = replay.AddFrame(MakeObservation(2));
  replay.Push({a, 3, 0.5f, 1.25f, b});
  EXPECT_EQ(replay.FrameObservation(a).data, MakeObservation(1).data);
  EXPECT_EQ(replay.FrameObservation(b).data, MakeObservation(2).data);
  // Frame a is the first seen (the template): 3 encoding tags only. Frame b at most: overhead 1
  // byte per pixel, robot free (equal to the template), distance 4 bytes per pixel, 3 tags (less
  // where deflate shrinks them). Plus the record.
  const int plane = kShape.height * kShape.width;
  EXPECT_LE(replay.bytes_per_transition(), 3.0 + (plane * 5 + 3) + sizeof(Transition));
  EXPECT_GT(replay.bytes_per_transition(), 3.0 + 3 + sizeof(Transition));
}

TEST(ReplayBuffer, SmoothDistanceChannelsDeflateLosslessly) {
  // A 96x96 frame like the simulation's: overhead classes in blocks, a constant robot disk and
  // two distance fields (smooth, float).
  const ObservationShape shape{4, 96, 96};
  ReplayBuffer replay(4, shape, 1);
  auto make = [&](float shift) {
    sim::Observation o;
    o.channels = 4;
    o.height = o.width = 96;
    o.data.resize(shape.floats());
    for (int r = 0; r < 96; ++r) {
      for (int c = 0; c < 96; ++c) {
        const int i = r * 96 + c;
        o.data[i] = static_cast<float>(((r / 12 + c / 16) % 4) + 1) / 8.0f;
        o.data[9216 + i] = (r - 48) * (r - 48) + (c - 48) * (c - 48) < 36 ? 1.0f : 0.0f;
        o.data[2 * 9216 + i] = 0.25f * (std::abs(r - 48) + std::abs(c - 48)) / 96.0f + shift;
        o.data[3 * 9216 + i] = 0.25f * (std::max(r, 95 - c)) / 96.0f;
      }
    }
    return o;
  };
  const FrameId a = replay.AddFrame(make(0.0f));
  const FrameId b = replay.AddFrame(make(0.01f));
  replay.Push({a, 0, 0.0f, 1.0f, b});
  EXPECT_EQ(replay.FrameObservation(b).data, make(0.01f).data);
  EXPECT_LT(replay.bytes_per_transition(), (9216 + 2 * 9216 * 4) / 3.0);
}

TEST(ReplayBuffer, NonEighthValuesFallBackToFloat) {
  ReplayBuffer replay(4, kShape, 1);
  sim::Observation o = MakeObservation(0);
  replay.ReleaseFrame(replay.AddFrame(o));          // template: the first frame
  o.data[3] = 0.3f;                                 // not k/8
  o.data[kShape.height * kShape.width + 2] = 0.5f;  // robot channel differs from the template
  const FrameId f = replay.AddFrame(o);
  EXPECT_EQ(replay.FrameObservation(f).data, o.data);
}

TEST(ReplayBuffer, WrapsAroundAndFreesEvictedFrames) {
  const int capacity = 5;
  ReplayBuffer replay(capacity, kShape, 1);
  FrameId current = replay.AddFrame(MakeObservation(0));
  for (int t = 0; t < 23; ++t) {
    const bool done = t % 7 == 6;
    const FrameId next = done ? kNoFrame : replay.AddFrame(MakeObservation(t + 1));
    replay.Push({current, t, static_cast<float>(t), 1.0f, next});
    replay.ReleaseFrame(current);
    current = done ? replay.AddFrame(MakeObservation(1000 + t)) : next;
    EXPECT_LE(replay.size(), capacity);
    EXPECT_LE(replay.frames_in_use(), capacity + 1 + 1);
  }
  EXPECT_EQ(replay.size(), capacity);
  EXPECT_EQ(replay.total_pushed(), 23);
  // The last five transitions (18..22) are kept, the oldest evicted.
  std::vector<int> actions;
  for (int i = 0; i < replay.size(); ++i) actions.push_back(replay.transition(i).action);
  std::sort(actions.begin(), actions.end());
  EXPECT_EQ(actions, (std::vector<int>{18, 19, 20, 21, 22}));
  // Transition 20 ended its episode (20 % 7 == 6): no next state.
  for (int i = 0; i < replay.size(); ++i) {
    const Transition& t = replay.transition(i);
    EXPECT_EQ(t.next_state == kNoFrame, t.action % 7 == 6);
    if (t.next_state != kNoFrame) {
      EXPECT_EQ(replay.FrameObservation(t.next_state).data, MakeObservation(t.action + 1).data);
    }
  }
}

TEST(ReplayBuffer, SamplesUniformlyWithoutRepeats) {
  const int capacity = 8;
  ReplayBuffer replay(capacity, kShape, 1);
  FrameId current = replay.AddFrame(MakeObservation(0));
  for (int t = 0; t < capacity; ++t) {
    const FrameId next = replay.AddFrame(MakeObservation(t + 1));
    replay.Push({current, t, static_cast<float>(t), 1.0f, next});
    replay.ReleaseFrame(current);
    current = next;
  }
  std::mt19937_64 rng(42);
  TransitionBatch batch;
  std::map<int, int> counts;
  const int draws = 4000;
  for (int d = 0; d < draws; ++d) {
    replay.Sample(3, rng, &batch);
    std::set<std::int64_t> distinct(batch.actions.begin(), batch.actions.end());
    ASSERT_EQ(distinct.size(), 3u);
    for (auto a : batch.actions) ++counts[static_cast<int>(a)];
    // Decoded states line up with their actions.
    EXPECT_FLOAT_EQ(batch.rewards[0], static_cast<float>(batch.actions[0]));
  }
  // Each transition expected 3/8 of draws = 1500; allow 5 standard deviations (~155).
  for (int a = 0; a < capacity; ++a) EXPECT_NEAR(counts[a], 1500, 160) << "transition " << a;
}

// Six transitions of one actor through a buffer of 4; returns the frame the actor holds.
FrameId PushSixTransitions(ReplayBuffer& replay) {
  FrameId current = replay.AddFrame(MakeObservation(0));
  for (int t = 0; t < 6; ++t) {
    const FrameId next = replay.AddFrame(MakeObservation(t + 1));
    replay.Push({current, t, 0.25f * t, 1.0f, next});
    replay.ReleaseFrame(current);
    current = next;
  }
  return current;
}

TEST(ReplayBuffer, SaveLoadRoundTrip) {
  ReplayBuffer replay(4, kShape, 1);
  const FrameId current = PushSixTransitions(replay);
  std::stringstream bytes;
  replay.Save(bytes);
  ReplayBuffer copy(4, kShape, 1);
  copy.Load(bytes);
  ASSERT_EQ(copy.size(), replay.size());
  EXPECT_EQ(copy.total_pushed(), 6);
  for (int i = 0; i < replay.size(); ++i) {
    EXPECT_EQ(copy.transition(i).action, replay.transition(i).action);
    EXPECT_EQ(copy.FrameObservation(copy.transition(i).state).data,
              replay.FrameObservation(replay.transition(i).state).data);
  }
  EXPECT_EQ(copy.FrameObservation(current).data, MakeObservation(6).data);  // the held frame survives
  std::mt19937_64 r1(3), r2(3);
  TransitionBatch b1, b2;
  replay.Sample(2, r1, &b1);
  copy.Sample(2, r2, &b2);
  EXPECT_EQ(b1.states, b2.states);

  ReplayBuffer other_shape(4, {2, 4, 5}, 1);
  std::stringstream again;
  replay.Save(again);
  EXPECT_THROW(other_shape.Load(again), std::runtime_error);
}

// Every count and index read from a replay file is checked before use (not by assert): a
// corrupt one is refused with a message naming the value, and the buffer stays as it was.
TEST(ReplayBuffer, LoadChecksEveryIndexAndKeepsTheBufferOnFailure) {
  ReplayBuffer replay(4, kShape, 1);
  const FrameId current = PushSixTransitions(replay);
  std::stringstream saved;
  replay.Save(saved);
  const std::string good = saved.str();
  // The file ends with the transition table (20-byte records), the ring index and the count pushed.
  ASSERT_EQ(sizeof(Transition), 20u);
  const std::size_t end = good.size();
  const std::size_t last_transition = end - 12 - sizeof(Transition);
  const std::size_t first_frame_references = 8 + 5 * 4 + 1 + kShape.floats() * sizeof(float);
  auto with = [&](std::size_t offset, auto value) {
    std::string bytes = good;
    std::memcpy(bytes.data() + offset, &value, sizeof(value));
    return bytes;
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {with(last_transition, std::int32_t{100000}), "100000"},                        // state frame id
      {with(last_transition + 16, std::int32_t{7777}), "7777"},                       // next-state frame id
      {with(last_transition + 4, std::int32_t{-3}), "action -3"},                     // action
      {with(end - 12, std::int32_t{9}), "next ring index is 9"},                      // ring index
      {with(end - 8, std::int64_t{2}), "says 2 transitions were pushed"},             // count pushed
      {with(first_frame_references, std::int32_t{99}), "frame 0 has 99 references"},  // reference count
      {good + "x", "bytes after its end"},
      {good.substr(0, end - 3), "truncated"},
  };
  ReplayBuffer copy(4, kShape, 1);
  for (const auto& [bytes, expected] : cases) {
    std::stringstream corrupt(bytes);
    try {
      copy.Load(corrupt);
      ADD_FAILURE() << "a corrupt file was loaded (expected '" << expected << "')";
    } catch (const std::runtime_error& error) {
      EXPECT_NE(std::string(error.what()).find(expected), std::string::npos) << error.what();
    }
    EXPECT_EQ(copy.size(), 0);  // untouched
  }
  {  // A channel encoding outside the three there are.
    ReplayBuffer one(4, kShape, 1);
    const FrameId a = one.AddFrame(MakeObservation(0));
    one.Push({a, 1, 0.0f, 1.0f, one.AddFrame(MakeObservation(1))});
    std::stringstream bytes;
    one.Save(bytes);
    std::string corrupt = bytes.str();
    corrupt[first_frame_references + 4] = 7;  // frame a's first channel
    std::stringstream in(corrupt);
    try {
      copy.Load(in);
      ADD_FAILURE() << "a bad channel encoding was loaded";
    } catch (const std::runtime_error& error) {
      EXPECT_NE(std::string(error.what()).find("encoding 7"), std::string::npos) << error.what();
    }
  }
  std::stringstream intact(good);
  copy.Load(intact);
  EXPECT_EQ(copy.size(), 4);
  EXPECT_EQ(copy.FramesHeldOutside(), std::vector<FrameId>{current});  // the actor's frame
  std::stringstream corrupt(cases[0].first);
  EXPECT_THROW(copy.Load(corrupt), std::runtime_error);
  EXPECT_EQ(copy.size(), 4);
  EXPECT_EQ(copy.FrameObservation(copy.transition(0).state).data,
            replay.FrameObservation(replay.transition(0).state).data);
}

}  // namespace
}  // namespace sam::learner
