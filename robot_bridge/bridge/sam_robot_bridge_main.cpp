// sam_robot_bridge: the sam.v1.Environment service served by tracked real robots.
//   sam_robot_bridge --config stations.yaml [--port 50052]
//   sam_robot_bridge --fake-world [--real-time]
#include "robot_bridge/bridge/robot_bridge_host.h"

int main(int argc, char** argv) {
  return sam::bridge::RunRobotBridge(argc, argv, sam::bridge::BuiltInStationAssembly());
}
