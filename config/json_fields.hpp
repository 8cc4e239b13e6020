#pragma once
// Reading the plain parameter structs of core/ from JSON, with errors that name the file and field.
//
// Every configuration file is a JSON object; a field is addressed by its dotted path ("X_IS.p"). A
// missing field, a wrong type or a non-finite number raises ConfigError with the file and the path, so
// the user can fix the file without reading code. Optional fields keep the struct's documented default.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "core/geometry/rigid_transform.hpp"

namespace plumbline::config {

/// The one exception type of configuration loading: what is wrong, in which file, at which field.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, const std::string& field, const std::string& what)
      : std::runtime_error(file + ": field '" + field + "': " + what), file_(file), field_(field) {}
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_;
  std::string field_;
};

/// A JSON object being read, with the file name and the path of the object for error messages.
class JsonFields {
 public:
  JsonFields(const nlohmann::json& object, std::string file, std::string path = "");

  /// Parses a whole file; a syntax error names the file, line and column.
  static nlohmann::json parse_file(const std::string& file);

  bool has(const std::string& key) const;
  /// A required finite number.
  double number(const std::string& key) const;
  /// An optional finite number: `fallback` when absent.
  double number(const std::string& key, double fallback) const;
  /// A required integer.
  long long integer(const std::string& key) const;
  long long integer(const std::string& key, long long fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string string(const std::string& key) const;
  std::string string(const std::string& key, const std::string& fallback) const;
  /// An array of exactly 3 finite numbers.
  Eigen::Vector3d vector3(const std::string& key) const;
  Eigen::Vector3d vector3(const std::string& key, const Eigen::Vector3d& fallback) const;
  /// A pose object {"p": [x, y, z] (m), "rpy_deg": [roll, pitch, yaw] (deg, R = Rz(yaw) Ry(pitch)
  /// Rx(roll))} or {"p": [...], "q_wxyz": [w, x, y, z]} (normalized; must not be zero).
  geometry::RigidTransform pose(const std::string& key) const;
  /// The sub-object at `key`, for nested reading.
  JsonFields object(const std::string& key) const;

  const std::string& file() const { return file_; }
  std::string path_of(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  const nlohmann::json& required(const std::string& key) const;

  const nlohmann::json& object_;
  std::string file_;
  std::string path_;
};

}  // namespace plumbline::config
