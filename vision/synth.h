#pragma once
// Synthetic ground-truth videos of AprilTags (and other planar patterns, e.g.
// chessboards) seen by a known pinhole camera with distortion.
//
// Rendering is exact area sampling of hard-edged planar patterns: every
// output pixel averages supersample x supersample rays through the (distorted)
// camera, each intersected with the pattern planes (nearest plane wins); then
// optional Gaussian blur, Gaussian sensor noise, rounding to 8 bits, and the
// codec. Ground truth: the projections (with distortion) of each tag's black-
// square corners and centre, and camera_T_tag, in the same conventions as
// AprilTagTracker (OpenCV pixels, AprilTag corner order; see apriltag_detector.h).
//
// Library use (what `fgc synth` does):
//   SynthScene scene;                      // camera, fps, per-frame TagPlacements
//   scene.camera = CameraModel::FromFov(640, 480, 60);
//   scene.frames.push_back({{/*id*/0, /*size_m*/0.04, camera_T_tag}});
//   auto summary = WriteSynthVideo(scene, SynthVideoOptions{}, "out.avi", "out_truth.csv");

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "fgc/util/status.h"
#include "fgc/vision/camera.h"

namespace fgc::vision {

// One tag in one frame.
struct TagPlacement {
  int id = 0;
  double size_m = 0.04;                                            // black-square edge [m]
  Eigen::Isometry3d camera_T_tag = Eigen::Isometry3d::Identity();  // tag frame: apriltag_detector.h
};

// Any planar black/white pattern: `bitmap` (CV_8UC1, 0 = black, 255 = white)
// centred on the pattern origin, x along columns, y along rows, each bitmap
// pixel `cell_m` wide. Outside the bitmap the pattern is transparent.
struct PatternPlacement {
  cv::Mat bitmap;
  double cell_m = 0.001;
  Eigen::Isometry3d camera_T_pattern = Eigen::Isometry3d::Identity();
};

struct SynthRenderOptions {
  int supersample = 4;         // rays per pixel per axis (4 -> 16 per pixel)
  double noise_sigma = 2.0;    // Gaussian sensor noise [grey levels]
  double blur_sigma_px = 0.0;  // Gaussian blur before the noise [px]; 0 = none
  double black_level = 20.0;   // grey level of black print
  double white_level = 235.0;  // grey level of white print
  double background_level = 128.0;
  // Width of the white border around each tag's black square, in bit cells
  // (tag36h11's own bitmap has 1; larger values add white around it).
  int white_border_cells = 2;
  uint64_t seed = 1;  // noise seed; frame k uses seed + k (reproducible)
  util::Status Validate() const;
};

// Renders frames for a fixed camera (precomputes the undistortion of every
// pixel once, so construction costs ~1 s at 1920x1080 with distortion on two cores).
class TagRenderer {
 public:
  TagRenderer(const CameraModel& camera, const std::string& family,
              const SynthRenderOptions& options);
  // 8-bit grey frame. frame_index selects the noise realisation.
  cv::Mat Render(const std::vector<TagPlacement>& tags, uint64_t frame_index,
                 const std::vector<PatternPlacement>& patterns = {}) const;
  // Noise-free float image (before blur/noise/rounding), for tests.
  cv::Mat RenderIdeal(const std::vector<TagPlacement>& tags,
                      const std::vector<PatternPlacement>& patterns = {}) const;
  // Render's frame by the straightforward path (every sample of every pixel in each
  // pattern's box; Render skips the samples of pixels inside one cell colour): the
  // reference tests and bench_synth compare Render with, byte for byte. ~5x slower.
  cv::Mat RenderReference(const std::vector<TagPlacement>& tags, uint64_t frame_index,
                          const std::vector<PatternPlacement>& patterns = {}) const;
  const CameraModel& camera() const { return camera_; }

 private:
  cv::Mat RenderIdeal(const std::vector<TagPlacement>& tags,
                      const std::vector<PatternPlacement>& patterns, bool reference) const;
  void Draw(const PatternPlacement& p, bool reference, cv::Mat* canvas) const;
  cv::Mat Finish(cv::Mat canvas, uint64_t frame_index) const;  // blur, noise, 8 bits
  CameraModel camera_;
  std::string family_;
  SynthRenderOptions options_;
  cv::Mat norm_map_;  // CV_64FC2 normalised coords of pixel (u, v) at (v + 2, u + 2); empty: no
                      // distortion
  int black_cells_ = 8;
};

// Ground truth of one tag in one frame.
struct TagTruth {
  int64_t frame = 0;
  double time_s = 0;
  int id = 0;
  double size_m = 0;
  cv::Point2d centre_px;                  // projection of the tag origin
  std::array<cv::Point2d, 4> corners_px;  // c0..c3 (AprilTag order)
  Eigen::Isometry3d camera_T_tag = Eigen::Isometry3d::Identity();
  bool in_view = false;  // whole tag (with border) inside the image, in front
};
TagTruth ComputeTagTruth(const CameraModel& camera, const TagPlacement& tag);
// Tag-frame coordinates [m] of corner k of a tag with black-square edge size_m.
Eigen::Vector3d TagCorner(int k, double size_m);

struct SynthScene {
  CameraModel camera;
  std::string family = "tag36h11";
  double fps = 30.0;                              // [frames/s]
  std::vector<std::vector<TagPlacement>> frames;  // per frame, the tags in view
};

struct SynthVideoOptions {
  SynthRenderOptions render;
  // FourCC ("MJPG", "avc1" = H.264, "mp4v", "FFV1" = lossless, ...) or "" to
  // choose from the extension: .mp4 -> avc1, .avi -> MJPG, .mkv -> FFV1.
  // A path without extension (or ending in '/') is a folder of PNG frames
  // (frame_000000.png, ...), lossless.
  std::string codec;
  bool progress = true;           // util::Progress bar on a terminal
  util::Status Validate() const;  // names the field, the allowed range and the value
};

struct SynthSummary {
  int64_t frames = 0;
  int64_t tag_rows = 0;          // ground-truth rows written
  int64_t tags_out_of_view = 0;  // rows with in_view = 0
  std::string video_path, ground_truth_path, codec;
  double seconds = 0;
  std::string BriefReport() const;
};

// Renders the scene to video_path (atomically: temp file, then rename) and
// writes the ground truth CSV beside it (columns: frame, time_s, tag_id,
// size_mm, cx_px, cy_px, c0x_px ... c3y_px, tx_mm, ty_mm, tz_mm, rx_rad,
// ry_rad, rz_rad (camera_T_tag, Rodrigues), in_view).
util::Expected<SynthSummary> WriteSynthVideo(const SynthScene& scene,
                                             const SynthVideoOptions& options,
                                             const std::string& video_path,
                                             const std::string& ground_truth_csv);
util::Status WriteGroundTruthCsv(const std::string& path, const std::vector<TagTruth>& rows);
util::Expected<std::vector<TagTruth>> ReadGroundTruthCsv(const std::string& path);

// Scene file (YAML), format in docs/vision.md#scene-file.
util::Expected<SynthScene> LoadSynthScene(const std::string& path);

}  // namespace fgc::vision
