// The master-slave composition: the slave's progress follows the master's, through one row
// that replaces the slave's own progress constraint while they are coupled.
#pragma once

#include "concerto/skill/skill_pair.hpp"

namespace concerto::skill {

// first is the master, second the slave. On the slave: e = s_slave, e_d = s_master with
// feed-forward ds_master, the master's progress rate of the last cycle (not its nominal
// rate, so a stalled master stops the slave): J_s x = ds_master + K (s_master - s_slave),
// weighted as the slave's progress. |s_slave - s_master| decays with time constant 1 / K.
// Master of Type I or II, slave of Type I; the composite has the master's type and progress.
template <class Master, class Slave>
struct MasterSlave : SkillPair<Master, Slave> {
  static_assert(has_progress<Master>, "concerto: master_slave needs a master of Type I or II");
  static_assert(is_type_i<Slave>, "concerto: master_slave needs a slave of Type I");
  static constexpr SkillType kType = Master::kType;
  static constexpr int kRows = Master::kRows + Slave::kRows + 1;

  double gain = 1.0;  // K, 1/s

  template <class Context, class Writer>
  [[nodiscard]] bool write_task_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    const SkillWeights f = combine(this->weights, factors);
    return this->write_both_task_rows(ctx, writer, factors) &&
           this->second.write_progress_tracking(ctx, writer, this->first.progress(), this->first.progress_rate(), gain,
                                                f.progress * this->second.weights.progress);
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    return this->first.write_progress_rows(ctx, writer, combine(this->weights, factors));
  }
};

// Its skills are checked against the protocol before it is instantiated (skill_protocol.hpp).
template <class Master, class Slave>
struct ComposedOf<MasterSlave<Master, Slave>> {
  using type = SkillList<Master, Slave>;
};

template <class Master, class Slave>
[[nodiscard]] MasterSlave<Master, Slave> master_slave(const Master& master, const Slave& slave, double gain) noexcept {
  return {{master, slave}, gain};
}

}  // namespace concerto::skill
