#pragma once
// Typed exceptions of the core. The core never prints and never exits: every failure is thrown with a
// message that says what is wrong and where (which simplex, which file and line).
#include <cstdint>
#include <stdexcept>
#include <string>

namespace gamer {

// Base of everything the core throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The mesh is invalid for the requested operation, or the input arrays describe no valid mesh.
class MeshError : public Error {
 public:
  using Error::Error;
};

// A file could not be read or written. what() is "<path>:<line>: <message>" (line 0 = not line-based,
// then the byte offset is in the message).
class FileError : public Error {
 public:
  FileError(const std::string& path, std::uint64_t line, const std::string& message)
      : Error(path + ":" + std::to_string(line) + ": " + message), path_(path), line_(line) {}
  const std::string& path() const { return path_; }
  std::uint64_t line() const { return line_; }

 private:
  std::string path_;
  std::uint64_t line_;
};

// An option or argument value outside what the operation accepts (a negative iteration count, a
// mask of the wrong length): what() names the function, the option and the value. Not an Error:
// it derives from std::invalid_argument, which the Python bindings turn into ValueError, the
// exception Python code raises for a bad argument.
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The user asked for the operation to stop (progress callback returned false).
class Cancelled : public Error {
 public:
  Cancelled() : Error("operation cancelled") {}
};

}  // namespace gamer
