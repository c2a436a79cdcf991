# The closed-loop waypoint controller: tracked poses in, wheel speeds out.
