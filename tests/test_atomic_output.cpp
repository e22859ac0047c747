// Safe output (engine/io/atomic_file): a result file or folder is complete or unchanged, also
// when the writer fails or the process is stopped by a signal; temporary names cannot be planted;
// names that become file names are checked. And the JSON reader refuses duplicate keys; CSV
// numbers are printf's %.*g exactly (a fast path beside std::to_chars).
#include <gtest/gtest.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <random>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "engine/core/errors.hpp"
#include "engine/io/atomic_file.hpp"
#include "engine/io/json_reader.hpp"
#include "engine/io/results.hpp"

namespace camber {
namespace {

namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("camber-atomic-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Everything in `d` (names), sorted.
std::vector<std::string> listing(const fs::path& d) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(d)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(AtomicFile, WritesReplacesAndLeavesNothingOnFailure) {
  const fs::path d = freshDir("file");
  const fs::path f = d / "out.csv";
  for (int round = 0; round < 3; ++round) {
    writeFileAtomically(f.string(), [&](std::ostream& os) { os << "round " << round << "\n"; });
    EXPECT_EQ(slurp(f), "round " + std::to_string(round) + "\n");
    EXPECT_EQ(listing(d), std::vector<std::string>{"out.csv"});
  }
  EXPECT_THROW(writeFileAtomically(f.string(), [](std::ostream& os) {
                 os << std::string(100000, 'x');
                 throw std::runtime_error("writer failed");
               }),
               std::runtime_error);
  EXPECT_EQ(slurp(f), "round 2\n");
  EXPECT_EQ(listing(d), std::vector<std::string>{"out.csv"});
  // A target folder that does not exist: a clear error, nothing created.
  EXPECT_THROW(writeFileAtomically((d / "no" / "x.csv").string(), [](std::ostream& os) { os << 1; }), InputError);
}

// A symlink planted where the old predictable temporary name was, or as the target itself,
// never makes Camber write through it.
TEST(AtomicFile, NeverWritesThroughAPlantedSymlink) {
  const fs::path d = freshDir("symlink");
  const fs::path victim = d / "victim.txt";
  std::ofstream(victim) << "precious\n";
  fs::create_symlink(victim, d / (".~out.csv." + std::to_string(::getpid()) + ".tmp"));
  fs::create_symlink(victim, d / "link.csv");
  writeFileAtomically((d / "out.csv").string(), [](std::ostream& os) { os << "result\n"; });
  writeFileAtomically((d / "link.csv").string(), [](std::ostream& os) { os << "result\n"; });
  EXPECT_EQ(slurp(victim), "precious\n");
  EXPECT_EQ(slurp(d / "out.csv"), "result\n");
  EXPECT_FALSE(fs::is_symlink(d / "link.csv"));  // the link itself was replaced
}

TEST(AtomicDirectory, CompleteOrUnchanged) {
  const fs::path base = freshDir("dir");
  const fs::path out = base / "results";
  for (int round = 0; round < 2; ++round) {
    writeDirectoryAtomically(out.string(), [&](const std::string& tmp) {
      for (const char* name : {"f0.csv", "f1.csv", "f2.csv", "f3.csv", "f4.csv"}) std::ofstream(fs::path(tmp) / name) << round;
    });
    EXPECT_EQ(listing(out).size(), 5u);
    EXPECT_EQ(slurp(out / "f3.csv"), std::to_string(round));
    EXPECT_EQ(listing(base), std::vector<std::string>{"results"});
  }
  EXPECT_THROW(writeDirectoryAtomically(out.string(),
                                        [&](const std::string& tmp) {
                                          std::ofstream(fs::path(tmp) / "f0.csv") << "partial";
                                          throw std::runtime_error("run failed");
                                        }),
               std::runtime_error);
  EXPECT_EQ(slurp(out / "f0.csv"), "1");
  EXPECT_EQ(listing(base), std::vector<std::string>{"results"});
  std::ofstream(base / "plain") << "a file";
  EXPECT_THROW(writeDirectoryAtomically((base / "plain").string(), [](const std::string&) {}), InputError);
  EXPECT_EQ(slurp(base / "plain"), "a file");
}

// A child process stopped by a signal in the middle of writing a file or filling a folder:
// no temporary file or folder is left and the previous result is intact.
void stopWhileWriting(int sig, bool folder) {
  const fs::path base = freshDir("signal-" + std::to_string(sig) + (folder ? "-dir" : "-file"));
  const fs::path target = base / (folder ? "results" : "out.csv");
  if (folder) {
    writeDirectoryAtomically(target.string(), [](const std::string& tmp) { std::ofstream(fs::path(tmp) / "a.csv") << "old"; });
  } else {
    std::ofstream(target) << "old";
  }
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::close(fds[0]);
    auto ready = [&] {
      const char c = 'r';
      (void)!::write(fds[1], &c, 1);
      for (;;) ::pause();
    };
    if (folder)
      writeDirectoryAtomically(target.string(), [&](const std::string& tmp) {
        for (const char* name : {"new0.csv", "new1.csv", "new2.csv"}) std::ofstream(fs::path(tmp) / name) << "new";
        fs::create_directories(fs::path(tmp) / "figures");
        std::ofstream(fs::path(tmp) / "figures" / "a.png") << "png";
        ready();
      });
    else
      writeFileAtomically(target.string(), [&](std::ostream& os) {
        os << std::string(200000, 'n');
        os.flush();
        ready();
      });
    ::_exit(0);
  }
  ::close(fds[1]);
  char c = 0;
  ASSERT_EQ(::read(fds[0], &c, 1), 1);
  ::close(fds[0]);
  ::kill(pid, sig);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "status " << status;
  EXPECT_EQ(listing(base), std::vector<std::string>{target.filename().string()});
  if (folder) {
    EXPECT_EQ(listing(target), std::vector<std::string>{"a.csv"});
  } else {
    EXPECT_EQ(slurp(target), "old");
  }
}

TEST(AtomicOutput, ASignalLeavesNoTemporaryAndTheOldResult) {
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    stopWhileWriting(sig, false);
    stopWhileWriting(sig, true);
  }
}

TEST(SafeNames, OnlyPlainFileNameCharacters) {
  for (const char* ok : {"l0_f", "k_stab_r", "a.b", "x-1", "c+d=e", "A9"}) EXPECT_TRUE(isSafeFileComponent(ok)) << ok;
  for (const std::string& bad : {std::string(""), std::string("."), std::string(".."), std::string("x/../../escaped"),
                                std::string("a b"), std::string("a,b"), std::string("tab\t"), std::string("q\"uote"),
                                std::string("nul\0x", 5), std::string(201, 'a'), std::string("\xc3\xa9")})
    EXPECT_FALSE(isSafeFileComponent(bad)) << escapeForMessage(bad);
  EXPECT_EQ(escapeForMessage(std::string("a\nb\x01\xff", 5)), "a\\x0ab\\x01\\xff");
}

TEST(JsonReader, RefusesDuplicateKeysNamingTheirPointer) {
  const fs::path d = freshDir("json");
  struct Case {
    std::string text, pointer, key;
  };
  for (const Case& c : {Case{R"({"a": 1, "a": 2})", "/a", "a"},
                        Case{R"({"bodies": [{"name": "x"}, {"name": "y", "mass": 1, "mass": 2}]})", "/bodies/1/mass", "mass"},
                        Case{R"({"p": {"q": [[1], {"r/s": 0, "r/s": 1}]}})", "/p/q/1/r~1s", "r/s"},
                        Case{R"([{"k": 0}, {"k": 1, "z": {"k": 2, "k": 3}}])", "/1/z/k", "k"}}) {
    const fs::path f = d / "dup.json";
    std::ofstream(f) << c.text;
    try {
      JsonIn::parseFile(f.string());
      ADD_FAILURE() << "accepted " << c.text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), c.pointer) << e.what();
      EXPECT_NE(std::string(e.what()).find("duplicate key \"" + c.key + "\""), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("dup.json"), std::string::npos) << e.what();
    }
  }
  // The same keys in different objects are fine.
  std::ofstream(d / "ok.json") << R"({"a": {"k": 1}, "b": {"k": 2}, "c": [{"k": 1}, {"k": 2}]})";
  EXPECT_EQ(JsonIn::parseFile((d / "ok.json").string())["c"][1]["k"], 2);
}

// appendCsvNumber takes a fast path (one exact scaling by a power of ten) where it can decide the
// rounding, std::to_chars elsewhere: both must print exactly what to_chars prints with that
// precision, over random bit patterns of every magnitude, decimal near-ties (x.5 at the last
// digit, which a scaled value cannot always decide), powers of ten and their neighbours.
TEST(CsvNumbers, FastPathPrintsExactlyWhatToCharsPrints) {
  auto reference = [](double v, int digits) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, digits);
    return std::string(buf, r.ptr);
  };
  long checked = 0, differ = 0;
  std::string first_bad;
  auto check = [&](double v, int digits) {
    std::string row;
    appendCsvNumber(row, v, digits);
    const std::string want = reference(v, digits);
    ++checked;
    // (and within the length that row buffers reserve per number)
    if ((row != want || row.size() > kCsvNumberLength) && differ++ == 0)
      first_bad = std::to_string(digits) + " digits: " + row + " instead of " + want;
  };
  std::mt19937_64 rng(20261220);
  std::uniform_real_distribution<double> unit(1.0, 10.0);
  std::uniform_int_distribution<int> expo(-75, 75);  // past the fast path's |k| ≤ 66
  for (int digits : {1, 3, 6, 10, 12, 15}) {
    for (int i = 0; i < 200000; ++i) {
      const double v = unit(rng) * std::pow(10.0, expo(rng));
      check(v, digits);
      check(-v, digits);
    }
    // Arbitrary bit patterns (every binade, subnormals, infinities and NaN excluded by isfinite).
    for (int i = 0; i < 100000; ++i) {
      const std::uint64_t bits = rng();
      double v;
      std::memcpy(&v, &bits, sizeof v);
      if (std::isfinite(v)) check(v, digits);
    }
    // Near-ties: n + 1/2 at the last printed digit, and the doubles next to them.
    std::uniform_int_distribution<long long> mant(1, 999999999999LL);
    for (int i = 0; i < 100000; ++i) {
      long long n = mant(rng);
      long long top = 1;
      for (int k = 0; k < digits && k < 12; ++k) top *= 10;
      n %= top;
      const double x = (static_cast<double>(n) + 0.5) * std::pow(10.0, expo(rng) / 4);
      for (double y : {x, std::nextafter(x, 0.0), std::nextafter(x, 1e300)}) check(y, digits);
    }
    for (int k = -30; k <= 30; ++k) {
      const double p = std::pow(10.0, k);
      for (double y : {p, std::nextafter(p, 0.0), std::nextafter(p, 1e300), 9.5 * p, 9.999999999995 * p,
                       0.15 * p, 2.5 * p, 1.0 / 3.0 * p})
        check(y, digits);
    }
    for (double y : {0.0, -0.0, 1.0, -1.0, 0.5, 0.0001, 0.00001, 123456789012.0, 1234567890123.0,
                     std::numeric_limits<double>::min(), std::numeric_limits<double>::denorm_min(),
                     std::numeric_limits<double>::max(), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()})
      check(y, digits);
  }
  // Every six-digit half of the 12 digits (the fast path makes each half's three pairs by
  // fixed-point multiplication): integers of 12 digits whose low half, then high half, runs over
  // all its values.
  for (long long w = 0; w < 1000000; ++w) {
    check(static_cast<double>(100000000000LL + w), 12);
    if (w >= 100000) check(static_cast<double>(w * 1000000LL + 654321), 12);
  }
  EXPECT_EQ(differ, 0) << "of " << checked << "; first: " << first_bad;
  EXPECT_GT(checked, 4900000);
}

}  // namespace
}  // namespace camber
