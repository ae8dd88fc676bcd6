#pragma once
// Decodes ahead on its own thread: a bounded queue of frames between VideoSource::Read (decoding
// and the grey conversion) and the consumer (tag detection), so on a machine with >= 2 cores the
// two overlap instead of running one after the other. Frames, their order, times and the final
// status are exactly those of calling source->Read() in a loop.
//
//   FramePrefetcher pre(&source, 4);
//   Frame f;
//   while (true) {
//     util::Status s = pre.Next(&f);
//     if (s.code() == util::StatusCode::kNotFound) break;  // end of the range, as Read()
//     FGC_RETURN_IF_ERROR(s);
//     ...
//   }

#include <cstddef>
#include <thread>

#include "fgc/util/bounded_queue.h"
#include "fgc/util/status.h"
#include "fgc/vision/video_source.h"

namespace fgc::vision {

class FramePrefetcher {
 public:
  // capacity >= 1 frames decoded ahead (memory: capacity frames). The source must outlive this
  // object and is used only by the decoder thread until it is destroyed. to_grey: colour frames
  // are turned into 8-bit grey on the decoder thread (cv::COLOR_BGR2GRAY, the conversion a grey
  // VideoSource makes), so a consumer that wants grey does not pay for it.
  FramePrefetcher(VideoSource* source, std::size_t capacity, bool to_grey = false);
  ~FramePrefetcher();  // stops the decoder (a frame being decoded is finished first)
  FramePrefetcher(const FramePrefetcher&) = delete;
  FramePrefetcher& operator=(const FramePrefetcher&) = delete;

  // The next frame, or the status Read() returned (kNotFound at the end of the range). After a
  // non-ok status every further call returns it again.
  util::Status Next(Frame* frame);

 private:
  void Decode();

  VideoSource* source_;
  const bool to_grey_;
  util::BoundedQueue<Frame> queue_;
  util::Status end_;  // status that ended decoding (written before queue_ is closed)
  std::thread thread_;
};

}  // namespace fgc::vision
