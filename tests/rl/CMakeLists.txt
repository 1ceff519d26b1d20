grl_add_doctest(rl_targets SOURCES test_targets.cpp LABELS rl)
grl_add_doctest(rl_checkpoint_format SOURCES test_checkpoint_format.cpp LABELS rl)
grl_add_doctest(rl_exploration SOURCES test_exploration.cpp LABELS rl)
grl_add_doctest(rl_parameters SOURCES test_parameters.cpp LABELS rl)
grl_add_doctest(rl_agent SOURCES test_agent.cpp LABELS rl)
grl_add_doctest(rl_agent_learning SOURCES test_agent_learning.cpp LABELS rl)
# Its own binary: it replaces the global operator new to count allocations.
grl_add_doctest(rl_agent_nomalloc SOURCES test_agent_nomalloc.cpp LABELS rl)
grl_add_compile_fail(rl_agent_slot compile_fail_agent_slot.cpp)
