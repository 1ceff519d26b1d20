grl_add_doctest(rl_targets SOURCES test_targets.cpp LABELS rl)
grl_add_doctest(rl_checkpoint_format SOURCES test_checkpoint_format.cpp LABELS rl)
