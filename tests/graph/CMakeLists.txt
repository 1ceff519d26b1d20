grl_add_doctest(graph_batch SOURCES test_gcn_norm.cpp test_batch.cpp LABELS graph)
