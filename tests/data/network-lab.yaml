# A lab on the network (tests: systemd_unit_network_dropin): an Ethernet laser, a network camera
# with a port and a forehead camera without one.
devices:
  laser: {port: "tcp:10.0.0.5:10940"}
vision:
  camera: {device: "http://10.0.0.9:8080/video.mjpg"}
  fdm: {device: "rtsp://10.0.0.10/stream1"}
