#include "fgc/analysis/phase_attitude.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "fgc/util/csv.h"
#include "fgc/util/options_check.h"
#include "fgc/util/units.h"

namespace fgc::analysis {

util::Status PhaseFoldOptions::Validate() const {
  return util::OptionsCheck()
      .IntInRange("bins", bins, 4, 100000)
      .NonNegative("sigma_floor_rad", sigma_floor_rad, "rad")
      .NonNegative("prior_dof", prior_dof);
}

std::string PhaseAttitude::BriefReport() const {
  std::ostringstream os;
  os.precision(3);
  os << source << ": " << cycles << " cycles of " << period_s << " s folded into " << bins.size()
     << " bins of " << bin_width_s() << " s; cycle-to-cycle sem roll "
     << pooled_sem_rad[kRoll] / util::kRadPerDeg << " pitch "
     << pooled_sem_rad[kPitch] / util::kRadPerDeg << " deg";
  return os.str();
}

util::Expected<PhaseAttitude> FoldAttitude(const AttitudeSummary& s, const PhaseFoldOptions& o) {
  FGC_RETURN_IF_ERROR(o.Validate());
  if (s.cycles < 1 || !(s.period_s > 0))
    return util::InvalidArgument(s.source + ": no analysed cycle to fold");
  PhaseAttitude f;
  f.source = s.source;
  f.period_s = s.period_s;
  f.onset_s = s.onset_s;
  f.cycles = s.cycles;
  f.cycles_centre_s = s.onset_s + 0.5 * s.cycles * s.period_s;
  f.yaw_drift_rad_s = s.yaw_line.slope;
  const int B = o.bins, C = s.cycles;
  const double w = s.period_s / B;
  // Per (cycle, bin): sums for the per-cycle means; per bin: sums over all samples.
  std::vector<std::array<double, 3>> csum(static_cast<std::size_t>(B) * C, {0, 0, 0});
  std::vector<int> ccount(static_cast<std::size_t>(B) * C, 0);
  std::vector<double> cfirst(static_cast<std::size_t>(B) * C, 0.0), clast(cfirst);
  std::vector<std::array<double, 3>> sum(B, {0, 0, 0}), sum2(B, {0, 0, 0});
  std::vector<int> count(B, 0);
  std::vector<double> tsum(B, 0.0);
  for (std::size_t i = 0; i < s.grid.n; ++i) {
    const int c = s.CycleOf(i);
    if (c < 0) continue;
    const double t = s.grid.Time(i);
    const double phi = t - (s.onset_s + c * s.period_s);
    const int b = std::clamp(static_cast<int>(std::floor(phi / w)), 0, B - 1);
    const std::size_t k = static_cast<std::size_t>(c) * B + b;
    for (int a = 0; a < 3; ++a) {
      const double v = s.zeroed_rad[a][i];
      csum[k][a] += v;
      sum[b][a] += v;
      sum2[b][a] += v * v;
    }
    if (ccount[k] == 0) cfirst[k] = phi;
    clast[k] = phi;
    ++ccount[k];
    ++count[b];
    tsum[b] += t - f.cycles_centre_s;
  }
  f.bins.resize(B);
  std::array<double, 3> pooled_var{0, 0, 0};
  for (int b = 0; b < B; ++b) {
    PhaseBin& pb = f.bins[b];
    pb.start_s = b * w;
    pb.end_s = (b + 1) * w;
    pb.samples = count[b];
    if (count[b] == 0)
      return util::InvalidArgument(
          s.source + ": phase bin " + std::to_string(b) + " [" + util::FormatDouble(pb.start_s, 4) +
          ", " + util::FormatDouble(pb.end_s, 4) +
          ") s holds no sample; expected fewer bins than " + "samples per cycle (" +
          std::to_string(B) + " bins of " + util::FormatDouble(w, 4) + " s at " +
          util::FormatDouble(s.grid.dt_s, 4) + " s sampling)");
    pb.mean_time_s = tsum[b] / count[b];
    for (int a = 0; a < 3; ++a) {
      const double m = sum[b][a] / count[b];
      pb.mean_rad[a] = m;
      pb.spread_rad[a] = std::sqrt(std::max(0.0, sum2[b][a] / count[b] - m * m));
    }
    std::vector<std::array<double, 3>> means;
    double ws = 0, we = 0;
    for (int c = 0; c < C; ++c) {
      const std::size_t k = static_cast<std::size_t>(c) * B + b;
      if (ccount[k] == 0) continue;
      means.push_back({csum[k][0] / ccount[k], csum[k][1] / ccount[k], csum[k][2] / ccount[k]});
      ws += cfirst[k] - 0.5 * s.grid.dt_s;
      we += clast[k] + 0.5 * s.grid.dt_s;
    }
    pb.window_start_s = ws / means.size();
    pb.window_end_s = we / means.size();
    pb.cycles = static_cast<int>(means.size());
    for (int a = 0; a < 3; ++a) {
      if (pb.cycles < 2) {
        pb.sem_rad[a] = std::nan("");
        continue;
      }
      double mm = 0;
      for (const auto& m : means) mm += m[a];
      mm /= pb.cycles;
      double v = 0;
      for (const auto& m : means) v += (m[a] - mm) * (m[a] - mm);
      v /= (pb.cycles - 1);
      pb.sem_rad[a] = std::sqrt(v / pb.cycles);
      pooled_var[a] += pb.sem_rad[a] * pb.sem_rad[a];
    }
  }
  int multi = 0;
  for (const PhaseBin& pb : f.bins) multi += pb.cycles >= 2 ? 1 : 0;
  for (int a = 0; a < 3; ++a)
    f.pooled_sem_rad[a] = multi ? std::sqrt(pooled_var[a] / multi) : std::nan("");
  const double floor2 = o.sigma_floor_rad * o.sigma_floor_rad;
  bool one_cycle = false;
  for (PhaseBin& pb : f.bins)
    for (int a = 0; a < 3; ++a) {
      if (pb.cycles >= 2 && multi > 0) {
        const double k = pb.cycles - 1.0;
        const double pooled2 = f.pooled_sem_rad[a] * f.pooled_sem_rad[a];
        const double var =
            (k * pb.sem_rad[a] * pb.sem_rad[a] + o.prior_dof * pooled2) / (k + o.prior_dof);
        pb.sigma_rad[a] = std::sqrt(var + floor2);
      } else {
        one_cycle = true;
        pb.sigma_rad[a] = std::sqrt(pb.spread_rad[a] * pb.spread_rad[a] / pb.samples + floor2);
      }
    }
  if (one_cycle)
    f.warnings.push_back(
        "bins seen in only one cycle: their sigma is the within-bin spread / sqrt(samples), "
        "which ignores cycle-to-cycle variation (intervals too narrow); log more cycles");
  return f;
}

std::string PhaseAttitudeCsv(const std::vector<std::string>& names,
                             const std::vector<const PhaseAttitude*>& folds) {
  FGC_CHECK(names.size() == folds.size(), "PhaseAttitudeCsv: names and folds differ in size");
  std::ostringstream os;
  os << "file,bin,phase_start_s,phase_end_s,phase_centre_s,samples,cycles";
  for (int a = 0; a < 3; ++a)
    for (const char* q : {"mean", "spread", "sem", "sigma"})
      os << "," << AxisName(a) << "_" << q << "_deg";
  os << ",mean_time_s\n";
  auto deg = [](double v) {
    return std::isfinite(v) ? util::FormatDouble(v / util::kRadPerDeg, 8) : std::string("nan");
  };
  for (std::size_t k = 0; k < folds.size(); ++k)
    for (std::size_t b = 0; b < folds[k]->bins.size(); ++b) {
      const PhaseBin& pb = folds[k]->bins[b];
      os << util::CsvField(names[k]) << "," << b << "," << util::FormatDouble(pb.start_s, 10) << ","
         << util::FormatDouble(pb.end_s, 10) << "," << util::FormatDouble(pb.centre_s(), 10) << ","
         << pb.samples << "," << pb.cycles;
      for (int a = 0; a < 3; ++a)
        os << "," << deg(pb.mean_rad[a]) << "," << deg(pb.spread_rad[a]) << ","
           << deg(pb.sem_rad[a]) << "," << deg(pb.sigma_rad[a]);
      os << "," << util::FormatDouble(pb.mean_time_s, 10) << "\n";
    }
  return os.str();
}

nlohmann::json PhaseAttitudeJson(const PhaseAttitude& f) {
  auto num = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  auto deg3 = [&](const std::array<double, 3>& v) {
    return nlohmann::json::array(
        {num(v[0] / util::kRadPerDeg), num(v[1] / util::kRadPerDeg), num(v[2] / util::kRadPerDeg)});
  };
  nlohmann::json bins = nlohmann::json::array();
  for (const PhaseBin& pb : f.bins)
    bins.push_back({{"phase_centre_s", pb.centre_s()},
                    {"samples", pb.samples},
                    {"cycles", pb.cycles},
                    {"mean_deg", deg3(pb.mean_rad)},
                    {"spread_deg", deg3(pb.spread_rad)},
                    {"sem_deg", deg3(pb.sem_rad)},
                    {"sigma_deg", deg3(pb.sigma_rad)}});
  return {{"period_s", f.period_s},
          {"onset_s", f.onset_s},
          {"cycles", f.cycles},
          {"bin_width_s", f.bin_width_s()},
          {"yaw_drift_deg_per_min", f.yaw_drift_rad_s / util::kRadPerDeg * 60.0},
          {"pooled_sem_deg",
           {{"roll", num(f.pooled_sem_rad[0] / util::kRadPerDeg)},
            {"pitch", num(f.pooled_sem_rad[1] / util::kRadPerDeg)},
            {"yaw", num(f.pooled_sem_rad[2] / util::kRadPerDeg)}}},
          {"warnings", f.warnings},
          {"bins", bins}};
}

}  // namespace fgc::analysis
