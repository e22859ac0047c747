#include "engine/sensitivity/ranking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/core/errors.hpp"

namespace camber {

bool channelMatches(const std::string& pattern, const std::string& name) {
  // Iterative glob with backtracking to the last '*'.
  size_t p = 0, n = 0, star = std::string::npos, mark = 0;
  while (n < name.size()) {
    if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      mark = n;
    } else if (p < pattern.size() && pattern[p] == name[n]) {
      ++p;
      ++n;
    } else if (star != std::string::npos) {
      p = star + 1;
      n = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

std::vector<size_t> matchingChannels(const std::vector<std::string>& patterns, const std::vector<std::string>& names,
                                     std::string& unmatched) {
  unmatched.clear();
  std::vector<size_t> out;
  std::vector<bool> used(patterns.size(), false);
  for (size_t c = 0; c < names.size(); ++c) {
    bool keep = false;
    for (size_t p = 0; p < patterns.size(); ++p)
      if (channelMatches(patterns[p], names[c])) keep = used[p] = true;
    if (keep) out.push_back(c);
  }
  for (size_t p = 0; p < patterns.size(); ++p)
    if (!used[p]) {
      unmatched = patterns[p];
      break;
    }
  return out;
}

AccumulatingCoordinates accumulatingCoordinates(const Model& m) {
  AccumulatingCoordinates out;
  if (m.vehicle.bodywork < 0) return out;
  for (const Joint& jt : m.joints) {
    if (jt.cut) continue;
    if (jt.type == JointType::Free && jt.child == m.vehicle.bodywork && jt.parent < 0 && jt.frame.isIdentity(1e-12) &&
        jt.coords.size() == 6) {
      out.position.insert(out.position.end(), {jt.coords[0], jt.coords[1]});  // ground x, y
      out.heading = jt.coords[3];
      continue;
    }
    if (jt.type != JointType::Revolute || jt.coords.size() != 1) continue;
    for (const ForceElement& e : m.forces)
      if (e.kind == ForceElement::Kind::Tire && e.body_a == jt.child) {
        out.spin.push_back(jt.coords[0]);
        break;
      }
  }
  std::sort(out.position.begin(), out.position.end());
  std::sort(out.spin.begin(), out.spin.end());
  return out;
}

std::vector<RankEntry> rankParameters(const Model& m, const SensitivityResult& r, const RankOptions& o) {
  const auto& t = r.simulation.find("t")->values;
  const std::vector<std::string> patterns = o.channels.empty() ? std::vector<std::string>{"q.*"} : o.channels;
  const bool change = o.measure == RankMeasure::Change;
  // The channels to rank on, each with its own scale.
  std::string pat;
  std::vector<size_t> cols = matchingChannels(patterns, r.names, pat);
  if (change && o.channels.empty()) {
    // The paper's coordinates by their change from t = 0: the heading by its rate, the ground
    // position and the wheels' spin angles left out.
    const AccumulatingCoordinates acc = accumulatingCoordinates(m);
    auto index = [&](const std::string& name) {
      const auto it = std::find(r.names.begin(), r.names.end(), name);
      return it == r.names.end() ? r.names.size() : static_cast<size_t>(it - r.names.begin());
    };
    if (acc.heading >= 0) {
      const size_t a = index("q." + m.coordName(acc.heading)), b = index("qd." + m.coordName(acc.heading));
      for (size_t& c : cols)
        if (c == a && b < r.names.size()) c = b;
    }
    std::vector<int> out = acc.position;
    out.insert(out.end(), acc.spin.begin(), acc.spin.end());
    for (int k : out) {
      const size_t a = index("q." + m.coordName(k));
      cols.erase(std::remove(cols.begin(), cols.end(), a), cols.end());
    }
  }
  if (!pat.empty())
    throw InputError(o.source_file, o.source_where,
                     "\"" + pat + "\" matches no sensitivity channel of this run (channels are q.*, qd.*, qdd.*, pos.*, "
                     "vehicle.*, tire.<name>.fx|fy|fz|mz|slip|alpha|camber|grip, force.<name>.length|force, point.<name>.*)");
  std::vector<double> scale(cols.size(), 0.0);
  for (size_t i = 0; i < cols.size(); ++i) {
    // The channel's values: the states file's channel, or for the channels only the sensitivity
    // recorder computes (qdd, vehicle quantities of the AD evaluation), none: no relative value.
    const Channel* y = r.simulation.find(r.names[cols[i]]);
    if (!y || y->values.empty()) {
      scale[i] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    for (double v : y->values) scale[i] = std::max(scale[i], std::abs(change ? v - y->values.front() : v));
  }
  std::vector<RankEntry> out;
  for (size_t j = 0; j < r.params.size(); ++j) {
    const Parameter& p = m.parameters[static_cast<size_t>(r.params[j])];
    RankEntry e;
    e.param = r.params[j];
    e.name = p.name;
    e.unit = p.unit;
    const double span = p.upper - p.lower;
    size_t best = cols.size();
    for (size_t i = 0; i < cols.size(); ++i) {
      const auto& s = r.values[j][cols[i]];
      for (size_t k = 0; k < s.size(); ++k) {
        const double v = change ? s[k] - s.front() : s[k];
        const double n = std::abs(v * span);
        if (n > e.normalised || best == cols.size()) {
          e.normalised = n;
          e.raw = v;
          e.time = t[k];
          best = i;
        }
      }
    }
    if (best < cols.size()) {
      e.coordinate = r.names[cols[best]];
      e.channel_unit = r.units[cols[best]];
      const double sc = scale[best];
      e.relative = std::isfinite(sc) && sc > o.noise_floor ? std::abs(p.value * e.raw) / sc
                                                           : std::numeric_limits<double>::quiet_NaN();
    }
    out.push_back(e);
  }
  std::stable_sort(out.begin(), out.end(), [](const RankEntry& a, const RankEntry& b) { return a.normalised > b.normalised; });
  return out;
}

}  // namespace camber
