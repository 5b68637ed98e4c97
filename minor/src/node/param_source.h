// Where parameters come from: the ROS parameter server for the node, a YAML file
// plus `_name:=value` arguments for the offline runner. Both read the same names.
#pragma once

#include <map>
#include <string>

#include <ros/node_handle.h>

namespace minor {

class ParamSource {
 public:
  virtual ~ParamSource() = default;
  virtual double get(const std::string& name, double fallback) const = 0;
  virtual int get(const std::string& name, int fallback) const = 0;
  virtual bool get(const std::string& name, bool fallback) const = 0;
  virtual std::string get(const std::string& name, const std::string& fallback) const = 0;
};

/// Private parameters of a node (~name).
class RosParamSource : public ParamSource {
 public:
  explicit RosParamSource(const ros::NodeHandle& private_nh) : nh_(private_nh) {}
  double get(const std::string& name, double fallback) const override;
  int get(const std::string& name, int fallback) const override;
  bool get(const std::string& name, bool fallback) const override;
  std::string get(const std::string& name, const std::string& fallback) const override;

 private:
  ros::NodeHandle nh_;
};

/// Flat `name: value` YAML (as shipped in config/) overridden by `_name:=value`.
class MapParamSource : public ParamSource {
 public:
  /// Returns false with a message naming the file and line on a syntax error.
  bool loadYaml(const std::string& path, std::string* error);
  void set(const std::string& name, const std::string& value) { values_[name] = value; }
  double get(const std::string& name, double fallback) const override;
  int get(const std::string& name, int fallback) const override;
  bool get(const std::string& name, bool fallback) const override;
  std::string get(const std::string& name, const std::string& fallback) const override;
  /// Names set but never read: most likely typos.
  std::map<std::string, std::string> values() const { return values_; }

 private:
  std::map<std::string, std::string> values_;
};

}  // namespace minor
