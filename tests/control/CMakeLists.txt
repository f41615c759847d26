# QP solver: KKT, warm start, SLSQP agreement, status and degenerate cases (budget ≤ 60 s).
romrl_add_test(test_control_qp SOURCES qp_test.cpp qp_status_test.cpp qp_example.cpp LABELS control qp TIMEOUT 120)
# Allocation check in its own executable: it compiles the solver with Eigen's runtime
# malloc guard, which must not meet a differently compiled copy of the same inline code.
romrl_add_test(test_control_qp_alloc SOURCES qp_alloc_test.cpp LIBS romrl_alloc_counter LABELS control qp TIMEOUT 60)
# Walking state machine and swing-foot spline.
romrl_add_test(test_control_gait SOURCES gait_test.cpp LIBS romrl_alloc_counter LABELS control TIMEOUT 60)
romrl_asan_subset(TESTS test_control_qp test_control_qp_alloc test_control_gait)
# The OSC on the Cassie models (QP residuals, stands, allocation) and the walking
# trajectories (swing foot, regularization).
romrl_add_test(test_osc SOURCES osc_test.cpp trajectories_test.cpp LIBS romrl::sim romrl_alloc_counter LABELS control walk TIMEOUT 300)
