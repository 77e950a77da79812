kpnslam_add_test(test_kpn_log SOURCES log_test.cpp LIBS kpn::kpn LABELS unit)
kpnslam_add_test(test_kpn_channel SOURCES channel_test.cpp LIBS kpn::kpn LABELS unit)
kpnslam_add_test(test_kpn_graph SOURCES graph_test.cpp LIBS kpn::kpn LABELS unit)
kpnslam_add_test(test_kpn_replication SOURCES replication_test.cpp LIBS kpn::kpn LABELS unit)
