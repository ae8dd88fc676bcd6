#pragma once
// Small numeric helpers of the experiment analysis: uniform linear resampling,
// least-squares lines, percentiles, autocorrelation. Pure functions, no state.

#include <cstddef>
#include <vector>

namespace fgc::analysis {

// A uniform time grid t_i = t0_s + i * dt_s, i = 0..n-1.
struct UniformGrid {
  double t0_s = 0.0;
  double dt_s = 0.01;
  std::size_t n = 0;
  double Time(std::size_t i) const { return t0_s + static_cast<double>(i) * dt_s; }
};

// Grid from t.front() to t.back() (inclusive when it falls on the grid) with step dt_s.
// Precondition: t non-empty, strictly increasing, dt_s > 0.
UniformGrid MakeGrid(const std::vector<double>& t, double dt_s);

// Linear interpolation of (t, v) onto the grid; t strictly increasing, same size as v.
std::vector<double> ResampleLinear(const std::vector<double>& t, const std::vector<double>& v,
                                   const UniformGrid& grid);

// Linear interpolation of (t, v) at one time (clamped to the ends).
double InterpolateAt(const std::vector<double>& t, const std::vector<double>& v, double at);

// Least-squares line v ≈ intercept + slope * t (centred for conditioning).
struct Line {
  double slope = 0.0;
  double intercept = 0.0;  // value at t = 0
  double At(double t) const { return intercept + slope * t; }
};
// Precondition: at least 2 samples and not all t equal.
Line FitLine(const double* t, const double* v, std::size_t n);
// The same over values given by t(i) and v(i), i = 0..n-1 (no arrays needed; the same
// arithmetic, so the same result as over arrays holding them).
template <typename T, typename V>
Line FitLineOf(T t, V v, std::size_t n);
Line FitLine(const std::vector<double>& t, const std::vector<double>& v);

// Percentile with linear interpolation between order statistics (numpy's default
// "linear" method): p in [0, 100]. Precondition: v non-empty.
double Percentile(std::vector<double> v, double p);
// The same without a copy: reorders v (any order it is left in gives the same results).
double PercentileInPlace(std::vector<double>& v, double p);

// Unbiased, variance-normalised autocorrelation
//   r(k) = [sum_{i<n-k} x_i x_{i+k} / (n-k)] / [sum_i x_i^2 / n],  k = k_min..k_max
// (x is used as given; detrend it first). Unbiased because the biased estimator's
// (n-k)/n taper pulls the peak of a short record towards shorter lags (0.05 s for a
// sinusoid of 8 s over 3.5 cycles). Returns k_max-k_min+1 values; lags >= n give 0.
std::vector<double> Autocorrelation(const std::vector<double>& x, std::size_t k_min,
                                    std::size_t k_max);

// x minus its least-squares line over the sample index.
std::vector<double> DetrendLinear(const std::vector<double>& x);

// Autocorrelation(DetrendLinear(x)) of x[0..n) without either copy: the detrended values are
// recomputed where they are used (the same expression, so the same numbers).
std::vector<double> DetrendedAutocorrelation(const double* x, std::size_t n, std::size_t k_min,
                                             std::size_t k_max);

double Mean(const std::vector<double>& v);
double StdDev(const std::vector<double>& v);  // population (divide by n)

template <typename T, typename V>
Line FitLineOf(T t, V v, std::size_t n) {
  double mt = 0, mv = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mt += t(i);
    mv += v(i);
  }
  mt /= static_cast<double>(n);
  mv /= static_cast<double>(n);
  double stt = 0, stv = 0;
  for (std::size_t i = 0; i < n; ++i) {
    stt += (t(i) - mt) * (t(i) - mt);
    stv += (t(i) - mt) * (v(i) - mv);
  }
  Line l;
  l.slope = stv / stt;
  l.intercept = mv - l.slope * mt;
  return l;
}

}  // namespace fgc::analysis
