#include "cli/report/table.h"

#include <array>
#include <cstdio>

namespace s3d::cli {
namespace {

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// A block's time columns: its two parts and their sum (SettingResult::totalMs).
struct TimeColumns {
  std::array<const char*, 3> markdown;
  std::array<const char*, 3> csv;
  double (*first)(const SettingResult&);
  double (*second)(const SettingResult&);
};

TimeColumns timeColumns(Measured block) {
  if (block == Measured::FinishedEyes)
    return {{"reproject ms", "eyes' post ms", "stage ms"},
            {"reproject_ms", "eyes_post_ms", "stage_ms"},
            [](const SettingResult& r) { return r.reprojectMs; },
            [](const SettingResult& r) { return r.eyesPostMs; }};
  return {{"render ms", "convert ms", "total ms"},
          {"render_ms", "convert_ms", "total_ms"},
          [](const SettingResult& r) { return r.renderMs; },
          [](const SettingResult& r) { return r.convertMs; }};
}

}  // namespace

std::string markdownTable(const std::vector<SettingResult>& results, Measured block) {
  const TimeColumns tc = timeColumns(block);
  std::string t = std::string("| setting | ") + tc.markdown[0] + " | " + tc.markdown[1] + " | " + tc.markdown[2] +
                  " | PSNR all (dB) | SSIM all | PSNR visible | PSNR rounding | "
                  "PSNR disocclusion | PSNR screen edge | Pareto front |\n"
                  "|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|:-:|\n";
  for (const SettingResult& r : results) {
    if (measuredOf(r.setting) != block) continue;
    const std::string label = settingLabel(r.setting);
    t += "| " + (isBlockDefault(r.setting) ? "**" + label + "**" : label) + " | " + fixed(tc.first(r), 2) + " | " +
         fixed(tc.second(r), 2) + " | " + fixed(r.totalMs(), 2) + " | ";
    const ErrorMetrics& all = r.errors[static_cast<int>(ErrorClass::All)];
    t += fixed(all.psnrDb, 2) + " | " + fixed(all.ssim, 4) + " | ";
    for (ErrorClass c : {ErrorClass::Visible, ErrorClass::Rounding, ErrorClass::Disocclusion, ErrorClass::ScreenEdge}) {
      const ErrorMetrics& m = r.errors[static_cast<int>(c)];
      t += (m.pixels ? fixed(m.psnrDb, 2) : std::string("-")) + " | ";
    }
    t += std::string(r.onFront ? "yes" : "") + " |\n";
  }
  return t;
}

std::string csvTable(const std::vector<SettingResult>& results, Measured block) {
  const TimeColumns tc = timeColumns(block);
  std::string t = std::string("axis,value,default,pareto,") + tc.csv[0] + "," + tc.csv[1] + "," + tc.csv[2];
  for (const char* key : kErrorClassKeys)
    for (const char* m : {"psnr_db", "ssim", "mae", "max_abs", "pixels"}) t += std::string(",") + key + "_" + m;
  t += "\n";
  for (const SettingResult& r : results) {
    if (measuredOf(r.setting) != block) continue;
    t += r.setting.axis + "," + r.setting.value + "," + (isBlockDefault(r.setting) ? "1" : "0") + "," +
         (r.onFront ? "1" : "0") + "," + number(tc.first(r)) + "," + number(tc.second(r)) + "," + number(r.totalMs());
    for (const ErrorMetrics& m : r.errors) {
      if (m.pixels == 0) {
        t += ",,,,,0";
        continue;
      }
      t += "," + number(m.psnrDb) + "," + number(m.ssim) + "," + number(m.mae) + "," + number(m.maxAbs) + "," +
           std::to_string(m.pixels);
    }
    t += "\n";
  }
  return t;
}

}  // namespace s3d::cli
