// sam_viewer_write_tiny_policy OUT.pt: writes the viewer tests' tiny TorchScript policy, for the
// browser test's sam_viewer --model.
#include <cstdio>
#include <exception>

#include "tests/viewer/tiny_policy.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT.pt (one argument: the file to write)\n", argv[0]);
    return 2;
  }
  try {
    sam::viewer::WriteTinyPolicy(argv[1]);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: cannot write %s: %s\n", argv[0], argv[1], error.what());
    return 1;
  }
  return 0;
}
