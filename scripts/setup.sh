#!/usr/bin/env bash
# Installs the Debian 12 packages sam needs. Idempotent; run as root (or with sudo).
#   scripts/setup.sh                     the build set: everything to build, test and run (CI, developers,
#                                        the image's build stage)
#   scripts/setup.sh --runtime server    only the shared libraries sam_env_server loads: the server image
#   scripts/setup.sh --runtime bridge    only the shared libraries sam_robot_bridge loads (the simulation's,
#                                        OpenCV for cameras, AprilTag, yaml-cpp): the bridge image
#   scripts/setup.sh --runtime learner   only the shared libraries sam_learner and sam_eval load, and Python
#                                        gRPC for the client scripts: the learner image
#   scripts/setup.sh [--runtime ROLE] --list   print the set, install nothing
# The runtime sets are the packages behind the binaries' NEEDED libraries (readelf -d, dpkg -S), plus what
# they load at run time (Mesa's EGL and software rasterizer, OpenBLAS behind LibTorch). docker/Dockerfile
# checks every binary in each runtime image with ldd, so a library added to a target without its package
# here fails the image build instead of the container.
set -euo pipefail

usage() { echo "usage: $0 [--runtime server|bridge|learner] [--list]" >&2; exit 2; }

role=build
list_only=0
while [ $# -gt 0 ]; do
  case "$1" in
    --runtime) [ $# -ge 2 ] || usage; role=$2; shift 2 ;;
    --runtime=*) role=${1#--runtime=}; shift ;;
    --list) list_only=1; shift ;;
    -h|--help) usage ;;
    *) usage ;;
  esac
done

build_packages=(
  build-essential cmake ninja-build pkg-config git openssl libssl-dev
  libbullet-dev
  libgrpc++-dev libprotobuf-dev protobuf-compiler protobuf-compiler-grpc
  libtorch-dev libopenblas0-openmp
  libopencv-dev libopencv-contrib-dev
  libeigen3-dev
  libapriltag-dev
  libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libegl-dev libgl-dev libopengl-dev libegl-mesa0 libgl1-mesa-dri
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev zlib1g-dev
  python3-grpcio python3-protobuf python3-numpy python3-yaml python3-matplotlib
  python3-venv python3-pip python3-setuptools python3-wheel
  libcpp-httplib-dev chromium chromium-driver python3-selenium
  clang-format-14 clang-tidy-14
)

# What the simulation needs at run time, in the server and in the learner (which also simulates in-process):
# gRPC + Protobuf (+ Abseil), Bullet, spdlog + fmt, and headless rendering through Mesa's surfaceless EGL
# (libEGL/libOpenGL from GLVND, Mesa's EGL vendor library and its llvmpipe software rasterizer).
sim_runtime_packages=(
  libgrpc++1.51 libgrpc29 libprotobuf32 libabsl20220623
  libbullet3.24
  libspdlog1.10 libfmt9
  libegl1 libopengl0 libegl-mesa0 libgl1-mesa-dri
)

server_runtime_packages=(
  "${sim_runtime_packages[@]}"
)

bridge_runtime_packages=(
  "${sim_runtime_packages[@]}"
  libopencv-core406 libopencv-imgproc406 libopencv-imgcodecs406 libopencv-videoio406 libopencv-calib3d406
  libapriltag3 libyaml-cpp0.7
)

learner_runtime_packages=(
  "${sim_runtime_packages[@]}"
  libtorch1.13 libopenblas0-openmp
  libopencv-core406 libopencv-imgproc406 libopencv-imgcodecs406 libopencv-videoio406
  libyaml-cpp0.7 zlib1g
  python3-grpcio python3-protobuf python3-numpy
)

case "$role" in
  build) packages=("${build_packages[@]}") ;;
  server) packages=("${server_runtime_packages[@]}") ;;
  bridge) packages=("${bridge_runtime_packages[@]}") ;;
  learner) packages=("${learner_runtime_packages[@]}") ;;
  *) usage ;;
esac

if [ "$list_only" -eq 1 ]; then
  printf '%s\n' "${packages[@]}"
  exit 0
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages of the $role set already installed"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
echo "setup: installing (${role} set) ${missing[*]}"
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
