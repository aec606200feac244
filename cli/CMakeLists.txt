# The command line: one file per subcommand, plus the thin pipeline that joins the libraries.
file(GLOB_RECURSE S3D_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)  # bootstrap guard
  return()
endif()
list(REMOVE_ITEM S3D_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(s3d_cli STATIC ${S3D_CLI_SOURCES})
target_include_directories(s3d_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(s3d_cli PUBLIC s3d_stereo s3d_io s3d_render CLI11::CLI11 nlohmann_json::nlohmann_json opencv_imgproc opencv_photo)
add_executable(s3d main.cpp)
target_link_libraries(s3d PRIVATE s3d_cli)
