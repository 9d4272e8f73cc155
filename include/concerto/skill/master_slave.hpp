// The master-slave composition: the slave's progress follows the master's, through one row
// that replaces the slave's own progress constraint while they are coupled.
#pragma once

#include "concerto/skill/skill_concept.hpp"

namespace concerto::skill {

// On the slave: e = s_slave, e_d = s_master with feed-forward ds_master, the master's
// progress rate of the last cycle (not its nominal rate, so a stalled master stops the
// slave): J_s x = ds_master + K (s_master - s_slave), weighted as the slave's progress.
// |s_slave - s_master| decays with time constant 1 / K. Master of Type I or II, slave of
// Type I; the composite has the master's type and progress.
template <Skill Master, Skill Slave>
struct MasterSlave {
  static_assert(has_progress<Master>, "concerto: master_slave needs a master of Type I or II");
  static_assert(is_type_i<Slave>, "concerto: master_slave needs a slave of Type I");
  static constexpr SkillType kType = Master::kType;
  static constexpr int kRows = Master::kRows + Slave::kRows + 1;

  Master master;
  Slave slave;
  double gain = 1.0;  // K, 1/s
  SkillWeights weights{};

  template <class Context, class Writer>
  [[nodiscard]] bool write_task_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    const SkillWeights f = combine(weights, factors);
    return master.write_task_rows(ctx, writer, f) && slave.write_task_rows(ctx, writer, f) &&
           slave.write_progress_tracking(ctx, writer, master.progress(), master.progress_rate(), gain,
                                         f.progress * slave.weights.progress);
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    return master.write_progress_rows(ctx, writer, combine(weights, factors));
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_tracking(const Context& ctx, Writer& writer, double target, double target_rate,
                                             double k, double weight) noexcept
    requires(is_type_i<Master>)
  {
    return master.write_progress_tracking(ctx, writer, target, target_rate, k, weight);
  }
  template <class Context>
  void activate(const Context& ctx) noexcept {
    master.activate(ctx);
    slave.activate(ctx);
  }
  template <class Context>
  void step(const Context& ctx, double dt) noexcept {
    master.step(ctx, dt);
    slave.step(ctx, dt);
  }
  [[nodiscard]] double progress() const noexcept { return master.progress(); }
  [[nodiscard]] double progress_rate() const noexcept { return master.progress_rate(); }
  [[nodiscard]] double nominal_progress_rate() const noexcept { return master.nominal_progress_rate(); }
};

template <Skill Master, Skill Slave>
[[nodiscard]] MasterSlave<Master, Slave> master_slave(const Master& master, const Slave& slave, double gain) noexcept {
  return {master, slave, gain};
}

}  // namespace concerto::skill
