# Frame I/O: images through OpenImageIO, stereo EXR through OpenEXR, video through FFmpeg's
# libraries, sequences, atomic writes.
file(GLOB S3D_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(s3d_io STATIC ${S3D_IO_SOURCES})
target_include_directories(s3d_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(s3d_io PUBLIC opencv_core OpenEXR::OpenEXR)
target_link_libraries(s3d_io PRIVATE PkgConfig::FFMPEG TBB::tbb ${CMAKE_DL_LIBS})
# The conversion loops vectorize only when comparisons may not trap (nothing here reads the
# floating-point exception flags).
set_source_files_properties(yuv_conversion.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-ffp-contract=off")

# OpenImageIO lives in a module that s3d_io dlopen()s on the first image read or write
# (io/oiio_module.cpp), so that s3d links none of the ~260 libraries OIIO brings. cli/ puts the
# module next to the s3d executable; s3d_io also knows its path in this build tree, and depends
# on it, so that every target linking s3d_io (tests, benchmarks) gets the module built.
file(GLOB S3D_OIIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/oiio/*.cpp)
add_library(s3d_oiio MODULE ${S3D_OIIO_SOURCES})
target_include_directories(s3d_oiio PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(s3d_oiio PRIVATE OpenImageIO::OpenImageIO)
set_target_properties(s3d_oiio PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
                      VISIBILITY_INLINES_HIDDEN ON)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/oiio_module.cpp PROPERTIES
                            COMPILE_DEFINITIONS S3D_OIIO_MODULE_BUILT_PATH="$<TARGET_FILE:s3d_oiio>")
add_dependencies(s3d_io s3d_oiio)
