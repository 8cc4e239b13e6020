#include "config/json_fields.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <Eigen/Geometry>

namespace plumbline::config {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

}  // namespace

JsonFields::JsonFields(const nlohmann::json& object, std::string file, std::string path)
    : object_(object), file_(std::move(file)), path_(std::move(path)) {
  if (!object_.is_object()) {
    throw ConfigError(file_, path_.empty() ? "(top level)" : path_, "expected a JSON object");
  }
}

nlohmann::json JsonFields::parse_file(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file, "(file)", "cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  try {
    return nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    // e.what() carries "line L, column C" from the parser's position.
    throw ConfigError(file, "(syntax)", e.what());
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(file, "(value)", e.what());  // e.g. a number too large for a double
  }
}

void JsonFields::fail(const std::string& key, const std::string& what) const {
  throw ConfigError(file_, path_of(key), what);
}

bool JsonFields::has(const std::string& key) const { return object_.contains(key); }

const nlohmann::json& JsonFields::required(const std::string& key) const {
  const auto it = object_.find(key);
  if (it == object_.end()) fail(key, "missing");
  return *it;
}

double JsonFields::number(const std::string& key) const {
  const nlohmann::json& v = required(key);
  if (!v.is_number()) fail(key, "expected a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(key, "not a finite number");
  return x;
}

double JsonFields::number(const std::string& key, double fallback) const {
  return has(key) ? number(key) : fallback;
}

long long JsonFields::integer(const std::string& key) const {
  const nlohmann::json& v = required(key);
  if (!v.is_number_integer()) fail(key, "expected an integer");
  return v.get<long long>();
}

long long JsonFields::integer(const std::string& key, long long fallback) const {
  return has(key) ? integer(key) : fallback;
}

bool JsonFields::boolean(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const nlohmann::json& v = required(key);
  if (!v.is_boolean()) fail(key, "expected true or false");
  return v.get<bool>();
}

std::string JsonFields::string(const std::string& key) const {
  const nlohmann::json& v = required(key);
  if (!v.is_string()) fail(key, "expected a string");
  return v.get<std::string>();
}

std::string JsonFields::string(const std::string& key, const std::string& fallback) const {
  return has(key) ? string(key) : fallback;
}

Eigen::Vector3d JsonFields::vector3(const std::string& key) const {
  const nlohmann::json& v = required(key);
  if (!v.is_array() || v.size() != 3) fail(key, "expected an array of 3 numbers");
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    if (!v[i].is_number()) fail(key, "element " + std::to_string(i) + " is not a number");
    out[i] = v[i].get<double>();
    if (!std::isfinite(out[i])) fail(key, "element " + std::to_string(i) + " is not finite");
  }
  return out;
}

Eigen::Vector3d JsonFields::vector3(const std::string& key, const Eigen::Vector3d& fallback) const {
  return has(key) ? vector3(key) : fallback;
}

geometry::RigidTransform JsonFields::pose(const std::string& key) const {
  const JsonFields pose = object(key);
  const Eigen::Vector3d p = pose.vector3("p");
  if (pose.has("rpy_deg") && pose.has("q_wxyz")) pose.fail("rpy_deg", "give either rpy_deg or q_wxyz, not both");
  if (pose.has("q_wxyz")) {
    const nlohmann::json& q = pose.required("q_wxyz");
    if (!q.is_array() || q.size() != 4) pose.fail("q_wxyz", "expected an array of 4 numbers [w, x, y, z]");
    double c[4];
    for (int i = 0; i < 4; ++i) {
      if (!q[i].is_number() || !std::isfinite(q[i].get<double>())) {
        pose.fail("q_wxyz", "element " + std::to_string(i) + " is not a finite number");
      }
      c[i] = q[i].get<double>();
    }
    const Eigen::Quaterniond quat(c[0], c[1], c[2], c[3]);
    if (quat.norm() < 1e-9) pose.fail("q_wxyz", "the quaternion is zero");
    return geometry::RigidTransform(quat, p);
  }
  const Eigen::Vector3d rpy = pose.vector3("rpy_deg", Eigen::Vector3d::Zero()) * kDegToRad;
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  return geometry::RigidTransform(R, p);
}

JsonFields JsonFields::object(const std::string& key) const {
  const nlohmann::json& v = required(key);
  if (!v.is_object()) fail(key, "expected a JSON object");
  return JsonFields(v, file_, path_of(key));
}

}  // namespace plumbline::config
