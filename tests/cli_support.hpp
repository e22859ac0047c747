#pragma once
// Running the real `camber` executable from a test: exit code and the combined output.
#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace camber::test {

inline const std::string kCamber = std::string(CAMBER_BINARY_DIR) + "/app/camber";

struct CliRun {
  int code;
  std::string out;
};

inline CliRun run(const std::string& args) {
  const std::string cmd = kCamber + " " + args + " 2>&1";
  CliRun r{0, {}};
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace camber::test
