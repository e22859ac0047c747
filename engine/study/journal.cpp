#include "engine/study/journal.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <unistd.h>

#include "engine/core/errors.hpp"

namespace camber {

Journal::Journal(std::string path, const std::string& project_hash, bool resume, bool write) : path_(std::move(path)) {
  bool fresh = true;
  if (resume) {
    std::ifstream in(path_);
    if (in) {
      fresh = false;
      std::string line;
      long n = 0;
      while (std::getline(in, line)) {
        ++n;
        nlohmann::json j;
        try {
          j = nlohmann::json::parse(line);
        } catch (const nlohmann::json::exception&) {
          if (in.peek() == EOF) break;  // a torn last line: the run died inside a write
          throw InputError(path_, "line " + std::to_string(n), "the journal is damaged (not a JSON line)");
        }
        if (n == 1) {
          if (!j.is_object() || j.value("journal", "") != "camber-journal/1")
            throw InputError(path_, "line 1", "not a Camber journal");
          if (j.value("project_hash", "") != project_hash)
            throw InputError(path_, "line 1",
                             "the journal belongs to another version of the project (hash " + j.value("project_hash", "") +
                                 ", now " + project_hash + "): run without --resume into a new folder");
          continue;
        }
        loaded_.push_back(std::move(j));
      }
    }
  }
  if (!write) return;
  const int flags = O_WRONLY | O_APPEND | O_CLOEXEC | O_NOFOLLOW | (fresh ? O_CREAT | O_EXCL : 0);
  fd_ = ::open(path_.c_str(), flags, 0644);
  if (fd_ < 0) {
    if (errno == EEXIST)
      throw InputError(path_, "", "a journal of an earlier run is here: pass --resume to continue it, or choose another --out");
    throw InputError(path_, "", std::string("cannot open the journal: ") + std::strerror(errno));
  }
  if (fresh) append({{"journal", "camber-journal/1"}, {"project_hash", project_hash}});
}

Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

void Journal::append(const nlohmann::json& record) {
  if (fd_ < 0) return;  // read-only
  const std::string line = record.dump() + "\n";
  size_t done = 0;
  while (done < line.size()) {
    const ssize_t w = ::write(fd_, line.data() + done, line.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw InputError(path_, "", std::string("cannot append to the journal: ") + std::strerror(errno));
    }
    done += static_cast<size_t>(w);
  }
  ::fdatasync(fd_);
  ++appended_;
}

}  // namespace camber
