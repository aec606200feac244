#include "cli/report/table.h"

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

bool isDefault(const SettingResult& r) { return r.setting.axis == "default"; }

}  // namespace

std::string markdownTable(const std::vector<SettingResult>& results) {
  std::string t =
      "| setting | render ms | convert ms | total ms | PSNR all (dB) | SSIM all | PSNR visible | PSNR rounding | "
      "PSNR disocclusion | PSNR screen edge | Pareto front |\n"
      "|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|:-:|\n";
  for (const SettingResult& r : results) {
    const std::string label = settingLabel(r.setting);
    t += "| " + (isDefault(r) ? "**" + label + "**" : label) + " | " + fixed(r.renderMs, 2) + " | " +
         fixed(r.convertMs, 2) + " | " + fixed(r.totalMs(), 2) + " | ";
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

std::string csvTable(const std::vector<SettingResult>& results) {
  std::string t = "axis,value,default,pareto,render_ms,convert_ms,total_ms";
  for (const char* key : kErrorClassKeys)
    for (const char* m : {"psnr_db", "ssim", "mae", "max_abs", "pixels"}) t += std::string(",") + key + "_" + m;
  t += "\n";
  for (const SettingResult& r : results) {
    t += r.setting.axis + "," + r.setting.value + "," + (isDefault(r) ? "1" : "0") + "," + (r.onFront ? "1" : "0") +
         "," + number(r.renderMs) + "," + number(r.convertMs) + "," + number(r.totalMs());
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
