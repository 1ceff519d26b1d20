grl_add_doctest(env SOURCES test_leader_lane_env.cpp LABELS rl)
