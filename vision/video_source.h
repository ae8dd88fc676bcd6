#pragma once
// Frames from a video file (anything OpenCV's FFmpeg backend decodes: mp4/H.264,
// avi/MJPG, ...) or from a folder of images (sorted by file name).
//
//   auto src = vision::VideoSource::Open("clip.mp4");          // Expected<VideoSource>
//   if (!src.ok()) { ... src.status().message() ... }
//   vision::Frame f;
//   while (true) {
//     util::Status s = src->Read(&f);          // f.index is 0-based, f.time_s its time (s)
//     if (s.code() == util::StatusCode::kNotFound) break;   // clean end of the range
//     if (!s.ok()) { error: the message names the file and the frame }
//     ... use f.image (BGR or grey, as decoded) ...
//   }
//
// Errors are util::Status values whose message names the file and the frame:
//   missing file / folder        -> kNotFound      "clip.mp4: no such file"
//   not a video / no images      -> kInvalidArgument
//   corrupt or truncated video   -> kIoError "clip.mp4: frame 57: cannot decode (the file
//                                   announces 120 frames) -- truncated or corrupt video"
//   unreadable image in a folder -> kIoError "dir/img_0003.png: frame 3: cannot read image"
// The end of the requested range is the only kNotFound that Read() returns.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "fgc/util/status.h"
#include "fgc/vision/media_io.h"

namespace fgc::vision {

// Frame rates the toolkit accepts [frames/s] (given or from the file): beyond
// them times become meaningless (1e-320 fps gave time_s = inf).
inline constexpr double kMinFps = 1e-3;
inline constexpr double kMaxFps = 1e6;

// A video just written at `path` opens and announces `frames` frames; else an
// IoError naming `shown_path` (a codec or a full disk can leave a file that does
// not play, e.g. an mp4 without its "moov atom").
util::Status CheckVideoReadsBack(const std::string& path, int64_t frames,
                                 const std::string& shown_path, const std::string& codec);

// 8-bit BGR (or BGRA) to 8-bit grey, exactly cv::cvtColor(COLOR_BGR2GRAY / COLOR_BGRA2GRAY),
// computed on the calling thread: a whole frame would be split over OpenCV's worker threads,
// whose hand-offs cost a tracking pipeline that keeps both cores busy more than they gain
// (docs/performance.md). Grey input is shared, not copied. `in` and `*out` may be the same Mat.
void ConvertToGrey(const cv::Mat& in, cv::Mat* out);

struct VideoSourceOptions {
  // Frame rate [frames/s]. 0 = take it from the file; image folders (which have
  // none) then use default_image_fps. A value > 0 overrides the file's rate.
  double fps = 0.0;
  // Rate assumed for image folders when fps == 0 [frames/s].
  double default_image_fps = 30.0;
  // Frame range, 0-based and inclusive. last_frame = -1: to the end.
  int64_t first_frame = 0;
  int64_t last_frame = -1;
  // Convert every frame to 8-bit grey (what the trackers want); otherwise frames
  // come as decoded (usually 8-bit BGR).
  bool grey = false;
  util::Status Validate() const;  // names the field, the allowed range and the value
};

struct Frame {
  cv::Mat image;       // decoded frame (CV_8UC3 BGR, or CV_8UC1 if options.grey)
  int64_t index = -1;  // 0-based index in the whole video / folder (not in the range)
  // Time of the frame [s]: the container's timestamp (presentation time from
  // the start of the stream) for video files read at their own rate, so
  // variable-frame-rate video (phones) gets each frame's own time; index / fps
  // for image folders, for an fps override, and where the stream gives no
  // usable timestamps.
  double time_s = 0;
};

class VideoSource {
 public:
  // Opens a video file or a folder of images (extensions png, jpg, jpeg, bmp,
  // tif, tiff, pgm, ppm; case-insensitive; sorted by name).
  static util::Expected<VideoSource> Open(const std::string& path,
                                          const VideoSourceOptions& options = {});

  // Next frame of the range into *frame. Ok, kNotFound at the clean end of the
  // range, or an error naming the file and frame (see the header comment).
  util::Status Read(Frame* frame);

  const std::string& path() const { return path_; }
  bool is_image_folder() const { return is_folder_; }
  double fps() const { return fps_; }
  int width() const { return width_; }
  int height() const { return height_; }
  // Frames the container announces (video) or images found (folder); may be 0
  // for streams that do not say.
  int64_t announced_frame_count() const { return announced_count_; }
  // Frames in the requested range, as far as the announced count tells (for
  // progress bars); 0 when unknown.
  int64_t range_frame_count() const;
  // Index of the frame the next Read() returns.
  int64_t next_index() const { return next_index_; }
  // True when time_s comes from the container's timestamps (see Frame::time_s).
  bool timestamps_from_container() const { return use_pts_; }
  // Smallest and largest interval between consecutive frames read so far [s]
  // (0 before two frames), to tell variable-rate video.
  double min_frame_interval_s() const { return min_dt_; }
  double max_frame_interval_s() const { return max_dt_; }
  // Image files of a folder source, sorted (empty for videos).
  const std::vector<std::string>& image_files() const { return files_; }

 private:
  VideoSource() = default;
  std::string path_;
  VideoSourceOptions options_;
  bool is_folder_ = false;
  std::vector<std::string> files_;
  std::unique_ptr<VideoReader> cap_;  // video files (null for folders)
  double fps_ = 0;
  int width_ = 0, height_ = 0;
  int64_t announced_count_ = 0;
  int64_t next_index_ = 0;
  bool first_frame_pending_ = false;  // Open() already decoded the first frame of the range
  bool use_pts_ = false;              // time_s from the reader's PositionMs()
  double pending_time_s_ = 0;         // timestamp of the pending first frame
  double last_time_s_ = -1;           // of the previous frame read (-1: none)
  double min_dt_ = 0, max_dt_ = 0;
  // Frame time: the container's timestamp when usable (finite, increasing), else index / fps.
  double FrameTime(int64_t index, double pts_s);
  cv::Mat pending_;
  cv::Mat decoded_;  // colour buffer reused by Read() when frames are converted to grey
};

// Lists the image files of a folder, sorted by name (helper of Open(); exposed for tests).
std::vector<std::string> ListImageFiles(const std::string& dir);

}  // namespace fgc::vision
