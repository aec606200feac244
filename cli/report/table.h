#pragma once
// The report's table, as Markdown (for people and the README) and as CSV (for scripts).

#include <string>
#include <vector>

#include "cli/report/measure.h"

namespace s3d::cli {

// One row per setting: setting, render / convert / total ms per frame, PSNR and SSIM of all
// pixels, PSNR per class (visible, rounding, disocclusion, screen edge; "-" where the class
// never occurred), whether on the Pareto front; the default in bold.
std::string markdownTable(const std::vector<SettingResult>& results);

// Header line, then one line per setting: axis, value, default (0/1), pareto (0/1), render_ms,
// convert_ms, total_ms, and per class <class>_psnr_db, <class>_ssim, <class>_mae,
// <class>_max_abs, <class>_pixels (empty fields where the class never occurred).
std::string csvTable(const std::vector<SettingResult>& results);

}  // namespace s3d::cli
