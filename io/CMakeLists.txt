# Frame I/O: images through OpenImageIO, stereo EXR through OpenEXR, video through FFmpeg's
# libraries, sequences, atomic writes.
file(GLOB S3D_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(s3d_io STATIC ${S3D_IO_SOURCES})
target_include_directories(s3d_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(s3d_io PUBLIC opencv_core OpenImageIO::OpenImageIO OpenEXR::OpenEXR)
target_link_libraries(s3d_io PRIVATE TBB::tbb)
target_link_libraries(s3d_io PRIVATE PkgConfig::FFMPEG)
# The conversion loops vectorize only when comparisons may not trap (nothing here reads the
# floating-point exception flags).
set_source_files_properties(yuv_conversion.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-ffp-contract=off")
