#pragma once
// The journal of a batch run: one JSON line per finished evaluation (and per finished study
// product), appended and flushed to disk (fdatasync) as it completes, so that nothing computed
// is lost to Ctrl-C, a crash or a killed job. `camber run --resume` reads it back: every
// evaluation already journaled is a cache hit, and since the studies are deterministic the
// resumed run takes the same path and gives the same final results as an uninterrupted one.
// A torn last line (the process died inside a write) is ignored on reading.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace camber {

class Journal {
 public:
  // Opens `path` for appending. resume = false: the file must not exist yet (it is created
  // exclusively). resume = true: its records are read back (and it is created when missing);
  // its header must name the same project hash, or InputError.
  // write = false: read only (the other ranks of an MPI run); append() does nothing.
  Journal(std::string path, const std::string& project_hash, bool resume, bool write = true);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;
  void append(const nlohmann::json& record);
  const std::vector<nlohmann::json>& loaded() const { return loaded_; }
  const std::string& path() const { return path_; }
  long appended() const { return appended_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::vector<nlohmann::json> loaded_;
  long appended_ = 0;
};

}  // namespace camber
