#include "twip/experiment/disturbance_kinds.hpp"

#include <stdexcept>

namespace twip {

const std::vector<DisturbanceKind>& disturbance_kinds() {
  using D = Disturbance;
  using Kind = D::Kind;
  static const std::vector<DisturbanceKind> kinds{
      {"force_pulse", Kind::force_pulse, "a horizontal force on the chassis for `duration`",
       {{"duration", &D::duration_s, true, "s", "length of the pulse, > 0"},
        {"force", &D::force_N, true, "N", "along +x"},
        {"height", &D::height_m, false, "m", "point of application above the axle"}}},
      {"impulse", Kind::impulse, "an impulse applied as a force pulse of `width`",
       {{"impulse", &D::impulse_Ns, true, "N s", "along +x"},
        {"height", &D::height_m, false, "m", "point of application above the axle"},
        {"width", &D::duration_s, false, "s", "length of the equivalent force pulse, > 0"}}},
      {"torque_step", Kind::torque_step, "a pitch torque on the chassis from `t` on",
       {{"torque", &D::torque_Nm, true, "N m", "about the axle"}}},
      {"torque_pulse", Kind::torque_pulse, "a pitch torque on the chassis for `duration`",
       {{"duration", &D::duration_s, true, "s", "length of the pulse, > 0"},
        {"torque", &D::torque_Nm, true, "N m", "about the axle"}}},
  };
  return kinds;
}

const DisturbanceKey& disturbance_start_key() {
  static const DisturbanceKey t{"t", &Disturbance::t_s, true, "s", "start, >= 0"};
  return t;
}

const std::vector<DisturbanceKey>& disturbance_members() {
  using D = Disturbance;
  static const std::vector<DisturbanceKey> members{
      disturbance_start_key(),
      {"duration", &D::duration_s, false, "s", "pulse length or impulse width"},
      {"force", &D::force_N, false, "N", ""},
      {"impulse", &D::impulse_Ns, false, "N s", ""},
      {"height", &D::height_m, false, "m", ""},
      {"torque", &D::torque_Nm, false, "N m", ""}};
  return members;
}

const DisturbanceKind& disturbance_kind(Disturbance::Kind kind) {
  for (const DisturbanceKind& row : disturbance_kinds())
    if (row.kind == kind) return row;
  throw std::logic_error("disturbance kind missing from disturbance_kinds()");
}

}  // namespace twip
