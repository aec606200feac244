cmake_minimum_required(VERSION 3.25)
project(s3d LANGUAGES CXX VERSION 0.1.0)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(S3D_NATIVE "Tune for this machine's CPU (-march=native); off keeps binaries portable across a farm" OFF)
option(S3D_BUILD_TESTS "Build the tests and benchmarks" ON)
option(S3D_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer (scripts/test-sanitizers.sh)" OFF)
option(S3D_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; with S3D_SANITIZE the tests share the build)" OFF)

# OpenCV 4.6 headers mix enum types, which C++20 flags as deprecated: not our code.
add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-deprecated-enum-enum-conversion)
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")  # the sanitizer + fuzz build (scripts/test-sanitizers.sh)
  # The kernels combine comparisons with & on purpose: branch-free, so that they vectorize.
  add_compile_options(-Wno-bitwise-instead-of-logical -Wno-bitwise-conditional-parentheses)
endif()
if(S3D_NATIVE)
  add_compile_options(-march=native)
endif()
if(S3D_SANITIZE)
  # Every target, tests and s3d included; UB aborts (no recover) so a finding fails its test.
  set(s3d_sanitize_flags -fsanitize=address,undefined -fno-omit-frame-pointer
      -fno-sanitize-recover=undefined)
  add_compile_options(${s3d_sanitize_flags})
  add_link_options(${s3d_sanitize_flags})
  add_compile_definitions(S3D_VALIDATE_ITEMS)  # scatterItems checks its item buffer (validateItems)
endif()

find_package(TBB REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio)
find_package(OpenImageIO REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

add_subdirectory(stereo)
add_subdirectory(io)
add_subdirectory(render)
add_subdirectory(cli)

if(S3D_BUILD_TESTS OR S3D_FUZZ)
  enable_testing()
endif()
if(S3D_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(S3D_FUZZ)
  add_subdirectory(fuzz)
endif()
