#pragma once
// The one hand-off queue of the pipeline (docs/conventions.md: Pipeline and threads):
// bounded, blocking push for offline runs, drop-oldest push for live sources,
// Close() that wakes every waiter, and Pop() that returns empty once the
// queue is closed and drained.

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <utility>

namespace hgpt::vision {

template <typename T>
class BoundedQueue {
 public:
  // A queue holding at most `capacity` items; throws std::invalid_argument
  // for a capacity of 0 (a zero-capacity hand-off would deadlock).
  explicit BoundedQueue(size_t capacity) : capacity_(capacity) {
    if (capacity == 0) throw std::invalid_argument("BoundedQueue capacity must be > 0 (got 0)");
  }
  BoundedQueue(const BoundedQueue&) = delete;
  BoundedQueue& operator=(const BoundedQueue&) = delete;

  // Waits while the queue is full, then appends the item. Returns false (and
  // drops the item) when the queue is or becomes closed.
  bool Push(T item) {
    std::unique_lock lock(mutex_);
    not_full_.wait(lock, [&] { return closed_ || items_.size() < capacity_; });
    if (closed_) return false;
    items_.push_back(std::move(item));
    lock.unlock();
    not_empty_.notify_one();
    return true;
  }

  // Never waits: when the queue is full the oldest item is removed (counted
  // in NumDropped() and moved into *dropped when given). Returns false when
  // the queue is closed.
  bool PushDropOldest(T item, std::optional<T>* dropped = nullptr) {
    std::unique_lock lock(mutex_);
    if (closed_) return false;
    if (items_.size() >= capacity_) {
      if (dropped != nullptr) dropped->emplace(std::move(items_.front()));
      items_.pop_front();
      ++num_dropped_;
    }
    items_.push_back(std::move(item));
    lock.unlock();
    not_empty_.notify_one();
    return true;
  }

  // Waits for an item and removes it. Returns std::nullopt once the queue is
  // closed and every item pushed before Close() has been popped.
  std::optional<T> Pop() {
    std::unique_lock lock(mutex_);
    not_empty_.wait(lock, [&] { return closed_ || !items_.empty(); });
    return TakeFrontLocked(lock);
  }

  // Removes an item if one is there; never waits.
  std::optional<T> TryPop() {
    std::unique_lock lock(mutex_);
    return TakeFrontLocked(lock);
  }

  // No more pushes: every waiting Push/Pop wakes up; items already queued
  // can still be popped. Idempotent.
  void Close() {
    {
      std::lock_guard lock(mutex_);
      closed_ = true;
    }
    not_empty_.notify_all();
    not_full_.notify_all();
  }

  // Close() and discard the queued items (used when a run is aborted).
  void CloseAndClear() {
    std::deque<T> discarded;
    {
      std::lock_guard lock(mutex_);
      closed_ = true;
      discarded.swap(items_);
    }
    not_empty_.notify_all();
    not_full_.notify_all();
  }

  // True once Close() was called.
  bool IsClosed() const {
    std::lock_guard lock(mutex_);
    return closed_;
  }
  // Number of queued items (a snapshot).
  size_t Size() const {
    std::lock_guard lock(mutex_);
    return items_.size();
  }
  // Maximum number of queued items.
  size_t Capacity() const { return capacity_; }
  // Items removed by PushDropOldest() so far.
  uint64_t NumDropped() const {
    std::lock_guard lock(mutex_);
    return num_dropped_;
  }

 private:
  std::optional<T> TakeFrontLocked(std::unique_lock<std::mutex>& lock) {
    if (items_.empty()) return std::nullopt;
    std::optional<T> item(std::move(items_.front()));
    items_.pop_front();
    lock.unlock();
    not_full_.notify_one();
    return item;
  }

  const size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable not_empty_;
  std::condition_variable not_full_;
  std::deque<T> items_;
  bool closed_ = false;
  uint64_t num_dropped_ = 0;
};

}  // namespace hgpt::vision
