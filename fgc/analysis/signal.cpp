#include "fgc/analysis/signal.h"

#include <algorithm>
#include <cmath>

#include "fgc/util/status.h"

namespace fgc::analysis {

UniformGrid MakeGrid(const std::vector<double>& t, double dt_s) {
  FGC_CHECK(!t.empty(), "empty time vector");
  FGC_CHECK(dt_s > 0, "grid step must be positive");
  UniformGrid g;
  g.t0_s = t.front();
  g.dt_s = dt_s;
  // The small epsilon keeps a last stamp lying on the grid (up to rounding) inside it.
  g.n = static_cast<std::size_t>(std::floor((t.back() - t.front()) / dt_s + 1e-9)) + 1;
  return g;
}

std::vector<double> ResampleLinear(const std::vector<double>& t, const std::vector<double>& v,
                                   const UniformGrid& grid) {
  FGC_CHECK(t.size() == v.size() && !t.empty(), "time and value sizes differ or are empty");
  std::vector<double> out(grid.n);
  std::size_t j = 0;
  for (std::size_t i = 0; i < grid.n; ++i) {
    const double ti = grid.Time(i);
    while (j + 1 < t.size() && t[j + 1] < ti) ++j;
    if (ti <= t.front()) {
      out[i] = v.front();
    } else if (j + 1 >= t.size()) {
      out[i] = v.back();
    } else {
      const double w = (ti - t[j]) / (t[j + 1] - t[j]);
      out[i] = v[j] + w * (v[j + 1] - v[j]);
    }
  }
  return out;
}

double InterpolateAt(const std::vector<double>& t, const std::vector<double>& v, double at) {
  FGC_CHECK(t.size() == v.size() && !t.empty(), "time and value sizes differ or are empty");
  if (at <= t.front()) return v.front();
  if (at >= t.back()) return v.back();
  auto it = std::upper_bound(t.begin(), t.end(), at);
  const std::size_t j = static_cast<std::size_t>(it - t.begin()) - 1;
  const double w = (at - t[j]) / (t[j + 1] - t[j]);
  return v[j] + w * (v[j + 1] - v[j]);
}

Line FitLine(const double* t, const double* v, std::size_t n) {
  FGC_CHECK(n >= 2, "a line needs at least 2 samples");
  double mt = 0;
  for (std::size_t i = 0; i < n; ++i) mt += t[i];
  mt /= static_cast<double>(n);
  double stt = 0;
  for (std::size_t i = 0; i < n; ++i) stt += (t[i] - mt) * (t[i] - mt);
  FGC_CHECK(stt > 0, "a line needs at least 2 distinct abscissae");
  return FitLineOf([t](std::size_t i) { return t[i]; }, [v](std::size_t i) { return v[i]; }, n);
}

Line FitLine(const std::vector<double>& t, const std::vector<double>& v) {
  FGC_CHECK(t.size() == v.size(), "size mismatch");
  return FitLine(t.data(), v.data(), t.size());
}

double Percentile(std::vector<double> v, double p) { return PercentileInPlace(v, p); }

double PercentileInPlace(std::vector<double>& v, double p) {
  FGC_CHECK(!v.empty(), "percentile of an empty set");
  FGC_CHECK(p >= 0 && p <= 100, "percentile outside [0, 100]");
  const double pos = p / 100.0 * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(lo), v.end());
  const double a = v[lo];
  double b = a;
  if (hi != lo) b = *std::min_element(v.begin() + static_cast<std::ptrdiff_t>(lo) + 1, v.end());
  return a + (pos - static_cast<double>(lo)) * (b - a);
}

std::vector<double> Autocorrelation(const std::vector<double>& x, std::size_t k_min,
                                    std::size_t k_max) {
  FGC_CHECK(k_max >= k_min, "k_max < k_min");
  std::vector<double> r(k_max - k_min + 1, 0.0);
  double e = 0;
  for (double xi : x) e += xi * xi;
  if (e <= 0) return r;
  const std::size_t n = x.size();
  for (std::size_t k = k_min; k <= k_max && k < n; ++k) {
    double s = 0;
    for (std::size_t i = 0; i + k < n; ++i) s += x[i] * x[i + k];
    r[k - k_min] = (s / static_cast<double>(n - k)) / (e / static_cast<double>(n));
  }
  return r;
}

namespace {
// The least-squares line of x over the sample index (as a double), DetrendLinear's.
Line IndexLine(const double* x, std::size_t n) {
  return FitLineOf([](std::size_t i) { return static_cast<double>(i); },
                   [x](std::size_t i) { return x[i]; }, n);
}
}  // namespace

std::vector<double> DetrendLinear(const std::vector<double>& x) {
  FGC_CHECK(x.size() >= 2, "a line needs at least 2 samples");
  const Line l = IndexLine(x.data(), x.size());
  std::vector<double> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = x[i] - l.At(static_cast<double>(i));
  return out;
}

std::vector<double> DetrendedAutocorrelation(const double* x, std::size_t n, std::size_t k_min,
                                             std::size_t k_max) {
  FGC_CHECK(k_max >= k_min, "k_max < k_min");
  FGC_CHECK(n >= 2, "a line needs at least 2 samples");
  const Line l = IndexLine(x, n);
  auto d = [x, &l](std::size_t i) { return x[i] - l.At(static_cast<double>(i)); };
  std::vector<double> r(k_max - k_min + 1, 0.0);
  double e = 0;
  for (std::size_t i = 0; i < n; ++i) e += d(i) * d(i);
  if (e <= 0) return r;
  // Four lags per sweep: four independent sums, each added up in Autocorrelation's order (so
  // the same numbers), in a quarter of the sweeps.
  std::size_t k = k_min;
  for (; k + 3 <= k_max && k + 3 < n; k += 4) {
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    std::size_t i = 0;
    for (; i + k + 3 < n; ++i) {
      const double di = d(i);
      s0 += di * d(i + k);
      s1 += di * d(i + k + 1);
      s2 += di * d(i + k + 2);
      s3 += di * d(i + k + 3);
    }
    // The tails: lag k + j ends 3 - j samples later than lag k + 3.
    for (std::size_t t = i; t + k + 2 < n; ++t) s2 += d(t) * d(t + k + 2);
    for (std::size_t t = i; t + k + 1 < n; ++t) s1 += d(t) * d(t + k + 1);
    for (std::size_t t = i; t + k < n; ++t) s0 += d(t) * d(t + k);
    const double sums[4] = {s0, s1, s2, s3};
    for (std::size_t j = 0; j < 4; ++j)
      r[k + j - k_min] = (sums[j] / static_cast<double>(n - k - j)) / (e / static_cast<double>(n));
  }
  for (; k <= k_max && k < n; ++k) {
    double s = 0;
    for (std::size_t i = 0; i + k < n; ++i) s += d(i) * d(i + k);
    r[k - k_min] = (s / static_cast<double>(n - k)) / (e / static_cast<double>(n));
  }
  return r;
}

double Mean(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double StdDev(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  const double m = Mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size()));
}

}  // namespace fgc::analysis
