// Writing result files so that a fault never leaves half of one (issue: output files survive faults).
//
//   costate::WriteFileAtomically("out/summary.json", json_text);   // throws OutputError
//
// The text goes to a temporary file beside the target, is flushed and closed, and is renamed onto
// the target (atomic on POSIX file systems): a reader, or a run killed in between, sees the old file
// or the new one, never a mixture. A failed write (a full disk, a read-only directory) throws with
// the path and the system's reason and leaves the target as it was.
#pragma once

#include <stdexcept>
#include <string>

namespace costate {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace costate
