#include "learner/replay/replay_buffer.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <unordered_set>

#include <zlib.h>

namespace sam::learner {
namespace {

constexpr std::uint64_t kMagic = 0x53414d5245504c32ULL;  // "SAMREPL2"

template <typename T>
void WritePod(std::ostream& out, const T& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}
template <typename T>
T ReadPod(std::istream& in) {
  T value{};
  in.read(reinterpret_cast<char*>(&value), sizeof(T));
  if (!in) throw std::runtime_error("replay buffer file is truncated");
  return value;
}

// k/8 for an integer k in [0, 255], exactly.
bool IsEighths(const float* values, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) {
    const float scaled = values[i] * 8.0f;
    if (!(scaled >= 0.0f && scaled <= 255.0f) || scaled != std::floor(scaled) ||
        static_cast<float>(static_cast<int>(scaled)) / 8.0f != values[i]) {
      return false;
    }
  }
  return true;
}

}  // namespace

ReplayBuffer::ReplayBuffer(int capacity, ObservationShape shape, int max_pending_frames)
    : capacity_(capacity), shape_(shape) {
  assert(capacity > 0 && shape.floats() > 0 && max_pending_frames >= 0);
  // Each stored transition owns one state frame; next-state frames are other transitions'
  // state frames or frames actors still hold.
  const int slots = capacity + max_pending_frames + 1;
  frames_.resize(slots);
  free_frames_.reserve(slots);
  for (int i = slots - 1; i >= 0; --i) free_frames_.push_back(i);
  transitions_.reserve(capacity);
}

FrameId ReplayBuffer::AddFrame(const sim::Observation& observation) {
  if (observation.channels != shape_.channels || observation.height != shape_.height ||
      observation.width != shape_.width || observation.data.size() != shape_.floats()) {
    throw std::invalid_argument("replay buffer stores " + std::to_string(shape_.channels) + "x" +
                                std::to_string(shape_.height) + "x" + std::to_string(shape_.width) +
                                " observations, got " + std::to_string(observation.channels) + "x" +
                                std::to_string(observation.height) + "x" + std::to_string(observation.width));
  }
  if (free_frames_.empty()) {
    throw std::logic_error("replay buffer has no free frame slot: more frames held by actors than max_pending_frames");
  }
  if (!have_template_) {
    template_ = observation.data;
    have_template_ = true;
  }
  const FrameId id = free_frames_.back();
  free_frames_.pop_back();
  Frame& frame = frames_[id];
  frame.references = 1;
  frame.encodings.assign(shape_.channels, Encoding::kTemplate);
  frame.bytes.clear();
  const std::size_t plane = static_cast<std::size_t>(shape_.height) * shape_.width;
  for (int c = 0; c < shape_.channels; ++c) {
    const float* values = observation.data.data() + c * plane;
    if (std::memcmp(values, template_.data() + c * plane, plane * sizeof(float)) == 0) {
      frame.encodings[c] = Encoding::kTemplate;
    } else if (IsEighths(values, plane)) {
      frame.encodings[c] = Encoding::kEighths;
      const std::size_t offset = frame.bytes.size();
      frame.bytes.resize(offset + plane);
      for (std::size_t i = 0; i < plane; ++i) frame.bytes[offset + i] = static_cast<std::uint8_t>(values[i] * 8.0f);
    } else {
      frame.encodings[c] = Encoding::kFloat;
      const std::size_t offset = frame.bytes.size();
      frame.bytes.resize(offset + plane * sizeof(float));
      std::memcpy(frame.bytes.data() + offset, values, plane * sizeof(float));
    }
  }
  frame.raw_size = frame.bytes.size();
  frame.deflated = false;
  if (!frame.bytes.empty()) {
    uLongf packed_size = compressBound(frame.bytes.size());
    std::vector<std::uint8_t> packed(packed_size);
    if (compress2(packed.data(), &packed_size, frame.bytes.data(), frame.bytes.size(), 1) == Z_OK &&
        packed_size < frame.bytes.size()) {
      packed.resize(packed_size);
      frame.bytes = std::move(packed);
      frame.deflated = true;
    }
  }
  frame.bytes.shrink_to_fit();
  return id;
}

void ReplayBuffer::AddReference(FrameId frame) {
  assert(frame >= 0 && frame < static_cast<FrameId>(frames_.size()) && frames_[frame].references > 0);
  ++frames_[frame].references;
}

void ReplayBuffer::ReleaseFrame(FrameId frame) {
  if (frame == kNoFrame) return;
  assert(frame >= 0 && frame < static_cast<FrameId>(frames_.size()) && frames_[frame].references > 0);
  if (--frames_[frame].references == 0) {
    frames_[frame].bytes = {};
    frames_[frame].encodings.clear();
    free_frames_.push_back(frame);
  }
}

void ReplayBuffer::Push(const Transition& transition) {
  assert(transition.state != kNoFrame);
  AddReference(transition.state);
  if (transition.next_state != kNoFrame) AddReference(transition.next_state);
  if (static_cast<int>(transitions_.size()) < capacity_) {
    transitions_.push_back(transition);
  } else {
    Transition& evicted = transitions_[next_index_];
    ReleaseFrame(evicted.state);
    ReleaseFrame(evicted.next_state);
    evicted = transition;
    next_index_ = (next_index_ + 1) % capacity_;
  }
  ++total_pushed_;
}

void ReplayBuffer::DecodeFrame(FrameId id, float* out) const {
  assert(id >= 0 && id < static_cast<FrameId>(frames_.size()) && frames_[id].references > 0);
  const Frame& frame = frames_[id];
  const std::size_t plane = static_cast<std::size_t>(shape_.height) * shape_.width;
  const std::uint8_t* raw = frame.bytes.data();
  thread_local std::vector<std::uint8_t> inflated;
  if (frame.deflated) {
    inflated.resize(frame.raw_size);
    uLongf size = frame.raw_size;
    const int status = uncompress(inflated.data(), &size, frame.bytes.data(), frame.bytes.size());
    if (status != Z_OK || size != frame.raw_size) {
      throw std::runtime_error("replay frame " + std::to_string(id) + " does not inflate (zlib status " +
                               std::to_string(status) + ")");
    }
    raw = inflated.data();
  }
  std::size_t offset = 0;
  for (int c = 0; c < shape_.channels; ++c) {
    float* channel = out + c * plane;
    switch (frame.encodings[c]) {
      case Encoding::kTemplate: std::memcpy(channel, template_.data() + c * plane, plane * sizeof(float)); break;
      case Encoding::kEighths:
        for (std::size_t i = 0; i < plane; ++i) channel[i] = static_cast<float>(raw[offset + i]) / 8.0f;
        offset += plane;
        break;
      case Encoding::kFloat:
        std::memcpy(channel, raw + offset, plane * sizeof(float));
        offset += plane * sizeof(float);
        break;
    }
  }
}

sim::Observation ReplayBuffer::FrameObservation(FrameId frame) const {
  sim::Observation observation;
  observation.channels = shape_.channels;
  observation.height = shape_.height;
  observation.width = shape_.width;
  observation.data.resize(shape_.floats());
  DecodeFrame(frame, observation.data.data());
  return observation;
}

void ReplayBuffer::Sample(int batch_size, std::mt19937_64& rng, TransitionBatch* batch) const {
  assert(batch_size > 0 && batch_size <= size());
  // Floyd's algorithm: batch_size distinct indices, each subset equally likely.
  std::vector<int> chosen;
  chosen.reserve(batch_size);
  std::unordered_set<int> seen;
  const int n = size();
  for (int j = n - batch_size; j < n; ++j) {
    const int t = std::uniform_int_distribution<int>(0, j)(rng);
    if (seen.insert(t).second)
      chosen.push_back(t);
    else {
      seen.insert(j);
      chosen.push_back(j);
    }
  }
  const std::size_t floats = shape_.floats();
  batch->size = batch_size;
  batch->shape = shape_;
  batch->states.resize(batch_size * floats);
  batch->next_states.assign(batch_size * floats, 0.0f);
  batch->actions.resize(batch_size);
  batch->rewards.resize(batch_size);
  batch->ministeps.resize(batch_size);
  batch->nonterminal.resize(batch_size);
  for (int b = 0; b < batch_size; ++b) {
    const Transition& t = transitions_[chosen[b]];
    DecodeFrame(t.state, batch->states.data() + b * floats);
    if (t.next_state != kNoFrame) DecodeFrame(t.next_state, batch->next_states.data() + b * floats);
    batch->actions[b] = t.action;
    batch->rewards[b] = t.reward;
    batch->ministeps[b] = t.ministeps;
    batch->nonterminal[b] = t.next_state != kNoFrame ? 1.0f : 0.0f;
  }
}

int ReplayBuffer::frames_in_use() const { return static_cast<int>(frames_.size() - free_frames_.size()); }

std::size_t ReplayBuffer::bytes_in_use() const {
  std::size_t bytes =
      template_.size() * sizeof(float) + transitions_.capacity() * sizeof(Transition) + frames_.size() * sizeof(Frame);
  for (const Frame& frame : frames_) bytes += frame.bytes.capacity() + frame.encodings.capacity();
  return bytes;
}

double ReplayBuffer::bytes_per_transition() const {
  if (transitions_.empty()) return 0.0;
  std::size_t frame_bytes = 0;
  for (const Frame& frame : frames_) frame_bytes += frame.bytes.size() + frame.encodings.size();
  return static_cast<double>(frame_bytes) / transitions_.size() + sizeof(Transition);
}

void ReplayBuffer::Save(std::ostream& out) const {
  WritePod(out, kMagic);
  WritePod<std::int32_t>(out, capacity_);
  WritePod<std::int32_t>(out, shape_.channels);
  WritePod<std::int32_t>(out, shape_.height);
  WritePod<std::int32_t>(out, shape_.width);
  WritePod<std::int32_t>(out, static_cast<std::int32_t>(frames_.size()));
  WritePod<std::uint8_t>(out, have_template_ ? 1 : 0);
  if (have_template_) out.write(reinterpret_cast<const char*>(template_.data()), template_.size() * sizeof(float));
  for (const Frame& frame : frames_) {
    WritePod<std::int32_t>(out, frame.references);
    if (frame.references == 0) continue;
    out.write(reinterpret_cast<const char*>(frame.encodings.data()), frame.encodings.size());
    WritePod<std::uint64_t>(out, frame.raw_size);
    WritePod<std::uint8_t>(out, frame.deflated ? 1 : 0);
    WritePod<std::uint64_t>(out, frame.bytes.size());
    out.write(reinterpret_cast<const char*>(frame.bytes.data()), frame.bytes.size());
  }
  WritePod<std::int32_t>(out, static_cast<std::int32_t>(free_frames_.size()));
  out.write(reinterpret_cast<const char*>(free_frames_.data()), free_frames_.size() * sizeof(FrameId));
  WritePod<std::int32_t>(out, static_cast<std::int32_t>(transitions_.size()));
  out.write(reinterpret_cast<const char*>(transitions_.data()), transitions_.size() * sizeof(Transition));
  WritePod<std::int32_t>(out, next_index_);
  WritePod<std::int64_t>(out, total_pushed_);
  if (!out) throw std::runtime_error("writing the replay buffer failed");
}

void ReplayBuffer::Load(std::istream& in) {
  // Everything read is checked before it is used, and the buffer is replaced only once the whole
  // file has passed: a failed load leaves it as it was.
  auto fail = [](const std::string& what) -> void { throw std::runtime_error("replay buffer file: " + what); };
  if (ReadPod<std::uint64_t>(in) != kMagic) throw std::runtime_error("not a sam replay buffer file (bad magic)");
  const int capacity = ReadPod<std::int32_t>(in);
  ObservationShape shape;
  shape.channels = ReadPod<std::int32_t>(in);
  shape.height = ReadPod<std::int32_t>(in);
  shape.width = ReadPod<std::int32_t>(in);
  const int slots = ReadPod<std::int32_t>(in);
  if (capacity != capacity_ || !(shape == shape_) || slots != static_cast<int>(frames_.size())) {
    throw std::runtime_error("replay buffer file holds capacity " + std::to_string(capacity) + ", " +
                             std::to_string(shape.channels) + "x" + std::to_string(shape.height) + "x" +
                             std::to_string(shape.width) + ", " + std::to_string(slots) +
                             " slots; this run expects capacity " + std::to_string(capacity_) + ", " +
                             std::to_string(shape_.channels) + "x" + std::to_string(shape_.height) + "x" +
                             std::to_string(shape_.width) + ", " + std::to_string(frames_.size()) + " slots");
  }
  const std::uint8_t have_template_byte = ReadPod<std::uint8_t>(in);
  if (have_template_byte > 1) fail("template flag is " + std::to_string(have_template_byte) + ", not 0 or 1");
  const bool have_template = have_template_byte == 1;
  std::vector<float> templ(have_template ? shape_.floats() : 0, 0.0f);
  in.read(reinterpret_cast<char*>(templ.data()), templ.size() * sizeof(float));
  if (!in) throw std::runtime_error("replay buffer file is truncated");

  const std::size_t plane = static_cast<std::size_t>(shape_.height) * shape_.width;
  // A frame is referenced at most once as a state, once as a next state, and once by an actor.
  const std::int32_t max_references = 3;
  std::vector<Frame> frames(frames_.size());
  for (std::size_t f = 0; f < frames.size(); ++f) {
    Frame& frame = frames[f];
    frame.references = ReadPod<std::int32_t>(in);
    const std::string name = "frame " + std::to_string(f);
    if (frame.references < 0 || frame.references > max_references) {
      fail(name + " has " + std::to_string(frame.references) + " references, not in [0, " +
           std::to_string(max_references) + "]");
    }
    if (frame.references == 0) continue;
    if (!have_template) fail(name + " is in use but the file has no template observation");
    frame.encodings.resize(shape_.channels);
    in.read(reinterpret_cast<char*>(frame.encodings.data()), frame.encodings.size());
    if (!in) throw std::runtime_error("replay buffer file is truncated");
    std::uint64_t expected_raw = 0;
    for (int c = 0; c < shape_.channels; ++c) {
      const auto code = static_cast<std::uint8_t>(frame.encodings[c]);
      if (code > static_cast<std::uint8_t>(Encoding::kFloat)) {
        fail(name + " channel " + std::to_string(c) + " has encoding " + std::to_string(code) + ", not in [0, 2]");
      }
      expected_raw += frame.encodings[c] == Encoding::kEighths ? plane
                      : frame.encodings[c] == Encoding::kFloat ? plane * sizeof(float)
                                                               : 0;
    }
    frame.raw_size = ReadPod<std::uint64_t>(in);
    if (frame.raw_size != expected_raw) {
      fail(name + " says " + std::to_string(frame.raw_size) + " raw bytes; its channel encodings make " +
           std::to_string(expected_raw));
    }
    const std::uint8_t deflated = ReadPod<std::uint8_t>(in);
    if (deflated > 1) fail(name + " deflate flag is " + std::to_string(deflated) + ", not 0 or 1");
    frame.deflated = deflated == 1;
    const std::uint64_t stored = ReadPod<std::uint64_t>(in);
    const std::uint64_t max_stored = frame.deflated ? compressBound(frame.raw_size) : frame.raw_size;
    if ((frame.deflated && (stored == 0 || stored > max_stored)) || (!frame.deflated && stored != frame.raw_size)) {
      fail(name + " holds " + std::to_string(stored) + " bytes; with " + std::to_string(frame.raw_size) +
           " raw bytes, " + (frame.deflated ? "deflated" : "not deflated") + ", it must be " +
           (frame.deflated ? "in [1, " + std::to_string(max_stored) + "]" : std::to_string(frame.raw_size)));
    }
    frame.bytes.resize(stored);
    in.read(reinterpret_cast<char*>(frame.bytes.data()), frame.bytes.size());
    if (!in) throw std::runtime_error("replay buffer file is truncated");
  }

  const std::int32_t free_count = ReadPod<std::int32_t>(in);
  const auto unused = static_cast<std::int32_t>(
      std::count_if(frames.begin(), frames.end(), [](const Frame& frame) { return frame.references == 0; }));
  if (free_count != unused) {
    fail("free list has " + std::to_string(free_count) + " entries but " + std::to_string(unused) +
         " frames are unreferenced");
  }
  std::vector<FrameId> free_frames(free_count);
  in.read(reinterpret_cast<char*>(free_frames.data()), free_frames.size() * sizeof(FrameId));
  if (!in) throw std::runtime_error("replay buffer file is truncated");
  std::vector<bool> listed(frames.size(), false);
  for (std::size_t i = 0; i < free_frames.size(); ++i) {
    const FrameId id = free_frames[i];
    if (id < 0 || id >= slots || frames[id].references != 0 || listed[id]) {
      fail("free list entry " + std::to_string(i) + " is frame " + std::to_string(id) +
           ", not an unreferenced frame in [0, " + std::to_string(slots) + ") listed once");
    }
    listed[id] = true;
  }

  const std::int32_t count = ReadPod<std::int32_t>(in);
  if (count < 0 || count > capacity_) {
    fail("holds " + std::to_string(count) + " transitions, not in [0, " + std::to_string(capacity_) + "]");
  }
  std::vector<Transition> transitions(count);
  in.read(reinterpret_cast<char*>(transitions.data()), transitions.size() * sizeof(Transition));
  if (!in) throw std::runtime_error("replay buffer file is truncated");
  auto valid = [&](FrameId id) { return id >= 0 && id < slots && frames[id].references > 0; };
  for (std::size_t i = 0; i < transitions.size(); ++i) {
    const Transition& t = transitions[i];
    if (!valid(t.state) || (t.next_state != kNoFrame && !valid(t.next_state))) {
      fail("transition " + std::to_string(i) + " refers to frames " + std::to_string(t.state) + " -> " +
           std::to_string(t.next_state) + "; each must be a referenced frame in [0, " + std::to_string(slots) + ")" +
           " (the next state may also be " + std::to_string(kNoFrame) + ")");
    }
    if (t.action < 0 || !std::isfinite(t.reward) || !std::isfinite(t.ministeps) || t.ministeps < 0) {
      fail("transition " + std::to_string(i) + " has action " + std::to_string(t.action) + ", reward " +
           std::to_string(t.reward) + ", ministeps " + std::to_string(t.ministeps) +
           " (action >= 0, finite reward and ministeps >= 0 expected)");
    }
  }
  const std::int32_t next_index = ReadPod<std::int32_t>(in);
  const std::int64_t total_pushed = ReadPod<std::int64_t>(in);
  const bool full = count == capacity_;
  if (next_index < 0 || next_index >= capacity_ || (!full && next_index != 0)) {
    fail("next ring index is " + std::to_string(next_index) + " with " + std::to_string(count) + " of " +
         std::to_string(capacity_) + " transitions stored (expected " +
         (full ? "[0, " + std::to_string(capacity_) + ")" : std::string("0")) + ")");
  }
  if (full ? total_pushed < count : total_pushed != count) {
    fail("says " + std::to_string(total_pushed) + " transitions were pushed but it holds " + std::to_string(count) +
         " of " + std::to_string(capacity_));
  }
  if (in.peek() != std::char_traits<char>::eof()) fail("has bytes after its end");

  // Every reference a frame counts comes from a transition, or from an actor (at most one each).
  std::vector<int> from_transitions(frames.size(), 0);
  for (const Transition& t : transitions) {
    ++from_transitions[t.state];
    if (t.next_state != kNoFrame) ++from_transitions[t.next_state];
  }
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const int held = frames[f].references - from_transitions[f];
    if (held < 0 || held > 1) {
      fail("frame " + std::to_string(f) + " counts " + std::to_string(frames[f].references) +
           " references but transitions refer to it " + std::to_string(from_transitions[f]) + " times");
    }
  }

  have_template_ = have_template;
  template_ = std::move(templ);
  frames_ = std::move(frames);
  free_frames_ = std::move(free_frames);
  free_frames_.reserve(frames_.size());
  transitions_ = std::move(transitions);
  transitions_.reserve(capacity_);
  next_index_ = next_index;
  total_pushed_ = total_pushed;
}

std::vector<FrameId> ReplayBuffer::FramesHeldOutside() const {
  std::vector<int> from_transitions(frames_.size(), 0);
  for (const Transition& t : transitions_) {
    ++from_transitions[t.state];
    if (t.next_state != kNoFrame) ++from_transitions[t.next_state];
  }
  std::vector<FrameId> held;
  for (std::size_t f = 0; f < frames_.size(); ++f) {
    for (int k = from_transitions[f]; k < frames_[f].references; ++k) held.push_back(static_cast<FrameId>(f));
  }
  return held;
}

}  // namespace sam::learner
