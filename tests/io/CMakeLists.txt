# File formats for other tools: the .npz writer (NumPy's archive of .npy arrays).
grl_add_doctest(io_npz SOURCES test_npz.cpp LABELS io)
