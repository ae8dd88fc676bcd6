#include "fgc/vision/scale.h"

#include <cmath>
#include <map>

#include "fgc/util/atomic_file.h"
#include "fgc/util/csv.h"

namespace fgc::vision {

util::Expected<PlanarScale> ScaleFromPoints(const cv::Point2d& a, const cv::Point2d& b,
                                            double length_mm) {
  if (!(length_mm > 0) || !std::isfinite(length_mm))
    return util::InvalidArgument("known length must be > 0 mm");
  const double px = cv::norm(b - a);
  if (!(px > 0)) return util::InvalidArgument("the two points coincide");
  PlanarScale s;
  s.length_px = px;
  s.length_mm = length_mm;
  s.mm_per_px = length_mm / px;
  s.samples = 1;
  s.method = "points";
  return s;
}

util::Expected<PlanarScale> ScaleFromTag(const std::vector<TagObservation>& rows, int tag_id,
                                         double tag_size_mm) {
  if (!(tag_size_mm > 0)) return util::InvalidArgument("tag size must be > 0 mm");
  double sum = 0, sum2 = 0;
  int n = 0;
  for (const auto& o : rows) {
    if (o.detection.id != tag_id) continue;
    for (int k = 0; k < 4; ++k) {
      const double e = cv::norm(o.detection.corners_px[static_cast<size_t>((k + 1) % 4)] -
                                o.detection.corners_px[static_cast<size_t>(k)]);
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  if (n == 0) return util::NotFound("tag " + std::to_string(tag_id) + " was not seen");
  PlanarScale s;
  s.length_px = sum / n;
  s.spread_px = std::sqrt(std::max(0.0, sum2 / n - s.length_px * s.length_px));
  s.length_mm = tag_size_mm;
  s.mm_per_px = tag_size_mm / s.length_px;
  s.samples = n;
  s.method = "tag";
  return s;
}

util::Status WritePlanarTracksCsv(const std::string& path, const std::vector<TagObservation>& rows,
                                  const PlanarScale& scale) {
  using util::FormatDouble;
  util::AtomicFileWriter w(path);
  w.stream() << "frame,time_s,tag_id,x_mm,y_mm,dx_mm,dy_mm\n";
  std::map<int, cv::Point2d> first;
  for (const auto& o : rows) {
    const cv::Point2d p = o.detection.centre_px * scale.mm_per_px;
    auto it = first.emplace(o.detection.id, p).first;
    w.stream() << o.frame << ',' << FormatDouble(o.time_s) << ',' << o.detection.id << ','
               << FormatDouble(p.x) << ',' << FormatDouble(p.y) << ','
               << FormatDouble(p.x - it->second.x) << ',' << FormatDouble(p.y - it->second.y)
               << '\n';
  }
  FGC_RETURN_IF_ERROR(w.Commit());
  return util::Status::Ok();
}

}  // namespace fgc::vision
