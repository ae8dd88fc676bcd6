#include "fgc/vision/synth.h"

#include "fgc/vision/calibration.h"
#include "fgc/vision/video_source.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>
#include <sstream>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "fgc/util/atomic_file.h"
#include "fgc/util/csv.h"
#include "fgc/util/input_file.h"
#include "fgc/util/options_check.h"
#include "fgc/util/progress.h"
#include "fgc/util/units.h"
#include "fgc/util/yaml_reader.h"
#include "fgc/vision/apriltag_detector.h"
#include "fgc/vision/media_io.h"
#include "fgc/vision/pose.h"

namespace fgc::vision {
namespace fs = std::filesystem;

util::Status SynthRenderOptions::Validate() const {
  return util::OptionsCheck()
      .IntInRange("supersample", supersample, 1, 16)
      .NonNegative("noise_sigma", noise_sigma, "grey levels")
      .NonNegative("blur_sigma_px", blur_sigma_px, "px")
      .InRange("black_level", black_level, 0.0, 255.0, "grey levels")
      .InRange("white_level", white_level, 0.0, 255.0, "grey levels")
      .InRange("background_level", background_level, 0.0, 255.0, "grey levels")
      .IntInRange("white_border_cells", white_border_cells, 1, 100);
}

util::Status SynthVideoOptions::Validate() const {
  return util::OptionsCheck()
      .Nested("render", render.Validate())
      .That(codec.empty() || codec.size() == 4, "codec", "a FourCC of 4 characters or \"\"",
            "'" + codec + "'");
}

Eigen::Vector3d TagCorner(int k, double s) {
  static const double kSign[4][2] = {{-1, 1}, {1, 1}, {1, -1}, {-1, -1}};
  return {0.5 * s * kSign[k][0], 0.5 * s * kSign[k][1], 0.0};
}

TagRenderer::TagRenderer(const CameraModel& camera, const std::string& family,
                         const SynthRenderOptions& options)
    : camera_(camera), family_(family), options_(options) {
  // Callers validate first (WriteSynthVideo returns these errors); here they are programmer errors.
  const util::Status camera_ok = camera.Validate("synth camera"), options_ok = options.Validate();
  FGC_CHECK(camera_ok.ok(), camera_ok.message());
  FGC_CHECK(options_ok.ok(), options_ok.message());
  FGC_CHECK(IsSupportedTagFamily(family), "unknown tag family " + family);
  AprilTagBitmap(family, 0, &black_cells_);
  if (camera.has_distortion()) {
    // Normalised coordinates of every pixel centre (plus a 2 px margin);
    // subsamples interpolate bilinearly (the map is smooth, error ~1e-6 px).
    const int w = camera.width + 4, h = camera.height + 4;
    norm_map_.create(h, w, CV_64FC2);
    // Bands of rows in parallel: undistortPoints treats every point alone, so the map is
    // the same as from one call (it is most of fgc synth's start-up at 1080p).
    constexpr int kBandRows = 32;
    cv::parallel_for_(cv::Range(0, (h + kBandRows - 1) / kBandRows), [&](const cv::Range& bands) {
      for (int b = bands.start; b < bands.end; ++b) {
        const int va = b * kBandRows, vb = std::min(h, va + kBandRows);
        std::vector<cv::Point2d> px;
        px.reserve(static_cast<size_t>(w) * (vb - va));
        for (int v = va; v < vb; ++v)
          for (int u = 0; u < w; ++u) px.emplace_back(u - 2, v - 2);
        const std::vector<cv::Point2d> n = camera.Undistort(px);
        for (int v = va; v < vb; ++v) {
          cv::Vec2d* row = norm_map_.ptr<cv::Vec2d>(v);
          for (int u = 0; u < w; ++u) {
            const cv::Point2d& q = n[static_cast<size_t>(v - va) * w + u];
            row[u] = cv::Vec2d(q.x, q.y);
          }
        }
      }
    });
  }
}

namespace {

// Pattern-plane coordinates (bitmap columns, rows) of a normalised image point, and the
// homogeneous w (the point is on the camera's side of the plane's horizon iff w > 0).
struct PlanePoint {
  double col = 0, row = 0, w = 0;
};

}  // namespace

void TagRenderer::Draw(const PatternPlacement& p, bool reference, cv::Mat* canvas) const {
  const cv::Mat& bm = p.bitmap;
  const double half_w = 0.5 * bm.cols * p.cell_m, half_h = 0.5 * bm.rows * p.cell_m;
  const Eigen::Isometry3d& T = p.camera_T_pattern;
  std::vector<Eigen::Vector3d> outer;
  for (double sx : {-1.0, 1.0})
    for (double sy : {-1.0, 1.0}) {
      Eigen::Vector3d q = T * Eigen::Vector3d(sx * half_w, sy * half_h, 0);
      if (q.z() < 1e-6) return;  // (partly) behind the camera: not drawn
      outer.push_back(q);
    }
  std::vector<cv::Point2d> proj = camera_.Project(outer);
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  for (const auto& q : proj) {
    x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x), y1 = std::max(y1, q.y);
  }
  // Margin for edges bowed by distortion.
  const double m = 3 + 0.05 * std::max(x1 - x0, y1 - y0);
  const int u0 = std::max(0, static_cast<int>(std::floor(x0 - m)));
  const int v0 = std::max(0, static_cast<int>(std::floor(y0 - m)));
  const int u1 = std::min(camera_.width - 1, static_cast<int>(std::ceil(x1 + m)));
  const int v1 = std::min(camera_.height - 1, static_cast<int>(std::ceil(y1 + m)));
  if (u0 > u1 || v0 > v1) return;

  // Normalised image point -> pattern plane: inverse of [r1 r2 t].
  const Eigen::Matrix3d R = T.rotation();
  Eigen::Matrix3d M;
  M.col(0) = R.col(0);
  M.col(1) = R.col(1);
  M.col(2) = T.translation();
  const Eigen::Matrix3d Minv = M.inverse();
  // Sample positions: a rank-1 lattice of N = supersample^2 points (every
  // sample has its own x and its own y offset). A regular ss x ss grid would
  // quantise the coverage of near-axis-aligned edges to 1/ss of a pixel and
  // bias edge positions by up to 1/(2 ss) px; the lattice's 1/N steps do not.
  const int N = options_.supersample * options_.supersample;
  int gen = static_cast<int>(std::lround(N / 1.6180339887));
  while (gen > 1 && std::gcd(gen, N) != 1) ++gen;
  std::vector<cv::Point2d> off(static_cast<size_t>(N));
  for (int i = 0; i < N; ++i)
    off[static_cast<size_t>(i)] = {(i + 0.5) / N - 0.5,
                                   std::fmod((static_cast<double>(gen) * i + 0.5) / N, 1.0) - 0.5};
  const double n = N;
  const double inv_cell = 1.0 / p.cell_m;
  const double hc = 0.5 * bm.cols, hr = 0.5 * bm.rows;
  const bool distorted = !norm_map_.empty();
  const double black = options_.black_level, white = options_.white_level;

  // Normalised coordinates of image point (us, vs): the map (bilinear) or the pinhole.
  auto normalised = [&](double us, double vs, double* xn, double* yn) {
    if (distorted) {
      const double fx = us + 2, fy = vs + 2;
      const int ix = static_cast<int>(std::floor(fx)), iy = static_cast<int>(std::floor(fy));
      const double ax = fx - ix, ay = fy - iy;
      const cv::Vec2d* r0 = norm_map_.ptr<cv::Vec2d>(iy);
      const cv::Vec2d* r1 = norm_map_.ptr<cv::Vec2d>(iy + 1);
      const cv::Vec2d q = (1 - ay) * ((1 - ax) * r0[ix] + ax * r0[ix + 1]) +
                          ay * ((1 - ax) * r1[ix] + ax * r1[ix + 1]);
      *xn = q[0];
      *yn = q[1];
    } else {
      *xn = (us - camera_.cx) / camera_.fx;
      *yn = (vs - camera_.cy) / camera_.fy;
    }
  };
  // Every sample of pixel (u, v); returns the new value of the pixel (`current` if no
  // sample hits the pattern).
  auto sample_pixel = [&](int u, int v, float current) {
    double sum = 0;
    int hits = 0;
    for (const cv::Point2d& o : off) {
      double xn, yn;
      normalised(u + o.x, v + o.y, &xn, &yn);
      const double w = Minv(2, 0) * xn + Minv(2, 1) * yn + Minv(2, 2);
      if (w <= 0) continue;
      const double X = (Minv(0, 0) * xn + Minv(0, 1) * yn + Minv(0, 2)) / w;
      const double Y = (Minv(1, 0) * xn + Minv(1, 1) * yn + Minv(1, 2)) / w;
      const double cc = X * inv_cell + hc, rr = Y * inv_cell + hr;
      if (cc < 0 || rr < 0) continue;
      const int col = static_cast<int>(cc), r = static_cast<int>(rr);
      if (col >= bm.cols || r >= bm.rows) continue;
      ++hits;
      sum += bm.at<uint8_t>(r, col) ? white : black;
    }
    return hits ? static_cast<float>((sum + (n - hits) * current) / n) : current;
  };

  if (reference) {
    for (int v = v0; v <= v1; ++v) {
      float* row = canvas->ptr<float>(v);
      for (int u = u0; u <= u1; ++u) row[u] = sample_pixel(u, v, row[u]);
    }
    return;
  }

  // Fast path, same values: most pixels of a pattern see one bitmap cell colour with all
  // their samples (or miss it with all of them). Every sample of pixel (u, v) lies within
  // (u +- 0.5, v +- 0.5), so its normalised point is a convex combination of the
  // normalised points at the 3 x 3 integer positions u-1..u+1, v-1..v+1 (the bilinear
  // map's nodes; the pinhole is linear), and where w > 0 at all nine the plane map keeps
  // the samples inside the hull of the nine mapped points. A pixel whose hull box, widened
  // by kSlack_cells for rounding, lies in cells of one colour (or off the bitmap) gets the
  // value the sample loop would give: the same sum of N equal terms, in the same order.
  // Only the others (edge pixels) run the sample loop.
  constexpr double kSlack_cells = 1e-6;
  double sum_white = 0, sum_black = 0;
  for (int i = 0; i < N; ++i) sum_white += white, sum_black += black;
  const int gw = u1 - u0 + 3, gh = v1 - v0 + 3;  // nodes u0-1..u1+1, v0-1..v1+1
  std::vector<PlanePoint> grid(static_cast<size_t>(gw) * gh);
  double w_scale = 0;
  for (int k = 0; k < 3; ++k) w_scale = std::max(w_scale, std::abs(Minv(2, k)));
  const double w_min = 1e-3 * w_scale;  // well in front: no huge, ill-rounded coordinates
  for (int j = 0; j < gh; ++j)
    for (int i = 0; i < gw; ++i) {
      const int u = u0 - 1 + i, v = v0 - 1 + j;
      double xn, yn;
      if (distorted) {
        const cv::Vec2d& q = norm_map_.at<cv::Vec2d>(v + 2, u + 2);
        xn = q[0], yn = q[1];
      } else {
        normalised(u, v, &xn, &yn);
      }
      PlanePoint& g = grid[static_cast<size_t>(j) * gw + i];
      g.w = Minv(2, 0) * xn + Minv(2, 1) * yn + Minv(2, 2);
      if (g.w > w_min) {
        g.col = (Minv(0, 0) * xn + Minv(0, 1) * yn + Minv(0, 2)) / g.w * inv_cell + hc;
        g.row = (Minv(1, 0) * xn + Minv(1, 1) * yn + Minv(1, 2)) / g.w * inv_cell + hr;
      }
    }
  for (int v = v0; v <= v1; ++v) {
    float* row = canvas->ptr<float>(v);
    for (int u = u0; u <= u1; ++u) {
      bool front = true;
      double c_lo = 1e300, c_hi = -1e300, r_lo = 1e300, r_hi = -1e300;
      for (int j = 0; j < 3; ++j) {
        const PlanePoint* g = &grid[static_cast<size_t>(v - v0 + j) * gw + (u - u0)];
        for (int i = 0; i < 3; ++i) {
          front = front && g[i].w > w_min;
          c_lo = std::min(c_lo, g[i].col), c_hi = std::max(c_hi, g[i].col);
          r_lo = std::min(r_lo, g[i].row), r_hi = std::max(r_hi, g[i].row);
        }
      }
      if (front) {
        c_lo -= kSlack_cells, r_lo -= kSlack_cells, c_hi += kSlack_cells, r_hi += kSlack_cells;
        if (c_hi < 0 || r_hi < 0 || c_lo >= bm.cols || r_lo >= bm.rows) continue;  // all miss
        if (c_lo >= 0 && r_lo >= 0 && c_hi < bm.cols && r_hi < bm.rows) {
          const int ca = static_cast<int>(c_lo), cb = static_cast<int>(c_hi);
          const int ra = static_cast<int>(r_lo), rb = static_cast<int>(r_hi);
          const bool first_white = bm.at<uint8_t>(ra, ca) != 0;
          bool uniform = true;
          for (int r = ra; r <= rb && uniform; ++r)
            for (int c = ca; c <= cb && uniform; ++c)
              uniform = (bm.at<uint8_t>(r, c) != 0) == first_white;
          if (uniform) {  // all N samples hit one colour: hits = N
            row[u] =
                static_cast<float>(((first_white ? sum_white : sum_black) + (n - n) * row[u]) / n);
            continue;
          }
        }
      }
      row[u] = sample_pixel(u, v, row[u]);
    }
  }
}

cv::Mat TagRenderer::RenderIdeal(const std::vector<TagPlacement>& tags,
                                 const std::vector<PatternPlacement>& patterns) const {
  return RenderIdeal(tags, patterns, false);
}

cv::Mat TagRenderer::RenderIdeal(const std::vector<TagPlacement>& tags,
                                 const std::vector<PatternPlacement>& patterns,
                                 bool reference) const {
  cv::Mat canvas(camera_.height, camera_.width, CV_32F, cv::Scalar(options_.background_level));
  // Painter's order: farthest first, so nearer planes cover farther ones.
  std::vector<PatternPlacement> all = patterns;
  for (const TagPlacement& t : tags) {
    cv::Mat bm = AprilTagBitmap(family_, t.id);
    const int pad = options_.white_border_cells - 1;
    if (pad > 0)
      cv::copyMakeBorder(bm, bm, pad, pad, pad, pad, cv::BORDER_CONSTANT, cv::Scalar(255));
    PatternPlacement p;
    p.bitmap = bm;
    p.cell_m = t.size_m / black_cells_;
    p.camera_T_pattern = t.camera_T_tag;
    all.push_back(p);
  }
  std::sort(all.begin(), all.end(), [](const PatternPlacement& a, const PatternPlacement& b) {
    return a.camera_T_pattern.translation().z() > b.camera_T_pattern.translation().z();
  });
  for (const auto& p : all) Draw(p, reference, &canvas);
  return canvas;
}

cv::Mat TagRenderer::Finish(cv::Mat canvas, uint64_t frame_index) const {
  if (options_.blur_sigma_px > 0)
    cv::GaussianBlur(canvas, canvas, cv::Size(0, 0), options_.blur_sigma_px);
  if (options_.noise_sigma > 0) {
    cv::RNG rng(options_.seed * 1000003ULL + frame_index + 1);
    cv::Mat noise(canvas.size(), CV_32F);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, options_.noise_sigma);
    canvas += noise;
  }
  cv::Mat out;
  canvas.convertTo(out, CV_8U);  // rounds and saturates
  return out;
}

cv::Mat TagRenderer::Render(const std::vector<TagPlacement>& tags, uint64_t frame_index,
                            const std::vector<PatternPlacement>& patterns) const {
  return Finish(RenderIdeal(tags, patterns, false), frame_index);
}

cv::Mat TagRenderer::RenderReference(const std::vector<TagPlacement>& tags, uint64_t frame_index,
                                     const std::vector<PatternPlacement>& patterns) const {
  return Finish(RenderIdeal(tags, patterns, true), frame_index);
}

TagTruth ComputeTagTruth(const CameraModel& camera, const TagPlacement& tag) {
  TagTruth t;
  t.id = tag.id;
  t.size_m = tag.size_m;
  t.camera_T_tag = tag.camera_T_tag;
  std::vector<Eigen::Vector3d> pts;
  pts.push_back(tag.camera_T_tag.translation());
  for (int k = 0; k < 4; ++k) pts.push_back(tag.camera_T_tag * TagCorner(k, tag.size_m));
  bool in_front = true;
  for (const auto& p : pts) in_front = in_front && p.z() > 1e-6;
  if (!in_front) return t;
  std::vector<cv::Point2d> px = camera.Project(pts);
  t.centre_px = px[0];
  for (int k = 0; k < 4; ++k) t.corners_px[static_cast<size_t>(k)] = px[static_cast<size_t>(k) + 1];
  // In view when the square with a one-cell border is inside the image.
  std::vector<Eigen::Vector3d> outer;
  for (int k = 0; k < 4; ++k)
    outer.push_back(tag.camera_T_tag * TagCorner(k, tag.size_m * 10.0 / 8.0));
  t.in_view = true;
  for (const auto& q : camera.Project(outer))
    t.in_view =
        t.in_view && q.x >= 0 && q.y >= 0 && q.x <= camera.width - 1 && q.y <= camera.height - 1;
  return t;
}

std::string SynthSummary::BriefReport() const {
  std::ostringstream os;
  os << "synth: " << frames << " frames, " << tag_rows << " tag rows (" << tags_out_of_view
     << " out of view), codec " << codec << ", " << seconds << " s -> " << video_path << ", "
     << ground_truth_path;
  return os.str();
}

namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

void WriteTruthRow(std::ostream& os, const TagTruth& t) {
  using util::FormatDouble;
  cv::Vec3d r, tv;
  PoseToRvecTvec(t.camera_T_tag, &r, &tv);
  os << t.frame << ',' << FormatDouble(t.time_s) << ',' << t.id << ','
     << FormatDouble(t.size_m * 1e3) << ',' << FormatDouble(t.centre_px.x) << ','
     << FormatDouble(t.centre_px.y);
  for (const auto& c : t.corners_px) os << ',' << FormatDouble(c.x) << ',' << FormatDouble(c.y);
  os << ',' << FormatDouble(tv[0] * 1e3) << ',' << FormatDouble(tv[1] * 1e3) << ','
     << FormatDouble(tv[2] * 1e3) << ',' << FormatDouble(r[0]) << ',' << FormatDouble(r[1]) << ','
     << FormatDouble(r[2]) << ',' << (t.in_view ? 1 : 0) << '\n';
}

const char* kTruthHeader =
    "frame,time_s,tag_id,size_mm,cx_px,cy_px,c0x_px,c0y_px,c1x_px,c1y_px,c2x_px,c2y_px,c3x_px,c3y_"
    "px,"
    "tx_mm,ty_mm,tz_mm,rx_rad,ry_rad,rz_rad,in_view\n";

}  // namespace

util::Status WriteGroundTruthCsv(const std::string& path, const std::vector<TagTruth>& rows) {
  util::AtomicFileWriter w(path);
  w.stream() << kTruthHeader;
  for (const auto& t : rows) WriteTruthRow(w.stream(), t);
  FGC_RETURN_IF_ERROR(w.Commit());
  return util::Status::Ok();
}

util::Expected<std::vector<TagTruth>> ReadGroundTruthCsv(const std::string& path) {
  FGC_ASSIGN_OR_RETURN(const util::CsvTable table, util::ReadCsv(path));
  std::vector<TagTruth> rows;
  const auto& T = table;
  FGC_ASSIGN_OR_RETURN(
      const std::vector<int> col,
      T.RequireColumns({"frame",  "time_s", "tag_id", "size_mm", "cx_px",  "cy_px",  "c0x_px",
                        "c0y_px", "c1x_px", "c1y_px", "c2x_px",  "c2y_px", "c3x_px", "c3y_px",
                        "tx_mm",  "ty_mm",  "tz_mm",  "rx_rad",  "ry_rad", "rz_rad", "in_view"}));
  for (size_t i = 0; i < T.rows.size(); ++i) {
    double v[21];  // the required columns, in order
    for (int k = 0; k < 21; ++k) {
      FGC_ASSIGN_OR_RETURN(v[k], T.Number(i, col[static_cast<size_t>(k)]));
    }
    auto num = [&](int k) { return v[k]; };
    TagTruth t;
    t.frame = static_cast<int64_t>(num(0));
    t.time_s = num(1);
    t.id = static_cast<int>(num(2));
    t.size_m = num(3) * 1e-3;
    t.centre_px = {num(4), num(5)};
    for (int k = 0; k < 4; ++k)
      t.corners_px[static_cast<size_t>(k)] = {num(6 + 2 * k), num(7 + 2 * k)};
    t.camera_T_tag = PoseFromRvecTvec({num(17), num(18), num(19)},
                                      {num(14) * 1e-3, num(15) * 1e-3, num(16) * 1e-3});
    t.in_view = num(20) != 0;
    rows.push_back(t);
  }
  return rows;
}

util::Expected<SynthSummary> WriteSynthVideo(const SynthScene& scene,
                                             const SynthVideoOptions& options,
                                             const std::string& video_path,
                                             const std::string& ground_truth_csv) {
  const auto t0 = std::chrono::steady_clock::now();
  FGC_RETURN_IF_ERROR(scene.camera.Validate("synth camera"));
  FGC_RETURN_IF_ERROR(options.Validate());
  if (!(scene.fps > 0)) return util::InvalidArgument("synth: fps must be > 0");
  if (scene.frames.empty()) return util::InvalidArgument("synth: the scene has no frames");
  if (!IsSupportedTagFamily(scene.family))
    return util::InvalidArgument("synth: unknown tag family " + scene.family);
  const int ncodes = TagFamilySize(scene.family);
  for (size_t f = 0; f < scene.frames.size(); ++f)
    for (const auto& t : scene.frames[f])
      if (t.id < 0 || t.id >= ncodes || !(t.size_m > 0))
        return util::InvalidArgument("synth: frame " + std::to_string(f) + ": tag " +
                                     std::to_string(t.id) + " must have an id in 0.." +
                                     std::to_string(ncodes - 1) + " of " + scene.family +
                                     " and a size > 0");

  const std::string ext = Lower(fs::path(video_path).extension().string());
  const bool folder = ext.empty() || video_path.back() == '/';
  std::string codec = options.codec;
  if (!folder && codec.empty()) {
    if (ext == ".mp4" || ext == ".mov")
      codec = "avc1";
    else if (ext == ".avi")
      codec = "MJPG";
    else if (ext == ".mkv")
      codec = "FFV1";
    else
      return util::InvalidArgument(video_path +
                                   ": unknown video extension (use .mp4, .avi, .mkv or a folder)");
  }
  if (!folder && codec.size() != 4)
    return util::InvalidArgument("synth: codec must be a 4-letter FourCC, got '" + codec + "'");

  SynthSummary sum;
  sum.video_path = video_path;
  sum.ground_truth_path = ground_truth_csv;
  sum.codec = folder ? "png" : codec;
  TagRenderer renderer(scene.camera, scene.family, options.render);
  std::string folder_path = video_path;
  while (folder && folder_path.size() > 1 && folder_path.back() == '/') folder_path.pop_back();
  const std::string temp = util::TempPathFor(folder ? folder_path : video_path);
  FGC_ASSIGN_OR_RETURN(const MediaIo* media, Media());
  std::unique_ptr<VideoWriter> writer;
  std::error_code ec;
  if (folder) {
    fs::remove_all(temp, ec);
    fs::create_directories(temp, ec);
    if (ec) return util::IoError(temp + ": cannot create folder: " + ec.message());
  } else {
    writer = media->OpenVideoWriter(temp, VideoBackend::kFfmpeg, codec, scene.fps,
                                    cv::Size(scene.camera.width, scene.camera.height), true);
    if (!writer)
      return util::IoError(video_path + ": OpenCV/FFmpeg cannot write codec " + codec +
                           " to this file");
  }
  auto cleanup = [&]() {
    if (writer) writer->Close();
    fs::remove_all(temp, ec);
  };
  std::vector<TagTruth> truth;
  util::Progress progress("synth", scene.frames.size());
  if (!options.progress) progress.set_enabled(false);
  cv::Mat bgr;
  for (size_t f = 0; f < scene.frames.size(); ++f) {
    cv::Mat img = renderer.Render(scene.frames[f], f);
    for (const auto& t : scene.frames[f]) {
      TagTruth tt = ComputeTagTruth(scene.camera, t);
      tt.frame = static_cast<int64_t>(f);
      tt.time_s = static_cast<double>(f) / scene.fps;
      truth.push_back(tt);
      if (!tt.in_view) ++sum.tags_out_of_view;
    }
    if (folder) {
      char name[32];
      std::snprintf(name, sizeof name, "/frame_%06zu.png", f);
      if (!media->WriteImage(temp + name, img)) {
        cleanup();
        return util::IoError(folder_path + name + ": cannot write image");
      }
    } else {
      cv::cvtColor(img, bgr, cv::COLOR_GRAY2BGR);
      writer->Write(bgr);
    }
    progress.Update(f + 1);
  }
  progress.Finish();
  if (!folder) {
    writer->Close();
    // Check the file reads back with as many frames as written, so a codec
    // that silently produces an unreadable file is caught here.
    if (util::Status rb =
            CheckVideoReadsBack(temp, static_cast<int64_t>(scene.frames.size()), video_path, codec);
        !rb.ok()) {
      cleanup();
      return rb;
    }
  }
  sum.frames = static_cast<int64_t>(scene.frames.size());
  sum.tag_rows = static_cast<int64_t>(truth.size());
  if (util::Status s = WriteGroundTruthCsv(ground_truth_csv, truth); !s.ok()) {
    cleanup();
    return s;
  }
  try {
    if (folder) {
      if (fs::exists(folder_path, ec)) {
        if (!fs::is_directory(folder_path) || !fs::is_empty(folder_path)) {
          cleanup();
          return util::IoError(folder_path + ": output folder exists and is not empty");
        }
        fs::remove(folder_path, ec);
      }
    }
  } catch (const std::exception& e) {
    cleanup();
    return util::IoError(e.what());
  }
  if (util::Status c = util::CommitTempFile(temp, folder ? folder_path : video_path); !c.ok()) {
    cleanup();
    return c;
  }
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

// ---- scene file ----------------------------------------------------------------

namespace {

using util::NumberSpec;
using util::YamlReader;

fs::path Beside(const fs::path& dir, const std::string& file) {
  fs::path p = file;
  return p.is_relative() ? dir / p : p;
}

// t_mm and r_rad of `n` (a pose or a keyframe; the caller checks its keys).
util::Expected<Eigen::Isometry3d> PoseNode(const YamlReader& n) {
  FGC_ASSIGN_OR_RETURN(const std::vector<double> t, n.Doubles("t_mm", 3));
  std::vector<double> r = {0, 0, 0};
  if (n.Has("r_rad")) {
    FGC_ASSIGN_OR_RETURN(r, n.Doubles("r_rad", 3));
  }
  return PoseFromRvecTvec({r[0], r[1], r[2]}, {t[0] * 1e-3, t[1] * 1e-3, t[2] * 1e-3});
}

// camera_file (a calibrated camera) or camera (size and hfov_deg, or intrinsics).
util::Expected<CameraModel> ParseSceneCamera(const YamlReader& root, const fs::path& dir) {
  if (root.Has("camera_file")) {
    FGC_ASSIGN_OR_RETURN(const std::string file, root.String("camera_file"));
    return LoadCamera(Beside(dir, file).string());
  }
  if (!root.Has("camera")) return root.Error("missing key 'camera' (or 'camera_file')");
  const YamlReader c = root["camera"];
  FGC_RETURN_IF_ERROR(
      c.RequireKeys({"width", "height", "hfov_deg", "fx", "fy", "cx", "cy", "distortion"}));
  CameraModel camera;
  FGC_ASSIGN_OR_RETURN(camera.width, c.Int("width", NumberSpec::AnyInteger()));
  FGC_ASSIGN_OR_RETURN(camera.height, c.Int("height", NumberSpec::AnyInteger()));
  if (c.Has("hfov_deg")) {
    FGC_ASSIGN_OR_RETURN(const double hfov_deg, c.Double("hfov_deg"));
    camera = CameraModel::FromFov(camera.width, camera.height, hfov_deg);
  } else {
    FGC_ASSIGN_OR_RETURN(camera.fx, c.Double("fx"));
    FGC_ASSIGN_OR_RETURN(camera.fy, c.Double("fy"));
    FGC_ASSIGN_OR_RETURN(camera.cx, c.Double("cx"));
    FGC_ASSIGN_OR_RETURN(camera.cy, c.Double("cy"));
  }
  if (const YamlReader d = c["distortion"]; d.IsDefined()) {
    if (!d.IsSequence()) return d.ErrorExpected("a list k1, k2, p1, p2[, k3]");
    FGC_ASSIGN_OR_RETURN(camera.distortion, d.AsDoubles(0));
  }
  return camera;
}

// board: a calibration AprilGrid seen from `views` poses (one per frame), for
// camera-calibration examples and tests with known intrinsics. Returns the tags per view.
util::Expected<std::vector<std::vector<TagPlacement>>> ParseSceneBoard(const YamlReader& root,
                                                                       const fs::path& dir,
                                                                       SynthScene* scene) {
  const YamlReader b = root["board"];
  FGC_RETURN_IF_ERROR(b.RequireKeys({"file", "views", "distance_mm", "tilt_deg"},
                                    "{file: board.yaml, views: N, distance_mm: D, tilt_deg: T}"));
  FGC_ASSIGN_OR_RETURN(const std::string file, b.String("file"));
  FGC_ASSIGN_OR_RETURN(const CalibrationBoard board, LoadBoard(Beside(dir, file).string()));
  if (board.type != CalibrationBoard::Type::kAprilGrid)
    return b["file"].Error("only aprilgrid boards are rendered");
  FGC_ASSIGN_OR_RETURN(const int views, b.IntOr("views", 12, NumberSpec::Integer(1, 1000)));
  FGC_ASSIGN_OR_RETURN(const double dist_m,
                       b.DoubleOr("distance_mm", 0.4, NumberSpec::Positive().Unit("mm", 1e-3)));
  FGC_ASSIGN_OR_RETURN(const double tilt,
                       b.DoubleOr("tilt_deg", 25 * util::kRadPerDeg,
                                  NumberSpec::Finite().Unit("deg", util::kRadPerDeg)));
  if (!(tilt >= 0 && tilt < 1.4)) return b["tilt_deg"].ErrorExpected("0..80 (deg)");
  const double pitch = board.tag_size_m * (1 + board.tag_spacing);
  Eigen::Isometry3d centre_T_board = Eigen::Isometry3d::Identity();
  centre_T_board.translation() =
      -0.5 * pitch * Eigen::Vector3d(board.tag_cols - 1, board.tag_rows - 1, 0);
  std::vector<std::vector<TagPlacement>> board_frames;
  for (int i = 0; i < views; ++i) {
    // View 0 faces the camera; the others tilt towards directions spread
    // around the circle (tilts make the focal length observable), with a
    // little roll and distance change.
    double rx = 0, ry = 0;
    if (i > 0) {
      const double phi = 2 * util::kPi * (i - 1) / std::max(1, views - 1);
      const double mag = (i % 2 ? 1.0 : 0.6) * tilt;
      rx = mag * std::cos(phi), ry = mag * std::sin(phi);
    }
    const Eigen::Isometry3d camera_T_centre =
        PoseFromRvecTvec({rx, ry, 0.15 * std::sin(3.0 * i)},
                         {0.02 * dist_m * std::sin(1.7 * i), 0.02 * dist_m * std::cos(1.3 * i),
                          dist_m * (1 + 0.08 * std::sin(2.1 * i))});
    board_frames.push_back(board.Tags(camera_T_centre * centre_T_board));
  }
  if (board.family != scene->family) {
    if (root.Has("family"))
      return b.Error("the board's family " + board.family + " differs from the scene's family " +
                     scene->family);
    scene->family = board.family;
  }
  return board_frames;
}

// Poses at every frame, linearly interpolated between keyframes (held before the first
// and after the last).
util::Expected<std::vector<Eigen::Isometry3d>> ParseKeyframes(const YamlReader& k, int nframes) {
  if (!k.IsSequence() || k.size() == 0) return k.ErrorExpected("a non-empty list");
  std::vector<std::pair<int, Eigen::Isometry3d>> keys;
  for (std::size_t j = 0; j < k.size(); ++j) {
    FGC_RETURN_IF_ERROR(k[j].RequireKeys({"frame", "t_mm", "r_rad"}));
    FGC_ASSIGN_OR_RETURN(const int f, k[j].Int("frame", NumberSpec::AnyInteger()));
    if (!keys.empty() && f <= keys.back().first) return k[j]["frame"].Error("frames must increase");
    FGC_ASSIGN_OR_RETURN(const Eigen::Isometry3d pose, PoseNode(k[j]));
    keys.emplace_back(f, pose);
  }
  std::vector<Eigen::Isometry3d> poses;
  for (int f = 0; f < nframes; ++f) {
    if (f <= keys.front().first) {
      poses.push_back(keys.front().second);
    } else if (f >= keys.back().first) {
      poses.push_back(keys.back().second);
    } else {
      size_t j = 1;
      while (keys[j].first < f) ++j;
      const double s = double(f - keys[j - 1].first) / double(keys[j].first - keys[j - 1].first);
      poses.push_back(InterpolatePose(keys[j - 1].second, keys[j].second, s));
    }
  }
  return poses;
}

// One entry of `tags`: its per-frame poses (empty when poses_csv gives them).
util::Expected<std::vector<Eigen::Isometry3d>> ParseTagMotion(const YamlReader& t, int nframes,
                                                              double fps, bool poses_csv) {
  std::vector<Eigen::Isometry3d> poses;
  if (t.Has("keyframes")) {
    FGC_ASSIGN_OR_RETURN(poses, ParseKeyframes(t["keyframes"], nframes));
  } else if (t.Has("pose")) {
    FGC_RETURN_IF_ERROR(
        t["pose"].RequireKeys({"t_mm", "r_rad"}, "{t_mm: [x, y, z], r_rad: [rx, ry, rz]}"));
    FGC_ASSIGN_OR_RETURN(const Eigen::Isometry3d pose, PoseNode(t["pose"]));
    poses.assign(static_cast<size_t>(nframes), pose);
  } else if (!poses_csv) {
    return t.Error("needs 'pose' or 'keyframes' (or a top-level poses_csv)");
  }
  if (t.Has("sine") && !poses.empty()) {
    const YamlReader sine = t["sine"];
    FGC_RETURN_IF_ERROR(sine.RequireKeys({"amplitude_mm", "period_s"}));
    FGC_ASSIGN_OR_RETURN(const std::vector<double> a, sine.Doubles("amplitude_mm", 3));
    FGC_ASSIGN_OR_RETURN(const double period, sine.Double("period_s", NumberSpec::Positive()));
    for (int f = 0; f < nframes; ++f) {
      const double s = std::sin(2 * util::kPi * f / fps / period);
      poses[static_cast<size_t>(f)].translation() += Eigen::Vector3d(a[0], a[1], a[2]) * 1e-3 * s;
    }
  }
  return poses;
}

// Frames of the scene: given, or (with a board and no frames key) one per board view.
util::Expected<int> ParseFrameCount(const YamlReader& root, int board_views) {
  if (board_views > 0 && !root.Has("frames")) return board_views;
  FGC_ASSIGN_OR_RETURN(const int nframes, root.Int("frames", NumberSpec::Integer(1, 2147483647.0)));
  if (board_views > 0 && nframes != board_views)
    return root["frames"].Error("with a board, frames must equal board.views (or be left out)");
  return nframes;
}

// poses_csv: per-frame tag poses (frame, tag_id, tx_mm.., rx_rad..) replacing the YAML motion
// of the tags it lists; every tag must be in the scene's tags list (its size is needed).
util::Status ApplyPosesCsv(const std::string& scene_path, const fs::path& pp, int nframes,
                           std::map<int, double>& sizes,
                           std::map<int, std::vector<Eigen::Isometry3d>>& motion,
                           SynthScene& scene) {
  FGC_ASSIGN_OR_RETURN(const util::CsvTable T, util::ReadCsv(pp.string()));
  FGC_ASSIGN_OR_RETURN(const std::vector<int> c,
                       T.RequireColumns({"frame", "tag_id", "tx_mm", "ty_mm", "tz_mm", "rx_rad",
                                         "ry_rad", "rz_rad"}));
  std::map<int, bool> cleared;
  for (size_t i = 0; i < T.rows.size(); ++i) {
    double v[8];
    for (int k = 0; k < 8; ++k) {
      FGC_ASSIGN_OR_RETURN(v[k], T.Number(i, c[k]));
    }
    const int f = static_cast<int>(v[0]);
    const int id = static_cast<int>(v[1]);
    const std::string where =
        scene_path + ": " + pp.string() + ":" + std::to_string(T.line_numbers[i]);
    if (f < 0 || f >= nframes)
      return util::InvalidArgument(where + ": frame " + std::to_string(f) + " outside 0.." +
                                   std::to_string(nframes - 1));
    if (!sizes.count(id))
      return util::InvalidArgument(where + ": tag " + std::to_string(id) +
                                   " is not in the scene's tags list (its size is needed)");
    if (!cleared[id]) {
      motion.erase(id);  // the CSV replaces any motion given in the YAML for this tag
      cleared[id] = true;
    }
    TagPlacement p;
    p.id = id;
    p.size_m = sizes[id];
    p.camera_T_tag = PoseFromRvecTvec({v[5], v[6], v[7]}, {v[2] * 1e-3, v[3] * 1e-3, v[4] * 1e-3});
    scene.frames[static_cast<size_t>(f)].push_back(p);
  }
  return util::Status::Ok();
}

// The tags list: sizes and per-frame motion, placed into scene->frames.
util::Status ParseSceneTags(const YamlReader& root, const fs::path& dir, SynthScene* scene) {
  const int nframes = static_cast<int>(scene->frames.size());
  FGC_ASSIGN_OR_RETURN(const YamlReader tags, root.NonEmptyList("tags", "tags"));
  std::map<int, double> sizes;
  std::map<int, std::vector<Eigen::Isometry3d>> motion;  // id -> per frame pose
  for (size_t i = 0; i < tags.size(); ++i) {
    const YamlReader t = tags[i];
    FGC_RETURN_IF_ERROR(t.RequireKeys({"id", "size_mm", "keyframes", "pose", "sine"}));
    FGC_ASSIGN_OR_RETURN(const int id, t.Int("id", NumberSpec::AnyInteger()));
    FGC_ASSIGN_OR_RETURN(const double size_m,
                         t.Double("size_mm", NumberSpec::Positive().Unit("mm", 1e-3)));
    if (sizes.count(id)) return t["id"].Error("tag " + std::to_string(id) + " listed twice");
    sizes[id] = size_m;
    FGC_ASSIGN_OR_RETURN(std::vector<Eigen::Isometry3d> poses,
                         ParseTagMotion(t, nframes, scene->fps, root.Has("poses_csv")));
    if (!poses.empty()) motion[id] = std::move(poses);
  }
  if (root.Has("poses_csv")) {
    FGC_ASSIGN_OR_RETURN(const std::string file, root.String("poses_csv"));
    FGC_RETURN_IF_ERROR(
        ApplyPosesCsv(root.source(), Beside(dir, file), nframes, sizes, motion, *scene));
  }
  for (const auto& [id, poses] : motion)
    for (int f = 0; f < nframes; ++f)
      scene->frames[static_cast<size_t>(f)].push_back(
          {id, sizes[id], poses[static_cast<size_t>(f)]});
  return util::Status::Ok();
}

}  // namespace

util::Expected<SynthScene> LoadSynthScene(const std::string& path) {
  FGC_ASSIGN_OR_RETURN(const YamlReader root, YamlReader::ReadFile(path, "a scene file (YAML)",
                                                                   path + ": no such scene file"));
  FGC_RETURN_IF_ERROR(root.RequireKeys(
      {"camera_file", "camera", "fps", "family", "board", "frames", "tags", "poses_csv"},
      "a map with keys camera, fps, frames, tags"));
  const fs::path dir = fs::path(path).parent_path();
  SynthScene scene;
  FGC_ASSIGN_OR_RETURN(scene.camera, ParseSceneCamera(root, dir));
  FGC_RETURN_IF_ERROR(scene.camera.Validate(path + ": camera"));
  FGC_ASSIGN_OR_RETURN(scene.fps, root.DoubleOr("fps", 30.0, NumberSpec::Positive()));
  FGC_ASSIGN_OR_RETURN(scene.family, root.StringOr("family", scene.family));
  if (!IsSupportedTagFamily(scene.family))
    return root["family"].Error("unknown tag family '" + scene.family + "'");
  std::vector<std::vector<TagPlacement>> board_frames;
  if (root.Has("board")) {
    FGC_ASSIGN_OR_RETURN(board_frames, ParseSceneBoard(root, dir, &scene));
  }
  FGC_ASSIGN_OR_RETURN(const int nframes,
                       ParseFrameCount(root, static_cast<int>(board_frames.size())));
  scene.frames.assign(static_cast<size_t>(nframes), {});
  for (size_t f = 0; f < board_frames.size(); ++f) scene.frames[f] = board_frames[f];
  if (!board_frames.empty() && !root.Has("tags")) return scene;
  FGC_RETURN_IF_ERROR(ParseSceneTags(root, dir, &scene));
  return scene;
}

}  // namespace fgc::vision
