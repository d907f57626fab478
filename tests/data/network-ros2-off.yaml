# The ROS 2 bridge off: its peers are not allowed (nothing DDS runs).
ros2:
  enabled: false
  peers: 10.0.0.20
