#pragma once
/// @file
/// The robot and the scanner head as the compiled collision world sees them: type-erased wrappers around
/// any `kinematics::LinkFrameModel` robot (the OPW robots, `SerialChain<N>`, an integrator's own) and any
/// `kinematics::ScannerModel` head. A query makes one virtual call into the model, with the joints as a
/// plain array (`const double*`), and allocates nothing; the wrappers themselves are built once, with the
/// world.
///
/// Example:
/// @code
/// using namespace laserseq;
/// const collision::RobotLinks robot(kinematics::kuka_kr120r2500pro());  // 6 joints, 7 links, URDF names
/// std::vector<Pose> frames(robot.links());
/// robot.frames(q.data(), frames.data());                                 // base frame, [0] base link
/// const collision::ScannerFrames head(kinematics::TwoMirrorScanner{});
/// const Pose spot_in_flange = head.beam(u.data());
/// @endcode

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "laserseq/core/error.hpp"
#include "laserseq/core/types.hpp"
#include "laserseq/kinematics/concepts.hpp"

namespace laserseq::collision {

/// A robot for the collision world: its joint count, its link frames in the robot base frame, the flange in
/// the last link's frame, the link names and the joint limits. Immutable, cheap to copy (copies share the
/// model), every member `const`, noexcept and safe from several threads at once (as the model's
/// `link_frames` is).
class RobotLinks {
 public:
  /// Wraps a copy of `robot`. Its link names are `robot.link_names()` when it has them (see
  /// kinematics::NamedLinkFrameModel), else "link_0" … "link_<kLinks − 1>". Implicit, so that a world can
  /// be built from the model itself.
  template <kinematics::LinkFrameModel R>
  RobotLinks(const R& robot)  // NOLINT(google-explicit-constructor): a model is a RobotLinks
      : RobotLinks(robot, default_names(robot)) {}

  /// Wraps a copy of `robot` with the given link names (one per link frame, base link first). Throws
  /// laserseq::Error for a wrong count of names.
  template <kinematics::LinkFrameModel R>
  RobotLinks(const R& robot, std::vector<std::string> link_names)
      : model_(std::make_shared<const Model<R>>(robot)),
        dof_(R::kDof),
        links_(R::kLinks),
        names_(std::move(link_names)),
        tip_(robot.tip()),
        lower_(robot.limits().lower),
        upper_(robot.limits().upper) {
    if (names_.size() != static_cast<std::size_t>(R::kLinks))
      throw Error("collision::RobotLinks: " + std::to_string(names_.size()) + " link names for a robot of " +
                  std::to_string(R::kLinks) + " links");
    rest_ = rest_offsets_of(robot);
  }

  /// The number of robot joints.
  [[nodiscard]] int dof() const noexcept { return dof_; }
  /// The number of link frames, the base link included.
  [[nodiscard]] int links() const noexcept { return links_; }
  /// The link names, base link first.
  [[nodiscard]] const std::vector<std::string>& link_names() const noexcept { return names_; }
  /// Writes the `links()` link frames for the `dof()` joints at `q` into `out[0 … links())`, in the robot
  /// base frame ([0] the base link).
  void frames(const double* q, Pose* out) const noexcept { model_->frames(q, nullptr, out); }
  /// frames() placed by `base` (world_T_base): `out[i] = base · frame i`, the product computed once per link
  /// as the model returns its frame.
  void frames(const double* q, const Pose& base, Pose* out) const noexcept { model_->frames(q, &base, out); }
  /// The flange in the robot base frame for the joints at `q`: the last link frame times `tip()` (the
  /// product that places the link geometry, so that the head follows the links exactly; the model's
  /// `forward` equals it to rounding).
  [[nodiscard]] Pose flange(const double* q) const noexcept { return model_->flange(q); }
  /// The flange in the last link's frame.
  [[nodiscard]] const Pose& tip() const noexcept { return tip_; }
  /// The lower joint limits (rad or m).
  [[nodiscard]] const Eigen::VectorXd& lower_limits() const noexcept { return lower_; }
  /// The upper joint limits (rad or m).
  [[nodiscard]] const Eigen::VectorXd& upper_limits() const noexcept { return upper_; }
  /// Per link, where the next link frame's origin sits in the link's frame with every joint at 0 (for a
  /// prismatic next joint: its origin); for the last link, the flange's origin. What robot_capsules spans.
  /// For a SerialChain (and an OpwModel, through its chain) these are the joint origins themselves.
  [[nodiscard]] const std::vector<Vec3>& rest_offsets() const noexcept { return rest_; }

 private:
  struct ModelBase {
    virtual ~ModelBase() = default;
    virtual void frames(const double* q, const Pose* base, Pose* out) const noexcept = 0;
    [[nodiscard]] virtual Pose flange(const double* q) const noexcept = 0;
  };
  template <class R>
  struct Model final : ModelBase {
    explicit Model(const R& r) : robot(r) {}
    void frames(const double* q, const Pose* base, Pose* out) const noexcept override {
      const typename R::Joints joints = Eigen::Map<const typename R::Joints>(q);
      const std::array<Pose, static_cast<std::size_t>(R::kLinks)> f = robot.link_frames(joints);
      if (base) {
        for (std::size_t i = 0; i < f.size(); ++i) out[i] = *base * f[i];
      } else {
        for (std::size_t i = 0; i < f.size(); ++i) out[i] = f[i];
      }
    }
    [[nodiscard]] Pose flange(const double* q) const noexcept override {
      const typename R::Joints joints = Eigen::Map<const typename R::Joints>(q);
      const std::array<Pose, static_cast<std::size_t>(R::kLinks)> f = robot.link_frames(joints);
      return f.back() * robot.tip();
    }
    R robot;
  };

  template <class R>
  static std::vector<std::string> default_names(const R& robot) {
    std::vector<std::string> names;
    if constexpr (kinematics::NamedLinkFrameModel<R>) {
      const std::array<std::string_view, static_cast<std::size_t>(R::kLinks)> given = robot.link_names();
      for (const std::string_view n : given) names.emplace_back(n);
    } else {
      (void)robot;
      for (int i = 0; i < R::kLinks; ++i) names.push_back("link_" + std::to_string(i));
    }
    return names;
  }

  template <class R>
  static std::vector<Vec3> rest_offsets_of(const R& robot) {
    std::vector<Vec3> rest(static_cast<std::size_t>(R::kLinks));
    if constexpr (requires { robot.chain().joints(); }) {  // a model holding its chain (OpwModel)
      return rest_offsets_of(robot.chain());
    } else if constexpr (requires { robot.joints()[0].origin; } && R::kLinks == R::kDof + 1) {  // a SerialChain
      for (std::size_t i = 0; i + 1 < rest.size(); ++i) rest[i] = robot.joints()[i].origin.translation();
    } else {
      const std::array<Pose, static_cast<std::size_t>(R::kLinks)> f = robot.link_frames(R::Joints::Zero().eval());
      for (std::size_t i = 0; i + 1 < rest.size(); ++i)
        rest[i] = f[i].inverse(Eigen::Isometry) * f[i + 1].translation();
    }
    rest.back() = Pose(robot.tip()).translation();
    return rest;
  }

  std::shared_ptr<const ModelBase> model_;
  int dof_ = 0, links_ = 0;
  std::vector<std::string> names_;
  Pose tip_ = Pose::Identity();
  Eigen::VectorXd lower_, upper_;
  std::vector<Vec3> rest_;
};

/// A scanner head for the collision world: its joint count, the head frame on the flange, and the focal
/// spot frame. Immutable, cheap to copy (copies share the model), every member `const`, noexcept and safe
/// from several threads at once.
class ScannerFrames {
 public:
  /// Wraps a copy of `scanner`. Implicit, so that a world can be built from the model itself.
  template <kinematics::ScannerModel S>
  ScannerFrames(const S& scanner)  // NOLINT(google-explicit-constructor): a model is a ScannerFrames
      : model_(std::make_shared<const Model<S>>(scanner)), dof_(S::kDof), mount_(scanner.mount()) {}

  /// The number of scanner joints.
  [[nodiscard]] int dof() const noexcept { return dof_; }
  /// The head frame in the flange frame (flange_T_head).
  [[nodiscard]] const Pose& mount() const noexcept { return mount_; }
  /// The focal-spot frame in the flange frame for the `dof()` scanner joints at `u`.
  [[nodiscard]] Pose beam(const double* u) const noexcept { return model_->beam(u); }
  /// The focal-spot frame in the head frame: the scanner's own `head_beam(u)` when it has one (as
  /// kinematics::TwoMirrorScanner does), else mount()⁻¹ · beam(u).
  [[nodiscard]] Pose head_beam(const double* u) const noexcept { return model_->head_beam(u); }

 private:
  struct ModelBase {
    virtual ~ModelBase() = default;
    [[nodiscard]] virtual Pose beam(const double* u) const noexcept = 0;
    [[nodiscard]] virtual Pose head_beam(const double* u) const noexcept = 0;
  };
  template <class S>
  struct Model final : ModelBase {
    explicit Model(const S& s) : scanner(s), mount_inv(Pose(s.mount()).inverse(Eigen::Isometry)) {}
    [[nodiscard]] Pose beam(const double* u) const noexcept override {
      const typename S::Joints joints = Eigen::Map<const typename S::Joints>(u);
      return scanner.beam(joints);
    }
    [[nodiscard]] Pose head_beam(const double* u) const noexcept override {
      const typename S::Joints joints = Eigen::Map<const typename S::Joints>(u);
      if constexpr (requires {
                      { scanner.head_beam(joints) } -> std::convertible_to<Pose>;
                    })
        return scanner.head_beam(joints);
      else
        return mount_inv * Pose(scanner.beam(joints));
    }
    S scanner;
    Pose mount_inv;
  };

  std::shared_ptr<const ModelBase> model_;
  int dof_ = 0;
  Pose mount_ = Pose::Identity();
};

}  // namespace laserseq::collision
