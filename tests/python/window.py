"""A time-window left-turn planner written in Python (tests/python/turnlab_test.py, docs/python.md).

It follows the nominal path and turns when every oncoming vehicle that has not cleared a lane's
conflict zone reaches it at least 2 s after the ego has left the lane; otherwise it stops at
the hold point. Once past the hold point it keeps going.
"""
import math

import turnlab

CRUISE, LATERAL, ACCEL, BRAKE, MARGIN, HORIZON, DT = 8.0, 2.0, 1.5, 2.5, 2.0, 8.0, 0.1


class WindowPlanner(turnlab.Planner):
    name = "py-window"

    def setup(self, context):
        self.c = context
        self.s = None
        self.go = self.committed = False
        k = max(abs(context.curvature(0.5 * i)) for i in range(int(context.path_length / 0.5)))
        self.turn = min(CRUISE, math.sqrt(LATERAL / k))

    def profile(self, t0, v, stop):
        t, s, speed, accel = [], [], [], []
        x = self.s
        for i in range(int(HORIZON / DT) + 1):
            wanted = self.turn if abs(self.c.curvature(x + 5.0)) > 1e-3 else CRUISE
            if stop is not None:
                wanted = min(wanted, math.sqrt(2.0 * BRAKE * max(stop - x, 0.0)))
            a = max(-BRAKE - 1.0, min(ACCEL, (wanted - v) / 0.5))
            t.append(t0 + i * DT), s.append(x), speed.append(v), accel.append(a)
            x += max(v * DT + 0.5 * a * DT * DT, 0.0)
            v = max(v + a * DT, 0.0)
        return t, s, speed, accel

    def window_open(self, snapshot, t, s):
        def leaves(station):  # when the plan reaches `station`
            for ti, si in zip(t, s):
                if si >= station:
                    return ti - snapshot.t
            return math.inf

        for v in snapshot.vehicles:
            lane = self.c.lanes[v.lane]
            if v.s - v.length > lane.zone_out_s:
                continue
            to_zone = lane.zone_in_s - v.s
            arrival = 0.0 if to_zone <= 0 else to_zone / v.state.speed if v.state.speed > 0.1 else math.inf
            if arrival < leaves(lane.ego_out_s) + MARGIN:
                return False
        return True

    def plan(self, snapshot):
        self.s = self.c.station(snapshot.ego.x, snapshot.ego.y)
        v = max(snapshot.ego.speed, 0.0)
        go = self.profile(snapshot.t, v, None)
        self.committed = self.committed or (self.go and self.s > self.c.hold_s - 0.5)
        self.go = self.committed or self.window_open(snapshot, go[0], go[1])
        t, s, speed, accel = go if self.go else self.profile(snapshot.t, v, self.c.hold_s)
        return turnlab.Plan("go" if self.go else "yield", t, s, speed, accel=accel,
                            message="window open" if self.go else "waiting for a window")
