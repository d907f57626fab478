# The ROS 2 bridge with multicast discovery: the drop-in allows the RTPS discovery group.
ros2:
  enabled: true
  domain_id: 3
