#pragma once
// A bounded first-in first-out queue between two threads: Push blocks while the queue is full,
// Pop while it is empty, and Close() wakes both (Push then refuses, Pop hands out what is left
// and then reports the end). The hand-off of vision::FramePrefetcher (decoder thread -> tracker)
// and of TrackVideo's pose thread (tracker -> poses).
//
//   util::BoundedQueue<Frame> q(4);
//   producer: while (q.WaitForRoom()) { Frame f = Make(); if (!q.Push(std::move(f))) break; }
//             q.Close();
//   consumer: Frame f; while (q.Pop(&f)) Use(f);

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <utility>

#include "fgc/util/status.h"

namespace fgc::util {

template <typename T>
class BoundedQueue {
 public:
  explicit BoundedQueue(std::size_t capacity) : capacity_(capacity) {
    FGC_CHECK(capacity >= 1, "BoundedQueue: capacity must be >= 1");
  }
  BoundedQueue(const BoundedQueue&) = delete;
  BoundedQueue& operator=(const BoundedQueue&) = delete;

  // Blocks until there is room for an item or the queue is closed; false if closed. Lets a
  // producer wait before making an item, so at most `capacity` items ever exist.
  bool WaitForRoom() {
    std::unique_lock<std::mutex> lock(mutex_);
    not_full_.wait(lock, [this] { return closed_ || items_.size() < capacity_; });
    return !closed_;
  }
  // Blocks until there is room or the queue is closed; false (the item dropped) if closed.
  bool Push(T item) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      not_full_.wait(lock, [this] { return closed_ || items_.size() < capacity_; });
      if (closed_) return false;
      items_.push_back(std::move(item));
    }
    not_empty_.notify_one();
    return true;
  }
  // Blocks until there is an item (true, moved into *item) or the queue is closed and empty
  // (false). What the producer did before Close() is visible to the consumer after a false.
  bool Pop(T* item) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      not_empty_.wait(lock, [this] { return closed_ || !items_.empty(); });
      if (items_.empty()) return false;
      *item = std::move(items_.front());
      items_.pop_front();
    }
    not_full_.notify_one();
    return true;
  }
  // No more items: wakes every waiting Push, Pop and WaitForRoom. Idempotent.
  void Close() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    not_empty_.notify_all();
    not_full_.notify_all();
  }

 private:
  const std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable not_empty_, not_full_;
  std::deque<T> items_;
  bool closed_ = false;
};

}  // namespace fgc::util
