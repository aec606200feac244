# libFuzzer targets (clang only): fuzz_<name>.cpp, each with a seed corpus in corpus/<name>/.
# scripts/fuzz.sh runs each for a bounded time; ctest replays every corpus file once (label fuzz),
# so an input that once crashed stays a regression test.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "S3D_FUZZ needs clang for libFuzzer: configure with CXX=clang++")
endif()
# Coverage feedback from the libraries under test, not only from the targets themselves; the
# hooks this adds are weak no-ops in the sanitizer runtimes, so the tests link as before.
target_compile_options(s3d_stereo PRIVATE -fsanitize=fuzzer-no-link)
target_compile_options(s3d_render PRIVATE -fsanitize=fuzzer-no-link)

foreach(name clip_parser depth_decode reproject reproject_runs)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE s3d_stereo s3d_render)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_test(NAME Fuzz.${name}.ReplaysCorpus
           COMMAND fuzz_${name} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(Fuzz.${name}.ReplaysCorpus PROPERTIES LABELS fuzz TIMEOUT 300)
endforeach()
