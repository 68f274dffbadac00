#pragma once
//! @file fixed_vector.hpp
//! A vector whose capacity is part of its type: storage is inline (N * sizeof(T) bytes plus one size field),
//! nothing is ever allocated, and a full vector refuses push_back instead of growing.

#include <array>
#include <cstddef>
#include <pavise/assert.hpp>

namespace pavise {

//! Fixed-capacity vector. T must be default-constructible and copyable (all runtime value types are).
//! Footprint: sizeof(std::array<T, N>) + sizeof(std::size_t).
template <typename T, std::size_t N>
class FixedVector {
 public:
  static constexpr std::size_t kCapacity = N;  //!< Maximum number of elements.

  constexpr FixedVector() noexcept = default;

  //! Appends a copy of v. Returns false, and changes nothing, when the vector is full.
  constexpr bool push_back(const T& v) noexcept {
    if (size_ >= N) return false;
    data_[size_++] = v;
    return true;
  }
  //! Removes the last element; a no-op on an empty vector.
  constexpr void pop_back() noexcept {
    if (size_ > 0) --size_;
  }
  constexpr void clear() noexcept { size_ = 0; }
  //! Shrinks to n elements; n larger than size() is ignored (never grows with default values silently).
  constexpr void truncate(std::size_t n) noexcept {
    if (n < size_) size_ = n;
  }

  constexpr std::size_t size() const noexcept { return size_; }
  static constexpr std::size_t capacity() noexcept { return N; }
  constexpr bool empty() const noexcept { return size_ == 0; }
  constexpr bool full() const noexcept { return size_ == N; }

  constexpr T& operator[](std::size_t i) noexcept {
    PAVISE_ASSERT(i < size_);
    return data_[i];
  }
  constexpr const T& operator[](std::size_t i) const noexcept {
    PAVISE_ASSERT(i < size_);
    return data_[i];
  }
  constexpr T& back() noexcept { return (*this)[size_ - 1]; }
  constexpr const T& back() const noexcept { return (*this)[size_ - 1]; }

  constexpr T* begin() noexcept { return data_.data(); }
  constexpr T* end() noexcept { return data_.data() + size_; }
  constexpr const T* begin() const noexcept { return data_.data(); }
  constexpr const T* end() const noexcept { return data_.data() + size_; }
  constexpr T* data() noexcept { return data_.data(); }
  constexpr const T* data() const noexcept { return data_.data(); }

 private:
  std::array<T, N> data_{};
  std::size_t size_ = 0;
};

}  // namespace pavise
