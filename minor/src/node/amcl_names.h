// amcl's ROS parameters and what minor's localization node has for each, so that
// an amcl launch file pointed at minor is told what to rename instead of being
// silently ignored (the table docs/localization.md shows comes from here too).
#pragma once

#include <string>
#include <vector>

namespace minor {

struct AmclName {
  const char* amcl;   // amcl's private parameter
  const char* minor;  // minor's equivalent, "" when it has none
  const char* note;
};

const std::vector<AmclName>& amclNames();

/// For an amcl name minor does not know: what it is called here, or why there
/// is none; "" for other names.
std::string amclHint(const std::string& name);

/// The table as markdown rows: | `amcl` | `minor` or none | note |.
std::string formatAmclMarkdown();

}  // namespace minor
