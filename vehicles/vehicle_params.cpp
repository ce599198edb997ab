#include "vehicles/vehicle_params.h"

#include <cmath>

#include "common/format.h"
#include "vehicles/raycast_vehicle.h"

namespace turnlab::vehicles {

double VehicleParams::max_curvature() const { return 0.9 * std::tan(max_steer_rad) / wheelbase_m; }

std::vector<std::string> VehicleParams::Validate() const {
  std::vector<std::string> errors = ValidateFields(*this);
  if (!errors.empty()) return errors;
  if (rear_overhang_m + wheelbase_m > length_m) {
    errors.push_back("rear_overhang_m = " + FormatG(rear_overhang_m, 6) +
                     ": expected at most length_m - wheelbase_m = " +
                     FormatG(length_m - wheelbase_m, 6) + " (both axles inside the body)");
  }
  if (track_m > width_m) {
    errors.push_back("track_m = " + FormatG(track_m, 6) +
                     ": expected at most width_m = " + FormatG(width_m, 6));
  }
  if (!(height_m > RaycastVehicle::kBodyClearance + 0.1)) {
    errors.push_back("height_m = " + FormatG(height_m, 6) + ": expected more than the body " +
                     "clearance + 0.1 m = " + FormatG(RaycastVehicle::kBodyClearance + 0.1, 6));
  }
  if (!(cg_height_m < height_m)) {
    errors.push_back("cg_height_m = " + FormatG(cg_height_m, 6) +
                     ": expected below height_m = " + FormatG(height_m, 6));
  }
  return errors;
}

}  // namespace turnlab::vehicles
