// A SCIP echo record as the core's EchoScan: the one place where the device's format meets the
// algorithms, so neither the SCIP library nor the core includes the other. ROS-free.
#pragma once

#include "reflection_classifier/scan.h"
#include "reflection_classifier/scip/device.h"
#include "reflection_classifier/scip/protocol.h"

namespace reflection_classifier {
namespace scip {

// The record with the angles of the request's steps and clusters, its ranges by rangeOf.
void toEchoScan(const EchoRecord& record, const DeviceParameters& device,
                const DataRequest& request, EchoScan& out);

}  // namespace scip
}  // namespace reflection_classifier
