// Errors and warnings shared by every native module.
//
// An Error says what kind of failure it is, where it happened (file path plus
// a byte offset or a 1-based line, whichever applies) and what was expected.
// Errors cross into Python as midimotion.MidiMotionError with the same fields
// (see native/python/bind_core.cpp). Native code never aborts and never prints:
// it throws an Error or records a Warning on its result.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace midimotion::core {

enum class ErrorKind {
  kNotFormat,        // the input is not this format at all (wrong magic, empty)
  kCorrupt,          // the format is recognised but the data breaks it
  kInvalidArgument,  // a parameter or option is out of its documented range
  kInvalidData,      // well-formed input whose content cannot be used (missing joint...)
  kIo,               // the operating system refused (open, read, write)
  kUnsupported,      // valid but not handled by this build
  kCancelled,        // the caller's progress callback asked to stop
  kDevice,           // a capture device failed or disappeared
};

const char* error_kind_name(ErrorKind kind);

// Where something happened. Unknown fields stay at their defaults.
struct Location {
  std::string path;          // file the data came from; empty for in-memory data
  std::int64_t byte_offset = -1;  // 0-based byte offset into the file, or -1
  std::int64_t line = -1;         // 1-based line number for text formats, or -1
  std::string field;         // name of the field, parameter or element concerned

  std::string describe() const;  // "file.mid, byte 14, field 'division'"
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, std::string message, Location where = {});

  ErrorKind kind() const { return kind_; }
  const Location& where() const { return where_; }
  // The message without the location prefix.
  const std::string& message() const { return message_; }

 private:
  ErrorKind kind_;
  std::string message_;
  Location where_;
};

// A problem that was recovered from; listed on the result, never printed.
struct Warning {
  std::string message;
  Location where;
  std::string describe() const;
};

using Warnings = std::vector<Warning>;

// The one way the modules build an Error that names the field concerned: the
// message is kept as given (Error adds the "field '...'" place in front).
// `path` is the file the value came from, empty for in-memory data.
Error field_error(ErrorKind kind, std::string field, std::string message, std::string path = {});
// Throws field_error(kInvalidArgument, field, rule): the parameter or option
// `field` breaks `rule` ("must be >= 1").
[[noreturn]] void throw_invalid_argument(std::string field, std::string rule);
// The same for field `field` of the parameter struct `params`, named
// "params.field" ("EmbedParams.neighbours").
[[noreturn]] void throw_invalid_argument(const char* params, const char* field, std::string rule);

}  // namespace midimotion::core
