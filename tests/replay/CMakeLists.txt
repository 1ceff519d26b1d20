grl_add_doctest(replay SOURCES test_replay_buffer.cpp LABELS rl)
grl_add_doctest(replay_sum_tree SOURCES test_sum_tree.cpp LABELS rl replay)
