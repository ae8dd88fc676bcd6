#include "fgc/vision/frame_prefetch.h"

#include <utility>

namespace fgc::vision {

FramePrefetcher::FramePrefetcher(VideoSource* source, std::size_t capacity, bool to_grey)
    : source_(source), capacity_(capacity), to_grey_(to_grey) {
  FGC_CHECK(source != nullptr, "FramePrefetcher: source is null");
  FGC_CHECK(capacity >= 1, "FramePrefetcher: capacity must be >= 1");
  thread_ = std::thread([this] { Decode(); });
}

FramePrefetcher::~FramePrefetcher() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  not_full_.notify_all();
  thread_.join();
}

void FramePrefetcher::Decode() {
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      not_full_.wait(lock, [this] { return stop_ || queue_.size() < capacity_; });
      if (stop_) return;
    }
    Frame f;
    util::Status s = source_->Read(&f);  // outside the lock: this is the work to overlap
    const bool ok = s.ok();
    if (ok && to_grey_) ConvertToGrey(f.image, &f.image);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (ok) {
        queue_.push_back(std::move(f));
      } else {
        end_ = std::move(s);
        done_ = true;
      }
    }
    not_empty_.notify_one();
    if (!ok) return;
  }
}

util::Status FramePrefetcher::Next(Frame* frame) {
  std::unique_lock<std::mutex> lock(mutex_);
  not_empty_.wait(lock, [this] { return !queue_.empty() || done_; });
  if (queue_.empty()) return end_;
  *frame = std::move(queue_.front());
  queue_.pop_front();
  lock.unlock();
  not_full_.notify_one();
  return util::Status::Ok();
}

}  // namespace fgc::vision
