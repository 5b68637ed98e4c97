// What each part of the slam node is given, taken from the node's parameters
// (declared once in slam_params), so that the wiring in slam_node stays wiring.
#pragma once

#include <string>

#include "map_publisher.h"
#include "scan_receiver.h"
#include "slam_params.h"

namespace minor {

ScanReceiver::Options receiverOptions(const NodeParams& p);
MapPublisher::Options publisherOptions(const NodeParams& p);
/// Where ~save_state writes: state_file, or beside the map when it is empty.
std::string stateFilePath(const NodeParams& p);

}  // namespace minor
