// Output files as vkvol writes them: to a temporary beside the path, renamed into place when
// complete, so a failed or interrupted write never leaves a partial file or touches one that was
// there (write_image and write_images in vkvol/image.h work the same way).
#pragma once

#include <string>
#include <string_view>

#include "vkvol/result.h"

namespace vkvol {

// Writes `text` to `path` as a whole or not at all.
Result<void> write_text_file(const std::string& path, std::string_view text);

// Removes the temporaries of writes in progress. Async-signal-safe: call it from a SIGINT or
// SIGTERM handler so an interrupted write leaves nothing behind (the vkvol CLI does).
void remove_unfinished_writes() noexcept;

}  // namespace vkvol
