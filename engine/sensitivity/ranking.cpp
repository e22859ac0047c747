#include "engine/sensitivity/ranking.hpp"

#include <algorithm>
#include <cmath>

namespace camber {

std::vector<RankEntry> rankParameters(const Model& m, const SensitivityResult& r) {
  const auto& t = r.simulation.find("t")->values;
  std::vector<RankEntry> out;
  for (size_t j = 0; j < r.params.size(); ++j) {
    const Parameter& p = m.parameters[static_cast<size_t>(r.params[j])];
    RankEntry e;
    e.param = r.params[j];
    e.name = p.name;
    e.unit = p.unit;
    const double span = p.upper - p.lower;
    for (size_t c = 0; c < r.names.size(); ++c) {
      if (r.names[c].rfind("q.", 0) != 0) continue;
      const auto& s = r.values[j][c];
      const Channel* q = r.simulation.find(r.names[c]);
      double qscale = 0;
      if (q) {
        double dev = 0;
        for (double v : q->values) dev = std::max(dev, std::abs(v - q->values.front()));
        qscale = dev + std::abs(q->values.front());
      }
      for (size_t k = 0; k < s.size(); ++k) {
        const double n = std::abs(s[k] * span);
        if (n > e.normalised) {
          e.normalised = n;
          e.raw = s[k];
          e.coordinate = r.names[c];
          e.time = t[k];
        }
        if (qscale > 0) {
          const double rel = std::abs(p.value * s[k] / qscale);
          if (rel > e.relative) {
            e.relative = rel;
            e.relative_coordinate = r.names[c];
          }
        }
      }
    }
    out.push_back(e);
  }
  std::stable_sort(out.begin(), out.end(), [](const RankEntry& a, const RankEntry& b) { return a.normalised > b.normalised; });
  return out;
}

}  // namespace camber
