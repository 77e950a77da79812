kpnslam_add_test(test_kpn_log SOURCES log_test.cpp LIBS kpn::kpn LABELS unit)
