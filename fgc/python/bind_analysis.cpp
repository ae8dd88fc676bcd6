// The fgc/analysis module: IMU-log and track readers, attitude / displacement / phase-fold
// analyses and the trial manifest, as dicts of numpy arrays (SI: s, m, rad).
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "fgc/analysis/attitude.h"
#include "fgc/analysis/displacement.h"
#include "fgc/analysis/imu_log.h"
#include "fgc/analysis/phase_attitude.h"
#include "fgc/analysis/track.h"
#include "fgc/analysis/trials.h"
#include "fgc/python/common.h"

namespace fgc::python {
namespace {

namespace an = fgc::analysis;

py::array_t<double> Array(const std::vector<double>& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

// Three per-axis series -> (N, 3).
py::array_t<double> Columns(const std::array<std::vector<double>, 3>& axes) {
  const py::ssize_t n = static_cast<py::ssize_t>(axes[0].size());
  py::array_t<double> out({n, py::ssize_t{3}});
  auto a = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) a(i, k) = axes[k][i];
  return out;
}

py::dict ImuLogDict(const an::ImuLog& log) {
  py::dict d;
  d["source"] = log.source;
  d["layout"] = an::ToString(log.layout);
  d["time_s"] = Array(log.time_s);
  d["angle_rad"] = Columns(log.angle_rad);
  d["gyro_rad_s"] = Columns(log.gyro_rad_s);
  d["gyro_from_angles"] = log.gyro_from_angles;
  d["dropped_samples"] = log.dropped_samples;
  d["midnight_wraps"] = log.midnight_wraps;
  return d;
}

py::dict AxesDict(const std::array<an::AxisStats, 3>& axes) {
  py::dict d;
  for (int ax = 0; ax < 3; ++ax) {
    py::dict a;
    a["mean_max_rad"] = axes[ax].mean_max_rad;
    a["mean_min_rad"] = axes[ax].mean_min_rad;
    a["mean_p2p_rad"] = axes[ax].mean_p2p_rad();
    d[an::AxisName(ax)] = a;
  }
  return d;
}

py::dict AttitudeDict(const an::AttitudeSummary& s, const an::ImuLogInfo& info) {
  py::dict d;
  d["source"] = s.source;
  d["onset_s"] = s.onset_s;
  d["end_s"] = s.end_s;
  d["end_reason"] = an::ToString(s.end_reason);
  d["period_s"] = s.period_s;
  d["period_detected"] = s.period_detected;
  d["acf_peak"] = s.acf_peak;
  d["cycles"] = s.cycles;
  d["rest_rad"] = s.rest_rad;
  d["yaw_drift_rad_s"] = s.yaw_line.slope;
  d["axes"] = AxesDict(s.axes);
  d["warnings"] = s.warnings;
  const py::ssize_t c = static_cast<py::ssize_t>(s.cycle.size());
  py::array_t<double> start(c), end(c), max({c, py::ssize_t{3}}), min({c, py::ssize_t{3}});
  for (py::ssize_t i = 0; i < c; ++i) {
    start.mutable_at(i) = s.cycle[i].start_s;
    end.mutable_at(i) = s.cycle[i].end_s;
    for (int k = 0; k < 3; ++k) {
      max.mutable_at(i, k) = s.cycle[i].max_rad[k];
      min.mutable_at(i, k) = s.cycle[i].min_rad[k];
    }
  }
  d["cycle_start_s"] = start;
  d["cycle_end_s"] = end;
  d["cycle_max_rad"] = max;
  d["cycle_min_rad"] = min;
  std::vector<double> t(s.grid.n);
  std::vector<int> cycle(s.grid.n);
  for (std::size_t i = 0; i < s.grid.n; ++i) {
    t[i] = s.grid.Time(i);
    cycle[i] = s.CycleOf(i);
  }
  d["time_s"] = Array(t);
  d["zeroed_rad"] = Columns(s.zeroed_rad);
  d["gyro_norm_rad_s"] = Array(s.gyro_norm_rad_s);
  d["cycle"] = py::array_t<int>(static_cast<py::ssize_t>(cycle.size()), cycle.data());
  d["log"] = JsonToPy(an::ImuLogInfoJson(info));
  return d;
}

py::dict TrackDict(const an::Track& t) {
  py::dict d;
  d["source"] = t.source;
  d["format"] = an::ToString(t.format);
  d["metric_from_file"] = t.metric_from_file;
  d["tag_id"] = t.tag_id;
  d["first_frame"] = t.first_frame;
  d["time_s"] = Array(t.time_s);
  d["x_m"] = Array(t.x_m);
  d["y_up_m"] = Array(t.y_up_m);
  return d;
}

py::dict DisplacementDict(const an::DisplacementSummary& s, const an::Track& meta,
                          std::size_t frames, double period_s) {
  py::dict d;
  d["source"] = s.source;
  d["format"] = an::ToString(meta.format);
  d["metric_from_file"] = meta.metric_from_file;
  d["tag_id"] = meta.tag_id;
  d["frames"] = frames;
  d["run_start_frame"] = s.run_start_frame;
  d["valid_frames"] = s.valid_frames;
  d["cycles"] = s.cycles;
  d["speed_m_s"] = s.speed_m_s;
  d["direction"] = s.direction;
  d["vertical_spread_m"] = s.vertical_spread_m;
  d["vertical_p2p_m"] = s.vertical_p2p_m;
  d["vertical_line"] = py::make_tuple(s.vertical_line.slope, s.vertical_line.intercept);
  d["warnings"] = s.warnings;
  const std::size_t n = s.time_s.size();
  std::vector<double> fwd(n), vert(n);
  std::vector<int> cycle(n);
  for (std::size_t i = 0; i < n; ++i) {
    fwd[i] = s.Forward(i);
    vert[i] = s.VerticalDetrended(i);
    cycle[i] = s.CycleOf(i, period_s);
  }
  d["time_s"] = Array(s.time_s);
  d["x_m"] = Array(s.x_m);
  d["y_up_m"] = Array(s.y_up_m);
  d["forward_m"] = Array(fwd);
  d["vertical_detrended_m"] = Array(vert);
  d["cycle"] = py::array_t<int>(static_cast<py::ssize_t>(n), cycle.data());
  return d;
}

}  // namespace

void BindAnalysis(py::module_& m) {
  m.def(
      "read_imu_log",
      [](const std::string& path) {
        util::Expected<an::ImuLog> log = [&] {
          py::gil_scoped_release free;
          return an::ReadImuLog(path);
        }();
        return ImuLogDict(Value(std::move(log)));
      },
      py::arg("path"),
      "Reads a WitMotion (Chinese / English header) or plain-angles IMU CSV: dict with "
      "time_s (N,), angle_rad (N, 3; roll, pitch, yaw unwrapped), gyro_rad_s (N, 3), layout, "
      "gyro_from_angles, dropped_samples, midnight_wraps.");

  OptionsClass<an::AttitudeOptions>(m, "AttitudeOptions", "IMU attitude analysis settings.")
      .def_readwrite("sample_rate_hz", &an::AttitudeOptions::sample_rate_hz,
                     "resampling rate (Hz, default 100)")
      .def_readwrite("gyro_threshold_rad_s", &an::AttitudeOptions::gyro_threshold_rad_s,
                     "onset/end |gyro| threshold (rad/s, default 10 deg/s)")
      .def_readwrite("attitude_limit_rad", &an::AttitudeOptions::attitude_limit_rad,
                     "end at |roll| or |pitch| above (rad, default 12 deg)")
      .def_readwrite("period_s", &an::AttitudeOptions::period_s,
                     "gait period (s); 0 = detect by autocorrelation (default)")
      .def_readwrite("period_min_s", &an::AttitudeOptions::period_min_s, "default 6 s")
      .def_readwrite("period_max_s", &an::AttitudeOptions::period_max_s, "default 10 s")
      .def_readwrite("rest_exclude_s", &an::AttitudeOptions::rest_exclude_s, "default 0.5 s")
      .def_readwrite("zero_rest", &an::AttitudeOptions::zero_rest,
                     "subtract the rest attitude (default True)");
  m.def(
      "analyse_attitude",
      [](const std::string& path, const an::AttitudeOptions& options) {
        CheckOptions(options);
        an::ImuLogInfo info;
        util::Expected<an::AttitudeSummary> s = [&] {
          py::gil_scoped_release free;
          return an::AnalyseAttitudeFile(path, options, &info);
        }();
        return AttitudeDict(Value(std::move(s)), info);
      },
      py::arg("path"), py::arg("options") = an::AttitudeOptions{},
      "`fgc analyse attitude` of one IMU log: onset_s, end_s, end_reason, period_s, cycles, "
      "rest_rad, yaw_drift_rad_s, axes {roll, pitch, yaw: mean_max_rad, mean_min_rad, "
      "mean_p2p_rad}, per-cycle arrays cycle_start_s, cycle_end_s, cycle_max_rad / "
      "cycle_min_rad (C, 3), the resampled series time_s, zeroed_rad (N, 3), gyro_norm_rad_s, "
      "cycle (index or -1), warnings, log.");

  OptionsClass<an::PhaseFoldOptions>(m, "PhaseFoldOptions", "Phase-fold settings.")
      .def_readwrite("bins", &an::PhaseFoldOptions::bins, "bins over the cycle (>= 4, default 64)")
      .def_readwrite("sigma_floor_rad", &an::PhaseFoldOptions::sigma_floor_rad,
                     "added in quadrature to every bin sigma (rad, default 0.02 deg)")
      .def_readwrite("prior_dof", &an::PhaseFoldOptions::prior_dof, "default 2");
  m.def(
      "fold_attitude",
      [](const std::string& path, const an::AttitudeOptions& options,
         const an::PhaseFoldOptions& fold) {
        CheckOptions(options);
        CheckOptions(fold);
        util::Expected<an::PhaseAttitude> f = [&]() -> util::Expected<an::PhaseAttitude> {
          py::gil_scoped_release free;
          FGC_ASSIGN_OR_RETURN(const an::AttitudeSummary s, an::AnalyseAttitudeFile(path, options));
          return an::FoldAttitude(s, fold);
        }();
        return JsonToPy(an::PhaseAttitudeJson(Value(std::move(f))));
      },
      py::arg("path"), py::arg("options") = an::AttitudeOptions{},
      py::arg("fold") = an::PhaseFoldOptions{},
      "Attitude folded over the gait phase (docs/analysis.md), as its JSON dict.");

  OptionsClass<an::TrackReadOptions>(m, "TrackReadOptions", "Track reader settings.")
      .def_readwrite("fps", &an::TrackReadOptions::fps,
                     "frame rate (frames/s) for DLTdv xypts files (no time column)")
      .def_readwrite("m_per_px", &an::TrackReadOptions::m_per_px,
                     "image scale (m/px, default 0.490 / 1733)")
      .def_readwrite("tag_id", &an::TrackReadOptions::tag_id, "fgc track files: tag (-1 = only)")
      .def_readwrite("point", &an::TrackReadOptions::point, "xypts: point number (default 1)")
      .def_readwrite("prefer_metric", &an::TrackReadOptions::prefer_metric,
                     "use tx_mm/ty_mm when the file has them (default True)");
  m.def(
      "read_track",
      [](const std::string& path, const an::TrackReadOptions& options) {
        CheckOptions(options);
        util::Expected<an::Track> t = [&] {
          py::gil_scoped_release free;
          return an::ReadTrack(path, options);
        }();
        return TrackDict(Value(std::move(t)));
      },
      py::arg("path"), py::arg("options") = an::TrackReadOptions{},
      "Reads a DLTdv xypts CSV or an `fgc track` CSV: time_s, x_m (image right), y_up_m (up), "
      "m; NaN where not digitized.");

  OptionsClass<an::DisplacementOptions>(m, "DisplacementOptions", "Track displacement settings.")
      .def_readwrite("period_s", &an::DisplacementOptions::period_s,
                     "gait period (s, default 8.04)")
      .def_readwrite("spread_low_percent", &an::DisplacementOptions::spread_low_percent, "5 %")
      .def_readwrite("spread_high_percent", &an::DisplacementOptions::spread_high_percent, "95 %");
  m.def(
      "analyse_track",
      [](const std::string& path, const an::TrackReadOptions& read,
         const an::DisplacementOptions& options) {
        CheckOptions(read);
        CheckOptions(options);
        an::Track meta;
        std::size_t frames = 0;
        util::Expected<an::DisplacementSummary> s =
            [&]() -> util::Expected<an::DisplacementSummary> {
          py::gil_scoped_release free;
          FGC_ASSIGN_OR_RETURN(an::Track t, an::ReadTrack(path, read));
          meta.format = t.format;
          meta.metric_from_file = t.metric_from_file;
          meta.tag_id = t.tag_id;
          frames = t.size();
          return an::AnalyseDisplacement(std::move(t), options);
        }();
        return DisplacementDict(Value(std::move(s)), meta, frames, options.period_s);
      },
      py::arg("path"), py::arg("read") = an::TrackReadOptions{},
      py::arg("options") = an::DisplacementOptions{},
      "`fgc analyse track` of one track: speed_m_s, direction, vertical_spread_m, "
      "vertical_p2p_m, cycles, valid_frames, run_start_frame, frames, warnings, and the run's "
      "series time_s, x_m, y_up_m, forward_m, vertical_detrended_m, cycle.");

  m.def(
      "summarise_trials",
      [](const std::string& path) {
        const an::TrialManifest man = Value(an::ReadTrialManifest(path));
        const an::TrialSummary s = an::SummariseTrials(man);
        py::dict d;
        py::list conds;
        for (const an::ConditionRate& c : s.conditions) {
          py::dict cd;
          cd["name"] = c.name;
          cd["label"] = c.label;
          cd["successes"] = c.successes;
          cd["trials"] = c.trials;
          cd["rate"] = c.rate;
          cd["wilson_low"] = c.wilson_low;
          cd["wilson_high"] = c.wilson_high;
          conds.append(cd);
        }
        d["conditions"] = conds;
        d["fisher_p"] = s.fisher_p;
        d["description"] = man.description;
        return d;
      },
      py::arg("path"),
      "Success rates (95 % Wilson intervals) and Fisher's exact p of a trials manifest.");
}

}  // namespace fgc::python
