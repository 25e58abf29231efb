// Internal to skinning/: filling big arrays cheaply. On the project's machines (virtual
// machines) each 4 KB page fault costs about 13 µs, so merely touching a fresh 100 MB array
// costs some 300 ms; asking for transparent huge pages (2 MB) before the first touch makes that
// a few milliseconds. Linux only; elsewhere, and where huge pages are off, nothing happens.
#pragma once

#include <cstddef>
#include <vector>

namespace autorig {

// Asks that the untouched pages of [data, data + bytes) be backed by huge pages.
void prefer_huge_pages(const void* data, std::size_t bytes);

// reserve(n), then prefer_huge_pages over the new storage: call before filling the vector.
template <class T>
void reserve_big(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  prefer_huge_pages(v.data(), v.capacity() * sizeof(T));
}

}  // namespace autorig
