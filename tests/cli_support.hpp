#pragma once
// Running the real `camber` executable from a test: exit code and the combined output.
#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>
#include <sys/wait.h>

namespace camber::test {

inline const std::string kCamber = std::string(CAMBER_BINARY_DIR) + "/app/camber";

struct CliRun {
  int code;
  std::string out;
};

// Any shell command line (environment settings, another executable), stdout and stderr together.
inline CliRun shell(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  CliRun r{0, {}};
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline CliRun run(const std::string& args) { return shell(kCamber + " " + args); }

// The bundled inputs the command-line tests start from.
inline const std::string kSrc = CAMBER_SOURCE_DIR;
inline const std::string kPendulum = kSrc + "/models/benchmarks/a01-pendulum.json";
inline const std::string kCoach = kSrc + "/models/coach/coach.json";
inline const std::string kSteer = kSrc + "/models/maneuvers/step-steer.json";
inline const std::string kLane = kSrc + "/models/maneuvers/double-lane-change.json";
inline const std::string kBumps = kSrc + "/models/maneuvers/speed-bumps.json";
inline const std::string kTir = kSrc + "/assets/tires/truck_315-80R22.5_pac2002.tir";

inline nlohmann::json readJson(const std::string& p) { return nlohmann::json::parse(std::ifstream(p)); }
inline void writeJson(const std::string& p, const nlohmann::json& j) { std::ofstream(p) << j.dump(1); }

inline std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace camber::test
