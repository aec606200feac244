# The stereo core: parallax model, depth decoding, item-buffer reprojection, diagnostics.
# No file I/O here.
file(GLOB S3D_STEREO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/simd/*.cpp)
add_library(s3d_stereo STATIC ${S3D_STEREO_SOURCES})
target_include_directories(s3d_stereo PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(s3d_stereo PUBLIC opencv_core opencv_imgproc TBB::tbb)
# GCC vectorizes floor() only without trapping math; the kernels never rely on FP traps.
# No contraction into FMA: every instruction set must give the same bits (simd/isa.h).
# -Wno-psabi: the kernels pass wide vectors between inline functions of one instruction set.
target_compile_options(s3d_stereo PRIVATE -fno-trapping-math -ffp-contract=off -Wno-psabi)
