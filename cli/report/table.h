#pragma once
// The report's tables, as Markdown (for people and the README) and as CSV (for scripts): one
// per block of settings measured alike (Measured, sweep.h), each with its block's time columns.

#include <string>
#include <vector>

#include "cli/report/measure.h"

namespace s3d::cli {

// One row per setting of `block` (the others are left out): setting, the block's two time
// parts and their sum per frame (render / convert / total ms; reproject / eyes' post / stage ms),
// PSNR and SSIM of all pixels, PSNR per class (visible, rounding, disocclusion, screen edge;
// "-" where the class never occurred), whether on the Pareto front; the block's default in bold.
std::string markdownTable(const std::vector<SettingResult>& results, Measured block);

// Header line, then one line per setting of `block`: axis, value, default (0/1), pareto (0/1),
// the time parts and their sum (render_ms, convert_ms, total_ms; reproject_ms, eyes_post_ms,
// stage_ms), and per class <class>_psnr_db, <class>_ssim, <class>_mae, <class>_max_abs,
// <class>_pixels (empty fields where the class never occurred).
std::string csvTable(const std::vector<SettingResult>& results, Measured block);

}  // namespace s3d::cli
