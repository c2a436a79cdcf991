#!/usr/bin/env bash
# Generates the Python messages and gRPC stubs of proto/sam/v1/environment.proto into OUT_DIR
# (default: build/generated/python) with protoc and Debian's grpc_python_plugin.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
out="${1:-$root/build/generated/python}"
mkdir -p "$out"
protoc -I "$root/proto" --python_out="$out" --grpc_python_out="$out" \
  --plugin=protoc-gen-grpc_python="$(command -v grpc_python_plugin)" \
  "$root/proto/sam/v1/environment.proto"
echo "generated Python stubs in $out (set SAM_PYTHON_STUBS=$out)"
