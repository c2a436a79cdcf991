# Tests of the waypoint controller.
