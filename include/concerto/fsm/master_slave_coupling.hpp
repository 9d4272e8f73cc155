// A coupling between two regions (the paper's Fig. 6): while region kMaster is in state
// MasterTag and region kSlave in SlaveTag, the slave's progress follows the master's.
#pragma once

#include "concerto/skill/skill_concept.hpp"

namespace concerto::fsm {

// The row of skill::MasterSlave across regions: in place of the slave state's progress
// rows, J_s x = ds_master + K (s_master - s_slave), weighted as the slave's progress (its
// own w_p times its region's factor); ds_master is the master's rate over the last cycle,
// so a stalled master stops the slave. Master of Type I or II, slave of Type I.
template <int kMaster, class MasterTag, int kSlave, class SlaveTag>
struct MasterSlaveCoupling {
  static_assert(kMaster != kSlave, "concerto: a coupling joins states of two different regions");
  static constexpr int kRows = 1;  // the tracking row; the slave's own progress rows are not written
  static constexpr const char* kName = "master-slave";

  double gain = 1.0;  // K, 1/s

  // Region `region` of machine M is coupled (its progress rows replaced) by this coupling.
  template <class M>
  [[nodiscard]] static bool replaces(const M& m, int region) noexcept {
    return region == kSlave && active(m);
  }
  template <class M>
  [[nodiscard]] static bool active(const M& m) noexcept {
    return m.template region<kMaster>().template is_active<MasterTag>() &&
           m.template region<kSlave>().template is_active<SlaveTag>();
  }
  template <class M>
  static constexpr bool names_existing_states =
      M::template state_exists<kMaster, MasterTag> && M::template state_exists<kSlave, SlaveTag>;

  // The row for region `region` (the slave's), while active().
  template <class M, class Context, class Writer>
  [[nodiscard]] bool write_progress(M& m, int region, const Context& ctx, Writer& writer) const noexcept {
    (void)region;
    const auto& master = m.template region<kMaster>().template skill<MasterTag>();
    auto& slave_region = m.template region<kSlave>();
    auto& slave = slave_region.template skill<SlaveTag>();
    using Master = std::remove_cvref_t<decltype(master)>;
    using Slave = std::remove_cvref_t<decltype(slave)>;
    static_assert(skill::has_progress<Master>, "concerto: a master-slave coupling needs a master state of Type I or II");
    static_assert(skill::is_type_i<Slave>, "concerto: a master-slave coupling needs a slave state of Type I");
    return slave.write_progress_tracking(ctx, writer, master.progress(), master.progress_rate(), gain,
                                         slave_region.factors.progress * slave.weights.progress);
  }
};

}  // namespace concerto::fsm
