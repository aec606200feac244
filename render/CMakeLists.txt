# The renderer. For now: the analytic sample scene that the README's main job converts.
file(GLOB S3D_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT S3D_RENDER_SOURCES)  # bootstrap guard while the folder is being written
  return()
endif()
add_library(s3d_render STATIC ${S3D_RENDER_SOURCES})
target_include_directories(s3d_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(s3d_render PUBLIC opencv_core TBB::tbb)
