// GraphBatch: per-graph blocks of features, mask and Â; bounds are checked with messages.

#include <grl/graph/batch.hpp>

#include <doctest/doctest.h>

#include <cmath>

namespace {
grl::GraphObservation<3, 2, float> small_observation(float base) {
  grl::GraphObservation<3, 2, float> obs;
  obs.features << base, 1, base + 1, 2, 0, 0;
  obs.adjacency(0, 0) = obs.adjacency(1, 1) = 1;
  obs.adjacency(0, 1) = obs.adjacency(1, 0) = 1;
  obs.mask << 1, 0, 0;
  return obs;
}
}  // namespace

TEST_CASE("set_graph copies features and mask into the graph's rows and normalises Â") {
  grl::GraphBatch<3, 2, float> batch(2, grl::AdjacencyForms::both);
  CHECK(batch.size() == 2);
  CHECK(batch.rows() == 6);
  batch.set_graph(1, small_observation(5));
  batch.set_graph(0, small_observation(7));
  CHECK(batch.features()(0, 0) == 7);
  CHECK(batch.features()(3, 0) == 5);
  CHECK(batch.features()(4, 1) == 2);
  CHECK(batch.mask(3) == 1);
  CHECK(batch.mask(4) == 0);
  CHECK(batch.mask().size() == 6);
  // Two nodes joined, both with self-loops: every entry 1/2; the empty slot 2 is all zero.
  const auto a = batch.dense_adjacency(1);
  CHECK(a(0, 0) == doctest::Approx(0.5).epsilon(1e-6));  // (1/√2)² rounds in float
  CHECK(a(0, 1) == doctest::Approx(0.5).epsilon(1e-6));
  CHECK(a(1, 0) == doctest::Approx(0.5).epsilon(1e-6));
  CHECK(a.row(2).isZero());
  CHECK(a.col(2).isZero());
  const auto csr = batch.csr_adjacency(1);
  CHECK(csr.rows == 3);
  CHECK(csr.nonzeros() == 4);
  const auto view = batch.adjacency();
  CHECK(view.graphs == 2);
  CHECK(view.nodes == 3);
  CHECK(view.dense_block(1)[1] == a(0, 1));
}

TEST_CASE("resize keeps contents and checks its bounds") {
  grl::GraphBatch<3, 2, float> batch(4);
  batch.set_graph(0, small_observation(1));
  batch.resize(1);
  CHECK(batch.rows() == 3);
  CHECK(batch.features()(0, 0) == 1);
  CHECK(batch.adjacency().graphs == 1);
  CHECK_THROWS_WITH_AS(batch.resize(5), doctest::Contains("b = 5"), std::out_of_range);
  CHECK_THROWS_AS(batch.resize(0), std::out_of_range);
  CHECK_THROWS_WITH_AS(batch.set_graph(1, small_observation(1)),
                       doctest::Contains("graph 1, expected 0 <= i < size() = 1"), std::out_of_range);
  using Batch = grl::GraphBatch<3, 2, float>;
  CHECK_THROWS_WITH_AS(Batch(0), doctest::Contains("max_graphs = 0"), std::invalid_argument);
}

TEST_CASE("a batch keeps only the forms of Â it was built for") {
  grl::GraphBatch<3, 2, float> dense_only(1, grl::AdjacencyForms::dense);
  dense_only.set_graph(0, small_observation(1));
  CHECK(dense_only.forms() == grl::AdjacencyForms::dense);
  CHECK(dense_only.adjacency().has_dense());
  CHECK(!dense_only.adjacency().has_csr());
  CHECK_THROWS_WITH_AS(dense_only.csr_adjacency(0), doctest::Contains("keeps no csr form"), std::logic_error);
  grl::GraphBatch<3, 2, float> csr_only(1, grl::AdjacencyForms::csr);
  csr_only.set_graph(0, small_observation(1));
  CHECK(!csr_only.adjacency().has_dense());
  CHECK(csr_only.csr_adjacency(0).nonzeros() == 4);
  CHECK_THROWS_AS(csr_only.dense_adjacency(0), std::logic_error);
  CHECK(grl::GraphBatch<3, 2, float>(1).forms() == grl::AdjacencyForms::dense);
}

TEST_CASE("overwriting a graph replaces its edges entirely") {
  grl::GraphBatch<3, 2, float> batch(1, grl::AdjacencyForms::both);
  batch.set_graph(0, small_observation(1));
  grl::GraphObservation<3, 2, float> empty;
  batch.set_graph(0, empty);
  CHECK(batch.dense_adjacency(0).isZero());
  CHECK(batch.csr_adjacency(0).nonzeros() == 0);
  CHECK(batch.features().isZero());
}
