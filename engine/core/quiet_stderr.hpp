#pragma once
// Silences the process's stderr (file descriptor 2) for the lifetime of the object: ADOL-C
// prints warnings from inside library calls whose outcome Camber checks and reports itself
// (setNumDir's "number of directions changed", fov_forward's "branch switch detected, retaping
// recommended").
#include <cstdio>
#include <unistd.h>

namespace camber {

class QuietStderr {
 public:
  QuietStderr() {
    std::fflush(stderr);
    saved_ = dup(2);
    null_ = std::fopen("/dev/null", "w");
    if (null_) dup2(fileno(null_), 2);
  }
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      dup2(saved_, 2);
      close(saved_);
    }
    if (null_) std::fclose(null_);
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_ = -1;
  FILE* null_ = nullptr;
};

}  // namespace camber
