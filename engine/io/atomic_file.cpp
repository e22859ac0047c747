#include "engine/io/atomic_file.hpp"

#include <atomic>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <ext/stdio_filebuf.h>
#include <fcntl.h>
#include <filesystem>
#include <mutex>
#include <dirent.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>
#include <vector>

#include "engine/core/errors.hpp"

namespace camber {
namespace {

namespace fs = std::filesystem;

// Temporary paths alive now, for the signal handler: fixed storage, no allocation there.
constexpr int kSlots = 64;
constexpr size_t kPathMax = 4096;
char g_paths[kSlots][kPathMax];
std::atomic<int> g_state[kSlots];  // 0 free, 1 being written, 2 a file, 3 a folder
struct sigaction g_previous[3];
const int kSignals[3] = {SIGINT, SIGTERM, SIGHUP};

// Removes a folder tree with system calls only (a signal handler cannot allocate, and opendir
// does): getdents64 on an O_DIRECTORY descriptor, unlinkat for files, recursion for folders.
void removeTreeAsyncSafe(int parent_fd, const char* name, int depth) {
  if (depth > 8) return;
  const int fd = ::openat(parent_fd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) {
    ::unlinkat(parent_fd, name, 0);
    return;
  }
  alignas(8) char buf[4096];
  for (;;) {
    const long n = ::syscall(SYS_getdents64, fd, buf, sizeof buf);
    if (n <= 0) break;
    for (long off = 0; off < n;) {
      struct Dirent {
        unsigned long long ino;
        long long off;
        unsigned short reclen;
        unsigned char type;
        char name[1];
      };
      const auto* e = reinterpret_cast<const Dirent*>(buf + off);
      off += e->reclen;
      if (e->name[0] == '.' && (e->name[1] == 0 || (e->name[1] == '.' && e->name[2] == 0))) continue;
      if (e->type == DT_DIR) removeTreeAsyncSafe(fd, e->name, depth + 1);
      else ::unlinkat(fd, e->name, 0);
    }
  }
  ::close(fd);
  ::unlinkat(parent_fd, name, AT_REMOVEDIR);
}

void onSignal(int sig) {
  for (int i = 0; i < kSlots; ++i) {
    const int st = g_state[i].load();
    if (st == 2) ::unlink(g_paths[i]);
    if (st == 3) removeTreeAsyncSafe(AT_FDCWD, g_paths[i], 0);
  }
  for (int k = 0; k < 3; ++k)
    if (kSignals[k] == sig) ::sigaction(sig, &g_previous[k], nullptr);
  ::raise(sig);
}

void installHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int k = 0; k < 3; ++k) {
      struct sigaction sa {};
      struct sigaction old {};
      ::sigaction(kSignals[k], nullptr, &old);
      if (old.sa_handler == SIG_IGN) continue;  // ignored stays ignored (nohup)
      sa.sa_handler = onSignal;
      sigemptyset(&sa.sa_mask);
      sa.sa_flags = SA_RESETHAND;
      g_previous[k] = old;
      ::sigaction(kSignals[k], &sa, nullptr);
    }
  });
}

// A registration of a temporary path for the signal handler, released on scope exit.
class TempRegistration {
 public:
  TempRegistration(const std::string& path, int kind) {
    installHandlers();
    if (path.size() >= kPathMax) return;
    for (int i = 0; i < kSlots; ++i) {
      int expected = 0;
      if (g_state[i].compare_exchange_strong(expected, 1)) {
        std::memcpy(g_paths[i], path.c_str(), path.size() + 1);
        g_state[i].store(kind);
        slot_ = i;
        return;
      }
    }
  }
  ~TempRegistration() {
    if (slot_ >= 0) g_state[slot_].store(0);
  }
  TempRegistration(const TempRegistration&) = delete;
  TempRegistration& operator=(const TempRegistration&) = delete;

 private:
  int slot_ = -1;
};

mode_t fileMode() {
  static const mode_t mode = [] {
    const mode_t u = ::umask(0);
    ::umask(u);
    return static_cast<mode_t>(0666 & ~u);
  }();
  return mode;
}

// A mkstemp/mkdtemp template ".~<leaf><suffix>.XXXXXX" in `dir`, as the writable buffer they need.
std::vector<char> tempTemplate(const std::string& dir, const std::string& leaf, const char* suffix) {
  const std::string t = (fs::path(dir) / (".~" + leaf + suffix + ".XXXXXX")).string();
  std::vector<char> name(t.begin(), t.end());
  name.push_back('\0');
  return name;
}

std::string parentOf(const fs::path& target) {
  const fs::path p = target.parent_path();
  return p.empty() ? std::string(".") : p.string();
}

}  // namespace

bool isSafeFileComponent(const std::string& name) {
  if (name.empty() || name.size() > 200 || name == "." || name == "..") return false;
  for (unsigned char c : name)
    if (!(std::isalnum(c) || c == '_' || c == '-' || c == '.' || c == '+' || c == '=')) return false;
  return true;
}

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  (void)fileMode();  // read the umask once, before any thread could race on it
  const fs::path target(path);
  std::vector<char> name = tempTemplate(parentOf(target), target.filename().string(), "");
  const int fd = ::mkostemp(name.data(), O_CLOEXEC);
  if (fd < 0) throw InputError(path, "", std::string("cannot create a temporary file beside the output: ") + std::strerror(errno));
  const std::string tmp(name.data());
  TempRegistration reg(tmp, 2);
  auto fail = [&](const std::string& why) {
    ::unlink(tmp.c_str());
    throw InputError(path, "", why);
  };
  {
    __gnu_cxx::stdio_filebuf<char> buf(fd, std::ios::out | std::ios::binary);
    std::ostream out(&buf);
    try {
      write(out);
    } catch (...) {
      ::unlink(tmp.c_str());
      throw;
    }
    out.flush();
    if (!out) fail("writing the output file failed (disk full?)");
    if (::fchmod(fd, fileMode()) != 0 || ::fsync(fd) != 0)
      fail(std::string("cannot finish the output file: ") + std::strerror(errno));
  }  // the filebuf closes fd
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail(std::string("cannot move the finished output into place: ") + std::strerror(errno));
}

void writeDirectoryAtomically(const std::string& dir, const std::function<void(const std::string& tmp)>& fill) {
  const fs::path target = fs::path(dir).lexically_normal();
  const fs::path leaf = target.filename().empty() ? target.parent_path().filename() : target.filename();
  const std::string parent = parentOf(target.filename().empty() ? target.parent_path() : target);
  std::error_code ec;
  fs::create_directories(parent, ec);
  std::vector<char> name = tempTemplate(parent, leaf.string(), "");
  if (!::mkdtemp(name.data()))
    throw InputError(dir, "", std::string("cannot create a temporary folder beside the output: ") + std::strerror(errno));
  const std::string tmp(name.data());
  ::chmod(tmp.c_str(), static_cast<mode_t>(0777 & ~(0666 & ~fileMode())));  // 0777 less the umask
  TempRegistration reg(tmp, 3);
  auto cleanup = [&] {
    std::error_code e2;
    fs::remove_all(tmp, e2);
  };
  try {
    fill(tmp);
  } catch (...) {
    cleanup();
    throw;
  }
  const fs::path final_path = fs::path(parent) / leaf;
  if (fs::exists(fs::symlink_status(final_path, ec))) {
    if (!fs::is_directory(fs::symlink_status(final_path, ec))) {
      cleanup();
      throw InputError(dir, "", "exists and is not a folder: nothing was written");
    }
    // Swap: the old folder aside, the new one in, then the old one removed.
    std::vector<char> old_name = tempTemplate(parent, leaf.string(), ".old");
    if (!::mkdtemp(old_name.data())) {
      cleanup();
      throw InputError(dir, "", std::string("cannot move the previous results aside: ") + std::strerror(errno));
    }
    const std::string old_dir = std::string(old_name.data()) + "/previous";
    if (::rename(final_path.c_str(), old_dir.c_str()) != 0) {
      const int err = errno;
      cleanup();
      fs::remove_all(old_name.data(), ec);
      throw InputError(dir, "", std::string("cannot move the previous results aside: ") + std::strerror(err));
    }
    if (::rename(tmp.c_str(), final_path.c_str()) != 0) {
      const int err = errno;
      ::rename(old_dir.c_str(), final_path.c_str());  // put the old one back
      cleanup();
      fs::remove_all(old_name.data(), ec);
      throw InputError(dir, "", std::string("cannot move the new results into place: ") + std::strerror(err));
    }
    fs::remove_all(old_name.data(), ec);
    return;
  }
  if (::rename(tmp.c_str(), final_path.c_str()) != 0) {
    const int err = errno;
    cleanup();
    throw InputError(dir, "", std::string("cannot move the new results into place: ") + std::strerror(err));
  }
}

}  // namespace camber
