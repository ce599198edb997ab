// Commands to the ego car, shared by the kinematic bicycle, the Bullet raycast vehicle and the
// tracking controller.
#pragma once

namespace turnlab::vehicles {

struct Controls {
  double accel = 0.0;  // [m/s^2] commanded longitudinal acceleration, negative brakes
  double steer = 0.0;  // [rad] commanded road-wheel angle, positive left
};

}  // namespace turnlab::vehicles
