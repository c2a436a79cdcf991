// A deterministic stand-in for libFuzzer's driver (for compilers without -fsanitize=fuzzer):
// feeds LLVMFuzzerTestOneInput valid requests of every RPC, seeded mutations of them (byte
// flips, truncations, insertions) and random bytes, for --inputs N or --seconds S.
//   sam_fuzz_handlers_driver [--inputs N] [--seconds S] [--seed K]
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "sam/v1/environment.pb.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

std::string WithSelector(std::uint8_t selector, const google::protobuf::Message& message) {
  return std::string(1, static_cast<char>(selector)) + message.SerializeAsString();
}

std::vector<std::string> SeedCorpus() {
  std::vector<std::string> corpus;
  corpus.push_back(WithSelector(0, sam::v1::GetServerInfoRequest()));
  sam::v1::CreateEnvRequest create;
  corpus.push_back(WithSelector(1, create));
  create.set_seed(7);
  create.mutable_config()->set_env_name("SmallColumns");
  create.mutable_config()->set_inactivity_cutoff(3);
  corpus.push_back(WithSelector(1, create));
  sam::v1::CreateEnvRequest overrides;
  auto* entry = overrides.mutable_config()->add_overrides();
  entry->set_key("use_steering_commands");
  entry->set_value("true");
  corpus.push_back(WithSelector(1, overrides));
  for (int id = 0; id < 3; ++id) {
    sam::v1::ResetRequest reset;
    reset.set_env_id(std::string(1, static_cast<char>(id)));
    reset.set_seed(static_cast<std::uint64_t>(id));
    corpus.push_back(WithSelector(2, reset));
    for (std::int64_t action : {std::int64_t{0}, std::int64_t{4000}, std::int64_t{9215}, std::int64_t{17}}) {
      sam::v1::StepRequest step;
      step.set_env_id(std::string(1, static_cast<char>(id)));
      step.set_action(action);
      corpus.push_back(WithSelector(3, step));
    }
    sam::v1::CloseEnvRequest close;
    close.set_env_id(std::string(1, static_cast<char>(id)));
    corpus.push_back(WithSelector(5, close));
  }
  // StepStream sequences: length-prefixed messages, valid ones and garbage between them.
  for (int id = 0; id < 3; ++id) {
    std::string sequence(1, static_cast<char>(6));
    for (std::int64_t action : {std::int64_t{4000}, std::int64_t{-1}, std::int64_t{9000}}) {
      sam::v1::StepRequest step;
      step.set_env_id(std::string(1, static_cast<char>(id)));
      step.set_action(action);
      const std::string bytes = step.SerializeAsString();
      sequence += static_cast<char>(bytes.size());
      sequence += bytes;
    }
    sequence += std::string("\x04\xff\xff\xff\xff", 5);
    corpus.push_back(sequence);
  }
  // Override lists: (key index, value length, value) triples.
  auto triple = [](std::uint8_t key, const std::string& value) {
    return std::string(1, static_cast<char>(key)) + static_cast<char>(value.size()) + value;
  };
  corpus.push_back(std::string(1, static_cast<char>(7)) + triple(2, "5") + triple(11, "0.5") + triple(13, "1e-310"));
  corpus.push_back(std::string(1, static_cast<char>(7)) + triple(17, "true") + triple(16, "0.25") +
                   triple(21, "18446744073709551616"));
  return corpus;
}

std::string Mutate(std::string input, std::mt19937_64& generator) {
  std::uniform_int_distribution<int> kind(0, 4);
  std::uniform_int_distribution<int> byte(0, 255);
  const int edits = 1 + static_cast<int>(generator() % 4);
  for (int e = 0; e < edits; ++e) {
    const std::size_t at = input.empty() ? 0 : generator() % input.size();
    switch (kind(generator)) {
      case 0:
        if (!input.empty()) input[at] = static_cast<char>(byte(generator));
        break;
      case 1:
        if (!input.empty()) input[at] = static_cast<char>(input[at] ^ (1 << (generator() % 8)));
        break;
      case 2: input.resize(at); break;
      case 3: input.insert(input.begin() + static_cast<long>(at), static_cast<char>(byte(generator))); break;
      case 4:
        if (at + 1 < input.size()) input.erase(at, 1 + generator() % (input.size() - at - 1));
        break;
    }
  }
  return input;
}

}  // namespace

int main(int argc, char** argv) {
  long inputs = 2000;
  double seconds = 60.0;
  std::uint64_t seed = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--inputs") == 0)
      inputs = std::atol(argv[i + 1]);
    else if (std::strcmp(argv[i], "--seconds") == 0)
      seconds = std::atof(argv[i + 1]);
    else if (std::strcmp(argv[i], "--seed") == 0)
      seed = std::strtoull(argv[i + 1], nullptr, 10);
  }
  const std::vector<std::string> corpus = SeedCorpus();
  std::mt19937_64 generator(seed);
  const auto stop_at = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  long run = 0;
  for (; run < inputs && std::chrono::steady_clock::now() < stop_at; ++run) {
    std::string input;
    const std::uint64_t choice = generator() % 10;
    if (run < static_cast<long>(corpus.size())) {
      input = corpus[static_cast<std::size_t>(run)];
    } else if (choice < 3) {
      input = corpus[generator() % corpus.size()];
    } else if (choice < 9) {
      input = Mutate(corpus[generator() % corpus.size()], generator);
    } else {
      input.resize(generator() % 64);
      for (char& c : input) c = static_cast<char>(generator());
    }
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(input.data()), input.size());
  }
  std::printf("fuzz driver: %ld inputs, no crash, every status in the contract\n", run);
  return 0;
}
