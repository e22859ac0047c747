#pragma once
// Atomic output. A file is written to a temporary file created exclusively beside the target
// (mkostemp: O_CREAT | O_EXCL with an unpredictable name, so a planted file or symlink is never
// opened or followed), flushed to disk, then renamed over the target; a failure never leaves a
// partial or lost file. A folder of results is built under a temporary name and swapped into
// place at the end, so it is either complete or unchanged. Temporary files and folders are
// removed when the process is stopped by SIGINT, SIGTERM or SIGHUP (the previous handler then
// runs, or the default action).
#include <functional>
#include <ostream>
#include <string>

namespace camber {

// Calls `write` with a stream on a temporary file, then renames it to `path`.
// Throws InputError naming the path when the file cannot be written.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// Fills a new temporary folder beside `dir` (`fill` gets its path) and then replaces `dir` by it
// (an existing `dir` is moved aside and removed only once the new one is in place). Throws
// InputError naming `dir` when it cannot be created or swapped; on any exception the temporary
// folder is removed and `dir` is unchanged.
void writeDirectoryAtomically(const std::string& dir, const std::function<void(const std::string& tmp)>& fill);

// A name that is safe as a file name component: letters, digits, '_', '-', '.', '+' and '=',
// not empty, not "." or "..", at most 200 bytes. Model and project names that become file
// names are checked with this at load time.
bool isSafeFileComponent(const std::string& name);

}  // namespace camber
