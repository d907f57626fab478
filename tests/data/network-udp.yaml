# Head poses from trackers on other PCs (tests: systemd_unit_network_dropin); the laser by name
# (localhost resolves from /etc/hosts, so no resolver on the network is asked).
devices:
  laser: {port: "tcp:localhost:10940"}
vision:
  source: udp
  udp: {bind: 0.0.0.0, allow_from: "127.0.0.1, 10.0.0.7, 192.168.2.0/24"}
