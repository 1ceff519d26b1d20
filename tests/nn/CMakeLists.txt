grl_add_doctest(nn_kernels SOURCES test_kernels.cpp LABELS nn)
grl_add_doctest(nn_layers SOURCES test_dense.cpp test_graph_conv.cpp LABELS nn)
grl_add_doctest(nn_graph_layers SOURCES test_graph_attention.cpp test_graph_attention_gradients.cpp
                test_graph_sage.cpp test_nearest_concat.cpp LABELS nn)
# PyTorch golden values (scripts/make_gnn_golden.py wrote the file; no Python at test time).
grl_add_doctest(nn_gnn_golden SOURCES test_gnn_golden.cpp LABELS nn)
target_compile_definitions(nn_gnn_golden PRIVATE
  GRL_GNN_GOLDEN_FILE="${CMAKE_CURRENT_SOURCE_DIR}/data/gnn_golden.txt")
grl_add_doctest(nn_chain SOURCES test_chain.cpp LABELS nn)
grl_add_doctest(nn_optimizer SOURCES test_optimizer.cpp test_init.cpp LABELS nn)
# Known answers of the random generator (reference SplitMix64 / xoshiro256** outputs).
grl_add_doctest(nn_random SOURCES test_random.cpp LABELS nn)

# Every allocation fails this binary: Eigen's runtime guard plus a counting operator new.
grl_add_doctest(nn_noalloc SOURCES test_noalloc.cpp LABELS nn)
target_compile_definitions(nn_noalloc PRIVATE EIGEN_RUNTIME_NO_MALLOC)

grl_add_compile_fail(nn_width_mismatch compile_fail_width_mismatch.cpp EXPECT "ChainsFrom<")
grl_add_compile_fail(nn_non_layer_in_slot compile_fail_non_layer.cpp EXPECT "(&& |satisfy ')LayerSpec")
grl_add_compile_fail(nn_bad_activation compile_fail_bad_activation.cpp EXPECT "satisf(y|action of) [^A-Za-z]*Activation")
grl_add_compile_fail(nn_gat_heads_not_dividing compile_fail_gat_heads.cpp EXPECT "must be divisible by Heads")
grl_add_compile_fail(nn_gat_bad_activation compile_fail_gat_activation.cpp EXPECT "satisf(y|action of) [^A-Za-z]*Activation")
grl_add_compile_fail(nn_gat_bad_combine compile_fail_gat_combine.cpp EXPECT "satisf(y|action of) [^A-Za-z]*HeadCombination")
grl_add_compile_fail(nn_sage_bad_reduction compile_fail_sage_reduction.cpp EXPECT "satisf(y|action of) [^A-Za-z]*NeighbourReduction")
