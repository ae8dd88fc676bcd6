#include "fgc/vision/video_source.h"
#include "fgc/util/options_check.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include <opencv2/imgproc.hpp>

namespace fgc::vision {
namespace fs = std::filesystem;

namespace {

bool IsImageExtension(std::string ext) {
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  static const char* kExt[] = {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm", ".ppm"};
  for (const char* e : kExt)
    if (ext == e) return true;
  return false;
}

void ToRequested(const cv::Mat& in, bool grey, cv::Mat* out) {
  if (grey && (in.channels() == 3 || in.channels() == 4))
    ConvertToGrey(in, out);
  else
    *out = in;
}

}  // namespace

void ConvertToGrey(const cv::Mat& in, cv::Mat* out) {
  if (in.channels() == 1) {
    *out = in;
    return;
  }
  FGC_CHECK(in.depth() == CV_8U && (in.channels() == 3 || in.channels() == 4),
            "ConvertToGrey needs 8-bit BGR or BGRA");
  const cv::Mat src = in;  // keeps the pixels if `out` is `in`
  const int code = in.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY;
  out->create(src.rows, src.cols, CV_8UC1);
  // OpenCV asks for w*h/2^16 parallel stripes: bands of at most 2^16 pixels are converted as one
  // stripe, in place, by the same kernel (tests/vision/test_video_source.cpp compares all 2^24
  // colours with the whole-frame call).
  const int band = std::max(1, (1 << 16) / std::max(1, src.cols));
  for (int y = 0; y < src.rows; y += band) {
    const cv::Range rows(y, std::min(src.rows, y + band));
    cv::Mat dst = (*out)(rows, cv::Range::all());
    cv::cvtColor(src(rows, cv::Range::all()), dst, code);
    FGC_CHECK(dst.data == out->ptr(y), "cvtColor reallocated a band");
  }
}

util::Status CheckVideoReadsBack(const std::string& path, int64_t frames,
                                 const std::string& shown_path, const std::string& codec) {
  FGC_ASSIGN_OR_RETURN(const MediaIo* media, Media());
  const std::unique_ptr<VideoReader> cap = media->OpenVideoReader(path);
  const double n = cap ? cap->FrameCount() : -1;
  if (std::llround(n) == static_cast<long long>(frames)) return util::Status::Ok();
  return util::IoError(
      shown_path + ": the " + codec + " video does not read back (" +
      (n < 0 ? std::string("it does not open") : std::to_string(std::llround(n)) + " frames") +
      "; " + std::to_string(frames) + " written; disk full?)");
}

std::vector<std::string> ListImageFiles(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file()) continue;
    if (IsImageExtension(entry.path().extension().string())) files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

util::Status VideoSourceOptions::Validate() const {
  return util::OptionsCheck()
      .NonNegative("fps", fps, "frames/s")
      .Positive("default_image_fps", default_image_fps, "frames/s")
      .AtLeast("first_frame", first_frame, 0)
      .That(last_frame == -1 || last_frame >= first_frame, "last_frame",
            "-1 (to the end) or a frame >= first_frame " + std::to_string(first_frame),
            std::to_string(last_frame));
}

util::Expected<VideoSource> VideoSource::Open(const std::string& path,
                                              const VideoSourceOptions& options) {
  if (util::Status s = options.Validate(); !s.ok())
    return util::InvalidArgument(path + ": " + s.message());
  if (options.fps != 0 && !(options.fps >= kMinFps && options.fps <= kMaxFps))
    return util::InvalidArgument(path + ": frame rate " + std::to_string(options.fps) +
                                 ": expected 0 (from the file) or 0.001..1e6 frames/s");
  std::error_code ec;
  if (!fs::exists(path, ec)) return util::NotFound(path + ": no such file or folder");

  VideoSource src;
  src.path_ = path;
  src.options_ = options;
  src.next_index_ = options.first_frame;

  if (fs::is_directory(path, ec)) {
    src.is_folder_ = true;
    src.files_ = ListImageFiles(path);
    if (src.files_.empty())
      return util::InvalidArgument(path +
                                   ": folder holds no images (png, jpg, bmp, tif, pgm, ppm)");
    src.announced_count_ = static_cast<int64_t>(src.files_.size());
    if (options.first_frame >= src.announced_count_)
      return util::InvalidArgument(path + ": first frame " + std::to_string(options.first_frame) +
                                   " is past the last image (" +
                                   std::to_string(src.announced_count_) + " images)");
    src.fps_ = options.fps > 0 ? options.fps : options.default_image_fps;
    if (!(src.fps_ > 0))
      return util::InvalidArgument(path + ": image folders need a frame rate > 0");
    const std::string& first = src.files_[static_cast<size_t>(options.first_frame)];
    FGC_ASSIGN_OR_RETURN(const MediaIo* media, Media());
    cv::Mat img = media->ReadImage(first);
    if (img.empty())
      return util::IoError(first + ": frame " + std::to_string(options.first_frame) +
                           ": cannot read image");
    src.width_ = img.cols;
    src.height_ = img.rows;
    return src;
  }

  FGC_ASSIGN_OR_RETURN(const MediaIo* media, Media());
  src.cap_ = media->OpenVideoReader(path);
  if (!src.cap_) {
    const bool empty = std::filesystem::file_size(path, ec) == 0 && !ec;
    return util::InvalidArgument(
        path + (empty ? ": empty file (0 bytes)" : ": not a video OpenCV can open") +
        "; expected a video file (mp4, avi, mkv, ...) or a folder of images");
  }
  src.fps_ = options.fps > 0 ? options.fps : src.cap_->Fps();
  if (!(src.fps_ >= kMinFps && src.fps_ <= kMaxFps))
    return util::InvalidArgument(path + ": the video does not state a usable frame rate (" +
                                 std::to_string(src.fps_) + "); give one with --fps");
  double n = src.cap_->FrameCount();
  src.announced_count_ = (n > 0 && std::isfinite(n)) ? static_cast<int64_t>(std::llround(n)) : 0;
  // Skip to the first frame by decoding (seeking by frame number is not exact
  // for every codec, and a skipped frame that fails to decode is still an error).
  for (int64_t i = 0; i < options.first_frame; ++i) {
    if (!src.cap_->Grab()) {
      if (i == 0) return util::InvalidArgument(path + ": not a video (no decodable frame)");
      return util::IoError(path + ": frame " + std::to_string(i) +
                           ": cannot decode while seeking to frame " +
                           std::to_string(options.first_frame) + " (the file announces " +
                           std::to_string(src.announced_count_) + " frames)");
    }
  }
  if (!src.cap_->Read(&src.pending_) || src.pending_.empty()) {
    if (options.first_frame == 0)
      return util::InvalidArgument(path + ": not a video (no decodable frame)");
    return util::IoError(path + ": frame " + std::to_string(options.first_frame) +
                         ": cannot decode (the file announces " +
                         std::to_string(src.announced_count_) + " frames)");
  }
  src.first_frame_pending_ = true;
  // Each frame's own time where the container has timestamps (variable-rate
  // video); a given --fps means "assume this constant rate".
  src.use_pts_ = !(options.fps > 0);
  src.pending_time_s_ = src.cap_->PositionMs() * 1e-3;
  src.width_ = src.pending_.cols;
  src.height_ = src.pending_.rows;
  return src;
}

int64_t VideoSource::range_frame_count() const {
  int64_t end = announced_count_;  // exclusive
  if (options_.last_frame >= 0)
    end = end > 0 ? std::min(end, options_.last_frame + 1) : options_.last_frame + 1;
  return end > options_.first_frame ? end - options_.first_frame : 0;
}

util::Status VideoSource::Read(Frame* frame) {
  const int64_t i = next_index_;
  if (options_.last_frame >= 0 && i > options_.last_frame) return util::NotFound("end of range");
  frame->index = i;
  frame->time_s = static_cast<double>(i) / fps_;
  if (is_folder_) {
    if (i >= announced_count_) {
      if (options_.last_frame >= 0)
        return util::IoError(path_ + ": frame " + std::to_string(i) + ": requested last frame " +
                             std::to_string(options_.last_frame) + " but the folder holds only " +
                             std::to_string(announced_count_) + " images");
      return util::NotFound("end of images");
    }
    const std::string& file = files_[static_cast<size_t>(i)];
    FGC_ASSIGN_OR_RETURN(const MediaIo* media, Media());
    cv::Mat img = media->ReadImage(file);
    if (img.empty())
      return util::IoError(file + ": frame " + std::to_string(i) + ": cannot read image");
    if (img.cols != width_ || img.rows != height_)
      return util::InvalidArgument(file + ": frame " + std::to_string(i) + ": image is " +
                                   std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                                   ", expected " + std::to_string(width_) + "x" +
                                   std::to_string(height_) + " like the first image");
    if (img.depth() != CV_8U) img.convertTo(img, CV_8U, 1.0 / 256.0);  // 16-bit images
    ToRequested(img, options_.grey, &frame->image);
    ++next_index_;
    return util::Status::Ok();
  }
  // Grey output: decode into the same colour buffer every frame (no 6 MB allocation and page
  // faults per 1080p frame); colour output hands the decoded Mat itself to the caller.
  cv::Mat local;
  cv::Mat& img = options_.grey ? decoded_ : local;
  double pts_s = 0;
  if (first_frame_pending_) {
    img = pending_;
    pending_.release();
    first_frame_pending_ = false;
    pts_s = pending_time_s_;
  } else if (!cap_->Read(&img) || img.empty()) {
    // A stream that ends before the frames it announced (or before the
    // requested last frame) is truncated or corrupt, not a clean end.
    // Variable-rate streams announce duration x mean rate frames, an estimate:
    // for them the stream is complete when its timestamps reached the duration.
    const bool reached_duration = use_pts_ && last_time_s_ >= 0 &&
                                  last_time_s_ + 1.5 * std::max(max_dt_, 1.0 / fps_) >=
                                      0.98 * static_cast<double>(announced_count_) / fps_;
    const bool short_of_announced = announced_count_ > 0 && i < announced_count_ &&
                                    !(reached_duration && max_dt_ > 1.01 * min_dt_);
    const bool short_of_range = options_.last_frame >= 0 && i <= options_.last_frame;
    if (short_of_announced || short_of_range)
      return util::IoError(
          path_ + ": frame " + std::to_string(i) + ": cannot decode (the file announces " +
          std::to_string(announced_count_) + " frames" +
          (short_of_range ? ", last frame requested " + std::to_string(options_.last_frame)
                          : std::string()) +
          ") -- truncated or corrupt video");
    return util::NotFound("end of video");
  } else {
    pts_s = cap_->PositionMs() * 1e-3;
  }
  frame->time_s = FrameTime(i, pts_s);
  ToRequested(img, options_.grey, &frame->image);
  if (frame->image.data == decoded_.data) decoded_.release();  // already grey: the caller's now
  ++next_index_;
  return util::Status::Ok();
}

double VideoSource::FrameTime(int64_t index, double pts_s) {
  double t = static_cast<double>(index) / fps_;
  if (use_pts_) {
    if (std::isfinite(pts_s) && pts_s >= 0 && pts_s > last_time_s_)
      t = pts_s;
    else
      use_pts_ = false;  // unusable timestamps: a constant rate for the rest (and said so)
  }
  if (last_time_s_ >= 0) {
    const double dt = t - last_time_s_;
    min_dt_ = min_dt_ > 0 ? std::min(min_dt_, dt) : dt;
    max_dt_ = std::max(max_dt_, dt);
  }
  last_time_s_ = t;
  return t;
}

}  // namespace fgc::vision
