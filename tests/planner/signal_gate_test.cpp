// Claims about the signal rules every planner runs under (planner/signal_gate.h).
#include "planner/signal_gate.h"

#include <gtest/gtest.h>

#include <cmath>

namespace turnlab::planner {
namespace {

// A planner that always goes and remembers the vehicles it was shown.
class AlwaysGo : public Planner {
 public:
  explicit AlwaysGo(std::vector<int>* seen) : seen_(seen) {}
  std::string_view name() const override { return "always-go"; }
  PlanResult Plan(const PlanningSnapshot& snapshot) override {
    seen_->clear();
    for (const auto& v : snapshot.vehicles) seen_->push_back(v.id);
    PlanResult r;
    r.decision = PlanDecision::kGo;
    r.message = "go";
    return r;
  }

 private:
  std::vector<int>* seen_;
};

world::Intersection Default() {
  return world::Intersection(world::IntersectionParams{}, VehicleBox{4.8, 1.85}, 1.0);
}

// 90 s plan shifted so that t = 0 is `cycle_t` into the cycle (38 s green, 5 yellow, 2 all red)
world::SignalPlan At(double cycle_t) {
  world::SignalPlan p;
  p.enabled = true;
  p.offset_s = std::fmod(90.0 - cycle_t, 90.0);
  return p;
}

// the ego on its approach, its reference point `before` [m] short of the stop-line station
PlanningSnapshot Ego(const world::Intersection& x, double before, double speed, double t = 0.0) {
  PlanningSnapshot s;
  s.t = t;
  const PathPoint p = x.nominal_path().At(x.ego_stop_line_s() - before);
  s.ego.position = p.position;
  s.ego.yaw = p.heading;
  s.ego.speed = speed;
  return s;
}

OncomingObservation Oncoming(const world::Intersection& x, int id, double to_line, double speed) {
  OncomingObservation o;
  o.id = id;
  o.lane = 0;
  o.s = x.oncoming_lanes()[0].stop_line_s - to_line;
  o.state.speed = speed;
  return o;
}

TEST(SignalGate, OncomingVehicleWillStopWhenItsComfortableStopEndsBeforeTheLine) {
  const world::Intersection x = Default();
  const world::OncomingLane& lane = x.oncoming_lanes()[0];
  world::SignalState red;
  red.phase = world::SignalPhase::kRed;
  // 13.9 m/s needs 13.9^2 / 3 = 64.4 m at 1.5 m/s^2
  EXPECT_TRUE(WillStopAtSignal(Oncoming(x, 1, 65.0, 13.9), lane, red, 1.5));
  EXPECT_FALSE(WillStopAtSignal(Oncoming(x, 1, 64.0, 13.9), lane, red, 1.5));
  EXPECT_FALSE(WillStopAtSignal(Oncoming(x, 1, -1.0, 0.0), lane, red, 1.5));  // past its line
  EXPECT_TRUE(WillStopAtSignal(Oncoming(x, 1, 2.0, 0.0), lane, red, 1.5));    // queued
  EXPECT_FALSE(WillStopAtSignal(Oncoming(x, 1, 65.0, 13.9), lane, world::SignalState{}, 1.5));
}

TEST(SignalGate, OnRedTheEgoBeforeItsLineStopsThereWhateverThePlannerSays) {
  const world::Intersection x = Default();
  std::vector<int> seen;
  SignalGate gate(std::make_unique<AlwaysGo>(&seen), x, At(60.0), SignalGateOptions{});
  const PlanResult r = gate.Plan(Ego(x, 30.0, 8.0));
  EXPECT_EQ(r.decision, PlanDecision::kYield);
  ASSERT_FALSE(r.trajectory.points.empty());
  EXPECT_NEAR(r.trajectory.points.back().s, x.ego_stop_line_s() - 1.0, 1e-6);
  EXPECT_NEAR(r.trajectory.points.back().speed, 0.0, 1e-6);
  EXPECT_NE(r.message.find("signal red: stop at the stop line"), std::string::npos) << r.message;
}

TEST(SignalGate, OnGreenThePlannerPlansAsWithoutSignal) {
  const world::Intersection x = Default();
  std::vector<int> seen;
  SignalGate gate(std::make_unique<AlwaysGo>(&seen), x, At(10.0), SignalGateOptions{});
  PlanningSnapshot s = Ego(x, 30.0, 8.0);
  s.vehicles = {Oncoming(x, 4, 80.0, 13.9)};
  const PlanResult r = gate.Plan(s);
  EXPECT_EQ(r.decision, PlanDecision::kGo);
  EXPECT_EQ(r.message, "go");
  EXPECT_EQ(seen, std::vector<int>{4});
}

TEST(SignalGate, YellowDecisionIsTakenOnceAndKept) {
  const world::Intersection x = Default();
  std::vector<int> seen;
  // yellow onset: 8 m/s needs 16 m at 2 m/s^2 (line 1 m short of the stop line)
  SignalGate far(std::make_unique<AlwaysGo>(&seen), x, At(38.0), SignalGateOptions{});
  EXPECT_EQ(far.Plan(Ego(x, 20.0, 8.0)).decision, PlanDecision::kYield);  // 19 m: stops
  // a stopping ego stays stopped for the whole yellow, even slower and nearer
  EXPECT_EQ(far.Plan(Ego(x, 5.0, 2.0, 1.0)).decision, PlanDecision::kYield);
  SignalGate near(std::make_unique<AlwaysGo>(&seen), x, At(38.0), SignalGateOptions{});
  EXPECT_EQ(near.Plan(Ego(x, 12.0, 8.0)).decision, PlanDecision::kGo);  // 11 m: goes on
  // kept in the yellow though it could stop now ...
  EXPECT_EQ(near.Plan(Ego(x, 11.0, 1.0, 1.0)).decision, PlanDecision::kGo);
  // ... but not into the red: before its line on red it stops
  EXPECT_EQ(near.Plan(Ego(x, 10.0, 1.0, 5.5)).decision, PlanDecision::kYield);
}

TEST(SignalGate, OnYellowAndRedVehiclesThatWillStopAreLeftOutOfTheSnapshot) {
  const world::Intersection x = Default();
  std::vector<int> seen;
  SignalGate gate(std::make_unique<AlwaysGo>(&seen), x, At(40.0), SignalGateOptions{});
  PlanningSnapshot s = Ego(x, -8.0, 0.0);  // waiting in the box, past its line
  s.vehicles = {Oncoming(x, 1, 80.0, 13.9), Oncoming(x, 2, 30.0, 13.9), Oncoming(x, 3, 2.0, 0.0),
                Oncoming(x, 5, -3.0, 12.0)};
  const PlanResult r = gate.Plan(s);
  EXPECT_EQ(r.decision, PlanDecision::kGo);   // past its line: the planner decides
  EXPECT_EQ(seen, (std::vector<int>{2, 5}));  // the ones that will still cross
}

}  // namespace
}  // namespace turnlab::planner
