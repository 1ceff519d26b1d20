// The whole GraphQNetwork against PyTorch: tests/qnet/data/qnet_golden.txt holds, for a small
// network with every block (encoder 4 -> 8 -> 6, GraphConv 6 -> 5 without bias, FC 5 -> 7,
// the concatenation 13 -> policy 9 -> 8, then the plain or the dueling head) on two 6-slot
// graphs (an empty slot each, masked HV rows, a node with only its self-loop), the Q-values,
// the gradients of L = 1/(2K) sum_i m_i (Q(i, a_i) - y_i)^2 over the K agent rows, the
// parameters after one Adam step and the Q-values after it, all computed in float64 by
// scripts/make_qnet_golden.py (torch autograd and torch.optim.Adam); no Python runs here.
//
// Each head runs with dense and CSR aggregation, in double and float. Errors are normwise,
// max |x - x_ref| / max |x_ref| per quantity; the Adam step is also compared on its own, as
// p_after - p, so that an error in it is not hidden under the parameters' size. The script
// keeps every ReLU input that matters at least 1e-4 away from 0, so float rounding cannot flip
// an activation. Tolerances (measured with g++ 12, AVX-512):
//   double: 1e-13 (Q, loss, gradients, parameters: <= 3e-16; the step: <= 5.6e-15, the
//           cancellation in p_after - p);
//   float:  1e-5 (Q <= 1.8e-7, gradients <= 5e-8, parameters <= 1.9e-7, Q after the step
//           <= 1.7e-6) and 3e-5 for the step (<= 8.2e-6): parameters near 0.5 carry float
//           rounding of 3e-8 against steps of at most lr = 1e-2, and Adam's first step
//           lr g / (|g| + eps) has slope lr / eps = 100 at g = 0, which scales the gradients'
//           float rounding for the smallest gradients.

#include "golden_file.hpp"

#include <grl/nn/optimizer.hpp>
#include <grl/rl/q_network.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#ifndef GRL_QNET_GOLDEN_FILE
#error "GRL_QNET_GOLDEN_FILE must name tests/qnet/data/qnet_golden.txt"
#endif

namespace {

using grl_test::golden_int;
using grl_test::GoldenCase;

const std::map<std::string, GoldenCase>& golden() {
  static const auto cases = grl_test::read_golden(GRL_QNET_GOLDEN_FILE);
  return cases;
}

constexpr int B = 2, N = 6, F = 4, A = 3;

// The script's widths (checked against the file below).
struct GoldenArchitecture {
  using encoder = grl::Layers<grl::Dense<8>, grl::Dense<6>>;
  using graph_conv = grl::GraphConv<5, grl::ReLU, grl::NoBias>;
  using graph_fc = grl::Layers<grl::Dense<7>>;
  using policy = grl::Layers<grl::Dense<9>, grl::Dense<8>>;
};
struct GoldenSparseArchitecture : GoldenArchitecture {
  using graph_conv = grl::GraphConv<5, grl::ReLU, grl::NoBias, grl::SparseAggregation>;
};

template <class Values>
double normwise_error(const Values& got, const std::vector<double>& want) {
  REQUIRE(static_cast<std::size_t>(got.size()) == want.size());
  double err = 0, scale = 0;
  for (std::size_t k = 0; k < want.size(); ++k) {
    err = std::max(err, std::abs(double(got[k]) - want[k]));
    scale = std::max(scale, std::abs(want[k]));
  }
  REQUIRE(scale > 0);
  return err / scale;
}

// Q of the agent rows as the file stores it: (graphs*N) x A row-major, masked rows 0.
template <class QMatrix>
std::vector<double> q_rows(const QMatrix& q) {
  std::vector<double> v;
  for (int i = 0; i < B * N; ++i)
    for (int a = 0; a < A; ++a) v.push_back(double(q(i, a)));
  return v;
}

template <class Net>
void check_network(const std::string& name, double tolerance, double step_tolerance) {
  using S = typename Net::scalar_type;
  const std::string form = Net::adjacency_forms == grl::AdjacencyForms::csr ? "CSR" : "dense";
  INFO("case " << name << ", " << form << ", " << sizeof(S) * 8 << "-bit");
  const GoldenCase& c = golden().at(name);
  REQUIRE(golden_int(c, "graphs") == B);
  REQUIRE(golden_int(c, "nodes") == N);
  REQUIRE(golden_int(c, "features") == F);
  REQUIRE(golden_int(c, "actions") == A);
  REQUIRE(c.at("encoder") == std::vector<double>{8, 6});
  REQUIRE(golden_int(c, "graph_conv") == 5);
  REQUIRE(c.at("graph_fc") == std::vector<double>{7});
  REQUIRE(c.at("policy") == std::vector<double>{9, 8});

  auto batch = Net::make_batch(B);
  for (int b = 0; b < B; ++b) {
    grl::GraphObservation<N, F, S> obs;
    for (int i = 0; i < N; ++i) {
      const int row = b * N + i;
      for (int j = 0; j < N; ++j) obs.adjacency(i, j) = static_cast<std::uint8_t>(c.at("adjacency").at((b * N + i) * N + j));
      for (int f = 0; f < F; ++f) obs.features(i, f) = static_cast<S>(c.at("x").at(row * F + f));
      obs.mask(i) = static_cast<std::uint8_t>(c.at("mask").at(row));
    }
    batch.set_graph(b, obs);
  }
  Net net(B, 1);
  const auto& params = c.at("params");
  REQUIRE(params.size() == Net::parameter_count);
  std::copy(params.begin(), params.end(), net.parameters().begin());
  const std::vector<S> before(net.parameters().begin(), net.parameters().end());

  // Forward.
  const auto& q = net.forward(batch);
  CHECK(normwise_error(q_rows(q), c.at("q")) <= tolerance);

  // The loss and its dL/dQ: only the taken action of each agent row.
  typename Net::q_matrix dq = Net::q_matrix::Zero(B * N, A);
  double k = 0, loss = 0;
  for (int i = 0; i < B * N; ++i) k += c.at("mask").at(i);
  for (int i = 0; i < B * N; ++i) {
    if (c.at("mask").at(i) == 0) continue;
    const int a = static_cast<int>(c.at("action").at(i));
    const double d = double(q(i, a)) - c.at("target").at(i);
    loss += 0.5 * d * d / k;
    dq(i, a) = static_cast<S>(d / k);
  }
  CHECK(std::abs(loss - c.at("loss").at(0)) <= tolerance * c.at("loss").at(0));

  // Backward.
  net.backward(dq);
  CHECK(normwise_error(net.gradients(), c.at("grads")) <= tolerance);

  // One Adam step with the script's hyper-parameters.
  grl::Adam<S> adam(Net::parameter_count,
                    {c.at("lr").at(0), c.at("beta1").at(0), c.at("beta2").at(0), c.at("eps").at(0)});
  adam.step(net.parameters(), net.gradients());
  CHECK(normwise_error(net.parameters(), c.at("params_after")) <= tolerance);
  std::vector<double> step, step_ref;
  for (std::size_t i = 0; i < Net::parameter_count; ++i) {
    step.push_back(double(net.parameters()[i]) - double(before[i]));
    step_ref.push_back(c.at("params_after").at(i) - params.at(i));
  }
  CHECK(normwise_error(step, step_ref) <= step_tolerance);

  // The updated network's forward.
  CHECK(normwise_error(q_rows(net.forward(batch)), c.at("q_after")) <= tolerance);
}

template <class Head>
void check_head(const std::string& name) {
  REQUIRE(golden_int(golden().at(name), "dueling") == int(std::is_same_v<Head, grl::DuelingHead<A>>));
  using Dense = GoldenArchitecture;
  using Sparse = GoldenSparseArchitecture;
  check_network<grl::GraphQNetwork<N, F, A, double, Head, Dense>>(name, 1e-13, 1e-13);
  check_network<grl::GraphQNetwork<N, F, A, double, Head, Sparse>>(name, 1e-13, 1e-13);
  check_network<grl::GraphQNetwork<N, F, A, float, Head, Dense>>(name, 1e-5, 3e-5);
  check_network<grl::GraphQNetwork<N, F, A, float, Head, Sparse>>(name, 1e-5, 3e-5);
}

}  // namespace

TEST_CASE("the Q-network with a plain head equals PyTorch: Q, gradients, one Adam step") {
  check_head<grl::PlainHead<A>>("plain");
}

TEST_CASE("the Q-network with a dueling head equals PyTorch: Q, gradients, one Adam step") {
  check_head<grl::DuelingHead<A>>("dueling");
}

TEST_CASE("the golden file has exactly the cases the tests above check") {
  std::set<std::string> names;
  for (const auto& [name, c] : golden()) names.insert(name);
  CHECK(names == std::set<std::string>{"plain", "dueling"});
}
