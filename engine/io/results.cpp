#include "engine/io/results.hpp"

#include <filesystem>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <iomanip>
#include <nlohmann/json.hpp>

#include "engine/core/errors.hpp"
#include "engine/io/atomic_file.hpp"

namespace camber {

void writeResultsCsv(const std::string& path, const SimulationResult& r) {
  writeFileAtomically(path, [&](std::ostream& os) {
    for (size_t c = 0; c < r.channels.size(); ++c) os << (c ? "," : "") << r.channels[c].name;
    os << '\n';
    const size_t n = r.channels.empty() ? 0 : r.channels[0].values.size();
    CsvRow row;
    char* const begin = row.reserve(r.channels.size());
    for (size_t i = 0; i < n; ++i) {
      char* o = begin;
      for (size_t c = 0; c < r.channels.size(); ++c) {
        o = writeCsvNumber(o, r.channels[c].values[i], 12);
        *o++ = ',';
      }
      if (o != begin) o[-1] = '\n';
      os.write(begin, o - begin);
    }
  });
}

namespace {

constexpr double kPow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                               1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// a · 10^k for |k| ≤ 66 by at most three products (or quotients) with exact powers of ten
// (10^j, j ≤ 22): within 1.5 ulp of the exact value.
double scaled(double a, int k) {
  double m = a;
  if (k >= 0) {
    for (; k > 22; k -= 22) m *= 1e22;
    return m * kPow10[k];
  }
  for (; k < -22; k += 22) m /= 1e22;
  return m / kPow10[-k];
}

// The %.*g form of v with `digits` significant digits, when it can be decided from a scaling
// m = |v| 10^k that is within 1.5 ulp of the exact a·10^k (|k| ≤ 66: values from about 1e-55 to
// 1e66 at 12 digits; the sensitivities a run writes reach 1e-30): rounding to the nearest
// integer is monotonic, so m's fraction above (below) one half by more than its error means the
// exact value's is too. Only a fraction within a few ulps of one half is left undecided: then
// nullptr, and the caller takes std::to_chars. Written at `out` (kCsvNumberRoom bytes: the
// digits are moved 12 at a time); returns the end.
// Some 6 times fewer instructions than libstdc++'s to_chars with a precision (a coach run
// writes 175 000 numbers; they were 13 % of `camber simulate`). Identical output: a test
// compares the two over millions of values and every near-tie.
char* fastNumber(char* out, double v, int digits) {
  if (digits < 1 || digits > 12 || !std::isfinite(v)) return nullptr;
  if (v == 0.0) {
    out[0] = '-';
    out += std::signbit(v);
    *out = '0';
    return out + 1;
  }
  const double a = std::fabs(v);
  // floor(log10 a) is floor(e2 · log10 2) or one more, e2 the binary exponent (from the bits:
  // a subnormal's is below the range of k anyway); 1233 / 4096 is log10 2 to 5e-6.
  std::uint64_t bits = 0;
  std::memcpy(&bits, &a, sizeof bits);
  const int e2 = static_cast<int>((bits >> 52) & 0x7ff) - 1023;
  int e = (e2 * 1233) >> 12;
  double m = 0;
  for (int pass = 0;; ++pass) {
    if (pass == 3) return nullptr;
    const int k = digits - 1 - e;
    if (k > 66 || k < -66) return nullptr;
    m = scaled(a, k);
    if (m >= kPow10[digits]) {
      ++e;
    } else if (m < kPow10[digits - 1]) {
      --e;
    } else {
      break;
    }
  }
  std::uint64_t n = static_cast<std::uint64_t>(m);  // m < 1e12: exact floor
  const double frac = m - static_cast<double>(n);
  if (std::fabs(frac - 0.5) <= 4.0 * m * std::numeric_limits<double>::epsilon()) return nullptr;
  if (frac > 0.5) ++n;
  if (n == static_cast<std::uint64_t>(kPow10[digits])) {
    n /= 10;
    ++e;
  }
  // The digits, two at a time from a table, in two independent halves of six (a chain of twelve
  // divisions by ten was most of the time).
  static constexpr char kPairs[] =
      "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
      "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
      "8081828384858687888990919293949596979899";
  // dg: the 12 digits, left-aligned, then '0' padding, so that every copy below can move a fixed
  // 12 bytes (one or two wide moves instead of a loop per character) and advance by the count
  // it needs; `out` has room for the overshoot (kCsvNumberRoom).
  char dg[24];
  std::memset(dg + 12, '0', 12);
  {
    std::uint64_t x = n * static_cast<std::uint64_t>(kPow10[12 - digits]);  // 12 digits, left-aligned
    const std::uint32_t hi = static_cast<std::uint32_t>(x / 1000000), lo = static_cast<std::uint32_t>(x % 1000000);
    // Six digits w < 10^6 as three pairs by fixed-point multiplication: w · 429497 (⌈2^32 / 10^4⌉)
    // holds w / 10^4 above bit 32 and the fraction below, whose products by 100 give the next
    // pairs (exact for every w < 10^6: tests/test_atomic_output.cpp checks all of them).
    auto six = [&](std::uint32_t w, char* out) {
      std::uint64_t f = std::uint64_t{w} * 429497u;
      std::memcpy(out, kPairs + 2 * (f >> 32), 2);
      f = std::uint64_t{static_cast<std::uint32_t>(f)} * 100u;
      std::memcpy(out + 2, kPairs + 2 * (f >> 32), 2);
      f = std::uint64_t{static_cast<std::uint32_t>(f)} * 100u;
      std::memcpy(out + 4, kPairs + 2 * (f >> 32), 2);
    };
    six(hi, dg);
    six(lo, dg + 6);
  }
  int len = digits;
  while (len > 1 && dg[len - 1] == '0') --len;
  char* o = out;  // sign, 12 digits, point, up to 4 leading zeros or an exponent, and the overshoot
  *o = '-';
  o += v < 0;
  if (e >= -4 && e < digits) {
    if (e >= 0) {
      // dg[0..e] (zeros past len), then the fraction dg[e+1..len) if any.
      std::memcpy(o, dg, 12);
      o += e + 1;
      if (len > e + 1) {
        *o = '.';
        std::memcpy(o + 1, dg + e + 1, 12);
        o += 1 + (len - e - 1);
      }
    } else {
      // "0." and -e-1 zeros (at most 3), then the digits.
      std::memcpy(o, "0.000", 5);
      o += 1 - e;
      std::memcpy(o, dg, 12);
      o += len;
    }
  } else {
    *o++ = dg[0];
    if (len > 1) {
      *o = '.';
      std::memcpy(o + 1, dg + 1, 12);
      o += len;
    }
    *o++ = 'e';
    *o++ = e < 0 ? '-' : '+';
    const int x = e < 0 ? -e : e;  // |e| < 100 here (|k| ≤ 66)
    std::memcpy(o, kPairs + 2 * x, 2);
    o += 2;
  }
  return o;
}

}  // namespace

char* writeCsvNumber(char* out, double v, int digits) {
  if (char* end = fastNumber(out, v, digits)) return end;
  return std::to_chars(out, out + kCsvNumberRoom, v, std::chars_format::general, digits).ptr;
}

void appendCsvNumber(std::string& row, double v, int digits) {
  char buf[kCsvNumberRoom];
  row.append(buf, writeCsvNumber(buf, v, digits));
}

char* CsvRow::reserve(size_t numbers) {
  const size_t need = numbers * (kCsvNumberLength + 1) + kCsvNumberRoom + 1;
  if (buf_.size() < need) buf_.resize(need);
  return buf_.data();
}

void writeUnitsSidecar(const std::string& csv_path, const std::vector<std::string>& names,
                       const std::vector<std::string>& units) {
  nlohmann::json u = {{"format", "camber-units/1"}, {"file", std::filesystem::path(csv_path).filename().string()},
                      {"columns", nlohmann::json::array()}};
  for (size_t c = 0; c < names.size(); ++c) u["columns"].push_back({{"name", names[c]}, {"unit", units.at(c)}});
  const std::string side = csv_path.substr(0, csv_path.size() - 4) + ".units.json";
  writeFileAtomically(side, [&](std::ostream& os) { os << u.dump(1) << '\n'; });
}

void writeResultsJson(const std::string& path, const Model& m, const SimulationResult& r) {
  nlohmann::json j;
  j["model"] = m.name;
  j["summary"] = {{"degrees_of_freedom", r.info.dof()},
                  {"coordinates", r.info.coordinates},
                  {"redundant_constraints", r.info.redundant()},
                  {"steps", r.stats.steps},
                  {"rhs_evaluations", r.rhs_evaluations},
                  {"repartitions", r.repartitions},
                  {"singular_passes", r.singular_passes},
                  {"singular_seconds", r.singular_seconds},
                  {"max_position_residual", r.max_position_residual},
                  {"wall_seconds", r.wall_seconds}};
  nlohmann::json ch = nlohmann::json::array();
  for (const Channel& c : r.channels) ch.push_back({{"name", c.name}, {"unit", c.unit}, {"values", c.values}});
  j["channels"] = ch;
  writeFileAtomically(path, [&](std::ostream& os) { os << j.dump(1) << '\n'; });
}

void writeResults(const std::string& path, const Model& m, const SimulationResult& r) {
  auto ends = [&](const char* s) {
    const std::string e(s);
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  if (ends(".csv")) {
    writeResultsCsv(path, r);
    std::vector<std::string> names, units;
    for (const Channel& c : r.channels) {
      names.push_back(c.name);
      units.push_back(c.unit);
    }
    writeUnitsSidecar(path, names, units);
  } else if (ends(".json")) writeResultsJson(path, m, r);
  else throw InputError(path, "--out", "output file must end in .csv or .json");
}

}  // namespace camber
