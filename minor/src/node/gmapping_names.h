// GMapping's ROS parameters (slam_gmapping's ~names) and what minor has for each,
// so that a GMapping launch file or YAML pointed at minor is told what to rename
// instead of being silently ignored. The one table: the unknown-parameter
// warnings of slam_node and slam_offline and the docs' table (docs/migrating.md) come from it.
#pragma once

#include <string>
#include <vector>

namespace minor {

struct GmappingName {
  const char* gmapping;  // slam_gmapping's private parameter
  const char* minor;     // minor's equivalent, "" when it has none
  const char* note;      // how the two differ, or what minor does instead
};

/// Every slam_gmapping parameter, in the order of its documentation.
const std::vector<GmappingName>& gmappingNames();

/// The entry for `name` (case-sensitive, as ROS names are), or nullptr.
const GmappingName* findGmappingName(const std::string& name);

/// What to tell a user who set `name`, which minor does not know: for a
/// GMapping name, its minor equivalent (or that there is none, and why);
/// otherwise "". E.g. "GMapping's 'delta' is minor's 'resolution'".
std::string gmappingHint(const std::string& name);

/// The table as README markdown rows: | `name` | `minor` or none | note |.
std::string formatGmappingMarkdown();

}  // namespace minor
