// The measures every scenario counts, on hand-made sequences: lane-change reversals and
// hard-braking onsets.
#include <grl/sumo/metrics.hpp>

#include <doctest/doctest.h>

using grl::sumo::HardBrakeCounter;
using grl::sumo::LaneChangeHistory;

TEST_CASE("a reversal is a change back within 5 s of the previous change") {
  LaneChangeHistory<3> h;
  constexpr double dt = 0.1;  // 50 steps are 5 s
  // Slot 0: 1 -> 2 at step 10, back 2 -> 1 at step 40 (3 s later): a reversal.
  CHECK_FALSE(h.record(0, 1, 2, 10, dt).reversal);
  const auto back = h.record(0, 2, 1, 40, dt);
  CHECK(back.reversal);
  CHECK(back.steps_since_previous == 30);
  // Back up again exactly 5 s later: counts.
  CHECK(h.record(0, 1, 2, 90, dt).reversal);
  // Slot 1: 1 -> 2, back after 6 s: not a reversal.
  CHECK_FALSE(h.record(1, 1, 2, 0, dt).reversal);
  CHECK_FALSE(h.record(1, 2, 1, 60, dt).reversal);
  // Slot 2: 0 -> 1 -> 2 within 2 s: the same direction, not a reversal.
  CHECK_FALSE(h.record(2, 0, 1, 5, dt).reversal);
  const auto same = h.record(2, 1, 2, 25, dt);
  CHECK_FALSE(same.reversal);
  CHECK(same.steps_since_previous == 20);
}

TEST_CASE("the first change of a slot has no previous one, also after clear()") {
  LaneChangeHistory<1> h;
  const auto first = h.record(0, 2, 1, 3, 0.1);
  CHECK_FALSE(first.reversal);
  CHECK(first.steps_since_previous > 1'000'000);
  h.clear();
  CHECK_FALSE(h.record(0, 1, 2, 4, 0.1).reversal);  // would be a reversal of the change before clear()
  // The window is in seconds: with 0.5 s steps it is 10 steps.
  CHECK(h.record(0, 2, 1, 14, 0.5).reversal);
  CHECK_FALSE(h.record(0, 1, 2, 25, 0.5).reversal);
}

TEST_CASE("a hard-braking onset counts once until the vehicle brakes more gently") {
  HardBrakeCounter<1> b;
  b.clear();
  constexpr double dt = 0.1, threshold = 4.5;
  CHECK_FALSE(b.record(0, 20.0, dt, threshold));  // first speed: no acceleration yet
  CHECK(b.record(0, 19.4, dt, threshold));        // -6 m/s²: an onset
  CHECK_FALSE(b.record(0, 18.8, dt, threshold));  // still braking hard: the same onset
  CHECK_FALSE(b.record(0, 18.5, dt, threshold));  // -3 m/s²
  CHECK(b.record(0, 17.9, dt, threshold));        // hard again: a second onset
  b.forget(0);
  CHECK_FALSE(b.record(0, 5.0, dt, threshold));  // a new vehicle in the slot starts afresh
}

TEST_CASE("braking at exactly the threshold is not harder than it, whatever the rounding") {
  HardBrakeCounter<1> b;
  b.clear();
  constexpr double dt = 0.1, threshold = 4.5;
  // SUMO's car at its decel of 4.5 m/s²: 0.45 m/s less per step, Δv / dt a hair above or
  // below 4.5 depending on the speeds' bits.
  int onsets = 0;
  double v = 20.0;
  b.record(0, v, dt, threshold);
  for (int k = 0; k < 40; ++k) {
    v -= 0.45;
    onsets += b.record(0, v, dt, threshold) ? 1 : 0;
    if (k % 2 == 1) {  // let go in between, so that every hard step would be an onset
      v -= 0.1;
      b.record(0, v, dt, threshold);
    }
  }
  CHECK(onsets == 0);
  CHECK(b.record(0, v - 0.4501, dt, threshold));  // 4.501 m/s²: harder
}
