// ISO 2631-1 frequency weightings (engine/optimization/iso2631): the analog filters against the
// standard's Table 3, their discretisation against sine responses over frequencies and sample
// rates, r.m.s. and VDV against closed forms and their derivative forms against differences;
// the maneuver's "comfort" block and its errors.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "engine/core/errors.hpp"
#include "engine/optimization/iso2631.hpp"
#include "engine/optimization/objectives.hpp"
#include "test_support.hpp"

namespace camber {
namespace {

using iso2631::Weighting;

// ISO 2631-1:1997 Table 3: weighting factors × 1000 at the nominal one-third-octave centre
// frequencies 0.1 … 80 Hz (band limiting included).
const double kFreq[] = {0.1, 0.125, 0.16, 0.2, 0.25, 0.315, 0.4, 0.5, 0.63, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5,
                        3.15, 4.0, 5.0, 6.3, 8.0, 10.0, 12.5, 16.0, 20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0};
const double kWk[] = {31.2, 48.6, 79.0, 121, 182, 263, 352, 418, 459, 477, 482, 484, 494, 531, 631,
                      804,  967,  1039, 1054, 1036, 988, 902, 768, 636, 513, 405, 314, 246, 186, 132};
const double kWd[] = {62.4, 97.3, 158, 243, 365, 530, 713, 853, 944, 992, 1011, 1008, 968, 890, 776,
                      642,  512,  409, 323, 253, 202, 161, 125, 100, 80.0, 63.2, 49.4, 38.8, 29.5, 21.1};

// The filters reproduce the table to its rounding (3 significant digits, up to 0.16 %); 0.5 % is
// far inside the tolerances ISO 8041 allows a vibration meter (about ±1 dB, 12 %) and tight
// enough that any wrong corner frequency or Q shows (Q4 0.63 → 0.7 moves Wk at 10 Hz by 5 %).
TEST(Iso2631, WeightingsMatchTheStandardsTable) {
  for (size_t i = 0; i < std::size(kFreq); ++i) {
    EXPECT_NEAR(1000 * std::abs(iso2631::response(Weighting::Wk, kFreq[i])), kWk[i], 5e-3 * kWk[i]) << "Wk " << kFreq[i] << " Hz";
    EXPECT_NEAR(1000 * std::abs(iso2631::response(Weighting::Wd, kFreq[i])), kWd[i], 5e-3 * kWd[i]) << "Wd " << kFreq[i] << " Hz";
  }
}

std::vector<double> times(double fs, double T) {
  std::vector<double> t;
  for (size_t k = 0; k <= static_cast<size_t>(std::llround(T * fs)); ++k) t.push_back(static_cast<double>(k) / fs);
  return t;
}

// A sine through the sampled filter: after the transient its amplitude is |W(f)| times the
// first-order hold's sinc²(f h) (the linear interpolation between samples of a sine), at every
// frequency and sample rate; a wrong discretisation (a zero-order hold, a bilinear map without
// prewarping) misses by several per cent at the higher frequencies.
TEST(Iso2631, SampledFilterGivesTheAnalogResponse) {
  for (Weighting w : {Weighting::Wk, Weighting::Wd})
    for (double fs : {200.0, 1000.0})
      for (double f : {0.5, 1.0, 4.0, 8.0, 16.0, 40.0}) {
        if (f > fs / 8) continue;  // at 5 samples a period the hold's images alias back by 0.3 %
        const std::vector<double> t = times(fs, 30.0);
        std::vector<double> u(t.size());
        for (size_t k = 0; k < t.size(); ++k) u[k] = std::sin(2 * M_PI * f * t[k]);
        iso2631::Filter filter(w);
        const std::vector<double> y = filter.apply(t, u);
        // Amplitude from the last 10 s (whole periods): sqrt(2) × r.m.s.
        double s = 0;
        size_t n = 0;
        for (size_t k = 0; k < t.size(); ++k)
          if (t[k] >= 20.0 && t[k] < 30.0) {
            s += y[k] * y[k];
            ++n;
          }
        const double amp = std::sqrt(2 * s / static_cast<double>(n));
        const double x = M_PI * f / fs, hold = std::pow(std::sin(x) / x, 2);
        const double expected = std::abs(iso2631::response(w, f)) * hold;
        EXPECT_NEAR(amp, expected, 2e-3 * expected) << iso2631::name(w) << " " << f << " Hz at " << fs << " Hz";
      }
}

// A constant input (gravity on an accelerometer, a static offset) is the filter's steady state:
// no output at all, not a start-up transient.
TEST(Iso2631, ConstantInputGivesNoOutput) {
  const std::vector<double> t = times(200.0, 5.0);
  const std::vector<double> u(t.size(), 9.81);
  for (Weighting w : {Weighting::Wk, Weighting::Wd}) {
    iso2631::Filter filter(w);
    for (double y : filter.apply(t, u)) EXPECT_NEAR(y, 0.0, 1e-9);
  }
}

// r.m.s. and VDV of a sine over whole periods: A/√2 and A (3T/8)^¼; the derivative forms against
// central differences of a perturbed signal.
TEST(Iso2631, RmsAndVdvOfASine) {
  const double A = 1.7, f = 2.0;
  const std::vector<double> t = times(1000.0, 4.0);
  std::vector<double> a(t.size()), da(t.size());
  for (size_t k = 0; k < t.size(); ++k) {
    a[k] = A * std::sin(2 * M_PI * f * t[k]);
    da[k] = std::cos(3 * t[k]) + 0.3;
  }
  EXPECT_NEAR(iso2631::rms(t, a), A / std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(iso2631::vdv(t, a), A * std::pow(3.0 * 4.0 / 8.0, 0.25), 1e-6);
  const double h = 1e-6;
  std::vector<double> ap(a), am(a);
  for (size_t k = 0; k < t.size(); ++k) {
    ap[k] += h * da[k];
    am[k] -= h * da[k];
  }
  EXPECT_NEAR(iso2631::rmsDerivative(t, a, da), (iso2631::rms(t, ap) - iso2631::rms(t, am)) / (2 * h), 1e-8);
  EXPECT_NEAR(iso2631::vdvDerivative(t, a, da), (iso2631::vdv(t, ap) - iso2631::vdv(t, am)) / (2 * h), 1e-8);
}

Maneuver bumps(const nlohmann::json& comfort) {
  nlohmann::json doc = nlohmann::json::parse(R"({"type": "speed_bumps", "speed": 8.33, "t_end": 2.2, "dt_out": 0.005,
      "bumps": {"first_x": 5.0, "spacing": 12.0, "count": 1, "length": 1.0, "height": 0.05}})");
  doc["comfort"] = comfort;
  return parseManeuver(doc, "bumps.json", "");
}

void expectManeuverError(const nlohmann::json& doc, const std::string& fragment) {
  try {
    parseManeuver(doc, "m.json", "");
    ADD_FAILURE() << "no error for " << doc.dump();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("m.json"), std::string::npos) << e.what();
  }
}

TEST(Iso2631, ComfortBlockIsValidated) {
  const Maneuver m = bumps({{"measure", "iso2631_vdv"}, {"point", "driver_seat"}, {"axis", "y"}});
  EXPECT_EQ(m.comfort.measure, Maneuver::Comfort::Measure::Iso2631Vdv);
  EXPECT_EQ(m.comfort.point, "driver_seat");
  EXPECT_EQ(m.comfort.axis, 1);
  nlohmann::json doc = nlohmann::json::parse(R"({"type": "speed_bumps", "speed": 8.33, "t_end": 2.2,
      "bumps": {"first_x": 5.0, "spacing": 12.0, "count": 1, "length": 1.0, "height": 0.05}})");
  doc["comfort"] = {{"measure", "iso2631"}};
  expectManeuverError(doc, "/comfort/measure");
  doc["comfort"] = {{"measure", "iso2631_rms"}};
  expectManeuverError(doc, "/comfort: missing required member \"point\"");
  doc["comfort"] = {{"measure", "iso2631_rms"}, {"point", "driver_seat"}, {"axis", "vertical"}};
  expectManeuverError(doc, "/comfort/axis");
  doc["comfort"] = {{"measure", "paper"}, {"point", "driver_seat"}};
  expectManeuverError(doc, "takes no point");
  nlohmann::json steer = nlohmann::json::parse(R"({"type": "step_steer", "speed": 22.2, "t_end": 6,
      "steering": {"t0": 1, "rate": 0.4, "amplitude": 0.08}, "transient": {"t0": 1, "t1": 3},
      "comfort": {"measure": "paper"}})");
  expectManeuverError(steer, "/comfort");
  // A point the model does not have: named with the points it has.
  const Model coach = loadModel(std::string(CAMBER_SOURCE_DIR) + "/models/coach/coach.json");
  const Maneuver nowhere = bumps({{"measure", "iso2631_rms"}, {"point", "roof"}});
  try {
    evaluateManeuver(applyManeuver(coach, nowhere), nowhere, {});
    ADD_FAILURE() << "no error for an unknown point";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no measuring point \"roof\""), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("driver_seat"), std::string::npos) << e.what();
  }
}

// Over one bump the ISO measures at the driver's seat are positive and differ from the paper's
// ψc: r.m.s. of the weighted signal below the unweighted one (Wk ≤ 1.06 everywhere).
TEST(Iso2631, CoachComfortMeasuresOverABump) {
  const Model coach = loadModel(std::string(CAMBER_SOURCE_DIR) + "/models/coach/coach.json");
  const Maneuver rms = bumps({{"measure", "iso2631_rms"}, {"point", "driver_seat"}, {"axis", "z"}});
  const Model m = applyManeuver(coach, rms);
  const SimulationResult run = simulate(m, maneuverOptions(rms));
  const Evaluation ev = evaluateRun(m, rms, run, nullptr);
  const std::vector<double>& t = test::channel(run, "t");
  const double raw = iso2631::rms(t, test::channel(run, "point.driver_seat.az"));
  EXPECT_GT(ev.objective.value, 0.05);
  EXPECT_LT(ev.objective.value, 1.06 * raw);
  EXPECT_EQ(ev.objective.unit, "m/s^2");
}

}  // namespace
}  // namespace camber
