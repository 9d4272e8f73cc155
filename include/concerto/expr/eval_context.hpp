// Everything an expression reads when it is evaluated: the values of every variable
// group, each robot's kinematics (computed once per update, shared by all expressions),
// time, input signals and runtime parameters. Fixed storage, no heap.
#pragma once

#include <array>
#include <cstddef>
#include <tuple>

#include "concerto/expr/variable_space.hpp"
#include <Eigen/Core>

#include "concerto/core/frame.hpp"
#include "concerto/kinematics/chain_frames.hpp"
#include "concerto/kinematics/chain_model.hpp"

namespace concerto::expr {

namespace detail {
template <class G, bool kRobot = G::kIsRobot>
struct GroupState {
  std::array<double, static_cast<std::size_t>(G::size)> values{};
};
template <class G>
struct GroupState<G, true> {
  std::array<double, static_cast<std::size_t>(G::size)> values{};
  ChainModel<G::size> model;    // configuration: the chain, its base in the cell, its tool
  ChainFrames<G::size> frames;  // this update's frames and Jacobians
  bool configured = false;

  void update() noexcept { frames.update(model, Eigen::Map<const Eigen::Matrix<double, G::size, 1>>(values.data())); }
};
}  // namespace detail

// kInputCapacity and kParameterCapacity count doubles: an input or parameter of a kind
// occupies consecutive slots (scalar 1, N-vector N, rotation 9 column-major, frame 12:
// rotation then origin).
template <class Space, int kInputCapacity = 64, int kParameterCapacity = 64>
class EvalContext {
 public:
  using SpaceType = Space;
  static constexpr int kInputs = kInputCapacity;
  static constexpr int kParameters = kParameterCapacity;

  // Configuration (not RT): attach a robot's kinematic chain; its joint count must equal
  // the group's size. A base or tool set before or after stays.
  template <class G, int kMaxSegments>
  [[nodiscard]] ChainStatus set_chain(const SerialChain<kMaxSegments>& chain) noexcept {
    static_assert(G::kIsRobot, "concerto: only a JointGroup has a kinematic chain");
    auto& s = state<G>();
    if (chain.joint_count() != G::size) return ChainStatus::kJointCountMismatch;
    const ChainStatus status = s.model.configure(chain);
    s.configured = status == ChainStatus::kOk;
    if (s.configured) s.update();
    return status;
  }
  // Configuration (not RT): the pose of robot G's base in the cell frame (m), and of its
  // tool centre point in its flange frame; every frame of G is recomputed at once.
  template <class G>
  [[nodiscard]] ChainStatus set_base(const Frame& base_in_cell) noexcept {
    static_assert(G::kIsRobot, "concerto: only a JointGroup has a base");
    auto& s = state<G>();
    const ChainStatus status = s.model.set_base(base_in_cell);
    if (status == ChainStatus::kOk && s.configured) s.update();
    return status;
  }
  template <class G>
  [[nodiscard]] ChainStatus set_tool(const Frame& tool_in_flange) noexcept {
    static_assert(G::kIsRobot, "concerto: only a JointGroup has a tool");
    auto& s = state<G>();
    const ChainStatus status = s.model.set_tool(tool_in_flange);
    if (status == ChainStatus::kOk && s.configured) s.update();
    return status;
  }
  template <class G>
  [[nodiscard]] bool chain_configured() const noexcept {
    return state<G>().configured;
  }

  // Sets a group's values (joint positions of a robot: its kinematics is recomputed at
  // once, so every expression of this cycle reads the same link frames). Real-time.
  template <class G, class Vec>
  void set_values(const Vec& values) noexcept {
    auto& s = state<G>();
    for (int i = 0; i < G::size; ++i) s.values[static_cast<std::size_t>(i)] = values[i];
    if constexpr (G::kIsRobot) s.update();
  }
  template <class G>
  [[nodiscard]] const double* values() const noexcept {
    return state<G>().values.data();
  }
  // This update's frames and Jacobians of robot G, in the cell frame.
  template <class G>
  [[nodiscard]] const ChainFrames<G::size>& kinematics() const noexcept {
    static_assert(G::kIsRobot, "concerto: only a JointGroup has kinematics");
    return state<G>().frames;
  }
  // Robot G's configuration: its folded chain, base and tool.
  template <class G>
  [[nodiscard]] const ChainModel<G::size>& model() const noexcept {
    static_assert(G::kIsRobot, "concerto: only a JointGroup has a kinematic model");
    return state<G>().model;
  }

  void set_time(double t) noexcept { time_ = t; }
  [[nodiscard]] double time() const noexcept { return time_; }
  // s, the period of the clock that drives the cycle (the controller's dt, set by it every
  // cycle before any skill reads it): what skills, profiles and compositions plan one cycle
  // ahead with, so that no skill parameter carries a period. 1 ms until a controller sets it.
  void set_cycle_time(double dt) noexcept { cycle_time_ = dt; }
  [[nodiscard]] double cycle_time() const noexcept { return cycle_time_; }

  [[nodiscard]] double* inputs() noexcept { return inputs_.data(); }
  [[nodiscard]] const double* inputs() const noexcept { return inputs_.data(); }
  [[nodiscard]] double* parameters() noexcept { return parameters_.data(); }
  [[nodiscard]] const double* parameters() const noexcept { return parameters_.data(); }

 private:
  template <class G>
  [[nodiscard]] auto& state() noexcept {
    static_assert(Space::template contains<G>, "concerto: the group is not in this context's variable space");
    return std::get<static_cast<std::size_t>(Space::template index_of<G>())>(groups_);
  }
  template <class G>
  [[nodiscard]] const auto& state() const noexcept {
    static_assert(Space::template contains<G>, "concerto: the group is not in this context's variable space");
    return std::get<static_cast<std::size_t>(Space::template index_of<G>())>(groups_);
  }

  template <class S>
  struct States;
  template <class... Gs>
  struct States<VariableSpace<Gs...>> {
    using type = std::tuple<detail::GroupState<Gs>...>;
  };

  typename States<Space>::type groups_{};
  double time_ = 0.0;
  double cycle_time_ = 0.001;
  std::array<double, static_cast<std::size_t>(kInputCapacity)> inputs_{};
  std::array<double, static_cast<std::size_t>(kParameterCapacity)> parameters_{};
};

}  // namespace concerto::expr
