#include "param_source.h"

#include <cmath>

#include <XmlRpcValue.h>
#include <ros/param.h>

namespace minor {

namespace {

std::string typeName(const XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return "a bool";
    case XmlRpc::XmlRpcValue::TypeInt:
      return "an integer";
    case XmlRpc::XmlRpcValue::TypeDouble:
      return "a number";
    case XmlRpc::XmlRpcValue::TypeString:
      return "the string '" + static_cast<std::string>(const_cast<XmlRpc::XmlRpcValue&>(v)) + "'";
    case XmlRpc::XmlRpcValue::TypeArray:
      return "a list";
    case XmlRpc::XmlRpcValue::TypeStruct:
      return "a dictionary";
    default:
      return "a value of another type";
  }
}

std::string wrongType(const ros::NodeHandle& nh, const std::string& name, const char* expected,
                      const XmlRpc::XmlRpcValue& v) {
  return nh.resolveName(name) + " must be " + expected + " but is " + typeName(v);
}

}  // namespace

std::string RosParamSource::read(const std::string& name, double* value) const {
  XmlRpc::XmlRpcValue v;
  if (!nh_.getParam(name, v))
    return "";
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble)
    *value = static_cast<double>(v);
  else if (v.getType() == XmlRpc::XmlRpcValue::TypeInt)
    *value = static_cast<int>(v);  // `resolution: 1` style integers for doubles
  else
    return wrongType(nh_, name, "a number", v);
  return "";
}

std::string RosParamSource::read(const std::string& name, long long* value) const {
  XmlRpc::XmlRpcValue v;
  if (!nh_.getParam(name, v))
    return "";
  if (v.getType() != XmlRpc::XmlRpcValue::TypeInt)
    return wrongType(nh_, name, "an integer", v);
  *value = static_cast<int>(v);
  return "";
}

std::string RosParamSource::read(const std::string& name, bool* value) const {
  XmlRpc::XmlRpcValue v;
  if (!nh_.getParam(name, v))
    return "";
  if (v.getType() != XmlRpc::XmlRpcValue::TypeBoolean)
    return wrongType(nh_, name, "true or false", v);
  *value = static_cast<bool>(v);
  return "";
}

std::string RosParamSource::read(const std::string& name, std::string* value) const {
  XmlRpc::XmlRpcValue v;
  if (!nh_.getParam(name, v))
    return "";
  if (v.getType() != XmlRpc::XmlRpcValue::TypeString)
    return wrongType(nh_, name, "a string", v);
  *value = static_cast<std::string>(v);
  return "";
}

std::vector<std::string> RosParamSource::names() const {
  std::vector<std::string> all, mine;
  ros::param::getParamNames(all);
  const std::string prefix = nh_.getNamespace() + "/";
  for (const std::string& n : all)
    if (n.rfind(prefix, 0) == 0 && n.find('/', prefix.size()) == std::string::npos)
      mine.push_back(n.substr(prefix.size()));
  return mine;
}

bool MapParamSource::loadYaml(const std::string& path, std::string* error) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    *error = path + ": cannot open";
    return false;
  } catch (const YAML::Exception& e) {
    *error = path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg;
    return false;
  }
  if (root.IsNull())
    return true;  // an empty file sets nothing
  if (!root.IsMap()) {
    *error = path + ": expected 'name: value' lines (a YAML map)";
    return false;
  }
  for (const auto& kv : root) {
    const std::string where = path + ":" + std::to_string(kv.first.Mark().line + 1);
    if (!kv.first.IsScalar() || !kv.second.IsScalar()) {
      *error = where + ": expected 'name: value' with a single value";
      return false;
    }
    values_[kv.first.Scalar()] = {kv.second, where};
  }
  return true;
}

void MapParamSource::set(const std::string& name, const std::string& value) {
  values_[name] = {YAML::Node(value), "the command line"};
}

template <typename T>
std::string MapParamSource::readAs(const std::string& name, const char* what, T* value) const {
  const auto it = values_.find(name);
  if (it == values_.end())
    return "";
  try {
    *value = it->second.node.as<T>();
  } catch (const YAML::Exception&) {
    return name + ": '" + it->second.node.Scalar() + "' (" + it->second.origin + ") is not " + what;
  }
  return "";
}

std::string MapParamSource::read(const std::string& name, double* value) const {
  return readAs(name, "a number", value);
}

std::string MapParamSource::read(const std::string& name, long long* value) const {
  return readAs(name, "an integer", value);
}

std::string MapParamSource::read(const std::string& name, bool* value) const {
  return readAs(name, "true or false", value);
}

std::string MapParamSource::read(const std::string& name, std::string* value) const {
  return readAs(name, "a string", value);
}

std::vector<std::string> MapParamSource::names() const {
  std::vector<std::string> out;
  for (const auto& kv : values_)
    out.push_back(kv.first);
  return out;
}

}  // namespace minor
