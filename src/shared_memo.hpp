#pragma once
// Internal (not installed): a process-wide memo of pure functions of some floating-point
// inputs, keyed by their exact bits, for the set-ups that many predictions repeat (the
// enclosures of Phi(h), the changes of coordinates).

#include <Eigen/Core>

#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

namespace lpvbox::detail {

/// The exact bits of the inputs (so -0.0 and 0.0 differ, and NaNs by payload: never a wrong hit).
class BitsKey {
 public:
  BitsKey& add(double x) {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    words_.push_back(bits);
    return *this;
  }
  BitsKey& add(std::uint64_t word) {
    words_.push_back(word);
    return *this;
  }
  BitsKey& add(const Eigen::MatrixXd& m) {
    add(static_cast<std::uint64_t>(m.rows())).add(static_cast<std::uint64_t>(m.cols()));
    const std::size_t at = words_.size();
    words_.resize(at + static_cast<std::size_t>(m.size()));
    std::memcpy(words_.data() + at, m.data(), static_cast<std::size_t>(m.size()) * sizeof(double));
    return *this;
  }
  bool operator<(const BitsKey& other) const { return words_ < other.words_; }

 private:
  std::vector<std::uint64_t> words_;
};

/// Values shared by every thread of the process, thread-safe; bounded (started afresh past
/// `max_entries`). The values are immutable once inserted.
template <typename Value>
class SharedMemo {
 public:
  explicit SharedMemo(std::size_t max_entries) : max_entries_(max_entries) {}
  std::shared_ptr<const Value> find(const BitsKey& key) const {
    const std::lock_guard lock(mutex_);
    const auto found = entries_.find(key);
    return found == entries_.end() ? nullptr : found->second;
  }
  void insert(BitsKey key, std::shared_ptr<const Value> value) {
    const std::lock_guard lock(mutex_);
    if (entries_.size() >= max_entries_) entries_.clear();
    entries_.emplace(std::move(key), std::move(value));
  }

 private:
  std::size_t max_entries_;
  mutable std::mutex mutex_;
  std::map<BitsKey, std::shared_ptr<const Value>> entries_;
};

}  // namespace lpvbox::detail
