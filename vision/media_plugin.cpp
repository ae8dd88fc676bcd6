// libfgc_media.so: the implementation of vision/media_io.h on OpenCV's videoio and imgcodecs,
// loaded at run time by vision::Media(). It is the only binary of the toolkit's process that
// links those modules.

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "fgc/vision/media_io.h"

namespace fgc::vision {
namespace {

class CvVideoReader final : public VideoReader {
 public:
  bool Open(const std::string& path) { return cap_.open(path, cv::CAP_FFMPEG); }
  bool Read(cv::Mat* frame) override { return cap_.read(*frame); }
  bool Grab() override { return cap_.grab(); }
  double Fps() const override { return cap_.get(cv::CAP_PROP_FPS); }
  double FrameCount() const override { return cap_.get(cv::CAP_PROP_FRAME_COUNT); }
  double PositionMs() const override { return cap_.get(cv::CAP_PROP_POS_MSEC); }

 private:
  // cv::VideoCapture::get is not const (it may query the backend).
  mutable cv::VideoCapture cap_;
};

class CvVideoWriter final : public VideoWriter {
 public:
  bool Open(const std::string& path, VideoBackend backend, int fourcc, double fps, cv::Size size,
            bool colour) {
    if (backend == VideoBackend::kFfmpeg)
      return writer_.open(path, cv::CAP_FFMPEG, fourcc, fps, size, colour);
    return writer_.open(path, fourcc, fps, size, colour);
  }
  void Write(const cv::Mat& frame) override { writer_.write(frame); }
  void Close() override { writer_.release(); }

 private:
  cv::VideoWriter writer_;
};

class CvMediaIo final : public MediaIo {
 public:
  std::unique_ptr<VideoReader> OpenVideoReader(const std::string& path) const override {
    auto reader = std::make_unique<CvVideoReader>();
    if (!reader->Open(path)) return nullptr;
    return reader;
  }
  std::unique_ptr<VideoWriter> OpenVideoWriter(const std::string& path, VideoBackend backend,
                                               const std::string& codec, double fps, cv::Size size,
                                               bool colour) const override {
    if (codec.size() != 4) return nullptr;
    const int fourcc = cv::VideoWriter::fourcc(codec[0], codec[1], codec[2], codec[3]);
    // Opened in place: the stream of a cv::VideoWriter is shared by its copies.
    auto writer = std::make_unique<CvVideoWriter>();
    if (!writer->Open(path, backend, fourcc, fps, size, colour)) return nullptr;
    return writer;
  }
  cv::Mat ReadImage(const std::string& path) const override {
    return cv::imread(path, cv::IMREAD_UNCHANGED);
  }
  bool WriteImage(const std::string& path, const cv::Mat& image) const override {
    return cv::imwrite(path, image);
  }
  bool EncodePng(const cv::Mat& image, std::vector<uint8_t>* png) const override {
    return cv::imencode(".png", image, *png);
  }
};

}  // namespace
}  // namespace fgc::vision

extern "C" __attribute__((visibility("default"))) const fgc::vision::MediaIo* fgc_media_io_v1() {
  static const fgc::vision::CvMediaIo media;
  return &media;
}
