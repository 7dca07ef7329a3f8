// 64-byte aligned allocator, so that every SoA array starts on a cache line and
// suits aligned SIMD loads of any width up to AVX-512.
#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace dem2d {

inline constexpr std::size_t c_arrayAlignment = 64;

template <class T>
struct AlignedAllocator {
    using value_type = T;

    AlignedAllocator() noexcept = default;
    template <class U>
    AlignedAllocator(const AlignedAllocator<U>& /*other*/) noexcept {}

    T* allocate(std::size_t n) {
        return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t{c_arrayAlignment}));
    }
    void deallocate(T* p, std::size_t /*n*/) noexcept {
        ::operator delete(p, std::align_val_t{c_arrayAlignment});
    }

    template <class U>
    bool operator==(const AlignedAllocator<U>& /*other*/) const noexcept { return true; }
};

template <class T>
using AlignedVector = std::vector<T, AlignedAllocator<T>>;

}  // namespace dem2d
