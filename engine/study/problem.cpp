#include "engine/study/problem.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

namespace camber {

std::string Problem::key(const std::vector<double>& x, bool gradient) {
  std::string k = gradient ? "g" : "v";
  for (double v : x) {
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    char buf[20];
    std::snprintf(buf, sizeof buf, ":%016llx", static_cast<unsigned long long>(bits));
    k += buf;
  }
  return k;
}

void Problem::setReference(const DesignEvaluation& initial) {
  const size_t m = numObjectives();
  offset_.assign(m, 0.0);
  scale_.assign(m, 1.0);
  if (norm_ == Normalisation::Initial) {
    for (size_t i = 0; i < m; ++i) {
      offset_[i] = initial.psi[i];
      scale_[i] = std::abs(initial.psi[i]) > 0 ? std::abs(initial.psi[i]) : 1.0;
    }
  }
  for (auto& [k, e] : cache_) normalise(e);
}

void Problem::normalise(DesignEvaluation& e) const {
  if (!e.ok || scale_.empty()) return;
  e.f.resize(e.psi.size());
  e.df.assign(e.dpsi.size(), {});
  for (size_t i = 0; i < e.psi.size(); ++i) {
    e.f[i] = (e.psi[i] - offset_[i]) / scale_[i];
    if (i < e.dpsi.size()) {
      e.df[i] = e.dpsi[i];
      for (double& d : e.df[i]) d /= scale_[i];
    }
  }
}

const DesignEvaluation& Problem::store(DesignEvaluation raw) {
  // A design whose numbers are not finite failed: NLopt never sees a NaN.
  auto finite = [](const std::vector<double>& v) {
    for (double x : v)
      if (!std::isfinite(x)) return false;
    return true;
  };
  if (raw.ok) {
    bool good = finite(raw.psi) && finite(raw.g);
    for (const auto& r : raw.dpsi) good = good && finite(r);
    for (const auto& r : raw.dg) good = good && finite(r);
    if (!good) {
      raw.ok = false;
      raw.cause = "a non-finite objective, constraint or gradient";
    }
  }
  normalise(raw);
  const std::string k = key(raw.x, raw.has_gradient);
  return cache_.insert_or_assign(k, std::move(raw)).first->second;
}

const DesignEvaluation& Problem::at(const std::vector<double>& x, bool gradient) {
  if (auto it = cache_.find(key(x, gradient)); it != cache_.end()) return it->second;
  DesignEvaluation raw = ev_->evaluate(x, gradient);
  ++computed_;
  simulations_ += raw.simulations;
  const DesignEvaluation& e = store(raw);
  if (sink_) sink_(record(e));
  return e;
}

nlohmann::json Problem::record(const DesignEvaluation& e) const {
  nlohmann::json r = {{"x", e.x}, {"gradient", e.has_gradient}, {"ok", e.ok}, {"seconds", e.seconds},
                      {"steps", e.steps}, {"simulations", e.simulations}};
  if (!e.ok) r["cause"] = e.cause;
  if (e.ok) {
    r["psi"] = e.psi;
    r["g"] = e.g;
    if (e.has_gradient) {
      r["dpsi"] = e.dpsi;
      r["dg"] = e.dg;
    }
  }
  return {{"evaluation", r}};
}

void Problem::absorb(const nlohmann::json& rec) {
  if (!rec.contains("evaluation")) return;
  const nlohmann::json& r = rec["evaluation"];
  DesignEvaluation e;
  e.x = r.at("x").get<std::vector<double>>();
  e.has_gradient = r.at("gradient").get<bool>();
  if (cache_.count(key(e.x, e.has_gradient))) return;
  e.ok = r.at("ok").get<bool>();
  e.cause = r.value("cause", "");
  e.seconds = r.value("seconds", 0.0);
  e.steps = r.value("steps", 0L);
  e.simulations = r.value("simulations", 0L);
  if (e.ok) {
    e.psi = r.at("psi").get<std::vector<double>>();
    e.g = r.at("g").get<std::vector<double>>();
    if (e.has_gradient) {
      e.dpsi = r.at("dpsi").get<std::vector<std::vector<double>>>();
      e.dg = r.at("dg").get<std::vector<std::vector<double>>>();
    }
  }
  store(std::move(e));
}

}  // namespace camber
