#include "view/client_queue.h"

#include <algorithm>
#include <utility>

namespace swarmproof::view {

bool ClientQueue::Push(std::string message) {
  if (overflowed_) return false;
  if (messages_.size() + 1 > limits_.max_queued_messages || bytes_ + message.size() > limits_.max_queued_bytes) {
    overflowed_ = true;
    messages_.clear();
    bytes_ = 0;
    return false;
  }
  bytes_ += message.size();
  peak_bytes_ = std::max(peak_bytes_, bytes_);
  messages_.push_back(std::move(message));
  return true;
}

std::optional<std::string> ClientQueue::Pop() {
  if (messages_.empty()) return std::nullopt;
  std::string m = std::move(messages_.front());
  messages_.pop_front();
  bytes_ -= m.size();
  return m;
}

}  // namespace swarmproof::view
