// Internal to the glTF loader: the error every loader step throws, and the
// checked index lookup all of them use.
//
// Steps throw FormatError with the problem only ("accessor 3 ..."); loadGltf
// catches it once and rethrows sl::InputError prefixed with the file name.
#pragma once

#include <fmt/format.h>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace sl::gltf {

struct FormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <class... Args>
[[noreturn]] void fail(fmt::format_string<Args...> format, Args&&... args) {
  throw FormatError(fmt::format(format, std::forward<Args>(args)...));
}

/// array[index] after checking the index: glTF 2.0 §3.3 says indices MUST
/// point to existing elements, and tinygltf 2.7 does not check most of them.
template <class T>
const T& at(const std::vector<T>& array, int index, const char* what) {
  if (index < 0 || size_t(index) >= array.size()) fail("{} {} does not exist ({} defined)", what, index, array.size());
  return array[size_t(index)];
}

}  // namespace sl::gltf
