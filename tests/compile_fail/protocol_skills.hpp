// A user's Type I skill assembled from one piece per member of the skill protocol, for the
// compile checks that a skill missing any one member names it: each *_fail.cpp derives a
// skill from every piece but one (skill/README.md lists the members), used in a state, in a
// composition or in a controller's machine.
#pragma once

#include "concerto/skill/master_slave.hpp"
#include "concerto/skill/parallel.hpp"
#include "concerto/skill/peers.hpp"
#include "concerto/skill/skill_type.hpp"
#include "input_skills.hpp"

namespace concerto::compile_check::protocol_piece {

struct Type { static constexpr skill::SkillType kType = skill::SkillType::kI; };
struct Rows { static constexpr int kRows = 1; };
struct OperandsOfNone { using Operands = expr::Operands<>; };
struct Weights { skill::SkillWeights weights{}; };
struct TaskRows {
  template <class Context, class Writer>
  bool write_task_rows(const Context&, Writer&, skill::SkillWeights) noexcept { return true; }
};
struct ProgressRows {
  template <class Context, class Writer>
  bool write_progress_rows(const Context&, Writer&, skill::SkillWeights) noexcept { return true; }
};
struct Activate {
  template <class Context>
  void activate(Context&) noexcept {}
};
struct Step {
  template <class Context>
  void step(const Context&, double) noexcept {}
};
struct Progress { double progress() const noexcept { return 0.0; } };
struct ProgressRate { double progress_rate() const noexcept { return 0.0; } };
struct NominalProgressRate { double nominal_progress_rate() const noexcept { return 0.0; } };
struct ProgressTracking {
  template <class Context, class Writer>
  bool write_progress_tracking(const Context&, Writer&, double, double, double, double) noexcept { return true; }
};

}  // namespace concerto::compile_check::protocol_piece

namespace concerto::compile_check {

namespace piece = protocol_piece;

// Every member: a skill (the twins use it in a state, as a master-slave's slave, a peer, in
// a nested composition and in a controller's machine).
struct CompleteSkill : piece::Type, piece::Rows, piece::OperandsOfNone, piece::Weights, piece::TaskRows,
                       piece::ProgressRows, piece::Activate, piece::Step, piece::Progress, piece::ProgressRate,
                       piece::NominalProgressRate, piece::ProgressTracking {};
// A Type II master for the slave checks.
struct TypeIIMaster : CompleteSkill {
  static constexpr skill::SkillType kType = skill::SkillType::kII;
};

}  // namespace concerto::compile_check
