#pragma once
/// All tabv messages (generated C types from idl/tabv/msgs/*.idl) and their C++ traits.
/// Generated names: module tabv::msgs, struct Odometry -> C type tabv_msgs_Odometry with the
/// topic descriptor tabv_msgs_Odometry_desc.
#include <dds/dds.h>

#include "tabv/msgs/Common.h"
#include "tabv/msgs/Perception.h"
#include "tabv/msgs/Planning.h"
#include "tabv/msgs/System.h"
#include "tabv/msgs/Vehicle.h"

namespace tabv {

/// MsgTraits<T>::descriptor() is the DDS topic descriptor of the generated C type T.
template <class T>
struct MsgTraits;

#define TABV_DECLARE_MSG(CType)                                                 \
  template <>                                                                   \
  struct MsgTraits<CType> {                                                     \
    static const dds_topic_descriptor_t* descriptor() { return &CType##_desc; } \
  }

TABV_DECLARE_MSG(tabv_msgs_Odometry);
TABV_DECLARE_MSG(tabv_msgs_Imu);
TABV_DECLARE_MSG(tabv_msgs_RotorSpeeds);
TABV_DECLARE_MSG(tabv_msgs_RotorThrustCommand);
TABV_DECLARE_MSG(tabv_msgs_ControlCommand);
TABV_DECLARE_MSG(tabv_msgs_PointCloud);
TABV_DECLARE_MSG(tabv_msgs_OccupancyMap);
TABV_DECLARE_MSG(tabv_msgs_Trajectory);
TABV_DECLARE_MSG(tabv_msgs_Goal);
TABV_DECLARE_MSG(tabv_msgs_Status);
TABV_DECLARE_MSG(tabv_msgs_Clock);
TABV_DECLARE_MSG(tabv_msgs_Ping);

#undef TABV_DECLARE_MSG

}  // namespace tabv
