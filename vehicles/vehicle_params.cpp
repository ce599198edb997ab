#include "vehicles/vehicle_params.h"

#include <cmath>

namespace turnlab::vehicles {

double VehicleParams::max_curvature() const { return 0.9 * std::tan(max_steer_rad) / wheelbase_m; }

}  // namespace turnlab::vehicles
