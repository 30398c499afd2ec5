#include "sensor/cola_framer.h"

namespace lidarmap::sensor::cola {

Framer::Framer(std::size_t max_frame_length) : max_frame_length_(max_frame_length) {}

void Framer::reset() {
  buffer_.clear();
  read_pos_ = scan_pos_ = 0;
  in_frame_ = discarding_ = false;
}

void Framer::feed(std::string_view bytes) {
  if (discarding_) {
    // Skip the rest of an oversize frame without buffering it.
    const auto etx = bytes.find(kEtx);
    if (etx == std::string_view::npos) return;
    discarding_ = false;
    bytes.remove_prefix(etx + 1);
  }
  buffer_.append(bytes.data(), bytes.size());
}

void Framer::compact() {
  if (read_pos_ == 0) return;
  if (read_pos_ >= buffer_.size()) {
    buffer_.clear();
  } else if (read_pos_ > 4096 && read_pos_ * 2 > buffer_.size()) {
    buffer_.erase(0, read_pos_);
  } else {
    return;
  }
  read_pos_ = 0;
}

std::optional<std::string> Framer::next() {
  for (;;) {
    if (!in_frame_) {
      const auto stx = buffer_.find(kStx, read_pos_);
      if (stx == std::string::npos) {
        garbage_bytes_ += buffer_.size() - read_pos_;
        read_pos_ = buffer_.size();
        compact();
        return std::nullopt;
      }
      garbage_bytes_ += stx - read_pos_;
      read_pos_ = stx;
      in_frame_ = true;
      scan_pos_ = 1;
    }
    // Look for ETX, or a new STX that means the previous frame was cut off.
    const std::size_t from = read_pos_ + scan_pos_;
    const auto end = buffer_.find_first_of(std::string_view("\x02\x03", 2), from);
    if (end == std::string::npos) {
      const std::size_t len = buffer_.size() - read_pos_ - 1;
      if (len > max_frame_length_) {
        // Oversize: drop what we have and skip to the next ETX.
        ++oversize_frames_;
        buffer_.clear();
        read_pos_ = scan_pos_ = 0;
        in_frame_ = false;
        discarding_ = true;
        return std::nullopt;
      }
      scan_pos_ = buffer_.size() - read_pos_;
      compact();
      return std::nullopt;
    }
    if (buffer_[end] == kStx) {
      // An STX inside a frame: the frame before it never ended. Count it as garbage, resync.
      garbage_bytes_ += end - read_pos_;
      read_pos_ = end;
      scan_pos_ = 1;
      continue;
    }
    const std::size_t len = end - read_pos_ - 1;
    in_frame_ = false;
    if (len > max_frame_length_) {
      ++oversize_frames_;
      read_pos_ = end + 1;
      compact();
      continue;
    }
    std::string payload = buffer_.substr(read_pos_ + 1, len);
    read_pos_ = end + 1;
    compact();
    ++frames_;
    return payload;
  }
}

std::string frame(std::string_view payload) {
  std::string out;
  out.reserve(payload.size() + 2);
  out.push_back(kStx);
  out.append(payload.data(), payload.size());
  out.push_back(kEtx);
  return out;
}

}  // namespace lidarmap::sensor::cola
