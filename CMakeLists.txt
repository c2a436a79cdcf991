cmake_minimum_required(VERSION 3.25)
project(sam VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g1")

add_compile_options(-Wall -Wextra)

# CI builds with SAM_WERROR=ON (scripts/test.sh): a warning fails the build there, so the tree stays warning-free.
option(SAM_WERROR "Treat compiler warnings as errors" OFF)
if(SAM_WERROR)
  add_compile_options(-Werror)
endif()

# Sanitized builds (scripts/sanitize.sh): "address", "undefined", "address,undefined" or "thread".
set(SAM_SANITIZE "" CACHE STRING "Sanitizers to build with: address, undefined, address,undefined or thread")
if(SAM_SANITIZE)
  string(REPLACE "," ";" sam_sanitizers "${SAM_SANITIZE}")
  foreach(sanitizer IN LISTS sam_sanitizers)
    if(NOT sanitizer MATCHES "^(address|undefined|thread)$")
      message(FATAL_ERROR "SAM_SANITIZE=${SAM_SANITIZE}: '${sanitizer}' is not one of address, undefined, thread")
    endif()
  endforeach()
  if("thread" IN_LIST sam_sanitizers AND NOT SAM_SANITIZE STREQUAL "thread")
    message(FATAL_ERROR "SAM_SANITIZE=${SAM_SANITIZE}: thread cannot be combined with another sanitizer")
  endif()
  # Frame pointers keep the reports' stacks whole; -fno-sanitize-recover makes every UBSan finding fail its test.
  add_compile_options(-fsanitize=${SAM_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${SAM_SANITIZE})
  if("undefined" IN_LIST sam_sanitizers)
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
endif()

option(SAM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SAM_BUILD_LEARNER "Build the LibTorch learner" ON)

# Every target includes headers by their path from the repository root: "server/sim/config.h".
set(SAM_SOURCE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
set(SAM_GENERATED_ROOT ${CMAKE_CURRENT_BINARY_DIR}/generated)

find_package(Threads REQUIRED)
# Bullet in double precision, as pybullet is built (Debian ships both; see docs/SIMULATION.md).
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET_FLOAT64 REQUIRED IMPORTED_TARGET bullet-float64)
# The physics extensions (server/sim/physics/) mirror Bullet 3.24's solver code line by line and
# are bit for bit Bullet's only against it: another Bullet needs the upgrade in docs/BULLET.md.
set(SAM_BULLET_VERSION 3.24)
if(NOT BULLET_FLOAT64_VERSION VERSION_EQUAL SAM_BULLET_VERSION)
  message(FATAL_ERROR "pkg-config's bullet-float64 is Bullet ${BULLET_FLOAT64_VERSION} (${BULLET_FLOAT64_INCLUDEDIR}); "
                      "sam needs Bullet ${SAM_BULLET_VERSION} (Debian 12: libbullet-dev), whose solver code "
                      "server/sim/physics/ mirrors. Another version: docs/BULLET.md, \"Upgrading Bullet\".")
endif()
find_file(SAM_BULLET_SCALAR_HEADER LinearMath/btScalar.h PATHS ${BULLET_FLOAT64_INCLUDE_DIRS} NO_DEFAULT_PATH NO_CACHE)
file(STRINGS "${SAM_BULLET_SCALAR_HEADER}" sam_bullet_header_version REGEX "^#define BT_BULLET_VERSION [0-9]+")
string(REGEX REPLACE "^#define BT_BULLET_VERSION ([0-9]+).*" "\\1" sam_bullet_header_version "${sam_bullet_header_version}")
string(REPLACE "." "" sam_bullet_wanted_header_version "${SAM_BULLET_VERSION}")
if(NOT sam_bullet_header_version STREQUAL sam_bullet_wanted_header_version)
  message(FATAL_ERROR "${SAM_BULLET_SCALAR_HEADER} says BT_BULLET_VERSION '${sam_bullet_header_version}', though "
                      "pkg-config's bullet-float64 is ${BULLET_FLOAT64_VERSION}; sam needs Bullet "
                      "${SAM_BULLET_VERSION}'s headers (${sam_bullet_wanted_header_version}). Another version: "
                      "docs/BULLET.md, \"Upgrading Bullet\".")
endif()
find_package(OpenGL REQUIRED COMPONENTS EGL OpenGL)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(spdlog REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json REQUIRED)

# gRPC's CMake config first asks for a c-ares CMake config, which Debian does not ship, and
# prints "Could NOT find c-ares" once per directory before its fallback finds the library.
# Find c-ares once here, quietly, the way that fallback does; then gRPC once for every part.
if(NOT TARGET c-ares::cares)
  find_path(c-ares_INCLUDE_DIR NAMES ares.h)
  find_library(c-ares_LIBRARY NAMES cares)
  if(c-ares_INCLUDE_DIR AND c-ares_LIBRARY)
    add_library(c-ares::cares UNKNOWN IMPORTED)
    set_target_properties(c-ares::cares PROPERTIES IMPORTED_LOCATION "${c-ares_LIBRARY}"
                                                   INTERFACE_INCLUDE_DIRECTORIES "${c-ares_INCLUDE_DIR}")
    set(c-ares_FOUND TRUE)
  endif()
endif()
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)

if(SAM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(proto)
add_subdirectory(server)
add_subdirectory(learner)
add_subdirectory(viewer)
add_subdirectory(robot_bridge)

if(SAM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
