# The command line in two layers: commands/ (a file per subcommand: its options, then a call
# into the pipeline) over pipeline/ (frame input, the batch pipeline, outputs, run records);
# report/ is the sweep behind `s3d report`. main.cpp dispatches to the commands.
file(GLOB S3D_CLI_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cpp)
add_library(s3d_cli STATIC ${S3D_CLI_SOURCES})
target_include_directories(s3d_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(s3d_cli PUBLIC s3d_stereo s3d_io s3d_render CLI11::CLI11 nlohmann_json::nlohmann_json opencv_imgproc opencv_photo)
add_executable(s3d main.cpp)
target_link_libraries(s3d PRIVATE s3d_cli)
# The OpenImageIO module (io/) beside the executable, where s3d looks for it (io/oiio_module.h).
set_target_properties(s3d_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY $<TARGET_FILE_DIR:s3d>)
