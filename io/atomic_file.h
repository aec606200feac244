#pragma once
// Atomic file creation: write under a temporary name in the destination folder, then rename,
// so that a reader (or --resume after a crash) never sees a half-written file.

#include <functional>
#include <string>

namespace s3d {

// Creates the parent folders of `path`, calls write(tmpPath) with a temporary path in the
// same folder that keeps the extension (so format-by-extension writers work), then renames
// it to `path`. If write throws, the temporary file is removed and the exception propagates.
void writeAtomically(const std::string& path, const std::function<void(const std::string&)>& write);

// A fresh temporary name for `path` in its folder, the one writeAtomically writes to
// (".<stem>.tmp-<pid>-<n><ext>": hidden, keeping the extension), for a writer that keeps its
// file open across calls (a video) and renames it itself.
std::string temporaryPathFor(const std::string& path);

// Writes `text` to `path` atomically. Throws IoError "<path><context>: cannot write the file"
// (context e.g. " (frame 12)", may be empty).
void writeTextFile(const std::string& path, const std::string& text, const std::string& context = "");

}  // namespace s3d
