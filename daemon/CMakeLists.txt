# daemon: slamd, slamctl and slam-dse. Glues kpn and slam to cameras, sysfs,
# sockets and systemd; exports nothing.
