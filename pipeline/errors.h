// The two kinds of failure pipeline/ reports to its callers.
//
// Both carry a one-line message that names the file (or path) and the
// problem, so a command-line tool can print what() and exit without adding
// context of its own.
#pragma once

#include <stdexcept>

namespace sl {

/// A scene or image that cannot be used: unreadable, malformed, unsafe or
/// unsupported. Example: "scene.glb: accessor 3 runs past the end of bufferView 1".
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// An output file that could not be written. Nothing is left at the path
/// (writes are atomic, see image_io.h).
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace sl
