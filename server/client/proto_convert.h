// Conversions between the simulation's plain structs and the sam.v1 wire messages, shared by
// the server and the clients so both sides read the contract the same way.
#pragma once

#include <string>

#include "sam/v1/environment.pb.h"
#include "server/sim/environment.h"

namespace sam::wire {

// Observation data travels as float32 little-endian bytes in C-H-W order.
void ObservationToProto(const sim::Observation& observation, v1::Observation* out);
// Into a caller's buffer (its capacity reused, so a client that keeps one allocates nothing per
// step). Throws std::invalid_argument, leaving `out` unchanged, when data's size is not
// channels*height*width*4 bytes.
void ObservationFromProto(const v1::Observation& proto, sim::Observation& out);

void SpecToProto(const sim::EnvSpec& spec, v1::EnvSpec* out);
// Throws std::invalid_argument for a shape that is not [C, H, W].
sim::EnvSpec SpecFromProto(const v1::EnvSpec& proto);

void StepInfoToProto(const sim::StepInfo& info, v1::StepInfo* out);
// reward, done and truncated live beside the info on the wire (StepResponse).
void StepResultToProto(const sim::StepResult& result, v1::StepResponse* out);
// Into a caller's buffer, like ObservationFromProto (and unchanged on the same error).
void StepResultFromProto(const v1::StepResponse& proto, sim::StepResult& out);

void SceneToProto(const sim::SceneSnapshot& scene, v1::GetSceneResponse* out);
sim::SceneSnapshot SceneFromProto(const v1::GetSceneResponse& proto);

}  // namespace sam::wire
