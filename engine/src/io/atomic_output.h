// Writing output files so that a failed or interrupted run changes nothing: each file is written
// to a temporary beside its path, and only when every one is complete are they renamed into place;
// a failure at any step puts every path back as it was. The temporaries are registered so a signal
// handler can remove them (remove_unfinished_writes in vkvol/output.h).
#pragma once

#include <functional>
#include <span>
#include <string>

#include "vkvol/result.h"

namespace vkvol::io {

struct PendingOutput {
  std::string path;  // where the file should end up
  // Writes the complete file at `temporary` (an empty file that already exists), reporting errors
  // that name `path`.
  std::function<Result<void>(const std::string& temporary)> write;
};

// All or nothing. Overwriting keeps the existing file's permission bits (and, for root, its
// owner); a new file gets 0666 less the umask.
Result<void> commit_outputs(std::span<const PendingOutput> outputs);

}  // namespace vkvol::io
