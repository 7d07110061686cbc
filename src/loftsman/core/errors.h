#pragma once
/// \file errors.h
/// The typed exception hierarchy (pmp `exceptions.h`, pbrt `FileLoc`). The library never aborts
/// or exits: bad input throws one of these, with a reason a designer can act on.

#include <stdexcept>
#include <string>

namespace loftsman {

/// Base of every Loftsman exception.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A precondition of a public function does not hold (bad parameter, unsupported request).
class InvalidInput : public Error {
 public:
  using Error::Error;
};

/// The connectivity cannot be a T-mesh (non-manifold edge, inconsistent orientation, ...).
class TopologyError : public Error {
 public:
  using Error::Error;
};

/// A model is invalid for the requested operation; `what()` lists the reasons.
class InvalidModel : public InvalidInput {
 public:
  using InvalidInput::InvalidInput;
};

/// Where in a file something went wrong: path, and a line or a JSON pointer when known.
struct FileLocation {
  std::string file;
  int line = 0;              ///< 1-based; 0 when unknown
  std::string json_pointer;  ///< RFC 6901, e.g. "/surfaces/0/vertices/3"; empty when unknown
  std::string to_string() const;
};

/// Reading or writing a file failed; carries the location.
class IoError : public Error {
 public:
  IoError(FileLocation where, const std::string& reason);
  const FileLocation& where() const { return where_; }
  const std::string& reason() const { return reason_; }

 private:
  FileLocation where_;
  std::string reason_;
};

}  // namespace loftsman
