grl_add_doctest(qnet SOURCES test_q_network.cpp test_q_network_gradients.cpp
                test_q_network_graph_layers.cpp test_q_network_parameters.cpp LABELS qnet)
# PyTorch golden values of the whole network: Q, gradients, one Adam step
# (scripts/make_qnet_golden.py wrote the file; no Python at test time).
grl_add_doctest(qnet_golden SOURCES test_qnet_golden.cpp LABELS qnet)
target_compile_definitions(qnet_golden PRIVATE
  GRL_QNET_GOLDEN_FILE="${CMAKE_CURRENT_SOURCE_DIR}/data/qnet_golden.txt")
grl_add_doctest(qnet_noalloc SOURCES test_qnet_noalloc.cpp LABELS qnet)
target_compile_definitions(qnet_noalloc PRIVATE EIGEN_RUNTIME_NO_MALLOC)
grl_add_compile_fail(qnet_head_actions compile_fail_head_actions.cpp EXPECT "num_actions\\)? == (A|3)")
grl_add_compile_fail(qnet_bad_head compile_fail_bad_head.cpp EXPECT "satisf(y|action of) [^A-Za-z]*QHead")
grl_add_compile_fail(qnet_graph_layer_in_policy compile_fail_graph_layer_in_policy.cpp EXPECT "satisf(y|action of) [^A-Za-z]*PerNodeLayers")
