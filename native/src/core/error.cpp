#include "midimotion/core/error.h"

#include <utility>

namespace midimotion::core {

const char* error_kind_name(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kNotFormat: return "not_format";
    case ErrorKind::kCorrupt: return "corrupt";
    case ErrorKind::kInvalidArgument: return "invalid_argument";
    case ErrorKind::kInvalidData: return "invalid_data";
    case ErrorKind::kIo: return "io";
    case ErrorKind::kUnsupported: return "unsupported";
    case ErrorKind::kCancelled: return "cancelled";
    case ErrorKind::kDevice: return "device";
  }
  return "unknown";
}

std::string Location::describe() const {
  std::string out;
  auto add = [&out](const std::string& part) {
    if (!out.empty()) out += ", ";
    out += part;
  };
  if (!path.empty()) add(path);
  if (byte_offset >= 0) add("byte " + std::to_string(byte_offset));
  if (line >= 0) add("line " + std::to_string(line));
  if (!field.empty()) add("field '" + field + "'");
  return out;
}

static std::string compose(const std::string& message, const Location& where) {
  const std::string place = where.describe();
  return place.empty() ? message : place + ": " + message;
}

Error::Error(ErrorKind kind, std::string message, Location where)
    : std::runtime_error(compose(message, where)),
      kind_(kind),
      message_(std::move(message)),
      where_(std::move(where)) {}

std::string Warning::describe() const { return compose(message, where); }

Error field_error(ErrorKind kind, std::string field, std::string message, std::string path) {
  Location where;
  where.path = std::move(path);
  where.field = std::move(field);
  return Error(kind, std::move(message), std::move(where));
}

void throw_invalid_argument(std::string field, std::string rule) {
  throw field_error(ErrorKind::kInvalidArgument, std::move(field), std::move(rule));
}

void throw_invalid_argument(const char* params, const char* field, std::string rule) {
  throw_invalid_argument(std::string(params) + "." + field, std::move(rule));
}

}  // namespace midimotion::core
