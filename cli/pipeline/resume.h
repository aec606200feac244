#pragma once
// --resume: a frame is complete when every file the run would write for it exists. Writes
// are atomic (temporary name, then rename), so an existing output is a whole one; a
// temporary left by a killed run has another (hidden) name and never counts.

#include <string>
#include <vector>

#include "cli/pipeline/frame_job.h"

namespace s3d::cli {

struct OutputSet {
  Layout layout = Layout::Separate;
  std::string pattern;         // -o
  std::vector<EyeView> eyes;   // the eyes written (names)
  std::string diagnosticsDir;  // empty: none
  bool sequence = false;
};

// Every file a frame's conversion writes: the layout's files and, with diagnostics, each
// eye's holes/parallax/clamps/window PNG and the stats JSON (as diagnostics_output.h names them).
std::vector<std::string> frameOutputFiles(const OutputSet& outputs, int frame);

// True when every file of frameOutputFiles exists.
bool frameComplete(const OutputSet& outputs, int frame);

// Removes what a killed run left of the frame's outputs: io's hidden temporaries
// ".<stem>.tmp-<pid>-<n><ext>" beside each output file. Safe on a farm because chunks are
// disjoint: no other task writes this frame. Returns how many were removed.
size_t removeStaleTemporaries(const OutputSet& outputs, int frame);

}  // namespace s3d::cli
