// Road validation (see road.hpp).
#include "engine/road/road.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "engine/core/errors.hpp"

namespace camber {
namespace {

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string bumpWhere(const std::string& where, std::size_t i, const char* field) {
  return where + "/bumps/" + std::to_string(i) + "/" + field;
}

// One bump on its own: finite start, positive length, non-negative height.
void validateBump(const SpeedBump& b, std::size_t i, const std::string& file,
                  const std::string& where) {
  if (!std::isfinite(b.x_start))
    throw InputError(file, bumpWhere(where, i, "x_start"), "bump start must be a finite number");
  if (!std::isfinite(b.length) || !(b.length > 0))
    throw InputError(file, bumpWhere(where, i, "length"),
                     "bump length must be a finite number > 0 m, got " + num(b.length));
  if (!std::isfinite(b.height) || b.height < 0)
    throw InputError(file, bumpWhere(where, i, "height"),
                     "bump height must be a finite number >= 0 m, got " + num(b.height));
}

}  // namespace

void validateRoad(const Road& road, const std::string& file, const std::string& where) {
  // Friction
  if (!std::isfinite(road.mu) || !(road.mu > 0))
    throw InputError(file, where + "/mu", "road friction mu must be > 0, got " + num(road.mu));

  // Each bump
  for (std::size_t i = 0; i < road.bumps.size(); ++i) validateBump(road.bumps[i], i, file, where);

  // No overlap: sort indices by start, each bump must start at or after the previous end
  std::vector<std::size_t> order(road.bumps.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return road.bumps[a].x_start < road.bumps[b].x_start;
  });
  for (std::size_t j = 1; j < order.size(); ++j) {
    const SpeedBump& prev = road.bumps[order[j - 1]];
    const SpeedBump& cur = road.bumps[order[j]];
    const double prev_end = prev.x_start + prev.length;
    if (cur.x_start < prev_end)
      throw InputError(file, bumpWhere(where, order[j], "x_start"),
                       "bump " + std::to_string(order[j]) + " starts at x = " + num(cur.x_start) +
                           " m, inside bump " + std::to_string(order[j - 1]) + " (x = " +
                           num(prev.x_start) + " .. " + num(prev_end) +
                           " m); bumps must not overlap");
  }
}

}  // namespace camber
