// Atomic file creation: the temporary file is a hidden sibling of the destination that keeps
// its extension (".<stem>.tmp-<pid>-<n><ext>"), so a format-by-extension writer picks the
// right format, a sequence scan skips it, and rename() replaces the target in one step
// (POSIX rename is atomic within one file system, hence the same folder).

#include "io/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>

#include "io/io_error.h"

namespace s3d {
namespace {

namespace fs = std::filesystem;

std::atomic<unsigned long> tempCounter{0};

fs::path tempSibling(const fs::path& target) {
  const unsigned long n = tempCounter.fetch_add(1, std::memory_order_relaxed);
  std::string name = ".";  // appended piecewise: GCC 12 warns falsely on "." + std::string
  name.append(target.stem().string()).append(".tmp-").append(std::to_string(::getpid()));
  name.append("-").append(std::to_string(n)).append(target.extension().string());
  return target.parent_path() / name;
}

}  // namespace

std::string temporaryPathFor(const std::string& path) { return tempSibling(fs::path(path)).string(); }

void writeAtomically(const std::string& path,
                     const std::function<void(const std::string&)>& write) {
  const fs::path target(path);
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
  const fs::path tmp = tempSibling(target);
  try {
    write(tmp.string());
    fs::rename(tmp, target);
  } catch (...) {
    std::error_code ignored;  // the original error is the one worth reporting
    fs::remove(tmp, ignored);
    throw;
  }
}

void writeTextFile(const std::string& path, const std::string& text, const std::string& context) {
  writeAtomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw IoError(path + context + ": cannot write the file");
  });
}

}  // namespace s3d
