#pragma once
// Video and image files: the only door to OpenCV's videoio and imgcodecs.
//
// Those two modules pull in FFmpeg, GDAL, HDF5, GDCM and every image codec (some 200 shared
// libraries, ~0.25 s of dynamic relocation and ~50 MB). So they live in a plugin, the shared
// library libfgc_media.so next to the executable, which Media() loads the first time a
// program reads or writes a video or an image file; commands that never touch one (most of
// `fgc`) start without them.
//
//   FGC_ASSIGN_OR_RETURN(const vision::MediaIo* media, vision::Media());
//   std::unique_ptr<vision::VideoReader> in = media->OpenVideoReader("clip.mp4");
//   if (!in) { ... not a video FFmpeg opens ... }
//   cv::Mat frame;
//   while (in->Read(&frame)) { ... }
//
// The plugin keeps OpenCV's behaviour as it is (same backends, flags and exceptions); callers
// word the errors, as they did when they called OpenCV themselves.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "fgc/util/status.h"

namespace fgc::vision {

// A decoding video stream (cv::VideoCapture with the FFmpeg backend).
class VideoReader {
 public:
  virtual ~VideoReader() = default;
  // Decodes the next frame into *frame; false at the end of the stream or when it does not decode.
  virtual bool Read(cv::Mat* frame) = 0;
  // Skips the next frame (decodes it without returning it); false as Read().
  virtual bool Grab() = 0;
  // What the container announces [frames/s]; 0 or NaN when it does not say.
  virtual double Fps() const = 0;
  // Frames the container announces; 0 or negative when it does not say.
  virtual double FrameCount() const = 0;
  // Presentation time of the frame last read [ms from the start of the stream].
  virtual double PositionMs() const = 0;
};

// An encoding video stream (cv::VideoWriter); frames must have the size given at opening.
class VideoWriter {
 public:
  virtual ~VideoWriter() = default;
  virtual void Write(const cv::Mat& frame) = 0;
  // Flushes and closes the file (also done by the destructor).
  virtual void Close() = 0;
};

// Which OpenCV video backend writes a file.
enum class VideoBackend {
  kAny,     // OpenCV's own choice (cv::CAP_ANY)
  kFfmpeg,  // FFmpeg only (cv::CAP_FFMPEG)
};

// The plugin's operations. Stateless: one instance for the whole process, safe from any thread
// (each reader / writer belongs to one thread at a time, as OpenCV's).
class MediaIo {
 public:
  virtual ~MediaIo() = default;
  // Opens a video file with the FFmpeg backend; nullptr when it does not open.
  virtual std::unique_ptr<VideoReader> OpenVideoReader(const std::string& path) const = 0;
  // Opens `path` for writing with the 4-character FourCC `codec` (e.g. "MJPG", "avc1") at `fps`
  // [frames/s]; nullptr when the backend cannot write that codec to that file.
  virtual std::unique_ptr<VideoWriter> OpenVideoWriter(const std::string& path,
                                                       VideoBackend backend,
                                                       const std::string& codec, double fps,
                                                       cv::Size size, bool colour) const = 0;
  // Reads an image file as stored (cv::IMREAD_UNCHANGED: depth and channels kept); empty when
  // the file does not decode.
  virtual cv::Mat ReadImage(const std::string& path) const = 0;
  // Writes an image file, format from the extension; false on failure.
  virtual bool WriteImage(const std::string& path, const cv::Mat& image) const = 0;
  // Encodes an image as PNG into *png; false on failure.
  virtual bool EncodePng(const cv::Mat& image, std::vector<uint8_t>* png) const = 0;
};

// The plugin, loaded on the first call (thread-safe; it stays loaded). An IoError naming the
// library's path when it is missing or does not load.
util::Expected<const MediaIo*> Media();

// Where Media() looks for the plugin: $FGC_MEDIA_LIBRARY when set, else the first readable of
// libfgc_media.so beside the running executable (build tree), EXE/../lib/fgc/ (installed
// programs), beside the shared object linking fgc::util (the Python module fgc/_fgc*.so) and
// LIB/fgc/ beside a shared libfgc_util (programs of users).
std::string MediaLibraryPath();

// Name of the function the plugin exports (extern "C", returns its const MediaIo*), and its
// interface version: a plugin from another build of different layout is refused by name.
inline constexpr const char* kMediaEntryPoint = "fgc_media_io_v1";
using MediaEntryPoint = const MediaIo* (*)();

}  // namespace fgc::vision
