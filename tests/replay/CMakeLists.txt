grl_add_doctest(replay SOURCES test_replay_buffer.cpp LABELS rl)
