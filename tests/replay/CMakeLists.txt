grl_add_doctest(replay SOURCES test_replay_buffer.cpp LABELS rl)
grl_add_doctest(replay_n_step SOURCES test_n_step.cpp LABELS rl)
grl_add_doctest(replay_sum_tree SOURCES test_sum_tree.cpp LABELS rl)
grl_add_doctest(replay_prioritized SOURCES test_prioritized.cpp LABELS rl)
