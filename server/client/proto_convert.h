// Conversions between the simulation's plain structs and the sam.v1 wire messages, shared by
// the server and the clients so both sides read the contract the same way.
#pragma once

#include <string>

#include "sam/v1/environment.pb.h"
#include "server/sim/environment.h"

namespace sam::wire {

// Observation data travels as float32 little-endian bytes in C-H-W order.
void ObservationToProto(const sim::Observation& observation, v1::Observation* out);
// Throws std::invalid_argument when data's size is not channels*height*width*4 bytes.
sim::Observation ObservationFromProto(const v1::Observation& proto);

void SpecToProto(const sim::EnvSpec& spec, v1::EnvSpec* out);
// Throws std::invalid_argument for a shape that is not [C, H, W].
sim::EnvSpec SpecFromProto(const v1::EnvSpec& proto);

void StepInfoToProto(const sim::StepInfo& info, v1::StepInfo* out);
// reward, done and truncated live beside the info on the wire (StepResponse).
void StepResultToProto(const sim::StepResult& result, v1::StepResponse* out);
sim::StepResult StepResultFromProto(const v1::StepResponse& proto);

void SceneToProto(const sim::SceneSnapshot& scene, v1::GetSceneResponse* out);
sim::SceneSnapshot SceneFromProto(const v1::GetSceneResponse& proto);

}  // namespace sam::wire
