// One robot's kinematics in one object, for code that has no evaluation context (tools,
// simulators, estimators): a ChainModel (configuration) and its ChainFrames (this update).
#pragma once

#include <Eigen/Core>

#include "concerto/core/frame.hpp"
#include "concerto/kinematics/chain_frames.hpp"
#include "concerto/kinematics/chain_model.hpp"
#include "concerto/kinematics/serial_chain.hpp"

namespace concerto {

// configure(), set_base(), set_tool() (not RT) change the model and recompute the frames
// at the last joint positions (zero after configure()); update(q) (RT) is
// ChainFrames::update on the model. The frame and Jacobian readers are the frames'.
template <int kMaxDof>
class ChainKinematics {
 public:
  static constexpr int kCapacity = kMaxDof;
  using Model = ChainModel<kMaxDof>;
  using Frames = ChainFrames<kMaxDof>;
  using Jacobian = typename Frames::Jacobian;
  using Vector = Eigen::Matrix<double, kMaxDof, 1>;

  template <int kMaxSegments>
  [[nodiscard]] ChainStatus configure(const SerialChain<kMaxSegments>& chain) noexcept {
    q_.setZero();
    const ChainStatus status = model_.configure(chain);
    frames_ = Frames{};
    if (status == ChainStatus::kOk) frames_.update(model_, q_);
    return status;
  }
  [[nodiscard]] ChainStatus set_base(const Frame& base_in_cell) noexcept { return refresh(model_.set_base(base_in_cell)); }
  [[nodiscard]] ChainStatus set_tool(const Frame& tool_in_flange) noexcept { return refresh(model_.set_tool(tool_in_flange)); }

  template <class Derived>
  void update(const Eigen::MatrixBase<Derived>& q) noexcept {
    for (int j = 0; j < model_.dof(); ++j) q_[j] = q[j];
    frames_.update(model_, q_);
  }

  [[nodiscard]] const Model& model() const noexcept { return model_; }
  [[nodiscard]] const Frames& frames() const noexcept { return frames_; }
  [[nodiscard]] int dof() const noexcept { return model_.dof(); }
  [[nodiscard]] int failed_segment() const noexcept { return model_.failed_segment(); }
  [[nodiscard]] const Frame& link_frame(int j) const noexcept { return frames_.link_frame(j); }
  [[nodiscard]] const Frame& flange() const noexcept { return frames_.flange(); }
  [[nodiscard]] const Frame& tool() const noexcept { return frames_.tool(); }
  [[nodiscard]] const Jacobian& flange_jacobian() const noexcept { return frames_.flange_jacobian(); }
  [[nodiscard]] const Jacobian& tool_jacobian() const noexcept { return frames_.tool_jacobian(); }
  [[nodiscard]] const Eigen::Vector3d& joint_axis(int j) const noexcept { return frames_.joint_axis(j); }
  [[nodiscard]] const Eigen::Vector3d& joint_origin(int j) const noexcept { return frames_.joint_origin(j); }
  [[nodiscard]] bool prismatic(int j) const noexcept { return model_.prismatic(j); }
  void point_jacobian(int link, const Eigen::Vector3d& point, Jacobian& out) const noexcept {
    frames_.point_jacobian(link, point, out);
  }

 private:
  ChainStatus refresh(ChainStatus status) noexcept {
    if (status == ChainStatus::kOk && model_.dof() > 0) frames_.update(model_, q_);
    return status;
  }

  Model model_;
  Frames frames_;
  Vector q_ = Vector::Zero();  // the positions of the last update, for a reconfiguration
};

}  // namespace concerto
