# The ROS 2 bridge with unicast peers (docs/ros2.md, "Network"): the drop-in allows the peers
# (loopback is allowed by the unit already).
ros2:
  enabled: true
  domain_id: 3
  interface: eth0
  peers: 10.0.0.20, 127.0.0.1, 10.0.0.21
