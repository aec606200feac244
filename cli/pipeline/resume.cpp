#include "cli/pipeline/resume.h"

#include <filesystem>

#include "cli/pipeline/diagnostics_output.h"

namespace s3d::cli {

std::vector<std::string> frameOutputFiles(const OutputSet& o, int frame) {
  std::vector<std::string> files = layoutFiles(o.layout, o.pattern, frame, o.eyes);
  if (!o.diagnosticsDir.empty()) {
    const std::vector<std::string> diagnostics = diagnosticFiles(o.diagnosticsDir, o.eyes, o.sequence, frame);
    files.insert(files.end(), diagnostics.begin(), diagnostics.end());
  }
  return files;
}

bool frameComplete(const OutputSet& o, int frame) {
  for (const std::string& file : frameOutputFiles(o, frame))
    if (!std::filesystem::is_regular_file(file)) return false;
  return true;
}

size_t removeStaleTemporaries(const OutputSet& o, int frame) {
  namespace fs = std::filesystem;
  size_t removed = 0;
  for (const std::string& file : frameOutputFiles(o, frame)) {
    const fs::path target(file);
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    const std::string prefix = "." + target.stem().string() + ".tmp-";
    const std::string ext = target.extension().string();
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (name.starts_with(prefix) && name.ends_with(ext) && fs::remove(it->path(), ec)) ++removed;
    }
  }
  return removed;
}

}  // namespace s3d::cli
