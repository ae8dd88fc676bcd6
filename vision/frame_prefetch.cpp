#include "fgc/vision/frame_prefetch.h"

#include <utility>

namespace fgc::vision {

FramePrefetcher::FramePrefetcher(VideoSource* source, std::size_t capacity, bool to_grey)
    : source_(source), to_grey_(to_grey), queue_(capacity) {
  FGC_CHECK(source != nullptr, "FramePrefetcher: source is null");
  thread_ = std::thread([this] { Decode(); });
}

FramePrefetcher::~FramePrefetcher() {
  queue_.Close();  // a frame being decoded is finished first, then dropped
  thread_.join();
}

void FramePrefetcher::Decode() {
  // Waits for room before decoding: at most `capacity` frames exist ahead of the consumer.
  while (queue_.WaitForRoom()) {
    Frame f;
    util::Status s = source_->Read(&f);  // this is the work to overlap
    if (!s.ok()) {
      end_ = std::move(s);
      queue_.Close();
      return;
    }
    if (to_grey_) ConvertToGrey(f.image, &f.image);
    if (!queue_.Push(std::move(f))) return;
  }
}

util::Status FramePrefetcher::Next(Frame* frame) {
  if (queue_.Pop(frame)) return util::Status::Ok();
  return end_;  // the queue is closed only after end_ is set (or by the destructor)
}

}  // namespace fgc::vision
