#pragma once
// Atomic file output: content goes to a temporary file beside the target, which is renamed
// over the target only once it is complete, so a failure never leaves a partial or lost file.
#include <functional>
#include <ostream>
#include <string>

namespace camber {

// Calls `write` with a stream on a temporary file, then renames it to `path`.
// Throws InputError naming the path when the file cannot be written.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace camber
