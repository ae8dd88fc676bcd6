// The vision module: AprilTag tracking of a video (`fgc track`) to a structured numpy array.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "fgc/python/common.h"
#include "fgc/util/csv.h"
#include "fgc/vision/apriltag_tracker.h"
#include "fgc/vision/camera.h"
#include "fgc/vision/pose.h"
#include "fgc/vision/video_source.h"

namespace fgc::python {
namespace {

// One row of the tracks array: the `fgc track` CSV columns in SI units (poses in m, rad).
struct TrackRow {
  std::int64_t frame;
  double time_s;
  std::int32_t tag_id;
  double cx_px, cy_px;
  double c0x_px, c0y_px, c1x_px, c1y_px, c2x_px, c2y_px, c3x_px, c3y_px;
  double margin;
  std::int32_t hamming;
  bool has_pose;
  double tx_m, ty_m, tz_m;        // camera_T_tag translation (NaN without a pose)
  double rx_rad, ry_rad, rz_rad;  // its rotation vector (Rodrigues)
  double reproj_px;
};

py::array_t<TrackRow> Rows(const std::vector<vision::TagObservation>& obs) {
  py::array_t<TrackRow> out(static_cast<py::ssize_t>(obs.size()));
  auto a = out.mutable_unchecked<1>();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const vision::TagObservation& o = obs[i];
    const vision::TagDetection& d = o.detection;
    TrackRow& r = a(static_cast<py::ssize_t>(i));
    r.frame = o.frame;
    r.time_s = o.time_s;
    r.tag_id = d.id;
    r.cx_px = d.centre_px.x;
    r.cy_px = d.centre_px.y;
    double* c = &r.c0x_px;
    for (int k = 0; k < 4; ++k) {
      c[2 * k] = d.corners_px[k].x;
      c[2 * k + 1] = d.corners_px[k].y;
    }
    r.margin = d.margin;
    r.hamming = d.hamming;
    r.has_pose = o.has_pose;
    r.tx_m = r.ty_m = r.tz_m = r.rx_rad = r.ry_rad = r.rz_rad = r.reproj_px = nan;
    if (o.has_pose) {
      cv::Vec3d rv, tv;
      vision::PoseToRvecTvec(o.camera_T_tag, &rv, &tv);
      r.tx_m = tv[0];
      r.ty_m = tv[1];
      r.tz_m = tv[2];
      r.rx_rad = rv[0];
      r.ry_rad = rv[1];
      r.rz_rad = rv[2];
      r.reproj_px = o.reproj_px;
    }
  }
  return out;
}

py::array_t<TrackRow> Track(const std::string& video, double tag_size_m, const py::object& camera,
                            const std::string& family, const std::vector<int>& ids, double fps,
                            std::int64_t first_frame, std::int64_t last_frame, bool roi,
                            bool subpixel, bool refine_edges, double decimate, int threads) {
  vision::TagTrackerOptions opt;
  opt.detector.family = family;
  if (!vision::IsSupportedTagFamily(family))
    throw util::Error("family: unknown tag family '" + family + "'");
  opt.tag_size_m = tag_size_m;
  opt.only_ids = ids;
  opt.roi_redetect = roi;
  opt.detector.subpixel_refine = subpixel;
  opt.detector.refine_edges = refine_edges;
  opt.detector.quad_decimate = decimate;
  opt.detector.threads = threads;
  if (!camera.is_none()) opt.camera = Value(vision::LoadCamera(py::str(camera)));
  if (opt.camera && !(tag_size_m > 0))
    throw py::value_error("tag_size_m: needed with camera (poses need the tag size)");
  CheckOptions(opt);
  vision::VideoSourceOptions so;
  so.fps = fps;
  so.first_frame = first_frame;
  so.last_frame = last_frame;
  so.grey = true;
  CheckOptions(so);
  std::vector<vision::TagObservation> rows;
  util::Expected<vision::TrackSummary> sum = [&]() -> util::Expected<vision::TrackSummary> {
    py::gil_scoped_release free;
    FGC_ASSIGN_OR_RETURN(vision::VideoSource src, vision::VideoSource::Open(video, so));
    return vision::TrackVideo(&src, opt, &rows, /*progress=*/false);
  }();
  const vision::TrackSummary s = Value(std::move(sum));
  if (rows.empty())  // as `fgc track` (cli/cmd_vision.cpp TrackAtLeastOneTag)
    throw util::Error(video + ": no " + family + " tags detected in any of the " +
                      std::to_string(s.stats.frames) + " frames" +
                      (ids.empty() ? "" : " (ids given)") +
                      "; expected at least one (check --family, focus and lighting)");
  return Rows(rows);
}

}  // namespace

void BindVision(py::module_& m) {
  PYBIND11_NUMPY_DTYPE(TrackRow, frame, time_s, tag_id, cx_px, cy_px, c0x_px, c0y_px, c1x_px,
                       c1y_px, c2x_px, c2y_px, c3x_px, c3y_px, margin, hamming, has_pose, tx_m,
                       ty_m, tz_m, rx_rad, ry_rad, rz_rad, reproj_px);
  m.def("track", &Track, py::arg("video"), py::arg("tag_size_m") = 0.0,
        py::arg("camera") = py::none(), py::arg("family") = "tag36h11",
        py::arg("ids") = std::vector<int>{}, py::arg("fps") = 0.0, py::arg("first_frame") = 0,
        py::arg("last_frame") = -1, py::arg("roi") = true, py::arg("subpixel") = true,
        py::arg("refine_edges") = true, py::arg("decimate") = 2.0, py::arg("threads") = 1,
        "`fgc track`: AprilTag observations of a video (or image folder) as a structured array, "
        "one row per frame and tag: frame, time_s, tag_id, cx_px, cy_px, c0x_px..c3y_px "
        "(corners, OpenCV pixels), margin, hamming, has_pose and, with a camera file and "
        "tag_size_m (tag edge, m), the pose camera_T_tag as tx_m, ty_m, tz_m (m) and "
        "rx_rad, ry_rad, rz_rad (rotation vector), reproj_px (NaN without a pose). fps: 0 = "
        "from the video. fgc.Error when no tag is seen.");
}

}  // namespace fgc::python
