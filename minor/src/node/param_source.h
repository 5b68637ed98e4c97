// Where parameters come from: the ROS parameter server for the node, a YAML file
// plus `_name:=value` arguments for the offline runner. Both read the same names
// and both report a value of the wrong type instead of falling back to a default.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <ros/node_handle.h>
#include <yaml-cpp/yaml.h>

namespace minor {

class ParamSource {
 public:
  virtual ~ParamSource() = default;
  /// Fills `value` when `name` is set. Returns "" on success or when the name is
  /// not set, else a message naming the parameter, what was found and where.
  virtual std::string read(const std::string& name, double* value) const = 0;
  virtual std::string read(const std::string& name, long long* value) const = 0;
  virtual std::string read(const std::string& name, bool* value) const = 0;
  virtual std::string read(const std::string& name, std::string* value) const = 0;
  /// Every name that is set, known or not.
  virtual std::vector<std::string> names() const = 0;
};

/// Private parameters of a node (~name).
class RosParamSource : public ParamSource {
 public:
  explicit RosParamSource(const ros::NodeHandle& private_nh) : nh_(private_nh) {}
  std::string read(const std::string& name, double* value) const override;
  std::string read(const std::string& name, long long* value) const override;
  std::string read(const std::string& name, bool* value) const override;
  std::string read(const std::string& name, std::string* value) const override;
  std::vector<std::string> names() const override;

 private:
  ros::NodeHandle nh_;
};

/// A flat YAML map of `name: value` (as shipped in config/), overridden by
/// `_name:=value` arguments, each read as a YAML scalar.
class MapParamSource : public ParamSource {
 public:
  /// Returns false with a message naming the file (and line) when it cannot be
  /// read or is not a flat map of scalars.
  bool loadYaml(const std::string& path, std::string* error);
  /// A value given on the command line.
  void set(const std::string& name, const std::string& value);
  std::string read(const std::string& name, double* value) const override;
  std::string read(const std::string& name, long long* value) const override;
  std::string read(const std::string& name, bool* value) const override;
  std::string read(const std::string& name, std::string* value) const override;
  std::vector<std::string> names() const override;

 private:
  struct Entry {
    YAML::Node node;     // a scalar
    std::string origin;  // "file.yaml:12" or "the command line"
  };
  template <typename T>
  std::string readAs(const std::string& name, const char* what, T* value) const;

  std::map<std::string, Entry> values_;
};

}  // namespace minor
