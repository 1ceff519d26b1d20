// NearestConcat: a hand-computed 5-slot graph (neighbours in order of distance on the
// position column, differences and presence bits, zero padding, an empty slot's zero row,
// ties by slot), finite-difference input gradients on random graphs, the Q-network built on
// it against finite differences, and the error for a batch without the dense form.

#include "graph_fixtures.hpp"
#include "finite_difference.hpp"

#include <grl/graph/batch.hpp>
#include <grl/nn/nearest_concat.hpp>
#include <grl/rl/q_network.hpp>

#include <doctest/doctest.h>

#include <stdexcept>
#include <vector>

using grl::NearestConcatLayer;
using grl::Trainable;

namespace {

// Slot 0 hears 1, 2, 3; slot 1 hears 0, 2; slot 2 hears 0, 1; slot 3 hears 0; slot 4 is
// empty (features present, as an encoder's output would be). Position: column 0.
grl::GraphBatch<5, 2, double> five_slot_batch() {
  grl::GraphObservation<5, 2, double> obs;
  for (int i = 0; i < 4; ++i) obs.adjacency(i, i) = 1;
  for (int j : {1, 2, 3}) obs.adjacency(0, j) = obs.adjacency(j, 0) = 1;
  obs.adjacency(1, 2) = obs.adjacency(2, 1) = 1;
  obs.features << 0, 1,  //
      3, 2,              //
      -1, 0,             //
      10, 5,             //
      7, 7;
  grl::GraphBatch<5, 2, double> batch(1, grl::AdjacencyForms::both);
  batch.set_graph(0, obs);
  return batch;
}

}  // namespace

TEST_CASE("NearestConcat on a hand-computed graph: nearest first, differences, presence, padding") {
  using L = NearestConcatLayer<2, 2, 0, double, Trainable>;
  static_assert(L::output_width == 8 && L::parameter_count == 0);
  auto batch = five_slot_batch();
  L layer(5);
  const double* y = layer.forward(nullptr, batch.features_data(), 5, batch.adjacency());
  const double expected[5][8] = {
      {0, 1, -1, -1, 1, 3, 1, 1},     // 2 (|-1 - 0| = 1) before 1 (3); 3 (10) left out
      {3, 2, -3, -1, 1, -4, -2, 1},   // 0 (3) before 2 (4)
      {-1, 0, 1, 1, 1, 4, 2, 1},      // 0 (1) before 1 (4)
      {10, 5, -10, -4, 1, 0, 0, 0},   // one neighbour: the second slot is padding
      {0, 0, 0, 0, 0, 0, 0, 0}};      // empty slot
  for (int i = 0; i < 5; ++i)
    for (int c = 0; c < 8; ++c) {
      CAPTURE(i);
      CAPTURE(c);
      CHECK(y[i * 8 + c] == doctest::Approx(expected[i][c]));
    }
}

TEST_CASE("NearestConcat breaks a tie in distance by slot and skips non-neighbours") {
  grl::GraphObservation<4, 2, double> obs;
  for (int i = 0; i < 4; ++i) obs.adjacency(i, i) = 1;
  obs.adjacency(0, 2) = obs.adjacency(2, 0) = 1;
  obs.adjacency(0, 3) = obs.adjacency(3, 0) = 1;
  obs.features << 0, 0,  // slot 1 is the nearest but no neighbour; 2 and 3 tie
      0.5, 0,             //
      -1, 2,              //
      1, 3;
  grl::GraphBatch<4, 2, double> batch(1, grl::AdjacencyForms::dense);
  batch.set_graph(0, obs);
  NearestConcatLayer<2, 1, 0, double, Trainable> layer(4);
  const double* y = layer.forward(nullptr, batch.features_data(), 4, batch.adjacency());
  CHECK(y[0] == 0);
  CHECK(y[2] == -1);  // slot 2 (x = -1) before slot 3 (x = 1): same distance, lower slot
  CHECK(y[3] == 2);
  CHECK(y[4] == 1);
}

TEST_CASE_TEMPLATE("NearestConcat input gradients match finite differences", L,
                   NearestConcatLayer<3, 1, 0, double, Trainable>, NearestConcatLayer<3, 2, 1, double, Trainable>,
                   NearestConcatLayer<2, 6, 0, double, Trainable>) {
  grl::Rng rng(11);
  grl::GraphBatch<7, 3, double> batch(3, grl::AdjacencyForms::both);
  for (int b = 0; b < 3; ++b) batch.set_graph(b, grl_test::random_observation<7, 3, double>(rng, 0.5));
  const int rows = batch.rows();
  L layer(rows);
  auto x = grl_test::random_vector(static_cast<std::size_t>(rows) * L::input_width, 22);
  const auto r = grl_test::random_vector(static_cast<std::size_t>(rows) * L::output_width, 23);
  auto loss = [&] { return grl_test::dot(layer.forward(nullptr, x.data(), rows, batch.adjacency()), r.data(), r.size()); };
  loss();
  const double* dx = layer.backward(nullptr, nullptr, r.data(), true);
  const std::vector<double> analytic(dx, dx + x.size());
  grl_test::check_gradient(analytic, grl_test::numeric_gradient(x, loss));
}

TEST_CASE("NearestConcat refuses a batch without the dense adjacency") {
  grl::GraphBatch<5, 2, double> batch(1, grl::AdjacencyForms::csr);
  NearestConcatLayer<2, 2, 0, double, Trainable> layer(5);
  CHECK_THROWS_WITH_AS(layer.forward(nullptr, batch.features_data(), 5, batch.adjacency()),
                       doctest::Contains("no dense form"), std::invalid_argument);
}

TEST_CASE("A Q-network on NearestMlpArchitecture: parameter gradients match finite differences") {
  using Net = grl::GraphQNetwork<6, 3, 2, double, grl::DuelingHead<2>, grl::NearestMlpArchitecture<3, 2, 1>>;
  Net net(2, 5);
  grl::Rng rng(7);
  auto batch = Net::make_batch(2);
  for (int b = 0; b < 2; ++b) {
    auto obs = grl_test::random_observation<6, 3, double>(rng, 0.6, 0.1);
    obs.mask.setZero();
    obs.mask[0] = obs.mask[1] = 1;
    for (int i = 0; i < 2; ++i) obs.adjacency(i, i) = 1;
    batch.set_graph(b, obs);
  }
  const auto weights = grl_test::random_vector(static_cast<std::size_t>(2 * 6 * 2), 3);
  auto loss = [&] {
    const auto& q = net.forward(batch);
    double s = 0;
    for (int r = 0; r < 12; ++r)
      for (int a = 0; a < 2; ++a) s += q(r, a) * weights[static_cast<std::size_t>(r * 2 + a)];
    return s;
  };
  loss();
  typename Net::q_matrix dq(12, 2);
  for (int r = 0; r < 12; ++r)
    for (int a = 0; a < 2; ++a) dq(r, a) = weights[static_cast<std::size_t>(r * 2 + a)];
  net.backward(dq);
  const std::vector<double> analytic(net.gradients().begin(), net.gradients().end());
  std::vector<double> p(net.parameters().begin(), net.parameters().end());
  auto loss_at = [&] {
    net.copy_parameters_from(p);
    return loss();
  };
  grl_test::check_gradient(analytic, grl_test::numeric_gradient(p, loss_at));
}
