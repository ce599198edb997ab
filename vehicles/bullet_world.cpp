#include "vehicles/bullet_world.h"

#include <BulletDynamics/Vehicle/btRaycastVehicle.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include "common/angles.h"
#include "common/fields.h"

namespace turnlab::vehicles {
namespace {

constexpr double kGravity = 9.81;          // [m/s^2]
constexpr double kAirDensity = 1.2;        // [kg/m^3]
constexpr double kAccelFilterTau = 0.05;   // [s] low-pass on the speed derivative
constexpr double kRollingFadeSpeed = 0.2;  // [m/s] rolling resistance fades in up to this speed

// collision filter groups: rays and the ego see the ground and the boxes; boxes and the ground
// never test each other
constexpr int kEgoGroup = 1 << 0;
constexpr int kGroundGroup = 1 << 1;
constexpr int kBoxGroup = 1 << 2;
constexpr int kRayGroup = 1 << 3;
constexpr int kBoxTag = 1;  // userIndex2 of box bodies

btTransform PlanarTransform(double x, double y, double z, double yaw) {
  btTransform tr;
  tr.setIdentity();
  tr.setOrigin(btVector3(x, y, z));
  tr.setRotation(btQuaternion(btVector3(0, 0, 1), yaw));
  return tr;
}

Pose3 ToPose3(const btTransform& tr) {
  const btQuaternion q = tr.getRotation();
  const btVector3& o = tr.getOrigin();
  return {o.x(), o.y(), o.z(), q.w(), q.x(), q.y(), q.z()};
}

bool IsFiniteVector(const btVector3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// Casts the wheel rays against the ground and the boxes only, never the ego's own chassis (the
// wheel hard points lie inside the body box). Mirrors btDefaultVehicleRaycaster otherwise.
class GroundRaycaster : public btVehicleRaycaster {
 public:
  explicit GroundRaycaster(btDynamicsWorld* world) : world_(world) {}
  void* castRay(const btVector3& from, const btVector3& to,
                btVehicleRaycasterResult& result) override {
    btCollisionWorld::ClosestRayResultCallback cb(from, to);
    cb.m_collisionFilterGroup = kRayGroup;
    cb.m_collisionFilterMask = kGroundGroup | kBoxGroup;
    world_->rayTest(from, to, cb);
    if (!cb.hasHit()) return nullptr;
    const btRigidBody* body = btRigidBody::upcast(cb.m_collisionObject);
    if (body == nullptr || !body->hasContactResponse()) return nullptr;
    result.m_hitPointInWorld = cb.m_hitPointWorld;
    result.m_hitNormalInWorld = cb.m_hitNormalWorld.normalized();
    result.m_distFraction = cb.m_closestHitFraction;
    return const_cast<btRigidBody*>(body);
  }

 private:
  btDynamicsWorld* world_;
};

// Planar unit forward axis of a chassis and its forward speed [m/s].
bool PlanarForward(const btRigidBody& body, btVector3& f, double& speed) {
  const btVector3 c = body.getWorldTransform().getBasis().getColumn(0);
  f = btVector3(c.x(), c.y(), 0.0);
  const double n = f.length();
  if (!(n > 1e-9)) return false;
  f /= n;
  const btVector3& v = body.getLinearVelocity();
  speed = v.x() * f.x() + v.y() * f.y();
  return true;
}

// btRaycastVehicle that turns the commanded acceleration into drive force or brake impulse at
// every substep, and applies rolling resistance and drag (Bullet applies none).
class EgoRaycast : public btRaycastVehicle {
 public:
  EgoRaycast(const btVehicleTuning& tuning, btRigidBody* chassis, btVehicleRaycaster* raycaster,
             const VehicleParams& p)
      : btRaycastVehicle(tuning, chassis, raycaster), p_(p) {}

  double accel_cmd = 0.0;  // [m/s^2], already clamped to the vehicle's limits

  void updateAction(btCollisionWorld* world, btScalar step) override {
    ApplyLongitudinal(step);
    btRaycastVehicle::updateAction(world, step);
  }

 private:
  void ApplyLongitudinal(double h) {
    btRigidBody* body = getRigidBody();
    btVector3 f;
    double v = 0.0;
    if (!PlanarForward(*body, f, v)) return;
    const double m = p_.mass_kg;
    // resistances: rolling resistance (fading to zero at standstill) and aerodynamic drag
    const double f_roll =
        p_.rolling_resistance * m * kGravity * std::clamp(v / kRollingFadeSpeed, -1.0, 1.0);
    const double f_drag = 0.5 * kAirDensity * p_.drag_area_m2 * v * std::abs(v);
    double j_res = (f_roll + f_drag) * h;
    if (std::abs(j_res) > m * std::abs(v)) j_res = m * v;  // never push the car backwards
    body->applyCentralImpulse(-f * j_res);

    // drive or brake: feed-forward force m*a plus the resistances
    const double force = m * accel_cmd + f_roll + f_drag;
    double engine = 0.0, brake = 0.0;
    if (accel_cmd <= 0.0 && std::abs(v) < RaycastVehicle::kHoldSpeed) {
      // standstill hold: an impulse bound larger than any needed, Bullet clamps it to the impulse
      // that stops the contact point
      brake = p_.mass_kg * kGravity * p_.tyre_friction * h;
    } else if (force > 0.0) {
      engine = force / 4.0;
    } else {
      brake = -force / 4.0 * h;  // Bullet's brake is an impulse bound per substep
    }
    for (int i = 0; i < getNumWheels(); ++i) {
      applyEngineForce(engine, i);  // the brake acts only while the engine force is zero
      setBrake(brake, i);
    }
  }

  VehicleParams p_;
};

}  // namespace

// ---------------------------------------------------------------------------------------------
// RaycastVehicle

struct RaycastVehicle::Impl {
  VehicleParams p;
  Controls cmd;
  double steer = 0.0;           // [rad] actual bicycle steering angle
  double accel_filtered = 0.0;  // [m/s^2]
  double last_speed = 0.0;      // [m/s]
  double time = 0.0;            // [s]
  btTransform body_offset;      // body box centre in the chassis (centre-of-mass) frame
  std::unique_ptr<btBoxShape> body_box;
  std::unique_ptr<btCompoundShape> compound;
  std::unique_ptr<btRigidBody> chassis;
  std::unique_ptr<GroundRaycaster> raycaster;
  std::unique_ptr<EgoRaycast> vehicle;

  double ForwardSpeed() const {
    btVector3 f;
    double v = 0.0;
    return PlanarForward(*chassis, f, v) ? v : std::nan("");
  }

  // Rate-limits the steering over dt and sets Ackermann angles on the front wheels.
  void ApplySteer(double dt) {
    const double target = std::clamp(cmd.steer, -p.max_steer_rad, p.max_steer_rad);
    const double max_step = p.max_steer_rate_radps * dt;
    steer += std::clamp(target - steer, -max_step, max_step);
    double left = steer, right = steer;
    if (std::abs(steer) > 1e-9) {
      // turning radius of the rear-axle centre, signed (positive to the left)
      const double r = p.wheelbase_m / std::tan(steer);
      left = std::atan(p.wheelbase_m / (r - 0.5 * p.track_m));
      right = std::atan(p.wheelbase_m / (r + 0.5 * p.track_m));
    }
    vehicle->setSteeringValue(left, 0);
    vehicle->setSteeringValue(right, 1);
    vehicle->setSteeringValue(0.0, 2);
    vehicle->setSteeringValue(0.0, 3);
  }
};

RaycastVehicle::RaycastVehicle(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RaycastVehicle::~RaycastVehicle() = default;

void RaycastVehicle::SetControls(const Controls& u) {
  impl_->cmd = u;
  impl_->vehicle->accel_cmd =
      std::clamp(u.accel, -impl_->p.max_decel_mps2, impl_->p.max_accel_mps2);
  if (!std::isfinite(u.accel)) impl_->vehicle->accel_cmd = 0.0;
  if (!std::isfinite(u.steer)) impl_->cmd.steer = impl_->steer;
}

const Controls& RaycastVehicle::controls() const { return impl_->cmd; }

VehicleState RaycastVehicle::state() const {
  const btRigidBody& body = *impl_->chassis;
  const btTransform& tr = body.getWorldTransform();
  VehicleState s;
  s.t = impl_->time;
  btVector3 f;
  double v = 0.0;
  if (!PlanarForward(body, f, v)) {
    s.speed = std::nan("");
    return s;
  }
  const btVector3 rear = tr * btVector3(-0.5 * impl_->p.wheelbase_m, 0.0, 0.0);
  s.position = {rear.x(), rear.y()};
  s.yaw = std::atan2(f.y(), f.x());
  s.speed = v;
  s.accel = impl_->accel_filtered;
  s.yaw_rate = body.getAngularVelocity().z();
  s.steer = impl_->steer;
  return s;
}

Pose3 RaycastVehicle::chassis_pose() const {
  return ToPose3(impl_->chassis->getWorldTransform() * impl_->body_offset);
}

std::array<Pose3, 4> RaycastVehicle::wheel_poses() const {
  std::array<Pose3, 4> out;
  for (int i = 0; i < 4; ++i) out[i] = ToPose3(impl_->vehicle->getWheelInfo(i).m_worldTransform);
  return out;
}

const VehicleParams& RaycastVehicle::params() const { return impl_->p; }

bool RaycastVehicle::IsHealthy() const {
  const btRigidBody& body = *impl_->chassis;
  const btTransform& tr = body.getWorldTransform();
  const btQuaternion q = tr.getRotation();
  return IsFiniteVector(tr.getOrigin()) && std::isfinite(q.w()) && std::isfinite(q.x()) &&
         std::isfinite(q.y()) && std::isfinite(q.z()) && IsFiniteVector(body.getLinearVelocity()) &&
         IsFiniteVector(body.getAngularVelocity());
}

// ---------------------------------------------------------------------------------------------
// BulletWorld

struct BulletWorld::Impl {
  struct Box {
    std::unique_ptr<btBoxShape> shape;
    std::unique_ptr<btRigidBody> body;
    double z = 0.0;  // [m] centre height
    Pose2 from, to;  // pose at the start and at the end of the current step
  };

  double dt = 0.01;
  int substeps = 2;
  double start_time = 0.0;
  long long steps = 0;

  // declaration order = reverse destruction order: the world outlives everything in it
  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::unique_ptr<btDiscreteDynamicsWorld> world;
  std::unique_ptr<btStaticPlaneShape> ground_shape;
  std::unique_ptr<btRigidBody> ground;
  std::map<int, Box> boxes;
  int next_box_id = 0;
  std::unique_ptr<RaycastVehicle> ego;
  std::vector<Contact> contacts;

  ~Impl() {
    if (ego) {
      world->removeAction(ego->impl_->vehicle.get());
      world->removeRigidBody(ego->impl_->chassis.get());
    }
    for (auto& [id, box] : boxes) world->removeRigidBody(box.body.get());
    if (ground) world->removeRigidBody(ground.get());
  }

  Box& FindBox(int id) {
    const auto it = boxes.find(id);
    if (it == boxes.end())
      throw std::out_of_range("BulletWorld: no box with id " + std::to_string(id));
    return it->second;
  }

  // Records the deepest ego-box contact point (distance <= 0) of each manifold.
  void ScanContacts(double t) {
    if (!ego) return;
    const btCollisionObject* chassis = ego->impl_->chassis.get();
    const int n = dispatcher->getNumManifolds();
    for (int i = 0; i < n; ++i) {
      const btPersistentManifold* m = dispatcher->getManifoldByIndexInternal(i);
      const bool ego_is_a = m->getBody0() == chassis;
      const btCollisionObject* other =
          ego_is_a ? m->getBody1() : (m->getBody1() == chassis ? m->getBody0() : nullptr);
      if (other == nullptr || other->getUserIndex2() != kBoxTag) continue;
      double best = 0.0;
      int best_j = -1;
      for (int j = 0; j < m->getNumContacts(); ++j) {
        const double d = m->getContactPoint(j).getDistance();
        if (d <= 0.0 && (best_j < 0 || d < best)) {
          best = d;
          best_j = j;
        }
      }
      if (best_j < 0) continue;
      const btManifoldPoint& pt = m->getContactPoint(best_j);
      const btVector3& w = ego_is_a ? pt.getPositionWorldOnB() : pt.getPositionWorldOnA();
      contacts.push_back({other->getUserIndex(), t, {w.x(), w.y()}, -best});
    }
  }
};

BulletWorld::BulletWorld(double physics_dt, int substeps, double start_time)
    : impl_(std::make_unique<Impl>()) {
  if (!(physics_dt > 0.0) || !std::isfinite(physics_dt) || substeps < 1 ||
      !std::isfinite(start_time)) {
    throw std::invalid_argument("BulletWorld: physics_dt must be > 0 and substeps >= 1");
  }
  Impl& w = *impl_;
  w.dt = physics_dt;
  w.substeps = substeps;
  w.start_time = start_time;
  w.config = std::make_unique<btDefaultCollisionConfiguration>();
  w.dispatcher = std::make_unique<btCollisionDispatcher>(w.config.get());
  w.broadphase = std::make_unique<btDbvtBroadphase>();
  w.solver = std::make_unique<btSequentialImpulseConstraintSolver>();
  w.world = std::make_unique<btDiscreteDynamicsWorld>(w.dispatcher.get(), w.broadphase.get(),
                                                      w.solver.get(), w.config.get());
  w.world->setGravity(btVector3(0, 0, -kGravity));
  // ground: the plane z = 0
  w.ground_shape = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0.0);
  btRigidBody::btRigidBodyConstructionInfo ci(0.0, nullptr, w.ground_shape.get());
  ci.m_friction = 1.0;
  w.ground = std::make_unique<btRigidBody>(ci);
  w.world->addRigidBody(w.ground.get(), kGroundGroup, kEgoGroup | kRayGroup);
}

BulletWorld::~BulletWorld() = default;

int BulletWorld::AddKinematicBox(const VehicleBox& box, double height, const Pose2& center_pose) {
  if (!(box.length > 0.0) || !(box.width > 0.0) || !(height > 0.0)) {
    throw std::invalid_argument("BulletWorld::AddKinematicBox: box dimensions must be > 0");
  }
  Impl& w = *impl_;
  const int id = w.next_box_id++;
  Impl::Box b;
  b.shape = std::make_unique<btBoxShape>(btVector3(box.length / 2, box.width / 2, height / 2));
  b.z = height / 2;
  b.from = b.to = center_pose;
  btRigidBody::btRigidBodyConstructionInfo ci(0.0, nullptr, b.shape.get());
  ci.m_startWorldTransform =
      PlanarTransform(center_pose.position.x, center_pose.position.y, b.z, center_pose.yaw);
  b.body = std::make_unique<btRigidBody>(ci);
  b.body->setCollisionFlags(b.body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  b.body->setActivationState(DISABLE_DEACTIVATION);
  b.body->setUserIndex(id);
  b.body->setUserIndex2(kBoxTag);
  w.world->addRigidBody(b.body.get(), kBoxGroup, kEgoGroup | kRayGroup);
  w.boxes.emplace(id, std::move(b));
  return id;
}

void BulletWorld::SetKinematicPose(int id, const Pose2& center_pose) {
  impl_->FindBox(id).to = center_pose;
}

void BulletWorld::RemoveKinematicBox(int id) {
  Impl::Box& b = impl_->FindBox(id);
  impl_->world->removeRigidBody(b.body.get());
  impl_->boxes.erase(id);
}

RaycastVehicle& BulletWorld::AddEgo(const VehicleParams& p, const VehicleState& start) {
  Impl& w = *impl_;
  if (w.ego) throw std::logic_error("BulletWorld::AddEgo: the world already has an ego");
  std::vector<std::string> errors;
  for (const auto& e : p.Validate()) errors.push_back("vehicle." + e);  // the scenario's rules
  if (!IsFinite(start) || start.speed < 0.0) {
    errors.push_back("start state: expected finite values and speed >= 0");
  }
  if (!errors.empty()) {
    std::string msg = "BulletWorld::AddEgo: invalid input:";
    for (const auto& e : errors) msg += "\n  " + e;
    throw std::invalid_argument(msg);
  }

  auto impl = std::make_unique<RaycastVehicle::Impl>();
  RaycastVehicle::Impl& e = *impl;
  e.p = p;
  e.time = time();
  const double L = p.wheelbase_m;
  const double m = p.mass_kg;
  // static sag: four springs of stiffness k per unit mass carry m*g (docs/dependencies.md)
  const double sag = std::min(kGravity / (4.0 * p.suspension_stiffness), p.suspension_max_travel_m);
  // wheel hard points relative to the centre of mass, so that the car rests at cg_height_m
  const double hard_z = p.wheel_radius_m + p.suspension_rest_length_m - sag - p.cg_height_m;

  // chassis: body box offset in a compound so the centre of mass sits low (docs/design.md, "Ego
  // vehicle")
  const double body_h = p.height_m - RaycastVehicle::kBodyClearance;
  const btVector3 half(p.length_m / 2, p.width_m / 2, body_h / 2);
  e.body_box = std::make_unique<btBoxShape>(half);
  e.body_offset.setIdentity();
  e.body_offset.setOrigin(btVector3(p.center_offset_m() - L / 2, 0.0,
                                    RaycastVehicle::kBodyClearance + body_h / 2 - p.cg_height_m));
  e.compound = std::make_unique<btCompoundShape>();
  e.compound->addChildShape(e.body_offset, e.body_box.get());
  btVector3 inertia(0, 0, 0);
  btBoxShape(btVector3(p.length_m / 2, p.width_m / 2, p.height_m / 2))
      .calculateLocalInertia(m, inertia);

  // start: centre of mass at the middle of the wheelbase, moving as the rear axle says
  const Vec2 h = Heading(start.yaw);
  const Vec2 com = start.position + h * (L / 2);
  const double steer0 = std::clamp(start.steer, -p.max_steer_rad, p.max_steer_rad);
  const double yaw_rate0 = start.speed * std::tan(steer0) / L;
  btRigidBody::btRigidBodyConstructionInfo ci(m, nullptr, e.compound.get(), inertia);
  ci.m_startWorldTransform = PlanarTransform(com.x, com.y, p.cg_height_m, start.yaw);
  ci.m_friction = 0.5;
  e.chassis = std::make_unique<btRigidBody>(ci);
  e.chassis->setActivationState(DISABLE_DEACTIVATION);
  const Vec2 v_com = h * start.speed + Perp(h) * (yaw_rate0 * L / 2);
  // Bullet integrates the position with the velocity after gravity and before the suspension
  // impulse of the substep; at rest the velocity read between substeps is therefore +g*h
  // upwards. Starting with that value starts exactly at equilibrium (no drop).
  const double sub_dt = w.dt / w.substeps;
  e.chassis->setLinearVelocity(btVector3(v_com.x, v_com.y, kGravity * sub_dt));
  e.chassis->setAngularVelocity(btVector3(0.0, 0.0, yaw_rate0));
  w.world->addRigidBody(e.chassis.get(), kEgoGroup, kGroundGroup | kBoxGroup);

  // raycast vehicle (docs/dependencies.md settings)
  btRaycastVehicle::btVehicleTuning tuning;
  tuning.m_suspensionStiffness = p.suspension_stiffness;
  tuning.m_suspensionCompression = p.suspension_compression;
  tuning.m_suspensionDamping = p.suspension_relaxation;
  tuning.m_maxSuspensionTravelCm = p.suspension_max_travel_m * 100.0;
  tuning.m_frictionSlip = p.tyre_friction;
  tuning.m_maxSuspensionForce = p.suspension_max_force_n;
  e.raycaster = std::make_unique<GroundRaycaster>(w.world.get());
  e.vehicle = std::make_unique<EgoRaycast>(tuning, e.chassis.get(), e.raycaster.get(), p);
  e.vehicle->setCoordinateSystem(1, 2, 0);  // z up, x forward; axle (0, -1, 0): up x axle = +x
  const btVector3 down(0, 0, -1), axle(0, -1, 0);
  const double xs[4] = {L / 2, L / 2, -L / 2, -L / 2};
  const double ys[4] = {p.track_m / 2, -p.track_m / 2, p.track_m / 2, -p.track_m / 2};
  for (int i = 0; i < 4; ++i) {
    btWheelInfo& wheel =
        e.vehicle->addWheel(btVector3(xs[i], ys[i], hard_z), down, axle, p.suspension_rest_length_m,
                            p.wheel_radius_m, tuning, i < 2);
    wheel.m_rollInfluence = p.roll_influence;
    wheel.m_deltaRotation = start.speed * sub_dt / p.wheel_radius_m;
  }
  w.world->addAction(e.vehicle.get());
  e.steer = steer0;
  e.cmd.steer = steer0;
  e.last_speed = start.speed;
  e.ApplySteer(0.0);
  // settle the wheels on the ground now, so poses are right before the first step
  for (int i = 0; i < 4; ++i) {
    e.vehicle->updateWheelTransform(i, false);
    e.vehicle->rayCast(e.vehicle->getWheelInfo(i));
    e.vehicle->updateWheelTransform(i, false);
  }
  w.ego.reset(new RaycastVehicle(std::move(impl)));
  return *w.ego;
}

RaycastVehicle* BulletWorld::ego() { return impl_->ego.get(); }

void BulletWorld::Step() {
  Impl& w = *impl_;
  if (w.ego) w.ego->impl_->ApplySteer(w.dt);
  const double h = w.dt / w.substeps;
  for (int k = 0; k < w.substeps; ++k) {
    // kinematic boxes move linearly between the poses of the previous and this step, so Bullet
    // sees a constant velocity over the substeps
    const double u = static_cast<double>(k + 1) / w.substeps;
    for (auto& [id, b] : w.boxes) {
      const Vec2 pos = b.from.position + (b.to.position - b.from.position) * u;
      const double yaw = b.from.yaw + AngleDiff(b.to.yaw, b.from.yaw) * u;
      b.body->setWorldTransform(PlanarTransform(pos.x, pos.y, b.z, yaw));
    }
    w.world->stepSimulation(h, 1, h);
    w.ScanContacts(w.start_time + w.steps * w.dt + (k + 1) * h);
  }
  for (auto& [id, b] : w.boxes) b.from = b.to;
  ++w.steps;
  if (w.ego) {
    RaycastVehicle::Impl& e = *w.ego->impl_;
    e.time = time();
    const double v = e.ForwardSpeed();
    const double raw = (v - e.last_speed) / w.dt;
    e.accel_filtered += w.dt / (kAccelFilterTau + w.dt) * (raw - e.accel_filtered);
    e.last_speed = v;
    for (int i = 0; i < 4; ++i) e.vehicle->updateWheelTransform(i, false);
  }
}

double BulletWorld::time() const { return impl_->start_time + impl_->steps * impl_->dt; }
double BulletWorld::physics_dt() const { return impl_->dt; }

std::vector<Contact> BulletWorld::TakeContacts() {
  std::vector<Contact> out;
  out.swap(impl_->contacts);
  return out;
}

}  // namespace turnlab::vehicles
