// FixedVector<T, N>: a vector with its capacity inside the object, for the
// small, bounded lists a robot's sensors return every tick (obstacles, visible
// tasks) so that sensing never touches the heap.
//
// Invariants: size() <= N; elements [0, size()) are the contents. Elements
// past size() stay constructed (T must be default-constructible) so that
// clear() and refilling reuse them, e.g. a std::string keeps its buffer.
//
// Thread-safety: none; a value type.
#ifndef SWARMPROOF_WORLD_FIXED_VECTOR_H_
#define SWARMPROOF_WORLD_FIXED_VECTOR_H_

#include <array>
#include <cassert>
#include <cstddef>
#include <utility>

namespace swarmproof::world {

template <typename T, size_t N>
class FixedVector {
 public:
  static constexpr size_t kCapacity = N;

  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == N; }
  static constexpr size_t capacity() { return N; }

  // REQUIRES: i < size()
  T& operator[](size_t i) {
    assert(i < size_);
    return items_[i];
  }
  const T& operator[](size_t i) const {
    assert(i < size_);
    return items_[i];
  }
  // REQUIRES: !empty()
  T& back() { return (*this)[size_ - 1]; }
  const T& back() const { return (*this)[size_ - 1]; }

  T* begin() { return items_.data(); }
  T* end() { return items_.data() + size_; }
  const T* begin() const { return items_.data(); }
  const T* end() const { return items_.data() + size_; }

  // REQUIRES: !full()
  void push_back(T item) {
    assert(size_ < N);
    items_[size_++] = std::move(item);
  }
  // Appends the element already constructed in the next slot and returns it
  // for the caller to overwrite, field by field: what it held before (from an
  // earlier fill) is still there, which is what lets a string member be
  // refilled without allocating. REQUIRES: !full()
  T& grow_back() {
    assert(size_ < N);
    return items_[size_++];
  }
  // REQUIRES: !empty()
  void pop_back() {
    assert(size_ > 0);
    --size_;
  }
  void clear() { size_ = 0; }

 private:
  std::array<T, N> items_{};
  size_t size_ = 0;
};

}  // namespace swarmproof::world

#endif  // SWARMPROOF_WORLD_FIXED_VECTOR_H_
