#pragma once

#include <cassert>
#include <cstddef>
#include <iterator>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/pose2d.h"
#include "scan/laser_scan.h"

namespace lidarmap::io {

// One scan of a recording with what was known at its time.
struct RecordedScan {
  LaserScan scan;                   // scan.stamp: the device clock mapped to host time
  double host_stamp = 0.0;          // host time the telegram arrived (bag record time); 0 = stamp
  std::string raw_telegram;         // the CoLa-A payload exactly as received, when recorded live
  std::optional<Pose2D> odometry;   // the robot's odometry pose at the scan (CARMEN logs give it)
  std::optional<Pose2D> truth;      // ground truth (simulator recordings)
};

// Scans kept in a file and decoded when asked for: an index of offsets in memory, nothing else
// per scan. Implementations are thread-safe (the GUI and the worker may read at once).
class ScanStore {
 public:
  virtual ~ScanStore() = default;
  virtual std::size_t size() const = 0;
  // Decodes scan i (i < size()). A scan that no longer decodes (the file changed under us) comes
  // back with no ranges.
  virtual RecordedScan at(std::size_t i) const = 0;
  // What is known from the index alone, without decoding (for summaries of long recordings).
  virtual double hostStamp(std::size_t i) const = 0;
  virtual bool hasTelegram(std::size_t i) const = 0;
  // Seconds from the first scan's stamp to the last's (decoded once, then kept).
  virtual double duration() const = 0;
};

// The scans of a recording: either in memory (readers of small text formats, tests, the
// simulator) or streamed from a ScanStore (bags and MCAP files of any length). Elements are
// handed out by value (a copy or a fresh decode), so that a streamed recording of hours never
// holds more than its index; in memory they can also be changed in place with mutableAt().
class ScanList {
 public:
  class const_iterator {
   public:
    using iterator_category = std::random_access_iterator_tag;
    using value_type = RecordedScan;
    using difference_type = std::ptrdiff_t;
    using pointer = void;
    using reference = const RecordedScan;

    const_iterator() = default;
    const_iterator(const ScanList* l, std::size_t i) : list_(l), i_(i) {}
    const RecordedScan operator*() const { return (*list_)[i_]; }
    const RecordedScan operator[](difference_type n) const { return (*list_)[i_ + n]; }
    const_iterator& operator++() { ++i_; return *this; }
    const_iterator operator++(int) { auto t = *this; ++i_; return t; }
    const_iterator& operator--() { --i_; return *this; }
    const_iterator operator--(int) { auto t = *this; --i_; return t; }
    const_iterator& operator+=(difference_type n) { i_ += n; return *this; }
    const_iterator& operator-=(difference_type n) { i_ -= n; return *this; }
    const_iterator operator+(difference_type n) const { return {list_, i_ + n}; }
    const_iterator operator-(difference_type n) const { return {list_, i_ - n}; }
    difference_type operator-(const const_iterator& o) const {
      return static_cast<difference_type>(i_) - static_cast<difference_type>(o.i_);
    }
    bool operator==(const const_iterator& o) const { return i_ == o.i_; }
    bool operator!=(const const_iterator& o) const { return i_ != o.i_; }
    bool operator<(const const_iterator& o) const { return i_ < o.i_; }
    bool operator>(const const_iterator& o) const { return i_ > o.i_; }
    bool operator<=(const const_iterator& o) const { return i_ <= o.i_; }
    bool operator>=(const const_iterator& o) const { return i_ >= o.i_; }

   private:
    const ScanList* list_ = nullptr;
    std::size_t i_ = 0;
  };
  using iterator = const_iterator;
  using value_type = RecordedScan;
  using size_type = std::size_t;

  ScanList() = default;
  ScanList(std::initializer_list<RecordedScan> l) : memory_(l) {}
  explicit ScanList(std::shared_ptr<const ScanStore> store) : store_(std::move(store)) {}

  bool streamed() const { return store_ != nullptr; }
  const ScanStore* store() const { return store_.get(); }
  std::size_t size() const { return store_ ? store_->size() : memory_.size(); }
  bool empty() const { return size() == 0; }

  // A copy (in memory) or a decode (streamed): const, so that writing to it does not compile.
  const RecordedScan operator[](std::size_t i) const {
    return store_ ? store_->at(i) : memory_[i];
  }
  const RecordedScan front() const { return (*this)[0]; }
  const RecordedScan back() const { return (*this)[size() - 1]; }
  const_iterator begin() const { return {this, 0}; }
  const_iterator end() const { return {this, size()}; }
  // The record time (host arrival) of scan i without decoding it.
  double hostStamp(std::size_t i) const {
    return store_ ? store_->hostStamp(i) : memory_[i].host_stamp;
  }
  bool hasTelegram(std::size_t i) const {
    return store_ ? store_->hasTelegram(i) : !memory_[i].raw_telegram.empty();
  }
  // Seconds from the first scan to the last (0 for fewer than two).
  double duration() const {
    if (store_) return store_->duration();
    return memory_.size() < 2 ? 0.0 : memory_.back().scan.stamp - memory_.front().scan.stamp;
  }

  // In memory only (checked in debug builds).
  RecordedScan& mutableAt(std::size_t i) {
    assert(!store_);
    return memory_[i];
  }
  std::vector<RecordedScan>& memory() {
    assert(!store_);
    return memory_;
  }
  void push_back(RecordedScan s) {
    assert(!store_);
    memory_.push_back(std::move(s));
  }
  template <typename... A>
  RecordedScan& emplace_back(A&&... a) {
    assert(!store_);
    return memory_.emplace_back(std::forward<A>(a)...);
  }
  void reserve(std::size_t n) {
    if (!store_) memory_.reserve(n);
  }
  void clear() {
    store_.reset();
    memory_.clear();
  }
  // Keeps the first n scans (in memory: drops the rest; streamed: copies n scans into memory).
  void truncate(std::size_t n);

 private:
  std::vector<RecordedScan> memory_;
  std::shared_ptr<const ScanStore> store_;
};

inline void ScanList::truncate(std::size_t n) {
  if (!store_) {
    if (n < memory_.size()) memory_.resize(n);
    return;
  }
  std::vector<RecordedScan> v;
  v.reserve(std::min(n, store_->size()));
  for (std::size_t i = 0; i < n && i < store_->size(); ++i) v.push_back(store_->at(i));
  store_.reset();
  memory_ = std::move(v);
}

}  // namespace lidarmap::io
