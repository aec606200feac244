find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
include(GoogleTest)

# One test executable per library; each folder's *.cpp files are its tests.
function(s3d_test_exe name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(sources)
    add_executable(${name} ${sources})
    target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE
      S3D_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
      S3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    if(TARGET s3d)
      target_compile_definitions(${name} PRIVATE S3D_BINARY="$<TARGET_FILE:s3d>")
    endif()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endif()
endfunction()

s3d_test_exe(s3d_stereo_tests stereo s3d_stereo)
# The io and cli tests make and inspect fixtures with OpenImageIO themselves; s3d_io does not
# link it (it loads io/'s OpenImageIO module on demand).
s3d_test_exe(s3d_io_tests io s3d_io OpenImageIO::OpenImageIO)
# A module with the OpenImageIO module's entry point but another version, for the loader's test.
add_library(s3d_oiio_stale_test_module MODULE io/stale_module/stale_module.cpp)
target_include_directories(s3d_oiio_stale_test_module PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(s3d_io_tests PRIVATE
  S3D_OIIO_MODULE="$<TARGET_FILE:s3d_oiio>"
  S3D_STALE_MODULE="$<TARGET_FILE:s3d_oiio_stale_test_module>")
add_dependencies(s3d_io_tests s3d_oiio_stale_test_module)
if(TARGET s3d_render)
  s3d_test_exe(s3d_render_tests render s3d_render)
endif()
# The stability suite: stiff and extreme inputs across the libraries (tests/stability/).
if(TARGET s3d_render)
  s3d_test_exe(s3d_stability_tests stability s3d_stereo s3d_render)
endif()
if(TARGET s3d_cli)
  s3d_test_exe(s3d_cli_tests cli s3d_cli OpenImageIO::OpenImageIO)
  target_compile_definitions(s3d_cli_tests PRIVATE S3D_OIIO_MODULE="$<TARGET_FILE:s3d_oiio>")
endif()
if(TARGET s3d_cli_tests)
  add_dependencies(s3d_cli_tests s3d)
endif()

# Benchmarks: built, never run by ctest (run build/tests/s3d_bench and s3d_batch_bench by hand).
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
list(REMOVE_ITEM bench_sources ${CMAKE_CURRENT_SOURCE_DIR}/bench/batch_bench.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/bench/render_bench.cpp ${CMAKE_CURRENT_SOURCE_DIR}/bench/probe_bench.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/bench/frame_passes_bench.cpp)
if(bench_sources)
  add_executable(s3d_bench ${bench_sources})
  target_link_libraries(s3d_bench PRIVATE s3d_stereo s3d_io s3d_render benchmark::benchmark opencv_imgproc)
  target_compile_options(s3d_bench PRIVATE -fno-trapping-math)
endif()
add_executable(s3d_render_bench bench/render_bench.cpp)
target_link_libraries(s3d_render_bench PRIVATE s3d_render s3d_stereo benchmark::benchmark opencv_imgproc)
target_compile_definitions(s3d_render_bench PRIVATE S3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(s3d_probe_bench bench/probe_bench.cpp)  # probe lookup modes: time and error
target_link_libraries(s3d_probe_bench PRIVATE s3d_render benchmark::benchmark)
target_compile_definitions(s3d_probe_bench PRIVATE S3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The frame's passes, shadow mask figures, split screen, post chain with the stereo stage
# (build/tests/s3d_frame_bench; the stage joins render and stereo in cli/pipeline).
if(TARGET s3d_cli)
  add_executable(s3d_frame_bench bench/frame_passes_bench.cpp)
  target_link_libraries(s3d_frame_bench PRIVATE s3d_cli s3d_render s3d_stereo benchmark::benchmark opencv_imgproc)
  target_compile_definitions(s3d_frame_bench PRIVATE S3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
if(TARGET s3d_cli)  # whole-command throughput: links the command line in-process
  add_executable(s3d_batch_bench bench/batch_bench.cpp)
  target_link_libraries(s3d_batch_bench PRIVATE s3d_cli benchmark::benchmark)
endif()
add_subdirectory(farm)
