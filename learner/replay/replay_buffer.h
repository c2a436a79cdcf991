// Uniform experience replay that stores each observation once and each channel as compactly as
// is exact: a channel identical to the one first seen (the robot disk, the position channels)
// takes no bytes, a channel whose values are all k/8 (the overhead map's six classes) takes one
// byte per pixel, anything else is float32; then each frame's bytes are deflated (zlib, level 1,
// lossless), which shrinks the smooth distance channels about six-fold.
//
// Observations live in reference-counted frame slots. An actor adds its current observation
// once (AddFrame), and a transition refers to its state frame and to its next-state frame, which
// is the state frame of the actor's following transition; a terminal transition has no next
// frame (its target uses no bootstrap).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <random>
#include <vector>

#include "server/sim/environment.h"

namespace sam::learner {

struct ObservationShape {
  int channels = 0;
  int height = 0;
  int width = 0;
  std::size_t floats() const { return static_cast<std::size_t>(channels) * height * width; }
  bool operator==(const ObservationShape&) const = default;
};

using FrameId = std::int32_t;
inline constexpr FrameId kNoFrame = -1;

struct Transition {
  FrameId state = kNoFrame;
  int action = 0;
  float reward = 0.0f;
  float ministeps = 0.0f;
  FrameId next_state = kNoFrame;  // kNoFrame: the episode ended with this step
};

// A sampled minibatch, decoded to float32 in N-C-H-W order.
struct TransitionBatch {
  int size = 0;
  ObservationShape shape;
  std::vector<float> states;       // size * shape.floats()
  std::vector<float> next_states;  // size * shape.floats(); zeros where terminal
  std::vector<std::int64_t> actions;
  std::vector<float> rewards;
  std::vector<float> ministeps;
  std::vector<float> nonterminal;  // 1 = bootstrap from next_states, 0 = episode ended
};

class ReplayBuffer {
 public:
  // `max_pending_frames`: how many frames actors may hold that no transition refers to yet
  // (one per environment instance is enough).
  ReplayBuffer(int capacity, ObservationShape shape, int max_pending_frames);

  // Stores an observation; the caller holds one reference until ReleaseFrame.
  FrameId AddFrame(const sim::Observation& observation);
  void ReleaseFrame(FrameId frame);
  // Stores a transition (taking its own references), evicting the oldest when full.
  void Push(const Transition& transition);

  // Draws `batch_size` distinct stored transitions uniformly (needs size() >= batch_size).
  void Sample(int batch_size, std::mt19937_64& rng, TransitionBatch* batch) const;
  // Writes frame `frame` as float32 C-H-W into `out` (shape().floats() values).
  void DecodeFrame(FrameId frame, float* out) const;
  sim::Observation FrameObservation(FrameId frame) const;

  int size() const { return static_cast<int>(transitions_.size()); }
  int capacity() const { return capacity_; }
  const ObservationShape& shape() const { return shape_; }
  const Transition& transition(int index) const { return transitions_.at(index); }
  std::int64_t total_pushed() const { return total_pushed_; }
  // Bytes of observation storage in use, per stored transition, and in total (frames + records).
  std::size_t bytes_in_use() const;
  double bytes_per_transition() const;
  int frames_in_use() const;

  void Save(std::ostream& out) const;
  // Replaces this buffer's contents; throws std::runtime_error naming the offending value on a
  // malformed or mismatched file (every count and index is checked before use), leaving the
  // buffer as it was.
  void Load(std::istream& in);
  // Frames referenced by no transition's count, i.e. held by actors, in increasing order (a
  // frame held twice appears twice): what a checkpoint's slots must hold, exactly.
  std::vector<FrameId> FramesHeldOutside() const;

 private:
  enum class Encoding : std::uint8_t { kTemplate = 0, kEighths = 1, kFloat = 2 };
  struct Frame {
    int references = 0;
    std::vector<Encoding> encodings;  // per channel
    std::uint64_t raw_size = 0;       // bytes of the concatenated non-template channels
    bool deflated = false;            // `bytes` holds them deflated (else raw)
    std::vector<std::uint8_t> bytes;
  };

  void AddReference(FrameId frame);

  int capacity_;
  ObservationShape shape_;
  std::vector<Frame> frames_;
  std::vector<FrameId> free_frames_;
  bool have_template_ = false;
  std::vector<float> template_;  // the first observation, per channel
  std::vector<Transition> transitions_;
  int next_index_ = 0;  // ring position of the next push once full
  std::int64_t total_pushed_ = 0;
};

}  // namespace sam::learner
